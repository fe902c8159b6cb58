// Small helpers of the stretch tests (stretch_simulation_test.cpp, stretch_run_cache_test.cpp).
#pragma once

#include <cstddef>

#include "terrain_speed_arbiter/core/decision/stretch_simulation.h"
#include "terrain_speed_arbiter/core/terrain/track_profile.h"

namespace tsa {
namespace stretch_fixtures {

/// The samples [first, last] of `preview` (as the decider copies them).
inline TrackProfiles Samples(const TrackProfiles& preview, std::size_t first, std::size_t last) {
  TrackProfiles out;
  out.ds_m = preview.ds_m;
  out.s_start_m = preview.s_m(first);
  out.z_left_m.assign(preview.z_left_m.begin() + first, preview.z_left_m.begin() + last + 1);
  out.z_right_m.assign(preview.z_right_m.begin() + first, preview.z_right_m.begin() + last + 1);
  return out;
}

/// A feature stretch with the cause range [begin_m, end_m].
inline Stretch FeatureAt(double begin_m, double end_m) {
  Stretch stretch;
  stretch.begin_m = begin_m;
  stretch.end_m = end_m;
  return stretch;
}

}  // namespace stretch_fixtures
}  // namespace tsa
