#include "terrain_speed_arbiter/core/decision/twist_clamp.h"

#include <cmath>

namespace tsa {

double ClampLimitMps(double commanded_mps, ArbiterStatus status, double age_s, double timeout_s) {
  const bool fresh = std::isfinite(age_s) && age_s >= 0.0 && age_s <= timeout_s;
  if (!fresh || status == ArbiterStatus::kFailsafe) return 0.0;
  return std::isfinite(commanded_mps) && commanded_mps > 0.0 ? commanded_mps : 0.0;
}

Twist6 ClampTwist(const Twist6& in, double limit_mps) {
  const double components[6] = {in.linear_x, in.linear_y, in.linear_z, in.angular_x, in.angular_y, in.angular_z};
  for (double value : components) {
    if (!std::isfinite(value)) return Twist6{};  // not scale * input: 0 * NaN is NaN
  }
  const double speed = std::hypot(in.linear_x, in.linear_y);
  if (!(std::isfinite(speed) && std::isfinite(limit_mps) && limit_mps > 0.0)) return Twist6{};
  const double scale = speed > limit_mps ? limit_mps / speed : 1.0;
  Twist6 out;
  out.linear_x = scale * in.linear_x;
  out.linear_y = scale * in.linear_y;
  out.linear_z = scale * in.linear_z;
  out.angular_x = scale * in.angular_x;
  out.angular_y = scale * in.angular_y;
  out.angular_z = scale * in.angular_z;
  return out;
}

}  // namespace tsa
