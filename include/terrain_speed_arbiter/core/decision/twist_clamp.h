// The cmd_vel clamp: a planner's velocity command capped by the commanded speed limit. ROS-free (the
// node converts geometry_msgs/Twist to and from Twist6).
#pragma once

#include "terrain_speed_arbiter/core/decision/fail_safe_supervisor.h"

namespace tsa {

/// A velocity command: linear [m/s] and angular [rad/s] components.
struct Twist6 {
  double linear_x = 0.0, linear_y = 0.0, linear_z = 0.0;
  double angular_x = 0.0, angular_y = 0.0, angular_z = 0.0;
};

/// The limit the clamp applies [m/s]: the last commanded limit while it is current (published
/// `age_s` ago, 0 <= age_s <= timeout_s; NaN: never published) and the arbiter is not FAILSAFE (the
/// fallback speed is for a planner that slows down on its own, not a speed to drive blind at); else 0.
double ClampLimitMps(double commanded_mps, ArbiterStatus status, double age_s, double timeout_s);

/// `in` with its planar speed hypot(linear_x, linear_y) capped at `limit_mps`, every component scaled by
/// the same factor (the path's curvature is kept). Zero when the limit is 0 or not finite (stop, also no
/// turning on the spot) and when any component is not finite.
Twist6 ClampTwist(const Twist6& in, double limit_mps);

}  // namespace tsa
