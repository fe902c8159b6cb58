#include "terrain_speed_arbiter/core/decision/fail_safe_supervisor.h"

#include <algorithm>
#include <cmath>

#include "terrain_speed_arbiter/core/common/check.h"

namespace tsa {
namespace {

InputMonitorOptions MonitorOptions(const std::string& name, double timeout_s, double future_tolerance_s) {
  InputMonitorOptions options;
  options.name = name;
  options.timeout_s = timeout_s;
  options.future_tolerance_s = future_tolerance_s;
  return options;
}

LimitGovernorOptions GovernorOptions(const FailSafeOptions& options) {
  LimitGovernorOptions governor = options.governor;
  governor.initial_limit_mps = options.fallback_speed_mps;
  return governor;
}

}  // namespace

bool FailSafeOptions::IsValid(std::string* why) const {
  if (!(std::isfinite(map_timeout_s) && map_timeout_s > 0.0)) return Invalid(why, "map_timeout must be finite and > 0");
  if (!(std::isfinite(path_timeout_s) && path_timeout_s > 0.0)) return Invalid(why, "path_timeout must be finite and > 0");
  if (!(std::isfinite(decision_timeout_s) && decision_timeout_s > 0.0)) {
    return Invalid(why, "decision_timeout must be finite and > 0");
  }
  if (!(std::isfinite(future_tolerance_s) && future_tolerance_s >= 0.0)) {
    return Invalid(why, "future_tolerance must be finite and >= 0");
  }
  if (!(std::isfinite(fallback_speed_mps) && fallback_speed_mps >= 0.0)) {
    return Invalid(why, "fallback_speed must be finite and >= 0");
  }
  return governor.IsValid(why);
}

FailSafeSupervisor::FailSafeSupervisor(const FailSafeOptions& options)
    : options_(options),
      map_((RequireValid(options, "FailSafeSupervisor options"),
            MonitorOptions("map", options.map_timeout_s, options.future_tolerance_s))),
      path_(MonitorOptions("path", options.path_timeout_s, options.future_tolerance_s)),
      governor_(GovernorOptions(options)) {}

void FailSafeSupervisor::DecisionMade(const Status& status, double speed_mps, bool degraded, const std::string& note,
                                      double now_s) {
  has_decision_ = true;
  decision_status_ = status;
  decision_speed_mps_ = speed_mps;
  decision_degraded_ = degraded;
  decision_note_ = note;
  decision_time_s_ = now_s;
}

SupervisorOutput FailSafeSupervisor::Step(double now_s, const Status& database, const Status& tf) {
  SupervisorOutput out;
  std::string failure;
  const Status map = map_.Check(now_s);
  const Status path = path_.Check(now_s);
  if (!database.ok) {
    failure = "database: " + database.reason;
  } else if (!map.ok) {
    failure = map.reason;
  } else if (!path.ok) {
    failure = path.reason;
  } else if (!tf.ok) {
    failure = "tf: " + tf.reason;
  } else if (!has_decision_) {
    failure = "no decision yet";
  } else if (!decision_status_.ok) {
    failure = "decision failed: " + decision_status_.reason;
  } else if (!(now_s >= decision_time_s_) || now_s - decision_time_s_ > options_.decision_timeout_s) {
    failure = "last decision is " + DescribeValue(now_s - decision_time_s_) + " s old (timeout " +
              DescribeValue(options_.decision_timeout_s) + " s)";
  } else if (!(std::isfinite(decision_speed_mps_) && decision_speed_mps_ >= 0.0)) {
    failure = "decision gave an invalid speed";
  }
  if (failure.empty()) {
    out.target_speed_mps = decision_speed_mps_;
    out.status = decision_degraded_ ? ArbiterStatus::kDegraded : ArbiterStatus::kOk;
    out.reason = decision_note_;  // why DEGRADED; a note when OK (an impassable stretch ahead, a stop)
  } else {
    // Bad input never raises the speed: the fallback only when it is below what stands.
    out.target_speed_mps = std::min(options_.fallback_speed_mps, governor_.commanded_mps());
    out.status = ArbiterStatus::kFailsafe;
    out.reason = failure;
  }
  if (settings_hold_ && out.target_speed_mps > settings_hold_mps_) {
    out.target_speed_mps = settings_hold_mps_;
    out.reason += (out.reason.empty() ? "" : "; ") +
                  std::string("held at ") + DescribeValue(settings_hold_mps_) + " m/s until a decision made with the new settings";
  }
  out.commanded_speed_mps = governor_.Update(out.target_speed_mps, now_s);
  return out;
}

void FailSafeSupervisor::HoldForSettingsChange() {
  settings_hold_mps_ = settings_hold_ ? std::min(settings_hold_mps_, governor_.commanded_mps()) : governor_.commanded_mps();
  settings_hold_ = true;
}

Status FailSafeSupervisor::SetTuning(const FailSafeOptions& options) {
  FailSafeOptions next = options_;
  next.fallback_speed_mps = options.fallback_speed_mps;
  next.governor.hold_time_s = options.governor.hold_time_s;
  next.governor.rise_rate_mps2 = options.governor.rise_rate_mps2;
  std::string why;
  if (!next.IsValid(&why)) return Status::Failure(why);
  options_ = next;
  governor_.SetTiming(next.governor.hold_time_s, next.governor.rise_rate_mps2);
  return Status::Ok();
}

}  // namespace tsa
