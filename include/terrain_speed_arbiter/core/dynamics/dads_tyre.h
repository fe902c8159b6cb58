// The DADS tyre model (Cho et al. 2009, section 2; PAPER.md): a slip-friction curve for the longitudinal
// force and a third-order polynomial in the slip angle for the lateral force, both cheap to evaluate.
#pragma once

namespace tsa {

/// Longitudinal friction coefficient mu_long(s) of the DADS curve, odd in the slip ratio s:
///   1.05 mu * 5 s for 0 <= s < 0.2; 1.05 mu for 0.2 <= s < 0.25;
///   1.05 mu - 0.05 mu (s - 0.25) / 0.25 for 0.25 <= s < 0.5; mu for s >= 0.5.
double DadsLongitudinalFriction(double slip_ratio, double friction);

/// Lateral force magnitude [N] of the DADS polynomial, odd in alpha [rad]:
///   C a - C^2 a|a| / (3 mu Fn) + C^3 a^3 / (27 mu^2 Fn^2) while |a| < 3 mu Fn / C, then mu Fn sign(a).
/// It acts against the lateral slip (the caller applies the sign). Zero when Fn <= 0.
double DadsLateralForce(double slip_angle_rad, double normal_force_n, double cornering_stiffness_nprad,
                        double friction);

/// Slip ratio s = (omega r - v_x) / max(|omega r|, |v_x|, eps), in [-1, 1].
double SlipRatio(double rolling_speed_mps, double longitudinal_speed_mps, double speed_floor_mps);

}  // namespace tsa
