#include "terrain_speed_arbiter/core/decision/input_monitor.h"

#include <cmath>

#include "terrain_speed_arbiter/core/common/check.h"

namespace tsa {

bool InputMonitorOptions::IsValid(std::string* why) const {
  if (!(std::isfinite(timeout_s) && timeout_s > 0.0)) return Invalid(why, name + " timeout_s must be finite and > 0");
  if (!(std::isfinite(future_tolerance_s) && future_tolerance_s >= 0.0)) {
    return Invalid(why, name + " future_tolerance_s must be finite and >= 0");
  }
  return true;
}

InputMonitor::InputMonitor(const InputMonitorOptions& options) : options_(options) {
  RequireValid(options_, "InputMonitor options");
}

Status InputMonitor::Record(double header_stamp_s, double now_s) {
  if (!std::isfinite(now_s)) return Status::Failure(options_.name + ": clock time is not finite");
  if (!std::isnan(last_clock_s_) && now_s < last_clock_s_) Reset();  // the clock jumped back
  last_clock_s_ = now_s;
  if (!std::isfinite(header_stamp_s) || header_stamp_s <= 0.0) {
    return Status::Failure(options_.name + ": header stamp is zero or invalid (" + DescribeValue(header_stamp_s) + ")");
  }
  if (header_stamp_s > now_s + options_.future_tolerance_s) {
    return Status::Failure(options_.name + ": header stamp " + DescribeValue(header_stamp_s) + " s is in the future (now " +
                           DescribeValue(now_s) + " s)");
  }
  if (!std::isnan(last_stamp_s_) && header_stamp_s < last_stamp_s_) {
    return Status::Failure(options_.name + ": header stamp jumped backward from " + DescribeValue(last_stamp_s_) + " to " +
                           DescribeValue(header_stamp_s) + " s");
  }
  last_receive_s_ = now_s;
  last_stamp_s_ = header_stamp_s;
  return Status::Ok();
}

Status InputMonitor::Check(double now_s) const {
  if (std::isnan(last_receive_s_)) return Status::Failure(options_.name + ": no valid data received");
  if (!std::isfinite(now_s) || now_s < last_receive_s_) return Status::Failure(options_.name + ": clock ran backward");
  const double receive_age_s = now_s - last_receive_s_;
  if (receive_age_s > options_.timeout_s) {
    return Status::Failure(options_.name + ": last received " + DescribeValue(receive_age_s) + " s ago (timeout " +
                           DescribeValue(options_.timeout_s) + " s)");
  }
  const double stamp_age_s = now_s - last_stamp_s_;
  if (stamp_age_s > options_.timeout_s) {
    return Status::Failure(options_.name + ": data stamped " + DescribeValue(stamp_age_s) + " s ago (timeout " +
                           DescribeValue(options_.timeout_s) + " s)");
  }
  return Status::Ok();
}

double InputMonitor::AgeS(double now_s) const {
  if (std::isnan(last_receive_s_)) return std::numeric_limits<double>::infinity();
  return now_s - last_receive_s_;
}

void InputMonitor::Reset() {
  last_receive_s_ = last_stamp_s_ = std::numeric_limits<double>::quiet_NaN();
}

}  // namespace tsa
