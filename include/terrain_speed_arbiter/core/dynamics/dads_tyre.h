// The DADS tyre model (Cho et al. 2009, section 2): a slip-friction curve for the longitudinal
// force and a third-order polynomial in the slip angle for the lateral force, both cheap to evaluate.
// Inline and written with selects instead of branches, so that the model's loop over the six wheels
// evaluates them for all wheels at once (vectorized).
#pragma once

#include <algorithm>
#include <cmath>

#include "terrain_speed_arbiter/core/common/cpu_dispatch.h"

namespace tsa {

/// Longitudinal friction coefficient mu_long(s) of the DADS curve, odd in the slip ratio s:
///   1.05 mu * 5 s for 0 <= s < 0.2; 1.05 mu for 0.2 <= s < 0.25;
///   1.05 mu - 0.05 mu (s - 0.25) / 0.25 for 0.25 <= s < 0.5; mu for s >= 0.5.
TSA_ALWAYS_INLINE
double DadsLongitudinalFriction(double slip_ratio, double friction) {
  const double s = std::abs(slip_ratio);
  const double peak = 1.05 * friction;
  const double rising = peak * 5.0 * s;
  const double falling = peak - (peak - friction) * (s - 0.25) / 0.25;
  const double mu = s < 0.2 ? rising : (s < 0.25 ? peak : (s < 0.5 ? falling : friction));
  return slip_ratio < 0.0 ? -mu : mu;
}

/// Lateral force magnitude [N] of the DADS polynomial, odd in alpha [rad]:
///   C a - C^2 a|a| / (3 mu Fn) + C^3 a^3 / (27 mu^2 Fn^2) while |a| < 3 mu Fn / C, then mu Fn sign(a).
/// It acts against the lateral slip (the caller applies the sign). Zero when Fn <= 0.
TSA_ALWAYS_INLINE
double DadsLateralForce(double slip_angle_rad, double normal_force_n, double cornering_stiffness_nprad,
                        double friction) {
  const double limit = friction * normal_force_n;
  const double a = std::abs(slip_angle_rad);
  const double c = cornering_stiffness_nprad;
  const double x = c * a / limit;  // in [0, 3) where the polynomial applies; not used elsewhere
  const double polynomial = limit * (x - x * x / 3.0 + x * x * x / 27.0);
  double force = a * c >= 3.0 * limit ? limit : polynomial;
  force = normal_force_n <= 0.0 ? 0.0 : force;
  return slip_angle_rad < 0.0 ? -force : force;
}

/// Slip ratio s = (omega r - v_x) / max(|omega r|, |v_x|, eps), in [-1, 1].
TSA_ALWAYS_INLINE
double SlipRatio(double rolling_speed_mps, double longitudinal_speed_mps, double speed_floor_mps) {
  const double scale =
      std::max(std::max(std::abs(rolling_speed_mps), std::abs(longitudinal_speed_mps)), speed_floor_mps);
  return (rolling_speed_mps - longitudinal_speed_mps) / scale;
}

}  // namespace tsa
