// Physical constants and unit conversions used across the core, in one place.
#pragma once

namespace tsa {

/// Standard gravity [m/s^2]: the g of operation-mode limits ("0.8 g") and of the reference vehicle.
constexpr double kStandardGravity_mps2 = 9.80665;

/// pi, for code that must not depend on M_PI.
constexpr double kPi = 3.14159265358979323846;

/// S(Omega0) and Gd(n0) are reported in units of 1e-6 m^3; multiply by this to get m^3.
constexpr double kMicroCubicMetre_m3 = 1e-6;

/// Degrees to radians.
constexpr double DegToRad(double degrees) { return degrees * kPi / 180.0; }

/// Radians to degrees.
constexpr double RadToDeg(double radians) { return radians * 180.0 / kPi; }

}  // namespace tsa
