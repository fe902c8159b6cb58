// A small deterministic random road for the dynamics tests and benchmark, by harmonic superposition of the
// paper's two-slope PSD (Cho et al. 2009, section 3.1): G(Omega) = S0 (Omega/Omega0)^-2 below Omega0 = 1/(2 pi)
// cycle/m and S0 (Omega/Omega0)^-1.5 above. The project's road generator (roughness/road_generator.h) is
// the real one; this stays independent of it so the dynamics checks do not depend on its details.
#pragma once

#include <cmath>
#include <random>

#include "terrain_speed_arbiter/core/common/units.h"
#include "terrain_speed_arbiter/core/terrain/track_profile.h"

namespace tsa {
namespace testing_roads {

/// Left and right tracks of `length_m` at spacing `ds_m`, S(Omega0) = `s0_1e6_m3` * 1e-6 m^3, 300 log-spaced
/// harmonics from 0.05 to 0.5/ds cycle/m. Below 0.5 cycle/m both tracks share their phases (long waves
/// span the vehicle's width), above it the phases are independent.
inline TrackProfiles HarmonicRoad(double s0_1e6_m3, double length_m, double ds_m, std::uint64_t seed) {
  const double omega0 = 1.0 / (2.0 * kPi);
  const double s0 = s0_1e6_m3 * kMicroCubicMetre_m3;
  const int harmonics = 300;
  const double omega_min = 0.05, omega_max = 0.5 / ds_m;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * kPi);
  const int n = static_cast<int>(std::lround(length_m / ds_m)) + 1;
  TrackProfiles p;
  p.s_start_m = 0.0;
  p.ds_m = ds_m;
  p.z_left_m.assign(n, 0.0);
  p.z_right_m.assign(n, 0.0);
  const double log_step = std::log(omega_max / omega_min) / harmonics;
  for (int k = 0; k < harmonics; ++k) {
    const double lo = omega_min * std::exp(k * log_step), hi = omega_min * std::exp((k + 1) * log_step);
    const double omega = std::sqrt(lo * hi);
    const double psd = s0 * std::pow(omega / omega0, omega <= omega0 ? -2.0 : -1.5);
    const double amplitude = std::sqrt(2.0 * psd * (hi - lo));
    const double phase_left = phase(rng);
    const double phase_right = omega < 0.5 ? phase_left : phase(rng);
    for (int i = 0; i < n; ++i) {
      const double arg = 2.0 * kPi * omega * i * ds_m;
      p.z_left_m[i] += amplitude * std::cos(arg + phase_left);
      p.z_right_m[i] += amplitude * std::cos(arg + phase_right);
    }
  }
  // Start the road at zero height on both tracks, so the flat run-in joins it without a step.
  const double z0_left = p.z_left_m[0], z0_right = p.z_right_m[0];
  for (int i = 0; i < n; ++i) {
    const double fade = std::min(1.0, i * ds_m / 2.0);  // 2 m ramp from flat into the road
    p.z_left_m[i] = fade * (p.z_left_m[i] - z0_left);
    p.z_right_m[i] = fade * (p.z_right_m[i] - z0_right);
  }
  return p;
}

/// A flat profile pair of `length_m` at height 0.
inline TrackProfiles FlatRoad(double length_m, double ds_m) {
  TrackProfiles p;
  p.ds_m = ds_m;
  const int n = static_cast<int>(std::lround(length_m / ds_m)) + 1;
  p.z_left_m.assign(n, 0.0);
  p.z_right_m.assign(n, 0.0);
  return p;
}

}  // namespace testing_roads
}  // namespace tsa
