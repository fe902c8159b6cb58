// Operation modes (Cho et al. 2009, Table 3): each a name, a limit on the vertical chassis acceleration and a
// speed cap, read from config/modes.yaml. Modes are data: adding one needs no code.
#pragma once

#include <string>
#include <vector>

#include "terrain_speed_arbiter/core/common/status.h"

namespace tsa {

/// One operation mode.
struct OperationMode {
  std::string name;               ///< unique, non-empty, e.g. "patrol"
  std::string description;        ///< free text, e.g. "slow"
  double accel_limit_mps2 = 0.0;  ///< limit on max |vertical chassis acceleration| [m/s^2], > 0
  double speed_cap_mps = 0.0;     ///< the mode's top speed [m/s], > 0
};

/// Result of reading a modes file.
struct OperationModesResult {
  Status status;                     ///< failure naming the entry and field on malformed input
  std::vector<OperationMode> modes;  ///< in file order; valid only when status.ok
};

/// Parses modes YAML: `modes:` a list of {name, description (optional), accel_limit_g (> 0, in g =
/// 9.80665 m/s^2), speed_cap_mps (> 0)}; names unique. Never throws on malformed content.
OperationModesResult ParseOperationModes(const std::string& yaml_text);
/// Reads and parses a modes file.
OperationModesResult LoadOperationModes(const std::string& path);
/// The mode named `name`, or nullptr.
const OperationMode* FindMode(const std::vector<OperationMode>& modes, const std::string& name);
/// "patrol, driving, attack, retreat": for messages that list the known modes.
std::string ModeNames(const std::vector<OperationMode>& modes);

}  // namespace tsa
