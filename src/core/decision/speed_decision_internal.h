// SpeedDecider's private types shared by speed_decision.cpp and speed_decision_simulation.cpp.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "terrain_speed_arbiter/core/decision/speed_decision.h"

namespace tsa {
namespace decision_internal {

inline double SteadyNowS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The assessed road's roughness as the decision reads the database with it.
inline RoughnessBound RoadRoughness(const RoadAssessment& road) {
  return RoughnessBound{road.s0_micro_m3, road.s0_bound_micro_m3, RoughnessPosteriorDof(road.psd)};
}

// Where the vehicle's reference point is on a preview: its samples may begin under the vehicle.
inline double VehicleS(const TrackProfiles& preview) { return preview.s_start_m + preview.behind_vehicle_m; }

// The preview up to stop_s_m (inclusive) into `out`.
inline void CutPreview(const TrackProfiles& preview, double stop_s_m, TrackProfiles* out) {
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
  out->behind_vehicle_m = std::min(preview.behind_vehicle_m, out->length_m());
}

// `preview` into `out` with the samples inside `stretches` unknown (NaN).
inline void MaskStretches(const TrackProfiles& preview, const std::vector<Stretch>& stretches, TrackProfiles* out) {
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

// `preview` into `out` with the samples inside `stretches` on the straight line between the known samples
// either side of each (left unknown where a side is unknown or beyond the preview): the road around them.
inline void BridgeStretches(const TrackProfiles& preview, const std::vector<Stretch>& stretches, TrackProfiles* out) {
  *out = preview;
  const std::size_t n = preview.size();
  if (n < 2) return;
  const double ds = preview.ds_m;
  for (const Stretch& stretch : stretches) {
    const double before = std::floor((stretch.begin_m - preview.s_start_m) / ds - 1e-9);
    const double after = std::ceil((stretch.end_m - preview.s_start_m) / ds + 1e-9);
    if (before < 0.0 || after > static_cast<double>(n - 1)) continue;
    const auto a = static_cast<std::size_t>(before), b = static_cast<std::size_t>(after);
    for (std::vector<double>* z : {&out->z_left_m, &out->z_right_m}) {
      const double za = (*z)[a], zb = (*z)[b];
      for (std::size_t i = a + 1; i < b; ++i) {
        const double w = static_cast<double>(i - a) / static_cast<double>(b - a);
        (*z)[i] = std::isfinite(za) && std::isfinite(zb) ? za + w * (zb - za) : std::numeric_limits<double>::quiet_NaN();
      }
    }
  }
}

// Fraction of samples [first, first + count) known on both tracks.
inline double KnownFraction(const TrackProfiles& profiles, std::size_t first, std::size_t count) {
  if (count == 0) return 0.0;
  std::size_t known = 0;
  for (std::size_t i = first; i < first + count; ++i) {
    if (std::isfinite(profiles.z_left_m[i]) && std::isfinite(profiles.z_right_m[i])) ++known;
  }
  return static_cast<double>(known) / static_cast<double>(count);
}

// The ride index of criteria values for a mode's limits: the largest value_i / limit_i, in the unit of the
// first limit (its own value for the first, so a mode with one limit compares that criterion itself).
// `binding` (optional) receives the criterion that gives it. NaN where a limited criterion is NaN.
inline double RideIndex(const std::vector<CriterionLimit>& limits, const RideCriteriaValues& values, RideCriterion* binding) {
  double index = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < limits.size(); ++i) {
    const double value = values.Get(limits[i].criterion);
    if (std::isnan(value)) return value;
    const double scaled = i == 0 ? value : limits[0].limit * (value / limits[i].limit);
    if (scaled > index) {
      index = scaled;
      if (binding != nullptr) *binding = limits[i].criterion;
    }
  }
  return index;
}

}  // namespace decision_internal

// One mode's limits, caps and first guess on an assessed road.
struct SpeedDecider::ModeSetting {
  std::vector<CriterionLimit> limits;  // ModeLimits(mode): the first is the reference
  double reference_limit = 0.0;        // limits[0].limit: every ride index is in its criterion's unit
  double cap_mps = 0.0;             // min(mode cap, vehicle limit)
  double db_cap_mps = 0.0;          // and the database's top speed
  double unknown_speed_mps = 0.0;   // UnknownTerrainSpeedMps(mode)
  RoughnessBound roughness;         // the road's S(Omega0) [1e-6 m^3], point and bound
  double v1_mps = std::numeric_limits<double>::quiet_NaN();  // first guess
  double discrete_height_m = 0.0;   // DiscreteFeatureHeightM(road)

  double Index(const RideCriteriaValues& values, RideCriterion* binding = nullptr) const {
    return decision_internal::RideIndex(limits, values, binding);
  }
};

// One stretch's simulated speed for one mode.
struct SpeedDecider::StretchAnswer {
  // A speed was decided by simulation: its a_max within the limit, and every grid speed below it too
  // (search.checked_below false when the budget or the preview left one out: the answer then stands on
  // the speeds simulated, below the one missing).
  bool answered = false;
  bool possible = true;       // false: the preview ends before the rear wheels have left the stretch
  bool deadline_hit = false;  // the time budget left simulations out
  bool failed = false;        // a run failed (diverged, overturned, ...) below any speed within the limit
  std::string reason;         // why not answered, or a note
  SpeedSearchResult search;   // the stretch's ride-index points within the mode's cap, v_det and its index
  RideCriteriaValues at_answer;  // every criterion simulated at v_det (NaN where not answered by a run)
};

// Every stretch's a_max(V) and every mode's answer on it.
struct SpeedDecider::Simulations {
  std::vector<Stretch> stretches;
  std::vector<std::vector<StretchAnswer>> answers;  // [stretch][mode]
  SimulationCounts counts;
};

}  // namespace tsa
