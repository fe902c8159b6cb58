// Profile CSV text -> ParseProfileCsv. An accepted profile must be consistent (what every later stage
// assumes) and its heights finite or NaN.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_input.h"
#include "terrain_speed_arbiter/core/terrain/track_profile.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using tsa_fuzz::PropertyFailed;
  const auto result = tsa::ParseProfileCsv(std::string(reinterpret_cast<const char*>(data), size));
  if (!result.status.ok) {
    if (result.status.reason.empty()) PropertyFailed("failed parse", "no reason given");
    return 0;
  }
  const tsa::TrackProfiles& p = result.profiles;
  const std::string problem = p.Inconsistency();
  if (!problem.empty()) PropertyFailed("ok profile", problem);
  if (p.size() < 2) PropertyFailed("ok profile", "fewer than 2 samples");
  if (!std::isfinite(p.length_m()) || !std::isfinite(p.s_m(p.size() - 1))) PropertyFailed("ok profile", "length not finite");
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (std::isinf(p.z_left_m[i]) || std::isinf(p.z_right_m[i])) PropertyFailed("ok profile", "infinite height");
    if (p.single_track && !(p.z_left_m[i] == p.z_right_m[i] || (std::isnan(p.z_left_m[i]) && std::isnan(p.z_right_m[i])))) {
      PropertyFailed("ok profile", "single-track profile with differing tracks");
    }
  }
  return 0;
}
