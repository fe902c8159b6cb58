// The speed decision per operation mode (Cho et al. 2009, section 3, Fig. 5): from the previewed
// wheel-track profiles, assess the road (roughness with the discrete features taken out, steps, slope),
// then for each mode find the highest speed whose predicted ride criteria (the paper's: the max vertical
// chassis acceleration) stay within the mode's limits: from the database on random roughness, at the
// stated confidence (over the roughness the estimate allows and the cell's road-to-road spread: doc/method.md,
// "Confidence"), and from simulation of the actual profile over
// each discrete bump, step or pothole (and, with verification on, over tiles covering the preview). The
// simulations are of stretches (stretch_simulation.h), shared by every mode: one a_max(V) per stretch on
// a grid of speeds, refined per mode towards its limit. The preview is also cut into windows, each decided
// on its own, and a braking envelope turns them into the speed profile along the path.
//
// SpeedDecider is immutable (its simulation pool is thread-safe); the scratch space, the cache of
// simulated runs, the cost estimate of the time budget and its clock live in a DecisionWorkspace, one per
// deciding thread.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "terrain_speed_arbiter/core/common/decision_clock.h"
#include "terrain_speed_arbiter/core/common/status.h"
#include "terrain_speed_arbiter/core/database/accel_database.h"
#include "terrain_speed_arbiter/core/decision/operation_modes.h"
#include "terrain_speed_arbiter/core/decision/passability.h"
#include "terrain_speed_arbiter/core/decision/speed_profile.h"
#include "terrain_speed_arbiter/core/decision/speed_search.h"
#include "terrain_speed_arbiter/core/decision/stretch_simulation.h"
#include "terrain_speed_arbiter/core/dynamics/ride_criteria.h"
#include "terrain_speed_arbiter/core/dynamics/simulator.h"
#include "terrain_speed_arbiter/core/roughness/features.h"
#include "terrain_speed_arbiter/core/roughness/road_psd.h"
#include "terrain_speed_arbiter/core/terrain/track_profile.h"

namespace tsa {

/// Where a mode's predicted acceleration came from (values of SpeedLimit.msg SOURCE_*).
enum class LimitSource { kDatabase = 0, kSimulation = 1, kFallback = 2 };
/// "database", "simulation", "fallback".
const char* LimitSourceName(LimitSource source);

/// How the first guess V1 is made.
enum class FirstGuess {
  kDatabaseInverse,  ///< the database's highest speed within the limit at the assessed roughness
  kFuzzy,            ///< the paper's fuzzy inference from obstacle height, roughness and slope
};

/// Options of the decision.
struct SpeedDecisionOptions {
  SpeedSearchOptions search;           ///< min speed, tolerance, evaluations (its time budget is ignored: see below)
  /// The probability with which a decided speed keeps every limit of the mode on random road, in (0.5,
  /// 0.999): the database is read at the confidence's quantile of a new road's value over the roughness
  /// the estimate allows and the cell's road-to-road spread (AccelStatistic::kPosteriorQuantile; where an
  /// estimate states no spread, at its bound and the cell's quantile, each at sqrt(confidence)).
  double confidence = 0.9;
  /// The database statistic of the point estimate (the paper's: the cell mean at the estimated
  /// S(Omega0)), reported beside the decision (ModeDecision::speed_at_point_estimate_mps); its criterion
  /// is ignored.
  AccelLookupOptions lookup;
  SpeedWindowOptions windows;          ///< windows of the speed profile (10 m every 5 m)
  RoadPsdOptions psd;                  ///< roughness estimate of the whole preview
  RoadFeatureOptions features;         ///< steps, bumps, slope detectors
  FirstGuess first_guess = FirstGuess::kDatabaseInverse;
  StretchOptions stretches;            ///< how features and tiles are simulated
  bool verify = false;                 ///< simulate the preview (tiles of it) to verify every decision
  /// Time on the workspace's clock for the simulations of one decision, every mode together [s], > 0.
  double decision_budget_s = 0.06;
  /// Threads of the decider's simulation pool besides the deciding one, >= 0; -1: the hardware
  /// concurrency minus one, at least one. A modelled clock counts a batch of simulations as run on this
  /// many plus one lanes, so offline decisions depend on it, not on the machine.
  int simulation_threads = -1;
  /// Rounds of refinement of each mode's speed between the grid speeds (one batch of simulations each), >= 0.
  int refine_rounds = 3;
  /// Starting estimate of the time per simulated second [s/s], >= 0; 0: the calibration (a flat run).
  double initial_simulation_cost_s_per_s = 0.0;
  double unverified_margin = 0.2;      ///< when simulation cannot finish: database answer for (1 - margin) a_lim, in [0, 1)
  /// A simulated stretch (a feature, a tile) allows its answer / (1 + this) [1], in [0, 0.5]: a vehicle
  /// holds its speed command only within a few per cent (its drive sags and surges over a bump, and it
  /// arrives off its command after a change), and over a bump a_max can rise 3 to 4 % per 1 % of speed (the
  /// reference vehicle over a 0.12 m cosine bump 0.6 m long near 4.8 m/s). The answer's simulated speed
  /// stays in StretchAnswer::search.
  double speed_tracking_margin = 0.03;
  /// A step, bump or pothole is "discrete" (decided by simulation, not the random-road database) when it
  /// is at least feature_height_m high and stands out of the road's own roughness: at least
  /// feature_sigma_factor times the height standard deviation sigma the assessed S(Omega0) gives at
  /// wavelengths up to a wheel diameter. Random roads hold steps of their own, which the database has
  /// seen: on 30 m previews of the paper's PSD the largest detector reading is 5.3 sigma in the median,
  /// 7.5 sigma at the 99th percentile (8.0 on 60 m), whatever the class (doc/method.md, step 4); the
  /// default flags about 1 % of random previews.
  double feature_height_m = 0.1;       ///< [m], > 0
  double feature_sigma_factor = 8.0;   ///< >= 0
  /// A tile below the database (see StretchOptions::below_database_tile_length_m) keeps each limit with
  /// this margin, a_max <= (1 - margin) x limit, in [0, 1): one run from rest on 5 m of rough road at a
  /// walking pace, against the database's statistics of whole roads, does not see the chassis state the
  /// vehicle brings to it.
  double below_database_margin = 0.2;
  double min_valid_fraction = 0.98;    ///< a window with less known data gets the unknown-terrain speed, in (0, 1]
  /// Speed on previews or windows with unknown stretches, and on previews too short to assess [m/s], >= 0.
  /// Per mode it is lowered where the database's roughest level with an answer there exceeds the mode's
  /// limit at it (SpeedDecider::UnknownTerrainSpeedMps).
  double unknown_terrain_speed_mps = 1.0;
  double a_brake_mps2 = 2.0;           ///< braking deceleration of the envelope [m/s^2], > 0
  double profile_ds_m = 0.5;           ///< spacing of the speed profile samples [m], > 0

  bool IsValid(std::string* why) const;
};

/// The assessed road (fields of RoadAssessment.msg).
struct RoadAssessment {
  Status status;                    ///< failure ("insufficient data: ...") when the roughness could not be estimated
  double preview_length_m = 0.0;    ///< [m], the ground under the vehicle included
  double behind_vehicle_m = 0.0;    ///< the preview begins this far behind the vehicle's reference point (TrackProfiles) [m]
  double valid_fraction = 0.0;      ///< [0, 1]
  /// Preview samples (both tracks) whose height used map cells filled across small holes
  /// (TrackExtractionResult::hole_filled_samples); 0 for profiles given directly.
  std::size_t hole_filled_samples = 0;
  double s0_micro_m3 = 0.0;        ///< S(Omega0) [1e-6 m^3] (paper)
  char road_class = '\0';           ///< 'A'..'H' (paper)
  int sub_level = 0;                ///< 1..6 (0 = none)
  double iso8608_gd_n0_micro_m3 = 0.0;       ///< Gd(n0) [1e-6 m^3] (ISO 8608:2016)
  char iso8608_class = '\0';        ///< 'A'..'H' (ISO 8608:2016)
  /// Upper bound of S(Omega0) at probability sqrt(SpeedDecisionOptions::confidence)
  /// (RoughnessUpperBound) [1e-6 m^3].
  double s0_bound_micro_m3 = 0.0;
  double max_step_height_m = 0.0;   ///< largest step, bump or pothole [m]
  double max_grade_rad = 0.0;       ///< [rad]
  double max_cross_slope_rad = 0.0;  ///< [rad]
  RoadPsdEstimate psd;              ///< the full estimate (of the passable part when a stretch is impassable), discrete features taken out
  RoadFeatures features;            ///< the full feature list
  /// The discrete features (SpeedDecider::DiscreteFeatureHeightM) as stretches by increasing s, merged
  /// where close: taken out of the roughness estimate, decided by simulation.
  std::vector<Stretch> discrete_stretches;
  /// Stretches the vehicle cannot cross (passability.h), by increasing s. With any, the roughness is
  /// assessed, and the modes decided, on the preview before stop_s_m only, and the vehicle stops there.
  std::vector<ImpassableStretch> impassable;
  double stop_s_m = 0.0;            ///< where the vehicle's reference point must stop: before the first stretch, by the front axle [m]
};

/// The decision for one mode.
struct ModeDecision {
  Status status;                     ///< failure only on misuse; run-time trouble falls back with a reason
  std::string mode;
  double accel_limit_mps2 = 0.0;     ///< the mode's a_lim [m/s^2] (0 when it has no peak limit)
  std::vector<CriterionLimit> limits;  ///< every limit of the mode (ModeLimits), the first its reference
  /// The criterion that binds at max_speed: the one nearest its limit there (CriterionKey); empty on a
  /// fallback.
  std::string binding_criterion;
  double confidence = 0.0;           ///< SpeedDecisionOptions::confidence the decision holds with
  /// The speed the same decision gives at the roughness's point estimate and the cell's
  /// AccelLookupOptions statistic (the paper's rule) [m/s]: max_speed_mps's margin is the difference.
  double speed_at_point_estimate_mps = 0.0;
  /// Every criterion predicted at max_speed where known (the database's statistic at the confidence, or
  /// the simulation's values); NaN elsewhere.
  RideCriteriaValues predicted;
  double speed_cap_mps = 0.0;        ///< min(mode cap, vehicle speed limit) [m/s]
  double max_speed_mps = 0.0;        ///< commanded at the vehicle: the speed profile at s = 0 [m/s]
  double predicted_accel_mps2 = std::numeric_limits<double>::quiet_NaN();  ///< a_max expected at max_speed [m/s^2] (predicted's peak)
  LimitSource source = LimitSource::kFallback;
  bool verified = false;             ///< the preview's speed was confirmed by simulation
  bool degraded = false;             ///< stands with a caveat (see reason)
  std::string reason;                ///< why fallback or degraded; notes otherwise
  double solve_time_s = 0.0;         ///< wall time of the decision it came from, every mode decided with it together [s]
  /// The model check's scale the decision applied to the model's predictions (SpeedDecider::Decide): 1
  /// when none; `predicted` and predicted_accel_mps2 include it.
  double ride_scale = 1.0;
  /// The whole-preview search (the paper's Table 2 columns); its accelerations are the mode's ride index
  /// (SpeedDecider's: each criterion over its limit, in the unit of the first limit; a_max for the paper's modes).
  SpeedSearchResult search;
  WindowSpeeds windows;              ///< per-window speeds before the envelope
  SpeedProfile profile;              ///< braking envelope along the preview (s from the preview start)
};

/// The simulations of one decision.
struct SimulationCounts {
  int stretches = 0;   ///< stretches simulated (features, and tiles with verification)
  int runs = 0;        ///< simulations run for this decision
  int reused = 0;      ///< simulations served by the cache of earlier decisions
  int skipped = 0;     ///< simulations the time budget left out
  double simulated_s = 0.0;  ///< simulated time of the runs [s]
};

/// All modes on one preview.
struct SpeedDecisions {
  RoadAssessment road;
  std::vector<ModeDecision> modes;  ///< in the order of the modes given
  SimulationCounts simulations;     ///< shared by the modes
};

/// The roughness estimated on one window along the path (SplitIntoPathWindows), kept while the heights in
/// it are unchanged: a window the preview has started to leave behind keeps the estimate it had.
struct WindowRoughnessMemo {
  long path_index = 0;
  double ds_m = 0.0;
  long first_k = 0;                         ///< lattice index round(s / ds) of its first sample
  std::vector<double> z_left_m, z_right_m;  ///< the heights it was estimated on (NaN where unknown)
  double s0_micro_m3 = 0.0;
  double s0_bound_micro_m3 = 0.0;           ///< its upper bound at the decision's confidence
  double degrees_of_freedom = 0.0;          ///< RoughnessBound::degrees_of_freedom of its estimate
};

/// A roughness as the decision reads the database with it: the point estimate, its spread and its upper
/// bound.
struct RoughnessBound {
  double s0_micro_m3 = 0.0;        ///< [1e-6 m^3]
  double s0_bound_micro_m3 = 0.0;  ///< at probability sqrt(confidence) (RoughnessUpperBound) [1e-6 m^3]
  /// The estimate's chi-square degrees of freedom (RoughnessPosteriorDof): the database is read over the
  /// roughness they allow (AccelStatistic::kPosteriorQuantile at the confidence). 0: no stated spread
  /// (an estimate bounded by the noise, a level taken as it is): read at the bound, the cell's quantile
  /// at sqrt(confidence).
  double degrees_of_freedom = 0.0;
};

/// The degrees of freedom a RoughnessBound reads an estimate with: its own when it succeeded, states them
/// (>= 2, finite) and is not bounded by the noise (then its S(Omega0) is already an upper bound); else 0.
double RoughnessPosteriorDof(const RoadPsdEstimate& estimate);

/// A stretch's last complete simulated answer for one limit, held for the decisions after it.
struct HeldAnswer {
  StretchKind kind = StretchKind::kFeature;
  double begin_m = 0.0, end_m = 0.0;  ///< the stretch's cause range [m]
  std::vector<CriterionLimit> limits;   ///< the limits it answers
  double cap_mps = 0.0;                 ///< and the cap (the stretch's ceiling where lower)
  double ds_m = 0.0;
  long first_k = 0;                         ///< lattice index round(s / ds) of the first height kept
  std::vector<double> z_left_m, z_right_m;  ///< the heights under the stretch it was simulated on
  SpeedSearchResult search;
  RideCriteriaValues criteria;              ///< every criterion at its speed
};

/// The mutable working data of decisions: simulation and estimator scratch, the simulations of the
/// latest preview (shared by its modes), the cost estimate the time budget uses and the clock. One per
/// thread that decides; a SpeedDecider itself is immutable and may be shared. A workspace serves one
/// decider at a time: a decider given a workspace another one used starts it afresh (the clock kept).
struct DecisionWorkspace {
  explicit DecisionWorkspace(DecisionClock clock_in) : clock(clock_in) {}

  std::uint64_t decider_id = 0;  ///< the decider this workspace's contents belong to (0: none)

  /// Wall time the budget expects per simulated second [s/s] (0 until the first budgeted search). Runs
  /// that measure more raise it at once; a search the estimate blocked lowers it by a fifth, not below
  /// the floor: the calibration (a flat run, on the clock's CPU time), twice its cost.
  double simulation_cost_s_per_s = 0.0;
  double simulation_cost_floor_s_per_s = 0.0;

  DecisionClock clock;
  SimulationWorkspace simulation;
  std::unique_ptr<RoadPsdEstimator> preview_estimator;
  std::unique_ptr<RoadPsdEstimator> window_estimator;
  std::unique_ptr<RoadFeatureExtractor> feature_extractor;
  RunCache runs;                   ///< simulated runs, reused while what they ran on is unchanged
  /// The stretches' last complete answers (of the latest preview), used when a decision's budget leaves
  /// a stretch's runs out and the heights under it are still those of the answer (StretchOptions).
  std::vector<HeldAnswer> held;
  std::vector<WindowRoughnessMemo> window_roughness;  ///< of the latest preview's windows
  TrackProfiles passable_preview;  ///< the preview before RoadAssessment::stop_s_m
  TrackProfiles masked_preview;    ///< the preview with its discrete stretches unknown (NaN)
  TrackProfiles bridged_preview;   ///< the preview with its discrete stretches bridged (for tiles below the database)
  TrackProfiles window_scratch;
  RoadPsdEstimate window_estimate;
};

/// The decision maker: the vehicle's simulator, the database, the modes and the options, immutable
/// after construction; every decision takes the workspace it works in.
class SpeedDecider {
 public:
  /// `simulator` and `database` must outlive the decider. Throws std::invalid_argument on invalid
  /// options or modes, an empty database, or a vehicle that does not rest on flat ground. The cap of a
  /// mode is min(mode cap, vehicle limit, database top speed).
  SpeedDecider(const Simulator& simulator, const AccelDatabase& database, std::vector<OperationMode> modes,
               const SpeedDecisionOptions& options);
  ~SpeedDecider();
  SpeedDecider(const SpeedDecider&) = delete;
  SpeedDecider& operator=(const SpeedDecider&) = delete;

  const std::vector<OperationMode>& modes() const { return modes_; }
  const SpeedDecisionOptions& options() const { return options_; }
  const Simulator& simulator() const { return simulator_; }
  const AccelDatabase& database() const { return database_; }

  /// Roughness, steps, slopes and impassable stretches of the preview.
  RoadAssessment Assess(const TrackProfiles& preview, DecisionWorkspace* workspace) const;

  /// One mode on a preview already assessed (by Assess on the same preview). Simulations of the preview
  /// are kept in the workspace, so the modes of one preview share them. An impassable stretch gets
  /// speed 0 and the braking envelope stops the vehicle before it; the reason names it.
  ModeDecision DecideMode(const OperationMode& mode, const TrackProfiles& preview, const RoadAssessment& road,
                          DecisionWorkspace* workspace, SimulationCounts* counts = nullptr) const;

  /// Assess, then every mode. With `ride_scale` k != 1 (the model check's scale, model_check.h: the
  /// vehicle's accelerations are k times the model's) every mode is decided on its limits ScaledForRide
  /// by k, and reported with its own limits, its predictions multiplied by k^RideScaleExponent and
  /// ModeDecision::ride_scale k. Throws std::invalid_argument unless k is finite and > 0.
  SpeedDecisions Decide(const TrackProfiles& preview, DecisionWorkspace* workspace, double ride_scale = 1.0) const;

  /// What the vehicle can cross (its file's passability section, or derived).
  const PassabilityLimits& passability() const { return passability_; }

  /// The unknown-terrain speed of a mode [m/s]: options' unknown_terrain_speed_mps (capped by the mode),
  /// lowered to the database's highest speed within the mode's limit on the roughest level that has an
  /// answer at that speed, where that level's a_max there exceeds the limit; 0 where no level has one.
  /// `note` (optional) says why when it was lowered.
  double UnknownTerrainSpeedMps(const OperationMode& mode, std::string* note = nullptr) const;

  /// The database's speed for `mode` on random road of roughness `roughness` (the highest with every limit
  /// kept at every speed up to it, capped by the mode): at the confidence (the bound, the quantile), or
  /// with `at_point` at the point estimate and options().lookup's statistic. For reports and plots.
  SpeedForLimitResult DatabaseSpeed(const OperationMode& mode, const RoughnessBound& roughness, bool at_point) const;

  /// Height from which a step, bump or pothole of an assessed road is discrete (see
  /// SpeedDecisionOptions::feature_sigma_factor) [m].
  double DiscreteFeatureHeightM(const RoadAssessment& road) const;

 private:
  struct ModeSetting;      // one mode's limit, caps, unknown-terrain speed and first guess on this road
  struct StretchAnswer;    // one stretch's simulated speed for one mode
  struct Simulations;      // every stretch's a_max(V) and every mode's answer on it

  ModeSetting Setting(const OperationMode& mode, const RoadAssessment& road) const;
  std::vector<ModeDecision> DecideModes(const std::vector<const OperationMode*>& modes, const TrackProfiles& preview,
                                        const RoadAssessment& road, DecisionWorkspace* workspace,
                                        SimulationCounts* counts) const;
  std::vector<ModeDecision> DecidePassable(const std::vector<const OperationMode*>& modes, const TrackProfiles& preview,
                                           const RoadAssessment& road, DecisionWorkspace* workspace,
                                           SimulationCounts* counts) const;
  // `at_point`: the database at the roughness's point estimate and options_.lookup's statistic (for
  // speed_at_point_estimate_mps) instead of the confidence's bound and quantile.
  void DecideWindows(const ModeSetting& setting, std::size_t mode_index, const TrackProfiles& preview,
                     const RoadAssessment& road, const std::vector<SpeedWindow>& windows,
                     const std::vector<RoughnessBound>& window_roughness, const Simulations& simulations,
                     const SpeedSearchResult& by_database, bool at_point, ModeDecision* decision) const;
  // Every window's S(Omega0) on `preview` (features taken out), from the workspace's memos where unchanged.
  std::vector<RoughnessBound> WindowRoughnesses(const TrackProfiles& preview, const std::vector<SpeedWindow>& windows,
                                                const RoughnessBound& fallback, DecisionWorkspace* workspace) const;
  // Simulation of the stretches (speed_decision_simulation.cpp).
  // `bridged` (or null): the preview the tiles with a speed ceiling run on (its discrete stretches bridged).
  Simulations Simulate(const std::vector<ModeSetting>& settings, const TrackProfiles& preview,
                       const std::vector<Stretch>& stretches, const TrackProfiles* bridged, DecisionWorkspace* workspace) const;
  void Hold(const std::vector<ModeSetting>& settings, const TrackProfiles& preview, Simulations* simulations,
            DecisionWorkspace* workspace) const;
  void Calibrate(DecisionWorkspace* workspace) const;
  void Bind(DecisionWorkspace* workspace) const;  // starts the workspace afresh if another decider used it
  RoughnessBound WindowRoughness(const TrackProfiles& preview, const SpeedWindow& window, const RoughnessBound& fallback,
                                 DecisionWorkspace* workspace) const;
  // How the database is read for a criterion on a roughness: at the confidence (over the estimate's
  // spread, or at its bound: RoughnessBound), or with options_.lookup's statistic at the point estimate.
  struct DatabaseRead {
    double s0_micro_m3 = 0.0;
    AccelLookupOptions options;
  };
  DatabaseRead Read(RideCriterion criterion, const RoughnessBound& roughness, bool at_point) const;
  // The mode's ride index at (speed, roughness) from the database (ModeSetting::Index); `binding`
  // (optional) receives the criterion that gives it.
  AccelLookupResult DatabaseIndex(const std::vector<CriterionLimit>& limits, double speed_mps, const RoughnessBound& roughness,
                                  bool at_point, RideCriterion* binding = nullptr) const;
  // Highest speed with every limit, scaled by `fraction`, kept for every v up to it (the first crossing).
  SpeedForLimitResult DatabaseMaxSpeed(const std::vector<CriterionLimit>& limits, double fraction, const RoughnessBound& roughness,
                                       bool at_point) const;
  // The search on the database for the ride index <= index_limit. `beyond` (optional) receives the reason
  // where the database says the vehicle cannot traverse.
  SpeedSearchResult DatabaseSearch(const ModeSetting& setting, double index_limit, double cap_mps, const RoughnessBound& roughness,
                                   double v1_guess_mps, bool at_point, std::string* beyond) const;
  // The database's answer for a window of roughness `roughness`, and whether the window lies below the
  // database: its lowest speed is already over the limits, on a road not beyond the vehicle, so that only
  // a simulation can tell a lower speed.
  SpeedSearchResult WindowDatabaseSearch(const ModeSetting& setting, const RoughnessBound& roughness, bool at_point,
                                         bool* below_database) const;

  const Simulator& simulator_;
  const AccelDatabase& database_;
  std::vector<OperationMode> modes_;
  SpeedDecisionOptions options_;
  PassabilityLimits passability_;
  std::vector<double> unknown_terrain_speed_mps_;  // UnknownTerrainSpeedMps of each of modes_
  std::uint64_t id_ = 0;                           // unique per decider, for DecisionWorkspace::decider_id
  std::unique_ptr<Simulator> stretch_simulator_;   // the vehicle's simulator with a short flat run-in
  double wheelbase_m_ = 0.0;                       // front to rear wheel centres [m]
  std::unique_ptr<SimulationPool> pool_;
};

}  // namespace tsa
