// The settings a running node may change (dynamic_reconfigure, doc/node.md, Live tuning): the active mode,
// the modes' limits and speed caps, the preview length, verification and its time budget, the fallback and
// unknown-terrain speeds, the hold time and the rise rate. A change is validated as the start-up
// parameters are; an invalid one is refused whole, with the reason, and what stands is kept.
#pragma once

#include <string>
#include <vector>

#include "terrain_speed_arbiter/core/arbiter.h"
#include "terrain_speed_arbiter/core/common/status.h"
#include "terrain_speed_arbiter/core/decision/operation_modes.h"

namespace tsa {

/// What the node runs with and a change may touch.
struct LiveConfiguration {
  std::vector<OperationMode> modes;
  ArbiterOptions options;
  std::string active_mode;
};

/// One change, as dynamic_reconfigure hands it over: every value, changed or not.
struct LiveSettings {
  std::string active_mode;
  /// Changes to the modes, a YAML map of mode name to {accel_limit_g, limits: {criterion key: limit},
  /// speed_cap_mps}, e.g. "{driving: {accel_limit_g: 1.2}, nrmm_ride: {limits: {absorbed_power_w: 5}}}".
  /// Only the fields given change; a limit can change but not be added or removed. "" or "{}": none.
  std::string mode_limits;
  double preview_length_m = 0.0;
  bool verification = false;
  double time_budget_s = 0.0;
  double fallback_speed_mps = 0.0;
  double unknown_terrain_speed_mps = 0.0;
  double hold_time_s = 0.0;
  double rise_rate_mps2 = 0.0;
};

/// The settings of `current` (mode_limits: every mode's limits, in DescribeModeLimits' form).
LiveSettings CurrentSettings(const LiveConfiguration& current);

/// Every mode's limits and cap in mode_limits' form: "{patrol: {accel_limit_g: 0.8, speed_cap_mps: 3}, ...}".
std::string DescribeModeLimits(const std::vector<OperationMode>& modes);

/// `current` with `settings` applied, or a failure naming the setting and why (an unknown mode, a
/// limit of 0, NaN, out of range, a malformed mode_limits); `current` is never changed.
struct LiveChange {
  Status status;
  LiveConfiguration next;  ///< when status.ok
  bool arbiter_changed = false;  ///< the modes or the decision's options differ: the arbiter is rebuilt
};
LiveChange ApplyLiveSettings(const LiveConfiguration& current, const LiveSettings& settings);

}  // namespace tsa
