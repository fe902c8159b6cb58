// The ground the vehicle model's tyres roll on (two tracks of heights) and the tyre state it reports for each
// wheel (VehicleModel::AppliedForces).
#pragma once

#include <vector>

#include <Eigen/Core>

namespace tsa {

/// Ground under the two wheel tracks: heights along world x, uniformly sampled, left and right.
/// Owned by the caller; the model reads it through this view.
struct TrackGround {
  double x_start_m = 0.0;         ///< world x of sample 0 [m]
  double dx_m = 0.0;              ///< sample spacing [m] > 0
  const double* z_left_m = nullptr;   ///< dim count: left track heights [m], finite
  const double* z_right_m = nullptr;  ///< dim count: right track heights [m], finite
  int count = 0;                  ///< number of samples >= 2
  /// Optional, to save a division per segment in the contact search: 1 / (dx^2 + (z[k+1] - z[k])^2) of each
  /// segment k of the track (ComputeInverseSegmentLength2), dim count - 1 [1/m^2]. nullptr: divided out.
  const double* inverse_length2_left = nullptr;
  const double* inverse_length2_right = nullptr;
};

/// Fills `inverse` (resized to count - 1) with 1 / (dx^2 + (z[k+1] - z[k])^2) of the segments of heights z[0..count).
void ComputeInverseSegmentLength2(const double* z, int count, double dx_m, std::vector<double>* inverse);

/// Tyre state of one wheel at one instant.
struct WheelContact {
  bool in_contact = false;         ///< the disc overlaps the profile and the normal force is positive
  double deflection_m = 0.0;       ///< radius minus the centre-to-ground distance (> 0 when overlapping) [m]
  double normal_force_n = 0.0;     ///< >= 0 [N]
  double longitudinal_force_n = 0.0;  ///< along the wheel heading in the contact plane [N]
  double lateral_force_n = 0.0;    ///< along the wheel axis in the contact plane [N]
  double slip_ratio = 0.0;         ///< in [-1, 1]
  double slip_angle_rad = 0.0;     ///< [rad]
  int segment = -1;                ///< profile segment of the nearest point (samples segment, segment+1); -1: none in reach
  Eigen::Vector3d point_W_m = Eigen::Vector3d::Zero();  ///< contact point in the world [m]
  Eigen::Vector3d centre_W_m = Eigen::Vector3d::Zero();  ///< wheel centre in the world [m]
  /// For segment -1 from the fast path: every profile segment is farther than radius + this from the wheel
  /// centre, as its search proved [m] >= 0 (0: not known). See ContactSearchCache::clearances.
  double clearance_m = 0.0;
};

}  // namespace tsa
