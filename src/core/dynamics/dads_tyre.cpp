#include "terrain_speed_arbiter/core/dynamics/dads_tyre.h"

#include <algorithm>
#include <cmath>

namespace tsa {

double DadsLongitudinalFriction(double slip_ratio, double friction) {
  const double s = std::abs(slip_ratio);
  const double peak = 1.05 * friction;
  double mu;
  if (s < 0.2) {
    mu = peak * 5.0 * s;
  } else if (s < 0.25) {
    mu = peak;
  } else if (s < 0.5) {
    mu = peak - (peak - friction) * (s - 0.25) / 0.25;
  } else {
    mu = friction;
  }
  return slip_ratio < 0.0 ? -mu : mu;
}

double DadsLateralForce(double slip_angle_rad, double normal_force_n, double cornering_stiffness_nprad,
                        double friction) {
  if (normal_force_n <= 0.0) return 0.0;
  const double limit = friction * normal_force_n;
  const double a = std::abs(slip_angle_rad);
  const double c = cornering_stiffness_nprad;
  double force;
  if (a * c >= 3.0 * limit) {
    force = limit;
  } else {
    const double x = c * a / limit;  // in [0, 3)
    force = limit * (x - x * x / 3.0 + x * x * x / 27.0);
  }
  return slip_angle_rad < 0.0 ? -force : force;
}

double SlipRatio(double rolling_speed_mps, double longitudinal_speed_mps, double speed_floor_mps) {
  const double scale =
      std::max({std::abs(rolling_speed_mps), std::abs(longitudinal_speed_mps), speed_floor_mps});
  return (rolling_speed_mps - longitudinal_speed_mps) / scale;
}

}  // namespace tsa
