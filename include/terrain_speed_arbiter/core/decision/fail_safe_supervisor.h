// What the node commands each cycle, ROS-free so it is tested without roscore (doc/design.md,
// Fail safe; Thin node): the latest decision's speed while every input is fresh and valid, else the
// fallback speed (or what stands, if lower: bad input never raises the speed) with status FAILSAFE and
// the reason; the result shaped by the LimitGovernor (falls
// at once, rises after the hold at the rise rate).
#pragma once

#include <limits>
#include <string>

#include "terrain_speed_arbiter/core/common/status.h"
#include "terrain_speed_arbiter/core/decision/input_monitor.h"
#include "terrain_speed_arbiter/core/decision/limit_governor.h"

namespace tsa {

/// Published status, with the values of SpeedLimits.msg.
enum class ArbiterStatus { kOk = 0, kDegraded = 1, kFailsafe = 2 };

/// Options of the supervisor.
struct FailSafeOptions {
  double map_timeout_s = 1.0;       ///< map older than this is stale [s], > 0
  double path_timeout_s = 2.0;      ///< path older than this is stale [s], > 0
  double decision_timeout_s = 2.0;  ///< a decision older than this no longer stands [s], > 0
  double future_tolerance_s = 0.1;  ///< stamps further ahead of the clock are invalid [s], >= 0
  double fallback_speed_mps = 0.0;  ///< commanded when anything is missing, stale or invalid [m/s], >= 0
  LimitGovernorOptions governor;    ///< hold time and rise rate (its initial limit is the fallback speed)

  bool IsValid(std::string* why) const;
};

/// One cycle's output.
struct SupervisorOutput {
  double commanded_speed_mps = 0.0;  ///< what to publish on speed_limit [m/s]
  ArbiterStatus status = ArbiterStatus::kFailsafe;
  std::string reason = "not run";    ///< why FAILSAFE or DEGRADED; when OK the decision's note (often empty)
  double target_speed_mps = 0.0;     ///< before the governor's hold and ramp [m/s]
};

/// Keeps the input monitors, the latest decision and the governor.
class FailSafeSupervisor {
 public:
  /// Throws std::invalid_argument on invalid options.
  explicit FailSafeSupervisor(const FailSafeOptions& options);

  /// A map message arrived (header stamp, clock time). Returns the failure for an invalid stamp.
  Status MapReceived(double stamp_s, double now_s) { return map_.Record(stamp_s, now_s); }
  /// A path message arrived.
  Status PathReceived(double stamp_s, double now_s) { return path_.Record(stamp_s, now_s); }
  /// A malformed or unusable map: the map counts as absent until a valid one arrives.
  void MapRejected() { map_.Reset(); }
  /// A malformed or unusable path.
  void PathRejected() { path_.Reset(); }

  /// A decision for the active mode finished at now_s. `speed_mps` is its commanded speed, `degraded`
  /// says it stands with a caveat (`note`). A failed decision is recorded as a reason to fall back.
  void DecisionMade(const Status& status, double speed_mps, bool degraded, const std::string& note, double now_s);
  /// Forget the last decision (e.g. the active mode changed and its speed is not decided yet).
  void ClearDecision() { has_decision_ = false; }

  /// Live tuning: the fallback speed and the governor's hold time and rise rate of `options` from the
  /// next cycle on (the timeouts stay as they are); the state (inputs, decision, commanded limit) is kept.
  /// Invalid options are refused with the reason and change nothing.
  Status SetTuning(const FailSafeOptions& options);

  /// Settings changed (live tuning): the target stays at most the limit commanded now until
  /// ReleaseSettingsHold (the node calls it with the first decision made with the new settings). A second
  /// hold before the release keeps the lower of the two.
  void HoldForSettingsChange();
  void ReleaseSettingsHold() { settings_hold_ = false; }
  bool settings_hold() const { return settings_hold_; }

  /// One publishing cycle at now_s; `database` and `tf` are the current health of those inputs.
  SupervisorOutput Step(double now_s, const Status& database, const Status& tf);

  const InputMonitor& map_monitor() const { return map_; }
  const InputMonitor& path_monitor() const { return path_; }

 private:
  FailSafeOptions options_;
  InputMonitor map_;
  InputMonitor path_;
  LimitGovernor governor_;
  bool has_decision_ = false;
  Status decision_status_;
  double decision_speed_mps_ = 0.0;
  bool decision_degraded_ = false;
  std::string decision_note_;
  double decision_time_s_ = std::numeric_limits<double>::quiet_NaN();
  bool settings_hold_ = false;
  double settings_hold_mps_ = 0.0;
};

}  // namespace tsa
