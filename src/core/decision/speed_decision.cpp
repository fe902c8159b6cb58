#include "terrain_speed_arbiter/core/decision/speed_decision.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <chrono>

#include "speed_decision_internal.h"
#include "terrain_speed_arbiter/core/common/check.h"
#include "terrain_speed_arbiter/core/decision/fuzzy_first_guess.h"

namespace tsa {
namespace {

double SteadyNowS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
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

// `preview` into `out` with the samples inside `stretches` unknown (NaN).
void MaskStretches(const TrackProfiles& preview, const std::vector<Stretch>& stretches, TrackProfiles* out) {
  *out = preview;
  for (std::size_t i = 0; i < preview.size(); ++i) {
    const double s = preview.s_m(i);
    for (const Stretch& stretch : stretches) {
      if (s >= stretch.begin_m && s <= stretch.end_m) {
        out->z_left_m[i] = out->z_right_m[i] = std::numeric_limits<double>::quiet_NaN();
      }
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
  if (!stretches.IsValid(&inner)) return Invalid(why, "stretches: " + inner);
  if (simulation_threads < -1) return Invalid(why, "simulation_threads must be >= 0, or -1 for the hardware concurrency minus one");
  if (refine_rounds < 0) return Invalid(why, "refine_rounds must be >= 0");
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
      const std::vector<Stretch> stretches = FeatureStretches(*assessed, candidates, height_m);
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
    road.discrete_stretches = FeatureStretches(*assessed, on_assessed, discrete_height_m(road.psd.s0_micro_m3));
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

std::vector<Stretch> SpeedDecider::FeatureStretches(const TrackProfiles& preview, const RoadFeatures& features,
                                                   double height_m) const {
  std::vector<Stretch> stretches;
  if (preview.size() < 2) return stretches;
  const StretchOptions& o = options_.stretches;
  const double s_last = preview.s_m(preview.size() - 1);
  for (const RoadFeature& feature : features.features) {  // by increasing s
    if (feature.height_m < height_m || feature.s_m > s_last) continue;
    Stretch stretch;
    stretch.kind = StretchKind::kFeature;
    stretch.begin_m = std::max(std::floor((feature.s_m - o.feature_half_length_m) / o.quantum_m) * o.quantum_m, preview.s_start_m);
    stretch.end_m = std::min(std::ceil((feature.s_m + o.feature_half_length_m) / o.quantum_m) * o.quantum_m, s_last);
    stretch.height_m = feature.height_m;
    if (!stretches.empty() && stretch.begin_m - stretches.back().end_m <= o.merge_gap_m) {
      stretches.back().end_m = std::max(stretches.back().end_m, stretch.end_m);
      stretches.back().height_m = std::max(stretches.back().height_m, stretch.height_m);
    } else {
      stretches.push_back(stretch);
    }
  }
  return stretches;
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

namespace {
void FallBack(const std::string& why, double speed_mps, double preview_length_m, ModeDecision* decision) {
  decision->source = LimitSource::kFallback;
  decision->max_speed_mps = speed_mps;
  decision->reason = why;
  decision->degraded = true;
  decision->profile = SpeedProfile{{0.0, std::max(preview_length_m, 0.0)}, {speed_mps, speed_mps}};
}

bool Overlaps(const Stretch& stretch, const SpeedWindow& window) {
  return stretch.begin_m <= window.s_end_m && stretch.end_m >= window.s_start_m;
}

void AddNote(const std::string& note, std::string* reason) {
  if (note.empty() || reason->find(note) != std::string::npos) return;
  *reason = reason->empty() ? note : *reason + "; " + note;
}
}  // namespace

// Windows: each by the database at its own roughness (the discrete features taken out), capped by the
// simulated answer of every stretch that overlaps it; unknown stretches get the unknown-terrain speed.
// A stretch whose simulation could not answer caps its windows with the database's answer for the
// reduced limit (1 - unverified_margin) a_lim, a feature also with the unknown-terrain speed when nothing
// of its response is known. Then the braking envelope, the commanded speed and its predicted a_max.
void SpeedDecider::DecideWindows(const ModeSetting& setting, std::size_t m, const TrackProfiles& preview,
                                 const RoadAssessment& road, const Simulations& sims, const SpeedSearchResult& by_database,
                                 DecisionWorkspace* ws, ModeDecision* decision) const {
  const std::vector<SpeedWindow> windows = SplitIntoWindows(preview, options_.windows);
  if (windows.empty()) {
    FallBack("preview too short for a window", setting.unknown_speed_mps, road.preview_length_m, decision);
    return;
  }
  const TrackProfiles& roughness_preview = road.discrete_stretches.empty() ? preview : ws->masked_preview;
  const double margin_a_lim = setting.a_lim_mps2 * (1.0 - options_.unverified_margin);
  LimitSource first_source = LimitSource::kDatabase;
  double first_s0_micro_m3 = setting.s0_micro_m3;
  const StretchAnswer* first_binding = nullptr;
  bool first_verified = !sims.stretches.empty();
  bool first_has_tile = false;
  for (std::size_t j = 0; j < windows.size(); ++j) {
    const SpeedWindow& window = windows[j];
    double speed = setting.unknown_speed_mps;
    LimitSource source = LimitSource::kFallback;
    double window_s0_micro_m3 = setting.s0_micro_m3;
    const StretchAnswer* binding = nullptr;
    if (KnownFraction(preview, window.first_sample, window.sample_count) < options_.min_valid_fraction) {
      AddNote("unknown stretches in the window at s = " + DescribeValue(window.s_start_m) + " m", &decision->reason);
      if (j == 0) first_verified = false;
    } else {
      window_s0_micro_m3 = WindowRoughness(roughness_preview, window, setting.s0_micro_m3, ws);
      const SpeedSearchResult window_db =
          DatabaseSearch(setting.a_lim_mps2, setting.db_cap_mps, window_s0_micro_m3, setting.v1_mps, nullptr);
      if (window_db.status.ok) {
        speed = window_db.v_det_mps;
        source = LimitSource::kDatabase;
      } else if (by_database.status.ok) {
        speed = by_database.v_det_mps;
        source = LimitSource::kDatabase;
      }
      for (std::size_t k = 0; k < sims.stretches.size(); ++k) {
        const Stretch& stretch = sims.stretches[k];
        if (!Overlaps(stretch, window)) continue;
        if (j == 0 && stretch.kind == StretchKind::kTile) first_has_tile = true;
        const StretchAnswer& answer = sims.answers[k][m];
        const std::string where = (stretch.kind == StretchKind::kTile ? "tile " : "feature ") + DescribeValue(stretch.begin_m) +
                                  ".." + DescribeValue(stretch.end_m) + " m";
        if (answer.answered) {
          if (answer.search.v_det_mps <= speed) {
            speed = answer.search.v_det_mps;
            source = LimitSource::kSimulation;
            binding = &answer;
          }
          if (!answer.reason.empty()) AddNote(where + ": " + answer.reason, &decision->reason);
          continue;
        }
        if (!answer.possible && stretch.kind == StretchKind::kTile) continue;  // the preview's tail: the database's
        if (j == 0) first_verified = false;
        if (!answer.possible) {
          // A feature too near the preview's end to be simulated yet: no more than the unknown-terrain speed
          // over it; the braking envelope carries it back.
          if (setting.unknown_speed_mps < speed) {
            speed = setting.unknown_speed_mps;
            source = LimitSource::kFallback;
          }
          AddNote(where + ": " + answer.reason + ", the unknown-terrain speed over it", &decision->reason);
          continue;
        }
        // The simulation could not answer (it failed, or the budget left it out): the database's answer
        // for the reduced limit, never more than the database gives; with nothing known of a feature's
        // response, no more than the unknown-terrain speed either.
        const SpeedSearchResult margin =
            DatabaseSearch(margin_a_lim, setting.db_cap_mps, window_s0_micro_m3, setting.v1_mps, nullptr);
        double capped = margin.status.ok ? margin.v_det_mps : 0.0;
        if (stretch.kind == StretchKind::kFeature) {
          if (by_database.status.ok) capped = std::min(capped, by_database.v_det_mps);
          capped = std::min(capped, setting.unknown_speed_mps);
        }
        if (capped < speed || stretch.kind == StretchKind::kFeature) {
          speed = std::min(speed, capped);
          source = stretch.kind == StretchKind::kFeature ? LimitSource::kFallback : LimitSource::kDatabase;
        }
        decision->degraded = true;
        AddNote(where + " unverified (" + answer.reason + "): the database's answer with margin " +
                    DescribeValue(options_.unverified_margin) +
                    (stretch.kind == StretchKind::kFeature ? ", at most the unknown-terrain speed" : ""),
                &decision->reason);
      }
    }
    decision->windows.s_start_m.push_back(window.s_start_m);
    decision->windows.s_end_m.push_back(window.s_end_m);
    decision->windows.speed_mps.push_back(std::max(speed, 0.0));
    if (j == 0) {
      first_source = source;
      first_s0_micro_m3 = window_s0_micro_m3;
      first_binding = binding;
    }
  }
  decision->profile = BrakingEnvelope(decision->windows, options_.a_brake_mps2, options_.profile_ds_m);
  decision->max_speed_mps = std::min(SpeedAt(decision->profile, preview.s_start_m), setting.cap_mps);
  decision->source = first_source;
  // Verified: every stretch of the preview has its simulated answer (and with verification a tile covers
  // the first window).
  bool all_answered = !sims.stretches.empty();
  for (std::size_t k = 0; k < sims.stretches.size(); ++k) {
    const StretchAnswer& answer = sims.answers[k][m];
    const bool tail_tile = sims.stretches[k].kind == StretchKind::kTile && !answer.possible;
    all_answered = all_answered && (answer.answered || tail_tile);
  }
  decision->verified = all_answered && first_verified && (!options_.verify || first_has_tile);
  decision->search = first_binding != nullptr ? first_binding->search : by_database;
  if (first_binding != nullptr) {
    decision->predicted_accel_mps2 = first_binding->search.a_max_mps2;
  } else if (first_source == LimitSource::kDatabase) {
    const AccelLookupResult at_speed = database_.Lookup(std::max(decision->max_speed_mps, database_.speeds_mps().front()),
                                                        first_s0_micro_m3, options_.lookup);
    if (at_speed.status.ok) decision->predicted_accel_mps2 = at_speed.a_mps2;
  }
}

std::vector<ModeDecision> SpeedDecider::DecidePassable(const std::vector<const OperationMode*>& modes,
                                                       const TrackProfiles& preview, const RoadAssessment& road,
                                                       DecisionWorkspace* ws, SimulationCounts* counts) const {
  std::vector<ModeDecision> decisions(modes.size());
  std::vector<ModeSetting> settings;
  std::vector<std::size_t> active;  // modes that go on to the search
  for (std::size_t m = 0; m < modes.size(); ++m) {
    const ModeSetting setting = Setting(*modes[m], road);
    ModeDecision& decision = decisions[m];
    decision.status = Status::Ok();
    decision.mode = modes[m]->name;
    decision.accel_limit_mps2 = setting.a_lim_mps2;
    decision.speed_cap_mps = setting.cap_mps;
    std::string why;
    if (!road.status.ok) {
      why = "road not assessed: " + road.status.reason;
    } else if (road.valid_fraction < options_.min_valid_fraction) {
      why = "preview has unknown stretches (valid fraction " + DescribeValue(road.valid_fraction) + ")";
    } else if (setting.cap_mps < options_.search.min_speed_mps) {
      why = "speed cap below the minimum speed of the search";
    }
    if (!why.empty()) {
      FallBack(why, setting.unknown_speed_mps, road.preview_length_m, &decision);
      continue;
    }
    settings.push_back(setting);
    active.push_back(m);
  }
  if (active.empty()) return decisions;

  // The stretches to simulate: the discrete features on this preview (it ends before an impassable
  // stretch, which has its own speed) and, with verification, tiles covering it.
  const double s_first = preview.s_start_m, s_last = preview.s_m(preview.size() - 1);
  std::vector<Stretch> stretches;
  for (const Stretch& stretch : road.discrete_stretches) {
    if (stretch.begin_m <= s_last) stretches.push_back(stretch);
  }
  if (options_.verify) {
    const double tile_m = options_.stretches.tile_length_m;
    for (double t = std::floor(s_first / tile_m) * tile_m; t < s_last; t += tile_m) {
      Stretch tile;
      tile.kind = StretchKind::kTile;
      tile.begin_m = t;
      tile.end_m = t + tile_m;
      stretches.push_back(tile);
    }
    std::stable_sort(stretches.begin(), stretches.end(), [](const Stretch& a, const Stretch& b) { return a.begin_m < b.begin_m; });
  }
  const Simulations sims = Simulate(settings, preview, stretches, ws);
  counts->stretches += sims.counts.stretches;
  counts->runs += sims.counts.runs;
  counts->reused += sims.counts.reused;
  counts->skipped += sims.counts.skipped;
  counts->simulated_s += sims.counts.simulated_s;
  if (!road.discrete_stretches.empty()) MaskStretches(preview, road.discrete_stretches, &ws->masked_preview);

  for (std::size_t i = 0; i < active.size(); ++i) {
    const ModeSetting& setting = settings[i];
    ModeDecision& decision = decisions[active[i]];
    SpeedSearchResult by_database;
    std::string beyond_database;  // why the database says the vehicle cannot traverse, where it does
    if (setting.db_cap_mps >= options_.search.min_speed_mps) {
      by_database = DatabaseSearch(setting.a_lim_mps2, setting.db_cap_mps, setting.s0_micro_m3, setting.v1_mps, &beyond_database);
    } else {
      by_database.status = Status::Failure("database top speed below the minimum speed");
    }
    if (stretches.empty() && !by_database.status.ok) {
      decision.search = by_database;
      FallBack("database: " + by_database.status.reason, setting.unknown_speed_mps, road.preview_length_m, &decision);
      continue;
    }
    DecideWindows(setting, i, preview, road, sims, by_database, ws, &decision);
    if (decision.max_speed_mps == 0.0 && !beyond_database.empty() && decision.source == LimitSource::kDatabase) {
      AddNote("cannot traverse: " + beyond_database, &decision.reason);
    }
  }
  return decisions;
}

std::vector<ModeDecision> SpeedDecider::DecideModes(const std::vector<const OperationMode*>& modes,
                                                    const TrackProfiles& preview, const RoadAssessment& road,
                                                    DecisionWorkspace* ws, SimulationCounts* counts) const {
  Bind(ws);
  const double start_s = SteadyNowS();
  if (road.impassable.empty()) {
    std::vector<ModeDecision> decisions = DecidePassable(modes, preview, road, ws, counts);
    for (ModeDecision& decision : decisions) decision.solve_time_s = SteadyNowS() - start_s;
    return decisions;
  }
  // The ground before the stop by itself; then speed 0 from the stop to the end of the preview, and the
  // braking envelope brings the vehicle to rest before it.
  const double s_first = preview.s_start_m, s_last = preview.s_m(preview.size() - 1);
  const double s_stop = std::max(s_first, road.stop_s_m);
  CutPreview(preview, road.stop_s_m, &ws->passable_preview);
  std::vector<ModeDecision> decisions;
  if (s_stop > s_first && ws->passable_preview.size() >= 2) {
    const TrackProfiles passable = ws->passable_preview;
    decisions = DecidePassable(modes, passable, road, ws, counts);
  } else {
    for (const OperationMode* mode : modes) {
      ModeDecision decision;
      decision.mode = mode->name;
      decision.accel_limit_mps2 = mode->accel_limit_mps2;
      decision.speed_cap_mps = std::min(mode->speed_cap_mps, simulator_.model().params().speed_limit_mps);
      decision.source = LimitSource::kFallback;
      decisions.push_back(decision);
    }
  }
  std::string reason = "impassable: " + road.impassable.front().Describe();
  if (road.impassable.size() > 1) reason += " (and " + std::to_string(road.impassable.size() - 1) + " more stretches)";
  reason += "; stop before s = " + DescribeValue(s_stop) + " m";
  for (ModeDecision& decision : decisions) {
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
    decision.reason = decision.reason.empty() ? reason : reason + "; " + decision.reason;
    decision.solve_time_s = SteadyNowS() - start_s;
    decision.status = Status::Ok();
  }
  return decisions;
}

ModeDecision SpeedDecider::DecideMode(const OperationMode& mode, const TrackProfiles& preview, const RoadAssessment& road,
                                      DecisionWorkspace* ws, SimulationCounts* counts) const {
  SimulationCounts own;
  return DecideModes({&mode}, preview, road, ws, counts != nullptr ? counts : &own).front();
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
  std::vector<const OperationMode*> modes;
  for (const OperationMode& mode : modes_) modes.push_back(&mode);
  decisions.modes = DecideModes(modes, preview, decisions.road, ws, &decisions.simulations);
  return decisions;
}

}  // namespace tsa
