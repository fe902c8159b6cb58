#include "terrain_speed_arbiter/core/decision/limit_governor.h"

#include <algorithm>
#include <cmath>

#include "terrain_speed_arbiter/core/common/check.h"

namespace tsa {

bool LimitGovernorOptions::IsValid(std::string* why) const {
  if (!(std::isfinite(hold_time_s) && hold_time_s >= 0.0)) return Invalid(why, "hold_time_s must be finite and >= 0");
  if (!(std::isfinite(rise_rate_mps2) && rise_rate_mps2 > 0.0)) return Invalid(why, "rise_rate_mps2 must be finite and > 0");
  if (!(std::isfinite(initial_limit_mps) && initial_limit_mps >= 0.0)) {
    return Invalid(why, "initial_limit_mps must be finite and >= 0");
  }
  return true;
}

LimitGovernor::LimitGovernor(const LimitGovernorOptions& options) : options_(options) {
  RequireValid(options_, "LimitGovernor options");
  commanded_mps_ = options_.initial_limit_mps;
}

double LimitGovernor::Update(double target_mps, double now_s) {
  if (!(target_mps >= 0.0)) target_mps = 0.0;  // NaN or negative: stop
  if (!std::isfinite(now_s)) {
    // No usable time: never rise.
    commanded_mps_ = std::min(commanded_mps_, target_mps);
    return commanded_mps_;
  }
  if (std::isnan(last_update_s_) || now_s < last_update_s_) {
    // First update, or time ran backward: the hold starts now.
    last_fall_s_ = now_s;
    last_update_s_ = now_s;
    commanded_mps_ = std::min(commanded_mps_, target_mps);
    return commanded_mps_;
  }
  // The ramp runs only from the end of the hold: a long hold is not paid back by a jump.
  const double rising_since_s = std::max(last_update_s_, last_fall_s_ + options_.hold_time_s);
  last_update_s_ = now_s;
  if (target_mps < commanded_mps_) {
    commanded_mps_ = target_mps;
    last_fall_s_ = now_s;
  } else if (now_s > rising_since_s) {
    commanded_mps_ = std::min(target_mps, commanded_mps_ + options_.rise_rate_mps2 * (now_s - rising_since_s));
  }
  return commanded_mps_;
}

void LimitGovernor::SetTiming(double hold_time_s, double rise_rate_mps2) {
  LimitGovernorOptions next = options_;
  next.hold_time_s = hold_time_s;
  next.rise_rate_mps2 = rise_rate_mps2;
  RequireValid(next, "LimitGovernor timing");
  options_ = next;
}

}  // namespace tsa
