#include "terrain_speed_arbiter/core/decision/speed_decision.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <chrono>
#include <cstring>

#include "terrain_speed_arbiter/core/common/check.h"
#include "terrain_speed_arbiter/core/decision/fuzzy_first_guess.h"

namespace tsa {
namespace {

double SteadyNowS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Bitwise: NaN marks unknown samples, and NaN != NaN.
bool SamePreview(const TrackProfiles& a, const TrackProfiles& b) {
  const auto same = [](const std::vector<double>& x, const std::vector<double>& y) {
    return x.size() == y.size() && (x.empty() || std::memcmp(x.data(), y.data(), x.size() * sizeof(double)) == 0);
  };
  return a.ds_m == b.ds_m && a.s_start_m == b.s_start_m && a.single_track == b.single_track &&
         same(a.z_left_m, b.z_left_m) && same(a.z_right_m, b.z_right_m);
}

// The preview up to stop_s_m (inclusive) into `out`.
void CutPreview(const TrackProfiles& preview, double stop_s_m, TrackProfiles* out) {
  out->s_start_m = preview.s_start_m;
  out->ds_m = preview.ds_m;
  out->single_track = preview.single_track;
  out->map_cell_m = preview.map_cell_m;
  out->z_left_m.clear();
  out->z_right_m.clear();
  out->noise_var_left_m2.clear();
  out->noise_var_right_m2.clear();
  for (std::size_t i = 0; i < preview.size() && preview.s_m(i) <= stop_s_m; ++i) {
    out->z_left_m.push_back(preview.z_left_m[i]);
    out->z_right_m.push_back(preview.z_right_m[i]);
    if (preview.has_stated_noise()) {
      out->noise_var_left_m2.push_back(preview.noise_var_left_m2[i]);
      out->noise_var_right_m2.push_back(preview.noise_var_right_m2[i]);
    }
  }
}

bool SameSpacing(double a, double b) { return std::abs(a - b) <= 1e-6 * std::max(a, b); }

// Fraction of samples [first, first + count) known on both tracks.
double KnownFraction(const TrackProfiles& profiles, std::size_t first, std::size_t count) {
  if (count == 0) return 0.0;
  std::size_t known = 0;
  for (std::size_t i = first; i < first + count; ++i) {
    if (std::isfinite(profiles.z_left_m[i]) && std::isfinite(profiles.z_right_m[i])) ++known;
  }
  return static_cast<double>(known) / static_cast<double>(count);
}

}  // namespace

const char* LimitSourceName(LimitSource source) {
  switch (source) {
    case LimitSource::kDatabase: return "database";
    case LimitSource::kSimulation: return "simulation";
    case LimitSource::kFallback: return "fallback";
  }
  return "unknown";
}

bool SpeedDecisionOptions::IsValid(std::string* why) const {
  std::string inner;
  if (!search.IsValid(&inner)) return Invalid(why, "search: " + inner);
  if (!lookup.IsValid(&inner)) return Invalid(why, "lookup: " + inner);
  if (!windows.IsValid(&inner)) return Invalid(why, "windows: " + inner);
  if (!psd.IsValid(&inner)) return Invalid(why, "psd: " + inner);
  if (!features.IsValid(&inner)) return Invalid(why, "features: " + inner);
  if (!(std::isfinite(decision_budget_s) && decision_budget_s > 0.0)) return Invalid(why, "decision_budget_s must be finite and > 0");
  if (!(std::isfinite(initial_simulation_cost_s_per_s) && initial_simulation_cost_s_per_s >= 0.0)) {
    return Invalid(why, "initial_simulation_cost_s_per_s must be finite and >= 0");
  }
  if (!(unverified_margin >= 0.0 && unverified_margin < 1.0)) return Invalid(why, "unverified_margin must be in [0, 1)");
  if (!(std::isfinite(feature_height_m) && feature_height_m > 0.0)) return Invalid(why, "feature_height_m must be finite and > 0");
  if (!(std::isfinite(feature_sigma_factor) && feature_sigma_factor >= 0.0)) {
    return Invalid(why, "feature_sigma_factor must be finite and >= 0");
  }
  if (!(min_valid_fraction > 0.0 && min_valid_fraction <= 1.0)) return Invalid(why, "min_valid_fraction must be in (0, 1]");
  if (!(std::isfinite(unknown_terrain_speed_mps) && unknown_terrain_speed_mps >= 0.0)) {
    return Invalid(why, "unknown_terrain_speed_mps must be finite and >= 0");
  }
  if (!(std::isfinite(a_brake_mps2) && a_brake_mps2 > 0.0)) return Invalid(why, "a_brake_mps2 must be finite and > 0");
  if (!(std::isfinite(profile_ds_m) && profile_ds_m > 0.0)) return Invalid(why, "profile_ds_m must be finite and > 0");
  return true;
}

// One mode's limit, caps and first guess on an assessed road.
struct SpeedDecider::ModeSetting {
  double a_lim_mps2 = 0.0;
  double cap_mps = 0.0;             // min(mode cap, vehicle limit)
  double db_cap_mps = 0.0;          // and the database's top speed
  double unknown_speed_mps = 0.0;   // UnknownTerrainSpeedMps(mode)
  double s0_micro_m3 = 0.0;                  // the road's S(Omega0) [1e-6 m^3]
  double v1_mps = std::numeric_limits<double>::quiet_NaN();  // first guess
  double discrete_height_m = 0.0;   // DiscreteFeatureHeightM(road)
};

// The whole preview's speed; `done` when the decision already ended (a fallback filled it in).
struct SpeedDecider::PreviewSpeed {
  bool done = false;
  double speed_mps = 0.0;
  double accel_mps2 = std::numeric_limits<double>::quiet_NaN();
  LimitSource source = LimitSource::kDatabase;
};

SpeedDecider::SpeedDecider(const Simulator& simulator, const AccelDatabase& database, std::vector<OperationMode> modes,
                           const SpeedDecisionOptions& options)
    : simulator_(simulator), database_(database), modes_(std::move(modes)), options_(options) {
  static std::atomic<std::uint64_t> next_id{1};
  id_ = next_id++;
  RequireValid(options_, "SpeedDecider options");
  Require(!database_.empty(), "SpeedDecider database", "a loaded database", "an empty one");
  const PassabilityLimitsResult passability = DerivePassabilityLimits(simulator_.model());
  Require(passability.status.ok, "SpeedDecider vehicle", "a vehicle that rests on flat ground", passability.status.reason);
  passability_ = passability.limits;
  Require(!modes_.empty(), "SpeedDecider modes", "at least one operation mode", 0);
  for (const OperationMode& mode : modes_) {
    RequirePositive(mode.accel_limit_mps2, "SpeedDecider mode " + mode.name + " accel_limit_mps2");
    RequirePositive(mode.speed_cap_mps, "SpeedDecider mode " + mode.name + " speed_cap_mps");
    unknown_terrain_speed_mps_.push_back(UnknownTerrainSpeedMps(mode));
  }
}

void SpeedDecider::Bind(DecisionWorkspace* ws) const {
  if (ws->decider_id == id_) return;
  *ws = DecisionWorkspace(ws->clock);
  ws->decider_id = id_;
}

void SpeedDecider::Calibrate(DecisionWorkspace* ws) const {
  if (ws->simulation_cost_floor_s_per_s > 0.0) return;
  // The cost of simulation, once per workspace (a short flat run), so the time budget is kept from the
  // first search on. On CPU time, not wall time: a start under load (the node starting beside a map
  // server) would otherwise set a cost that blocks every simulation, and blocked simulations never
  // measure a better one. Twice the flat run's cost: rough roads take about 1.75 times as many Newton
  // iterations.
  TrackProfiles flat;
  flat.ds_m = 0.05;
  flat.z_left_m.assign(241, 0.0);
  flat.z_right_m.assign(241, 0.0);
  const double cpu_start_s = ws->clock.CpuNowS();
  const SimulationResult calibration =
      simulator_.Run(flat, std::min(5.0, simulator_.model().params().speed_limit_mps), &ws->simulation);
  ws->clock.Simulated(calibration.sim_time_s);
  const double cpu_s = ws->clock.CpuNowS() - cpu_start_s;
  ws->simulation_cost_floor_s_per_s =
      calibration.sim_time_s > 0.0 && cpu_s > 0.0 ? 2.0 * cpu_s / calibration.sim_time_s : 0.01;
  ws->simulation_cost_s_per_s = options_.initial_simulation_cost_s_per_s > 0.0 ? options_.initial_simulation_cost_s_per_s
                                                                              : ws->simulation_cost_floor_s_per_s;
}

RoadAssessment SpeedDecider::Assess(const TrackProfiles& preview, DecisionWorkspace* ws) const {
  Bind(ws);
  RoadAssessment road;
  const std::string problem = preview.Inconsistency();
  if (!problem.empty()) {
    road.status = Status::Failure("invalid preview: " + problem);
    return road;
  }
  road.preview_length_m = preview.length_m();
  road.valid_fraction = preview.valid_fraction();
  if (preview.size() < 2) {
    road.status = Status::Failure("insufficient data: the preview holds fewer than two samples");
    return road;
  }
  if (!ws->preview_estimator || !SameSpacing(ws->preview_estimator->ds_m(), preview.ds_m)) {
    try {
      ws->preview_estimator = std::make_unique<RoadPsdEstimator>(options_.psd, preview.ds_m);
    } catch (const std::invalid_argument& error) {
      ws->preview_estimator.reset();
      road.status = Status::Failure(std::string("insufficient data: ") + error.what());
      return road;
    }
  }
  // The roughness estimate of the whole preview gives the measurement noise the feature detectors
  // allow for (re-estimated below on the passable part when a stretch is impassable).
  ws->preview_estimator->Estimate(preview, &road.psd);
  const double noise_sigma_m = road.psd.status.ok ? road.psd.noise_sigma_m : 0.0;
  if (!ws->feature_extractor) ws->feature_extractor = std::make_unique<RoadFeatureExtractor>(options_.features);
  ws->feature_extractor->Extract(preview, &road.features, noise_sigma_m);
  road.max_step_height_m = road.features.max_step_m;
  road.max_grade_rad = road.features.max_grade_rad;
  road.max_cross_slope_rad = road.features.max_cross_slope_rad;
  road.stop_s_m = preview.s_m(preview.size() - 1);
  const TrackProfiles* assessed = &preview;
  if (road.features.status.ok) road.impassable = FindImpassableStretches(preview, road.features, passability_);
  if (!road.impassable.empty()) {
    // The roughness of the ground the vehicle can drive, not of the wall ahead of it.
    road.stop_s_m = road.impassable.front().s_start_m - passability_.front_axle_ahead_m;
    CutPreview(preview, road.stop_s_m, &ws->passable_preview);
    assessed = &ws->passable_preview;
    if (ws->passable_preview.size() < 2) {
      road.status = Status::Failure("insufficient data: an impassable stretch lies at the vehicle");
      return road;
    }
  }
  if (assessed != &preview) ws->preview_estimator->Estimate(*assessed, &road.psd);
  if (!road.psd.status.ok) {
    road.status = road.psd.status;
    return road;
  }
  road.s0_micro_m3 = road.psd.s0_micro_m3;
  road.road_class = road.psd.level.road_class;
  road.sub_level = road.psd.level.sub_level;
  road.iso8608_gd_n0_micro_m3 = road.psd.iso8608_gd_n0_micro_m3;
  road.iso8608_class = road.psd.iso8608_class;
  road.status = road.features.status.ok ? Status::Ok() : road.features.status;
  return road;
}

double SpeedDecider::DiscreteFeatureHeightM(const RoadAssessment& road) const {
  // Height variance of the paper's PSD above n_c = 1 / wheel diameter (where n > Omega0, slope N2 = 1.5):
  // integral of S0 (n / n0)^-1.5 dn from n_c to infinity = 2 S0 n0^1.5 / sqrt(n_c).
  const double s0_m3 = std::max(road.s0_micro_m3, 0.0) * 1e-6;
  const double n0 = 1.0 / (2.0 * 3.14159265358979323846);
  const double n_c = 1.0 / options_.features.wheel_diameter_m;
  const double sigma_m = std::sqrt(2.0 * s0_m3 * std::pow(n0, 1.5) / std::sqrt(n_c));
  return std::max(options_.feature_height_m, options_.feature_sigma_factor * sigma_m);
}

double SpeedDecider::PredictedSimulationS(const TrackProfiles& preview, double speed_mps,
                                          const DecisionWorkspace& ws) const {
  for (const auto& cached : ws.simulations) {
    if (cached.first == speed_mps) return 0.0;
  }
  const VehicleParams& p = simulator_.model().params();
  const double wheelbase_m = std::abs(p.pivot_m[0].x() - p.pivot_m[2].x()) + 2.0 * p.wheel_radius_m;
  const double simulated_s = (simulator_.options().run_in_length_m + preview.length_m() + wheelbase_m) / speed_mps;
  return simulated_s * ws.simulation_cost_s_per_s;
}

AccelSample SpeedDecider::SimulatedAccel(const TrackProfiles& preview, double speed_mps, DecisionWorkspace* ws) const {
  for (const auto& cached : ws->simulations) {
    if (cached.first == speed_mps) return cached.second;
  }
  AccelSample sample;
  const double start_s = ws->clock.NowS();
  const SimulationResult run = simulator_.Run(preview, speed_mps, &ws->simulation);
  ws->clock.Simulated(run.sim_time_s);
  const double spent_s = ws->clock.NowS() - start_s;
  if (run.sim_time_s > 0.0 && spent_s > 0.0) {
    // Rough roads cost more Newton iterations: follow a slower cost at once, a faster one gradually.
    const double measured = spent_s / run.sim_time_s;
    ws->simulation_cost_s_per_s = std::max(measured, 0.8 * ws->simulation_cost_s_per_s + 0.2 * measured);
  }
  sample.status = run.status;
  if (run.status.ok) sample.a_max_mps2 = run.a_max_mps2;
  ws->simulations.emplace_back(speed_mps, sample);
  return sample;
}

SpeedSearchResult SpeedDecider::DatabaseSearch(double a_lim_mps2, double cap_mps, double s0_micro_m3, double v1_guess_mps,
                                               std::string* beyond) const {
  // Where the database knows the vehicle cannot go (rougher than its roughest level, or its runs failed
  // there), a_max is beyond every limit: the search goes below it, to 0 when nothing is left.
  const AccelAtSpeed lookup = [this, s0_micro_m3, beyond](double speed_mps) {
    const AccelLookupResult found = database_.Lookup(speed_mps, s0_micro_m3, options_.lookup);
    if (!found.status.ok && found.beyond_vehicle) {
      if (beyond != nullptr) *beyond = found.status.reason;
      return AccelSample{Status::Ok(), std::numeric_limits<double>::infinity()};
    }
    return AccelSample{found.status, found.a_mps2};
  };
  SpeedSearchOptions search = options_.search;
  search.time_budget_s = std::numeric_limits<double>::infinity();
  return SearchSpeed(v1_guess_mps, a_lim_mps2, cap_mps, lookup, search);
}

double SpeedDecider::WindowRoughness(const TrackProfiles& preview, const SpeedWindow& window, double fallback_s0_micro_m3,
                                     DecisionWorkspace* ws) const {
  if (!ws->window_estimator || !SameSpacing(ws->window_estimator->ds_m(), preview.ds_m)) {
    RoadPsdOptions psd = options_.psd;
    psd.segment_length_m = options_.windows.window_length_m / 3.0;
    psd.max_segment_length_m = std::max(psd.max_segment_length_m, psd.segment_length_m);
    try {
      ws->window_estimator = std::make_unique<RoadPsdEstimator>(psd, preview.ds_m);
    } catch (const std::invalid_argument&) {
      ws->window_estimator.reset();
      return fallback_s0_micro_m3;
    }
  }
  TrackProfiles& scratch = ws->window_scratch;
  scratch.ds_m = preview.ds_m;
  scratch.s_start_m = preview.s_m(window.first_sample);
  scratch.single_track = preview.single_track;
  scratch.z_left_m.assign(preview.z_left_m.begin() + window.first_sample,
                          preview.z_left_m.begin() + window.first_sample + window.sample_count);
  scratch.z_right_m.assign(preview.z_right_m.begin() + window.first_sample,
                           preview.z_right_m.begin() + window.first_sample + window.sample_count);
  scratch.map_cell_m = preview.map_cell_m;
  scratch.noise_var_left_m2.clear();
  scratch.noise_var_right_m2.clear();
  if (preview.has_stated_noise()) {
    scratch.noise_var_left_m2.assign(preview.noise_var_left_m2.begin() + window.first_sample,
                                     preview.noise_var_left_m2.begin() + window.first_sample + window.sample_count);
    scratch.noise_var_right_m2.assign(preview.noise_var_right_m2.begin() + window.first_sample,
                                      preview.noise_var_right_m2.begin() + window.first_sample + window.sample_count);
  }
  ws->window_estimator->Estimate(scratch, &ws->window_estimate);
  return ws->window_estimate.status.ok ? ws->window_estimate.s0_micro_m3 : fallback_s0_micro_m3;
}

SpeedDecider::ModeSetting SpeedDecider::Setting(const OperationMode& mode, const RoadAssessment& road) const {
  ModeSetting setting;
  setting.a_lim_mps2 = mode.accel_limit_mps2;
  setting.cap_mps = std::min(mode.speed_cap_mps, simulator_.model().params().speed_limit_mps);
  setting.db_cap_mps = std::min(setting.cap_mps, database_.speeds_mps().back());
  setting.unknown_speed_mps = -1.0;  // checked at construction for the decider's own modes
  for (std::size_t m = 0; m < modes_.size(); ++m) {
    if (modes_[m].name == mode.name && modes_[m].accel_limit_mps2 == mode.accel_limit_mps2 &&
        modes_[m].speed_cap_mps == mode.speed_cap_mps) {
      setting.unknown_speed_mps = unknown_terrain_speed_mps_[m];
    }
  }
  if (setting.unknown_speed_mps < 0.0) setting.unknown_speed_mps = UnknownTerrainSpeedMps(mode);
  setting.s0_micro_m3 = road.s0_micro_m3;
  setting.discrete_height_m = DiscreteFeatureHeightM(road);
  if (!road.status.ok) return setting;
  if (options_.first_guess == FirstGuess::kFuzzy) {
    setting.v1_mps = FuzzyFirstGuess({road.max_step_height_m, setting.s0_micro_m3, std::max(road.max_grade_rad, road.max_cross_slope_rad)},
                                     setting.cap_mps);
  } else {
    const SpeedForLimitResult inverse = database_.MaxSpeedWithin(setting.a_lim_mps2, setting.s0_micro_m3, options_.lookup);
    if (inverse.status.ok) setting.v1_mps = inverse.speed_mps;
  }
  return setting;
}

// The unknown-terrain speed over the whole preview, or less where the database already asks for less (a
// bump on a road the database says is too rough: the bump can only add to the road's own accelerations).
namespace {
void FallBack(const std::string& why, double speed_mps, double preview_length_m, ModeDecision* decision) {
  decision->source = LimitSource::kFallback;
  decision->max_speed_mps = speed_mps;
  decision->reason = why;
  decision->degraded = true;
  decision->profile = SpeedProfile{{0.0, std::max(preview_length_m, 0.0)}, {speed_mps, speed_mps}};
}
}  // namespace

SpeedDecider::PreviewSpeed SpeedDecider::SimulatedPreviewSpeed(const ModeSetting& setting, const TrackProfiles& preview,
                                                               const RoadAssessment& road, bool has_feature,
                                                               const SpeedSearchResult& by_database, DecisionWorkspace* ws,
                                                               ModeDecision* decision) const {
  PreviewSpeed out;
  Calibrate(ws);
  if (!SamePreview(ws->simulated_preview, preview)) {
    ws->simulated_preview = preview;
    ws->simulations.clear();
  }
  SpeedSearchOptions search = options_.search;
  search.time_budget_s = options_.decision_budget_s;
  search.predicted_evaluation_s = [this, &preview, ws](double speed_mps) { return PredictedSimulationS(preview, speed_mps, *ws); };
  const double v1_sim = by_database.status.ok && by_database.v_det_mps > 0.0 ? by_database.v_det_mps : setting.v1_mps;
  const AccelAtSpeed simulated = [this, &preview, ws](double speed_mps) { return SimulatedAccel(preview, speed_mps, ws); };
  const DecisionClock& clock = ws->clock;
  decision->search = SearchSpeed(v1_sim, setting.a_lim_mps2, setting.cap_mps, simulated, search, [&clock] { return clock.NowS(); });
  const SpeedSearchResult& found = decision->search;
  if (found.deadline_hit && found.evaluations == 0) {
    // Blocked by the cost estimate: let it fall towards the calibrated CPU cost, so that a simulation is
    // tried again and measures the machine as it is now (a slow one raises the estimate again at once).
    ws->simulation_cost_s_per_s = std::max(ws->simulation_cost_floor_s_per_s, 0.8 * ws->simulation_cost_s_per_s);
  }
  const double margin_a_lim = setting.a_lim_mps2 * (1.0 - options_.unverified_margin);
  if (found.status.ok) {
    out.speed_mps = found.v_det_mps;
    out.accel_mps2 = found.a_max_mps2;
    out.source = LimitSource::kSimulation;
    decision->verified = true;
    if (found.deadline_hit) decision->reason = "simulation search stopped at the time budget";
    if (!found.checked_below) {
      // The answer was simulated, but not every check speed below it: a resonance there is not ruled out.
      decision->degraded = true;
      decision->reason = "simulation search stopped at the time budget before every speed below " +
                         DescribeValue(found.v_det_mps) + " m/s was simulated";
    }
  } else if (!has_feature) {
    // Verification could not finish: the database answer for a reduced limit, marked unverified.
    const SpeedSearchResult margin = DatabaseSearch(margin_a_lim, setting.db_cap_mps, setting.s0_micro_m3, setting.v1_mps, nullptr);
    if (!margin.status.ok) {
      FallBack("verification failed (" + found.status.reason + ") and database: " + margin.status.reason,
               setting.unknown_speed_mps, road.preview_length_m, decision);
      out.done = true;
      return out;
    }
    out.speed_mps = margin.v_det_mps;
    out.accel_mps2 = margin.a_max_mps2;
    decision->degraded = true;
    decision->reason = "unverified (" + found.status.reason + "): database answer with margin " +
                       DescribeValue(options_.unverified_margin);
  } else {
    // A feature within the passability limits whose simulation failed: the database's answer with margin
    // for the road around it (0 where the database has none), never more than the database gives. When
    // the simulation did not even run (the time budget), nothing is known of the feature's response:
    // no more than the unknown-terrain speed either.
    const SpeedSearchResult margin = DatabaseSearch(margin_a_lim, setting.db_cap_mps, setting.s0_micro_m3, setting.v1_mps, nullptr);
    double speed = margin.status.ok ? margin.v_det_mps : 0.0;
    if (by_database.status.ok) speed = std::min(speed, by_database.v_det_mps);
    if (found.deadline_hit) speed = std::min(speed, setting.unknown_speed_mps);
    decision->source = LimitSource::kFallback;
    decision->max_speed_mps = speed;
    decision->degraded = true;
    decision->reason = "bump or step in the preview and its simulation failed (" + found.status.reason +
                       "): the database's answer with margin " + DescribeValue(options_.unverified_margin) +
                       (found.deadline_hit ? ", at most the unknown-terrain speed" : "");
    decision->profile = SpeedProfile{{preview.s_start_m, preview.s_m(preview.size() - 1)}, {speed, speed}};
    out.done = true;
  }
  return out;
}

// Windows: each by the database at its own roughness, capped by the simulated answer where the preview
// was simulated (always where a window holds a feature); unknown stretches get the unknown-terrain speed.
// Then the braking envelope, the commanded speed and its predicted a_max.
void SpeedDecider::DecideWindows(const ModeSetting& setting, const TrackProfiles& preview, const RoadAssessment& road,
                                 const PreviewSpeed& preview_speed, DecisionWorkspace* ws, ModeDecision* decision) const {
  const std::vector<SpeedWindow> windows = SplitIntoWindows(preview, options_.windows);
  if (windows.empty()) {
    FallBack("preview too short for a window", setting.unknown_speed_mps, road.preview_length_m, decision);
    return;
  }
  LimitSource first_window_source = preview_speed.source;
  double first_window_s0_micro_m3 = setting.s0_micro_m3;
  for (std::size_t j = 0; j < windows.size(); ++j) {
    const SpeedWindow& window = windows[j];
    double speed = preview_speed.speed_mps;
    LimitSource source = preview_speed.source;
    double window_s0_micro_m3 = setting.s0_micro_m3;
    bool window_has_feature = false;
    for (const RoadFeature& feature : road.features.features) {
      if (feature.height_m >= setting.discrete_height_m && feature.s_m >= window.s_start_m && feature.s_m <= window.s_end_m) {
        window_has_feature = true;
      }
    }
    if (KnownFraction(preview, window.first_sample, window.sample_count) < options_.min_valid_fraction) {
      speed = std::min(setting.unknown_speed_mps, preview_speed.speed_mps);
      source = LimitSource::kFallback;
    } else if (!window_has_feature && !decision->degraded) {
      window_s0_micro_m3 = WindowRoughness(preview, window, setting.s0_micro_m3, ws);
      const SpeedSearchResult window_db = DatabaseSearch(setting.a_lim_mps2, setting.db_cap_mps, window_s0_micro_m3, preview_speed.speed_mps, nullptr);
      if (window_db.status.ok) {
        speed = preview_speed.source == LimitSource::kSimulation ? std::min(window_db.v_det_mps, preview_speed.speed_mps)
                                                                 : window_db.v_det_mps;
        source = speed < preview_speed.speed_mps || preview_speed.source == LimitSource::kDatabase ? LimitSource::kDatabase
                                                                                                   : preview_speed.source;
      }
    }
    decision->windows.s_start_m.push_back(window.s_start_m);
    decision->windows.s_end_m.push_back(window.s_end_m);
    decision->windows.speed_mps.push_back(speed);
    if (j == 0) {
      first_window_source = source;
      first_window_s0_micro_m3 = window_s0_micro_m3;
    }
  }
  decision->profile = BrakingEnvelope(decision->windows, options_.a_brake_mps2, options_.profile_ds_m);
  decision->max_speed_mps = std::min(SpeedAt(decision->profile, 0.0), setting.cap_mps);
  decision->source = first_window_source;
  decision->predicted_accel_mps2 = preview_speed.accel_mps2;
  if (first_window_source == LimitSource::kDatabase) {
    const AccelLookupResult at_speed = database_.Lookup(std::max(decision->max_speed_mps, database_.speeds_mps().front()),
                                                        first_window_s0_micro_m3, options_.lookup);
    if (at_speed.status.ok) decision->predicted_accel_mps2 = at_speed.a_mps2;
  }
}

ModeDecision SpeedDecider::DecidePassable(const OperationMode& mode, const TrackProfiles& preview, const RoadAssessment& road,
                                          DecisionWorkspace* ws) const {
  const ModeSetting setting = Setting(mode, road);
  ModeDecision decision;
  decision.status = Status::Ok();
  decision.mode = mode.name;
  decision.accel_limit_mps2 = setting.a_lim_mps2;
  decision.speed_cap_mps = setting.cap_mps;
  const auto fall_back = [&](const std::string& why) {
    FallBack(why, setting.unknown_speed_mps, road.preview_length_m, &decision);
    return decision;
  };
  if (!road.status.ok) return fall_back("road not assessed: " + road.status.reason);
  if (road.valid_fraction < options_.min_valid_fraction) {
    return fall_back("preview has unknown stretches (valid fraction " + DescribeValue(road.valid_fraction) + ")");
  }
  if (setting.cap_mps < options_.search.min_speed_mps) return fall_back("speed cap below the minimum speed of the search");

  // The whole preview by the database, then by simulation where it is needed.
  SpeedSearchResult by_database;
  std::string beyond_database;  // why the database says the vehicle cannot traverse, where it does
  if (setting.db_cap_mps >= options_.search.min_speed_mps) {
    by_database = DatabaseSearch(setting.a_lim_mps2, setting.db_cap_mps, setting.s0_micro_m3, setting.v1_mps, &beyond_database);
  } else {
    by_database.status = Status::Failure("database top speed below the minimum speed");
  }
  // Features on this preview only (it ends before an impassable stretch, which has its own speed).
  const double preview_end_m = preview.s_m(preview.size() - 1);
  bool has_feature = false;
  for (const RoadFeature& feature : road.features.features) {
    if (feature.s_m <= preview_end_m && feature.height_m >= setting.discrete_height_m) has_feature = true;
  }
  PreviewSpeed preview_speed;
  if (options_.verify || has_feature) {
    preview_speed = SimulatedPreviewSpeed(setting, preview, road, has_feature, by_database, ws, &decision);
    if (preview_speed.done) return decision;
  } else {
    decision.search = by_database;
    if (!by_database.status.ok) return fall_back("database: " + by_database.status.reason);
    preview_speed.speed_mps = by_database.v_det_mps;
    preview_speed.accel_mps2 = by_database.a_max_mps2;
    if (preview_speed.speed_mps == 0.0 && !beyond_database.empty()) decision.reason = "cannot traverse: " + beyond_database;
  }
  DecideWindows(setting, preview, road, preview_speed, ws, &decision);
  return decision;
}

ModeDecision SpeedDecider::DecideMode(const OperationMode& mode, const TrackProfiles& preview, const RoadAssessment& road,
                                      DecisionWorkspace* ws) const {
  Bind(ws);
  const double start_s = SteadyNowS();
  if (road.impassable.empty()) {
    ModeDecision decision = DecidePassable(mode, preview, road, ws);
    decision.solve_time_s = SteadyNowS() - start_s;
    return decision;
  }
  // The ground before the stop by itself; then speed 0 from the stop to the end of the preview, and the
  // braking envelope brings the vehicle to rest before it.
  const double s_first = preview.s_start_m, s_last = preview.s_m(preview.size() - 1);
  const double s_stop = std::max(s_first, road.stop_s_m);
  CutPreview(preview, road.stop_s_m, &ws->passable_preview);
  ModeDecision decision;
  if (s_stop > s_first && ws->passable_preview.size() >= 2) {
    decision = DecidePassable(mode, ws->passable_preview, road, ws);  // which leaves passable_preview alone
  } else {
    decision.mode = mode.name;
    decision.accel_limit_mps2 = mode.accel_limit_mps2;
    decision.speed_cap_mps = std::min(mode.speed_cap_mps, simulator_.model().params().speed_limit_mps);
    decision.source = LimitSource::kFallback;
  }
  if (decision.windows.speed_mps.empty() && s_stop > s_first) {  // the passable part fell back to one speed
    decision.windows.s_start_m.push_back(s_first);
    decision.windows.s_end_m.push_back(s_stop);
    decision.windows.speed_mps.push_back(decision.max_speed_mps);
  }
  decision.windows.s_start_m.push_back(s_stop);
  decision.windows.s_end_m.push_back(std::max(s_stop, s_last));
  decision.windows.speed_mps.push_back(0.0);
  decision.profile = BrakingEnvelope(decision.windows, options_.a_brake_mps2, options_.profile_ds_m);
  decision.max_speed_mps = std::min(SpeedAt(decision.profile, s_first), decision.speed_cap_mps);
  std::string reason = "impassable: " + road.impassable.front().Describe();
  if (road.impassable.size() > 1) reason += " (and " + std::to_string(road.impassable.size() - 1) + " more stretches)";
  reason += "; stop before s = " + DescribeValue(s_stop) + " m";
  decision.reason = decision.reason.empty() ? reason : reason + "; " + decision.reason;
  decision.solve_time_s = SteadyNowS() - start_s;
  decision.status = Status::Ok();
  return decision;
}

double SpeedDecider::UnknownTerrainSpeedMps(const OperationMode& mode, std::string* note) const {
  const double speed = std::min({options_.unknown_terrain_speed_mps, mode.speed_cap_mps,
                                 simulator_.model().params().speed_limit_mps, database_.speeds_mps().back()});
  if (!(speed > 0.0)) return 0.0;
  const std::vector<double>& levels = database_.levels_s0_micro_m3();
  for (std::size_t l = levels.size(); l-- > 0;) {
    const AccelLookupResult found = database_.Lookup(speed, levels[l], options_.lookup);
    if (!found.status.ok) continue;
    if (found.a_mps2 <= mode.accel_limit_mps2) return speed;
    const SpeedForLimitResult within = database_.MaxSpeedWithin(mode.accel_limit_mps2, levels[l], options_.lookup);
    const double lowered = within.status.ok ? std::min(speed, within.speed_mps) : 0.0;
    if (note != nullptr) {
      *note = "unknown_terrain_speed " + DescribeValue(speed) + " m/s gives a_max " + DescribeValue(found.a_mps2) +
              " m/s^2 on the database's roughest level with an answer (S(Omega0) " + DescribeValue(levels[l]) +
              "), above mode " + mode.name + "'s limit " + DescribeValue(mode.accel_limit_mps2) + " m/s^2: " +
              DescribeValue(lowered) + " m/s used";
    }
    return lowered;
  }
  if (note != nullptr) *note = "no level of the database has an answer at the unknown-terrain speed: 0 m/s used";
  return 0.0;
}

SpeedDecisions SpeedDecider::Decide(const TrackProfiles& preview, DecisionWorkspace* ws) const {
  SpeedDecisions decisions;
  decisions.road = Assess(preview, ws);
  for (const OperationMode& mode : modes_) decisions.modes.push_back(DecideMode(mode, preview, decisions.road, ws));
  return decisions;
}

}  // namespace tsa
