#include "terrain_speed_arbiter/core/decision/input_monitor.h"

#include <cmath>
#include <utility>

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

Status InputMonitor::Reject(std::string why) {
  last_rejection_ = std::move(why);
  return Status::Failure(options_.name + ": " + last_rejection_);
}

Status InputMonitor::Record(double header_stamp_s, double now_s) {
  if (!std::isfinite(now_s)) return Reject("clock time is not finite");
  if (!std::isnan(last_clock_s_) && now_s < last_clock_s_) Reset();  // the clock jumped back
  last_clock_s_ = now_s;
  if (!std::isfinite(header_stamp_s) || header_stamp_s <= 0.0) {
    return Reject("header stamp is zero or invalid (" + DescribeValue(header_stamp_s) + ")");
  }
  if (header_stamp_s > now_s + options_.future_tolerance_s) {
    return Reject("header stamp " + DescribeValue(header_stamp_s) + " s is in the future (now " + DescribeValue(now_s) +
                  " s, tolerance " + DescribeValue(options_.future_tolerance_s) + " s)");
  }
  if (!std::isnan(last_stamp_s_) && header_stamp_s < last_stamp_s_) {
    return Reject("header stamp jumped backward from " + DescribeValue(last_stamp_s_) + " to " +
                  DescribeValue(header_stamp_s) + " s");
  }
  last_receive_s_ = now_s;
  last_stamp_s_ = header_stamp_s;
  last_rejection_.clear();
  return Status::Ok();
}

Status InputMonitor::Check(double now_s) const {
  std::string why;
  if (std::isnan(last_receive_s_)) {
    why = "no valid data received";
  } else if (!std::isfinite(now_s) || now_s < last_receive_s_) {
    why = "clock ran backward";
  } else if (now_s - last_receive_s_ > options_.timeout_s) {
    why = "last received " + DescribeValue(now_s - last_receive_s_) + " s ago (timeout " + DescribeValue(options_.timeout_s) + " s)";
  } else if (now_s - last_stamp_s_ > options_.timeout_s) {
    why = "data stamped " + DescribeValue(now_s - last_stamp_s_) + " s ago (timeout " + DescribeValue(options_.timeout_s) + " s)";
  } else {
    return Status::Ok();
  }
  if (!last_rejection_.empty()) why += "; the last one was rejected: " + last_rejection_;
  return Status::Failure(options_.name + ": " + why);
}

double InputMonitor::AgeS(double now_s) const {
  if (std::isnan(last_receive_s_)) return std::numeric_limits<double>::infinity();
  return now_s - last_receive_s_;
}

void InputMonitor::Reset() {
  last_receive_s_ = last_stamp_s_ = std::numeric_limits<double>::quiet_NaN();
  last_rejection_.clear();
}

}  // namespace tsa
