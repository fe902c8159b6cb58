// The fast contact search of VehicleModel::AppliedForces (private to src/core/dynamics): for each wheel, the
// nearest point of its track's profile to the wheel centre, within the radius. Header-only, inlined into each
// instruction-set copy of AppliedForces like the other helpers of the hot paths (cpu_dispatch.h).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "terrain_speed_arbiter/core/common/cpu_dispatch.h"
#include "terrain_speed_arbiter/core/dynamics/contact_search.h"
#include "terrain_speed_arbiter/core/dynamics/tyre_contact.h"
#include "terrain_speed_arbiter/core/dynamics/vehicle_kinematics.h"

namespace tsa {

/// One value per wheel, in wheel order.
using WheelValues = std::array<double, kNumWheels>;

/// What the search found for the six wheels, in the world's x-z plane of the profile: per quantity one value
/// per wheel (structure of arrays, as VehicleKinematics), so that the tyre loops over the wheels vectorize.
struct WheelSearches {
  alignas(16) WheelValues dist2_m2;    ///< squared centre-to-ground distance, radius^2 when out of reach [m^2]
  alignas(16) WheelValues point_x_m;   ///< nearest ground point, x [m]; out of reach the centre's x
  alignas(16) WheelValues point_z_m;   ///< nearest ground point, z [m]; out of reach the centre's z minus the radius
  alignas(16) WheelValues centre_x_m, centre_y_m, centre_z_m;  ///< wheel centre in the world [m]
  alignas(16) WheelValues clearance_m;  ///< for a wheel out of reach, the clearance its search proved [m] >= 0
  std::array<int, kNumWheels> segment;  ///< segment of the nearest point; -1: none within the radius
};

namespace contact_search {

// The fast path's contact search reaches this far beyond the wheel radius [m], so that it proves a clearance
// for a wheel out of reach (ContactSearchCache::clearances): far more than a wheel centre moves within the
// Newton iterations of one step (micrometres), and at 1 mm rarely one more segment of a 5 cm profile.
constexpr double kSearchMargin_m = 1e-3;
// Taken off a proven clearance for the rounding of the distances it comes from [m].
constexpr double kClearanceRounding_m = 1e-9;

// A window bound in segment units, clamped to [-1, count] before it is converted to int: the conversion of
// NaN, or of a value beyond int, is undefined. Values in that range pass unchanged; a NaN (the centre of a
// state gone non-finite) gives -1, and so an empty window.
TSA_ALWAYS_INLINE
double ClampWindowBound(double bound, int count) { return std::max(-1.0, std::min(bound, static_cast<double>(count))); }

// Squared distance from (cx, cz) to segment k and its nearest point, dividing by the segment's squared length.
TSA_ALWAYS_INLINE
double SegmentDistance2(const TrackGround& g, const double* z, int k, double cx, double cz, double* px,
                        double* pz) {
  const double dx = g.dx_m;
  const double x0 = g.x_start_m + k * dx;
  const double z0 = z[k];
  const double dz = z[k + 1] - z0;
  const double rx = cx - x0, rz = cz - z0;
  double t = (rx * dx + rz * dz) / (dx * dx + dz * dz);
  t = std::min(1.0, std::max(0.0, t));
  const double ex = rx - t * dx, ez = rz - t * dz;
  *px = x0 + t * dx;
  *pz = z0 + t * dz;
  return ex * ex + ez * ez;
}

// Nearest point of a polyline z(x) (uniform samples) to (cx, cz) among the segments within `reach` in x (the
// first least distance kept, segments in increasing order), and its squared distance (infinity: none). Every
// segment in reach is projected on in a branch-free loop that vectorizes, with the segments' inverse squared
// lengths when the ground carries them (a fixed segment is the caller's case).
TSA_ALWAYS_INLINE
double NearestProfilePointScan(const TrackGround& g, const double* z, const double* inverse_length2, double cx,
                               double cz, double reach, double* px, double* pz, int* segment) {
  const double inv_dx = 1.0 / g.dx_m;
  // Integer floor and ceiling by truncation (the same values as std::floor/ceil here: the clamps absorb the
  // negative side), without the library calls.
  const double lo = ClampWindowBound((cx - reach - g.x_start_m) * inv_dx, g.count);
  const double hi = ClampWindowBound((cx + reach - g.x_start_m) * inv_dx, g.count);
  const int k0 = std::max(static_cast<int>(lo), 0);
  const int hi_trunc = static_cast<int>(hi);
  const int k1 = std::min(hi_trunc + (hi_trunc < hi ? 1 : 0), g.count - 1);
  *segment = -1;
  double best = std::numeric_limits<double>::infinity();
  const double dx = g.dx_m, dx2 = dx * dx;
  constexpr int kChunk = 64;  // segments projected per pass (a reach of 64 segments is already a fine profile)
  alignas(16) double d2[kChunk], t_chunk[kChunk];
  for (int c0 = k0; c0 < k1; c0 += kChunk) {
    const int n = std::min(kChunk, k1 - c0);
    for (int j = 0; j < n; ++j) {
      const int k = c0 + j;
      const double x0 = g.x_start_m + k * dx;
      const double z0 = z[k];
      const double dz = z[k + 1] - z0;
      const double rx = cx - x0, rz = cz - z0;
      const double inverse = inverse_length2 != nullptr ? inverse_length2[k] : 1.0 / (dx2 + dz * dz);
      const double t = std::min(1.0, std::max(0.0, (rx * dx + rz * dz) * inverse));
      const double ex = rx - t * dx, ez = rz - t * dz;
      d2[j] = ex * ex + ez * ez;
      t_chunk[j] = t;
    }
    int first_least = -1;
    for (int j = 0; j < n; ++j) {
      const bool nearer = d2[j] < best;
      best = nearer ? d2[j] : best;
      first_least = nearer ? j : first_least;
    }
    if (first_least >= 0) {
      const int k = c0 + first_least;
      const double t = t_chunk[first_least];
      *segment = k;
      *px = g.x_start_m + k * dx + t * dx;
      *pz = z[k] + t * (z[k + 1] - z[k]);
    }
  }
  return best;
}

// The search of wheel `i`, whose centre is at `centre` in the world, into entry i of `wheels`.
TSA_ALWAYS_INLINE
void SearchWheel(const TrackGround& ground, double radius, const ContactSearchCache* cache, int i,
                 const Eigen::Vector3d& centre, WheelSearches* wheels) {
  const double radius2 = radius * radius;
  const double cx = centre.x(), cz = centre.z();
  const double* z = IsLeftWheel(i) ? ground.z_left_m : ground.z_right_m;
  double px = 0.0, pz = 0.0, d2;
  int segment = -1;
  double clearance = 0.0;
  const int fixed = cache != nullptr ? cache->segments[i] : -1;
  const WheelClearance* known = cache != nullptr && fixed < 0 ? &cache->clearances[i] : nullptr;
  const double moved2 = known != nullptr ? (cx - known->centre_x_m) * (cx - known->centre_x_m) +
                                               (cz - known->centre_z_m) * (cz - known->centre_z_m)
                                         : 0.0;
  if (fixed >= 0 && fixed < ground.count - 1) {
    d2 = SegmentDistance2(ground, z, fixed, cx, cz, &px, &pz);
    segment = fixed;
  } else if (known != nullptr && moved2 < known->clearance_m * known->clearance_m) {
    // Every segment is farther than radius + clearance from the known centre, and this one is nearer than
    // the clearance to it: out of reach, as a search would find.
    d2 = radius2;
    clearance = known->clearance_m - std::sqrt(moved2);
  } else {
    // The window reaches kSearchMargin_m beyond the radius, so that a wheel out of reach learns its
    // clearance: the segments outside the window are at least that far from the centre in x alone (the
    // nearest point within the radius, and so the forces, are those of a window of the radius).
    const double* inverse = IsLeftWheel(i) ? ground.inverse_length2_left : ground.inverse_length2_right;
    d2 = NearestProfilePointScan(ground, z, inverse, cx, cz, radius + kSearchMargin_m, &px, &pz, &segment);
    const double nearest = std::min(std::sqrt(d2), radius + kSearchMargin_m);
    clearance = std::max(0.0, nearest - radius - kClearanceRounding_m);
  }
  wheels->dist2_m2[i] = d2 < radius2 ? d2 : radius2;  // out of reach: no deflection, no force
  wheels->segment[i] = d2 < radius2 ? segment : -1;
  wheels->point_x_m[i] = d2 < radius2 ? px : cx;
  wheels->point_z_m[i] = d2 < radius2 ? pz : cz - radius;
  wheels->centre_x_m[i] = cx;
  wheels->centre_y_m[i] = centre.y();
  wheels->centre_z_m[i] = cz;
  wheels->clearance_m[i] = clearance;
}

}  // namespace contact_search

/// The search of every wheel, at `kin` over `ground` for wheels of `radius_m`. `cache` (may be nullptr)
/// fixes segments and skips the searches its clearances rule out (ContactSearchCache).
TSA_ALWAYS_INLINE
void SearchContacts(const VehicleKinematics& kin, const TrackGround& ground, double radius_m,
                    const ContactSearchCache* cache, WheelSearches* wheels) {
  const Eigen::Matrix3d& r = kin.rotation;
  for (int i = 0; i < kNumWheels; ++i) {
    // Formed as the tests' reference forms it, so that both find the same nearest segment.
    const Eigen::Vector3d centre = kin.position_W_m + r * kin.AxleC(i);
    contact_search::SearchWheel(ground, radius_m, cache, i, centre, wheels);
  }
}

}  // namespace tsa
