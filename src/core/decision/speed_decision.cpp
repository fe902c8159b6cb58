#include "terrain_speed_arbiter/core/decision/speed_decision.h"

#include <algorithm>
#include <atomic>
#include <cmath>

#include "speed_decision_internal.h"
#include "terrain_speed_arbiter/core/common/check.h"
#include "terrain_speed_arbiter/core/decision/fuzzy_first_guess.h"

namespace tsa {

using decision_internal::CutPreview;
using decision_internal::MaskStretches;

namespace {

bool SameSpacing(double a, double b) { return std::abs(a - b) <= 1e-6 * std::max(a, b); }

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
  if (!(confidence > 0.5 && confidence < 0.999)) {
    return Invalid(why, "confidence must be in (0.5, 0.999), got " + DescribeValue(confidence));
  }
  if (!windows.IsValid(&inner)) return Invalid(why, "windows: " + inner);
  if (!psd.IsValid(&inner)) return Invalid(why, "psd: " + inner);
  if (!features.IsValid(&inner)) return Invalid(why, "features: " + inner);
  if (!stretches.IsValid(&inner)) return Invalid(why, "stretches: " + inner);
  if (stretches.feature_min_speed_mps > search.min_speed_mps) {
    return Invalid(why, "stretches.feature_min_speed_mps must be <= search.min_speed_mps " + DescribeValue(search.min_speed_mps));
  }
  if (simulation_threads < -1) return Invalid(why, "simulation_threads must be >= 0, or -1 for the hardware concurrency minus one");
  if (refine_rounds < 0) return Invalid(why, "refine_rounds must be >= 0");
  if (!(std::isfinite(decision_budget_s) && decision_budget_s > 0.0)) return Invalid(why, "decision_budget_s must be finite and > 0");
  if (!(std::isfinite(initial_simulation_cost_s_per_s) && initial_simulation_cost_s_per_s >= 0.0)) {
    return Invalid(why, "initial_simulation_cost_s_per_s must be finite and >= 0");
  }
  if (!(unverified_margin >= 0.0 && unverified_margin < 1.0)) return Invalid(why, "unverified_margin must be in [0, 1)");
  if (!(below_database_margin >= 0.0 && below_database_margin < 1.0)) return Invalid(why, "below_database_margin must be in [0, 1)");
  if (!(speed_tracking_margin >= 0.0 && speed_tracking_margin <= 0.5)) {
    return Invalid(why, "speed_tracking_margin must be in [0, 0.5], got " + DescribeValue(speed_tracking_margin));
  }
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
    const std::vector<CriterionLimit> limits = ModeLimits(mode);
    for (const CriterionLimit& limit : limits) {
      RequirePositive(limit.limit, "SpeedDecider mode " + mode.name + " limit of " + CriterionKey(limit.criterion));
      Require(database_.HasCriterion(limit.criterion), "SpeedDecider mode " + mode.name,
              std::string("a database holding its criterion ") + CriterionKey(limit.criterion),
              "one holding " + database_.CriterionNames() + " (format " + std::to_string(database_.provenance().format_version) + ")");
    }
    RequirePositive(mode.speed_cap_mps, "SpeedDecider mode " + mode.name + " speed_cap_mps");
    unknown_terrain_speed_mps_.push_back(UnknownTerrainSpeedMps(mode));
  }
  SimulatorOptions stretch_options = simulator_.options();
  stretch_options.run_in_length_m = std::max(options_.stretches.flat_run_in_m, 1.5 * simulator_.model().params().wheel_radius_m);
  stretch_options.record_trace = false;
  stretch_simulator_ = std::make_unique<Simulator>(simulator_.model(), stretch_options);
  const VehicleParams& p = simulator_.model().params();
  double front = -1e9, rear = 1e9;
  for (int i = 0; i < kNumWheels; ++i) {
    const double x = p.pivot_m[i].x() - p.arm_length_m * std::cos(p.arm_nominal_angle_rad);
    front = std::max(front, x);
    rear = std::min(rear, x);
  }
  wheelbase_m_ = front - rear;
  pool_ = std::make_unique<SimulationPool>(options_.simulation_threads >= 0 ? options_.simulation_threads
                                                                            : DefaultSimulationThreads());
}

SpeedDecider::~SpeedDecider() = default;

void SpeedDecider::Bind(DecisionWorkspace* ws) const {
  if (ws->decider_id == id_) return;
  *ws = DecisionWorkspace(ws->clock);
  ws->decider_id = id_;
}

void SpeedDecider::Calibrate(DecisionWorkspace* ws) const {
  if (ws->simulation_cost_floor_s_per_s > 0.0) return;
  if (ws->clock.modelled() && ws->clock.modelled_cost_s_per_s() > 0.0) {
    // A modelled clock's cost is known exactly: no calibration run, and the budget plans on it.
    ws->simulation_cost_floor_s_per_s = ws->clock.modelled_cost_s_per_s();
    ws->simulation_cost_s_per_s = options_.initial_simulation_cost_s_per_s > 0.0 ? options_.initial_simulation_cost_s_per_s
                                                                                : ws->simulation_cost_floor_s_per_s;
    return;
  }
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
  road.behind_vehicle_m = preview.behind_vehicle_m;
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
  // The roughness of the road around the discrete features, which are decided by simulation: take them
  // out and estimate again, until the features that stand out of that roughness are those taken out
  // (each round can only give back features: the estimate rises as fewer are taken out).
  const auto discrete_height_m = [this](double s0_micro_m3) {
    RoadAssessment at;
    at.s0_micro_m3 = s0_micro_m3;
    return DiscreteFeatureHeightM(at);
  };
  if (road.features.status.ok) {
    const double assessed_end_m = assessed->s_m(assessed->size() - 1);
    double height_m = options_.feature_height_m;
    std::vector<Stretch> taken_out;
    const RoadPsdEstimate with_features = road.psd;
    RoadPsdEstimate without;
    for (int round = 0; round < 4; ++round) {
      RoadFeatures candidates;
      for (const RoadFeature& f : road.features.features) {
        if (f.s_m <= assessed_end_m) candidates.features.push_back(f);
      }
      const std::vector<Stretch> stretches = FeatureStretches(*assessed, candidates, height_m, options_.stretches);
      if (stretches.empty()) {
        if (!taken_out.empty()) road.psd = with_features;  // none stands out of the road without them
        break;
      }
      bool same = stretches.size() == taken_out.size();
      for (std::size_t k = 0; same && k < stretches.size(); ++k) {
        same = stretches[k].begin_m == taken_out[k].begin_m && stretches[k].end_m == taken_out[k].end_m;
      }
      if (same) break;
      MaskStretches(*assessed, stretches, &ws->masked_preview);
      ws->preview_estimator->Estimate(ws->masked_preview, &without);
      if (!without.status.ok) break;  // too little road around them: the estimate with them stands
      road.psd = without;
      taken_out = stretches;
      height_m = discrete_height_m(without.s0_micro_m3);
    }
    // The features that stand out of the roughness as estimated (with them, where too little road is
    // left without them) are decided by simulation.
    RoadFeatures on_assessed;
    for (const RoadFeature& f : road.features.features) {
      if (f.s_m <= assessed_end_m) on_assessed.features.push_back(f);
    }
    road.discrete_stretches = FeatureStretches(*assessed, on_assessed, discrete_height_m(road.psd.s0_micro_m3), options_.stretches);
  }
  road.s0_micro_m3 = road.psd.s0_micro_m3;
  road.s0_bound_micro_m3 = road.psd.status.ok ? RoughnessUpperBound(road.psd, std::sqrt(options_.confidence)) : road.s0_micro_m3;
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

double RoughnessPosteriorDof(const RoadPsdEstimate& estimate) {
  const double nu = estimate.degrees_of_freedom;
  return estimate.status.ok && !estimate.noise_limited && std::isfinite(nu) && nu >= 2.0 ? nu : 0.0;
}

SpeedDecider::DatabaseRead SpeedDecider::Read(RideCriterion criterion, const RoughnessBound& roughness, bool at_point) const {
  DatabaseRead read;
  read.options = options_.lookup;
  read.s0_micro_m3 = roughness.s0_micro_m3;
  if (!at_point && roughness.degrees_of_freedom > 0.0) {
    read.options.statistic = AccelStatistic::kPosteriorQuantile;
    read.options.quantile = options_.confidence;
    read.options.roughness_dof = roughness.degrees_of_freedom;
  } else if (!at_point) {
    read.options.statistic = AccelStatistic::kQuantile;
    read.options.quantile = std::sqrt(options_.confidence);
    read.s0_micro_m3 = roughness.s0_bound_micro_m3;
  }
  read.options.criterion = criterion;
  return read;
}

AccelLookupResult SpeedDecider::DatabaseIndex(const std::vector<CriterionLimit>& limits, double speed_mps, const RoughnessBound& roughness,
                                              bool at_point, RideCriterion* binding) const {
  RideCriteriaValues values;
  AccelLookupResult result;
  for (const CriterionLimit& limit : limits) {
    const DatabaseRead read = Read(limit.criterion, roughness, at_point);
    const AccelLookupResult found = database_.Lookup(speed_mps, read.s0_micro_m3, read.options);
    if (!found.status.ok) return found;
    values.Set(limit.criterion, found.a_mps2);
  }
  result.status = Status::Ok();
  result.a_mps2 = decision_internal::RideIndex(limits, values, binding);
  return result;
}

SpeedForLimitResult SpeedDecider::DatabaseMaxSpeed(const std::vector<CriterionLimit>& limits, double fraction,
                                                   const RoughnessBound& roughness, bool at_point) const {
  SpeedForLimitResult lowest;
  for (std::size_t i = 0; i < limits.size(); ++i) {
    const DatabaseRead read = Read(limits[i].criterion, roughness, at_point);
    const SpeedForLimitResult within = database_.MaxSpeedWithin(limits[i].limit * fraction, read.s0_micro_m3, read.options);
    if (!within.status.ok) return within;
    if (i == 0 || within.speed_mps < lowest.speed_mps) lowest = within;
  }
  return lowest;
}

SpeedForLimitResult SpeedDecider::DatabaseSpeed(const OperationMode& mode, const RoughnessBound& roughness, bool at_point) const {
  SpeedForLimitResult result = DatabaseMaxSpeed(ModeLimits(mode), 1.0, roughness, at_point);
  const double cap_mps = std::min(mode.speed_cap_mps, simulator_.model().params().speed_limit_mps);
  if (result.status.ok && result.speed_mps > cap_mps) result.speed_mps = cap_mps;
  return result;
}

SpeedSearchResult SpeedDecider::WindowDatabaseSearch(const ModeSetting& setting, const RoughnessBound& roughness, bool at_point,
                                                     bool* below_database) const {
  // First guess from the window's own roughness, so that its answer depends on its ground alone.
  const SpeedForLimitResult inverse = DatabaseMaxSpeed(setting.limits, 1.0, roughness, at_point);
  const double v1_mps = inverse.status.ok ? inverse.speed_mps : setting.v1_mps;
  std::string beyond;
  const SpeedSearchResult found =
      DatabaseSearch(setting, setting.reference_limit, setting.db_cap_mps, roughness, v1_mps, at_point, &beyond);
  *below_database = found.status.ok && found.v_det_mps == 0.0 && beyond.empty() &&
                    database_.speeds_mps().front() > options_.search.min_speed_mps;
  return found;
}

SpeedSearchResult SpeedDecider::DatabaseSearch(const ModeSetting& setting, double index_limit, double cap_mps,
                                               const RoughnessBound& roughness, double v1_guess_mps, bool at_point,
                                               std::string* beyond) const {
  // Where the database knows the vehicle cannot go (rougher than its roughest level, or its runs failed
  // there), the ride index is beyond every limit: the search goes below it, to 0 when nothing is left.
  const AccelAtSpeed lookup = [this, &setting, &roughness, at_point, beyond](double speed_mps) {
    const AccelLookupResult found = DatabaseIndex(setting.limits, speed_mps, roughness, at_point);
    if (!found.status.ok && found.beyond_vehicle) {
      if (beyond != nullptr) *beyond = found.status.reason;
      return AccelSample{Status::Ok(), std::numeric_limits<double>::infinity()};
    }
    return AccelSample{found.status, found.a_mps2};
  };
  // A lookup costs microseconds, not a simulation: the search goes to its speed resolution, with a
  // tolerance that is the same small share of the limit in whatever unit the mode's first limit is.
  SpeedSearchOptions search = options_.search;
  search.time_budget_s = std::numeric_limits<double>::infinity();
  search.tolerance_mps2 = 1e-3 * index_limit;
  search.max_evaluations = std::max(search.max_evaluations, 40);
  return SearchSpeed(v1_guess_mps, index_limit, cap_mps, lookup, search);
}

RoughnessBound SpeedDecider::WindowRoughness(const TrackProfiles& preview, const SpeedWindow& window, const RoughnessBound& fallback,
                                             DecisionWorkspace* ws) const {
  if (!ws->window_estimator || !SameSpacing(ws->window_estimator->ds_m(), preview.ds_m)) {
    RoadPsdOptions psd = options_.psd;
    psd.segment_length_m = options_.windows.window_length_m / 3.0;
    psd.max_segment_length_m = std::max(psd.max_segment_length_m, psd.segment_length_m);
    psd.gappy_segment_length_m = 0.0;  // a window's segments are short already
    try {
      ws->window_estimator = std::make_unique<RoadPsdEstimator>(psd, preview.ds_m);
    } catch (const std::invalid_argument&) {
      ws->window_estimator.reset();
      return fallback;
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
  if (!ws->window_estimate.status.ok) return fallback;
  return RoughnessBound{ws->window_estimate.s0_micro_m3, RoughnessUpperBound(ws->window_estimate, std::sqrt(options_.confidence)),
                        RoughnessPosteriorDof(ws->window_estimate)};
}

namespace {
bool SameOrBothUnknown(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }
}  // namespace

std::vector<RoughnessBound> SpeedDecider::WindowRoughnesses(const TrackProfiles& preview, const std::vector<SpeedWindow>& windows,
                                                            const RoughnessBound& fallback, DecisionWorkspace* ws) const {
  std::vector<RoughnessBound> s0(windows.size(), fallback);
  std::vector<WindowRoughnessMemo> kept;
  const double ds = preview.ds_m;
  for (std::size_t j = 0; j < windows.size(); ++j) {
    const SpeedWindow& window = windows[j];
    const long first_k = std::lround(preview.s_m(window.first_sample) / ds);
    const std::size_t count = window.sample_count;
    const WindowRoughnessMemo* found = nullptr;
    if (!window.clipped_end) {
      for (const WindowRoughnessMemo& memo : ws->window_roughness) {
        if (memo.path_index != window.path_index || memo.ds_m != ds || memo.first_k > first_k) continue;
        const auto offset = static_cast<std::size_t>(first_k - memo.first_k);
        // The same samples; for a window the preview has started to leave, those still ahead.
        if (window.clipped_start ? offset + count > memo.z_left_m.size() : offset + count != memo.z_left_m.size()) continue;
        bool same = true;
        for (std::size_t i = 0; same && i < count; ++i) {
          same = SameOrBothUnknown(memo.z_left_m[offset + i], preview.z_left_m[window.first_sample + i]) &&
                 SameOrBothUnknown(memo.z_right_m[offset + i], preview.z_right_m[window.first_sample + i]);
        }
        if (same) {
          found = &memo;
          break;
        }
      }
    }
    if (found != nullptr) {
      s0[j] = RoughnessBound{found->s0_micro_m3, found->s0_bound_micro_m3, found->degrees_of_freedom};
      kept.push_back(*found);
      continue;
    }
    // A window the preview has started to leave, first seen so, is estimated on a window's length from
    // the preview's start (the ground it has left is not in the preview).
    SpeedWindow estimated = window;
    if (window.clipped_start) {
      const auto full = static_cast<std::size_t>(std::lround(options_.windows.window_length_m / ds)) + 1;
      estimated.sample_count = std::min(std::max(count, full), preview.size() - window.first_sample);
    }
    s0[j] = WindowRoughness(preview, estimated, fallback, ws);
    if (window.clipped_end || !window.on_path) continue;  // still growing: estimated again next time
    WindowRoughnessMemo memo;
    memo.path_index = window.path_index;
    memo.ds_m = ds;
    memo.first_k = first_k;
    const std::size_t end = window.first_sample + estimated.sample_count;
    memo.z_left_m.assign(preview.z_left_m.begin() + window.first_sample, preview.z_left_m.begin() + end);
    memo.z_right_m.assign(preview.z_right_m.begin() + window.first_sample, preview.z_right_m.begin() + end);
    memo.s0_micro_m3 = s0[j].s0_micro_m3;
    memo.s0_bound_micro_m3 = s0[j].s0_bound_micro_m3;
    memo.degrees_of_freedom = s0[j].degrees_of_freedom;
    kept.push_back(std::move(memo));
  }
  ws->window_roughness = std::move(kept);
  return s0;
}

SpeedDecider::ModeSetting SpeedDecider::Setting(const OperationMode& mode, const RoadAssessment& road) const {
  ModeSetting setting;
  setting.limits = ModeLimits(mode);
  setting.reference_limit = setting.limits.front().limit;
  setting.cap_mps = std::min(mode.speed_cap_mps, simulator_.model().params().speed_limit_mps);
  setting.db_cap_mps = std::min(setting.cap_mps, database_.speeds_mps().back());
  setting.unknown_speed_mps = -1.0;  // checked at construction for the decider's own modes
  for (std::size_t m = 0; m < modes_.size(); ++m) {
    if (modes_[m].name == mode.name && ModeLimits(modes_[m]) == setting.limits &&
        modes_[m].speed_cap_mps == mode.speed_cap_mps) {
      setting.unknown_speed_mps = unknown_terrain_speed_mps_[m];
    }
  }
  if (setting.unknown_speed_mps < 0.0) setting.unknown_speed_mps = UnknownTerrainSpeedMps(mode);
  setting.roughness = decision_internal::RoadRoughness(road);
  setting.discrete_height_m = DiscreteFeatureHeightM(road);
  if (!road.status.ok) return setting;
  if (options_.first_guess == FirstGuess::kFuzzy) {
    setting.v1_mps = FuzzyFirstGuess({road.max_step_height_m, road.s0_micro_m3, std::max(road.max_grade_rad, road.max_cross_slope_rad)},
                                     setting.cap_mps);
  } else {
    const SpeedForLimitResult inverse = DatabaseMaxSpeed(setting.limits, 1.0, setting.roughness, false);
    if (inverse.status.ok) setting.v1_mps = inverse.speed_mps;
  }
  return setting;
}

double SpeedDecider::UnknownTerrainSpeedMps(const OperationMode& mode, std::string* note) const {
  const double speed = std::min({options_.unknown_terrain_speed_mps, mode.speed_cap_mps,
                                 simulator_.model().params().speed_limit_mps, database_.speeds_mps().back()});
  if (!(speed > 0.0)) return 0.0;
  const std::vector<double>& levels = database_.levels_s0_micro_m3();
  for (std::size_t l = levels.size(); l-- > 0;) {
    const std::vector<CriterionLimit> limits = ModeLimits(mode);
    RideCriterion binding = limits.front().criterion;
    const RoughnessBound level{levels[l], levels[l], 0.0};
    const AccelLookupResult found = DatabaseIndex(limits, speed, level, false, &binding);
    if (!found.status.ok) continue;
    if (found.a_mps2 <= limits.front().limit) return speed;
    const SpeedForLimitResult within = DatabaseMaxSpeed(limits, 1.0, level, false);
    const double lowered = within.status.ok ? std::min(speed, within.speed_mps) : 0.0;
    if (note != nullptr) {
      *note = "unknown_terrain_speed " + DescribeValue(speed) + " m/s exceeds mode " + mode.name + "'s limit of " +
              CriterionKey(binding) + " on the database's roughest level with an answer (S(Omega0) " + DescribeValue(levels[l]) +
              ", at confidence " + DescribeValue(options_.confidence) + "): " + DescribeValue(lowered) + " m/s used";
    }
    return lowered;
  }
  if (note != nullptr) *note = "no level of the database has an answer at the unknown-terrain speed: 0 m/s used";
  return 0.0;
}

SpeedDecisions SpeedDecider::Decide(const TrackProfiles& preview, DecisionWorkspace* ws, double ride_scale) const {
  Require(std::isfinite(ride_scale) && ride_scale > 0.0, "SpeedDecider::Decide ride_scale", "a finite value > 0", ride_scale);
  SpeedDecisions decisions;
  decisions.road = Assess(preview, ws);
  std::vector<OperationMode> scaled;
  scaled.reserve(modes_.size());
  std::vector<const OperationMode*> modes;
  for (const OperationMode& mode : modes_) {
    if (ride_scale == 1.0) {
      modes.push_back(&mode);
    } else {
      scaled.push_back(ScaledForRide(mode, ride_scale));
      modes.push_back(&scaled.back());
    }
  }
  decisions.modes = DecideModes(modes, preview, decisions.road, ws, &decisions.simulations);
  if (ride_scale == 1.0) return decisions;
  for (std::size_t m = 0; m < decisions.modes.size(); ++m) {
    ModeDecision& decision = decisions.modes[m];
    decision.accel_limit_mps2 = modes_[m].accel_limit_mps2;
    decision.limits = ModeLimits(modes_[m]);
    for (const RideCriterion criterion : AllRideCriteria()) {
      decision.predicted.Set(criterion, decision.predicted.Get(criterion) * std::pow(ride_scale, RideScaleExponent(criterion)));
    }
    decision.predicted_accel_mps2 *= ride_scale;
    decision.ride_scale = ride_scale;
  }
  return decisions;
}

}  // namespace tsa
