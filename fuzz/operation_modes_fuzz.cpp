// Modes YAML text -> ParseOperationModes (never throws). A refused file gives a reason and no modes; an
// accepted one at least one mode, unique non-empty names, and finite positive acceleration limits and
// speed caps (the decision divides by and compares with them); FindMode finds every listed mode.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <set>
#include <string>

#include "fuzz_input.h"
#include "terrain_speed_arbiter/core/decision/operation_modes.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using tsa_fuzz::PropertyFailed;
  const auto result = tsa::ParseOperationModes(std::string(reinterpret_cast<const char*>(data), size));
  if (!result.status.ok) {
    if (result.status.reason.empty()) PropertyFailed("refused modes", "no reason given");
    if (!result.modes.empty()) PropertyFailed("refused modes", "a partial list of modes");
    return 0;
  }
  if (result.modes.empty()) PropertyFailed("accepted modes", "no mode");
  std::set<std::string> names;
  for (const tsa::OperationMode& mode : result.modes) {
    if (mode.name.empty()) PropertyFailed("accepted modes", "empty name");
    if (!names.insert(mode.name).second) PropertyFailed("accepted modes", "duplicate name " + mode.name);
    if (!(std::isfinite(mode.accel_limit_mps2) && mode.accel_limit_mps2 > 0.0)) {
      PropertyFailed("accepted modes", mode.name + ": acceleration limit not finite and > 0");
    }
    if (!(std::isfinite(mode.speed_cap_mps) && mode.speed_cap_mps > 0.0)) {
      PropertyFailed("accepted modes", mode.name + ": speed cap not finite and > 0");
    }
    if (tsa::FindMode(result.modes, mode.name) != &mode) PropertyFailed("accepted modes", "FindMode misses " + mode.name);
  }
  if (tsa::ModeNames(result.modes).empty()) PropertyFailed("accepted modes", "empty list of names");
  return 0;
}
