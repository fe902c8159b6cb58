// What the contact search of one evaluation of the applied forces proved, kept by the caller for the later
// evaluations of the same time step (the Newton iterations of NewmarkIntegrator): each wheel's segment, and
// for a wheel out of reach how far it was from reach. VehicleModel::AppliedForces reads it through
// AppliedForceInputs::search_cache; the model itself holds no search state.
#pragma once

#include <array>

#include "terrain_speed_arbiter/core/dynamics/tyre_contact.h"
#include "terrain_speed_arbiter/core/dynamics/vehicle_params.h"

namespace tsa {

/// Where a wheel out of reach was, and how far from reach (WheelContact::centre_W_m x and z, clearance_m).
struct WheelClearance {
  double centre_x_m = 0.0, centre_z_m = 0.0;  ///< wheel centre, world x and z [m]
  double clearance_m = 0.0;                   ///< every segment is farther than radius + this from it [m] >= 0
};

/// The clearance the contact search of `contact` proved: its wheel centre, and for a wheel out of reach
/// (segment -1) its clearance_m; 0 for a wheel in reach.
inline WheelClearance ClearanceOf(const WheelContact& contact) {
  return WheelClearance{contact.centre_W_m.x(), contact.centre_W_m.z(), contact.segment < 0 ? contact.clearance_m : 0.0};
}

/// The contact search kept from a first evaluation, for the evaluations after it.
struct ContactSearchCache {
  /// Wheel i's contact is sought on segment segments[i] only (when >= 0) instead of the whole window: the
  /// Newton iterations of one step keep the segment found at their first iteration, so the residual stays
  /// smooth while the nearest point would jump between the two sides of a hollow.
  std::array<int, kNumWheels> segments{};
  /// For the wheels whose segment is -1 (none in reach at the first evaluation): while the wheel centre is
  /// nearer than the clearance to where that was found, no segment can be within the radius, so the search is
  /// skipped (it would find none: the forces are the same). Farther, or with a clearance of 0, the window is
  /// searched. The reference path of the tests ignores it.
  std::array<WheelClearance, kNumWheels> clearances{};

  /// Keeps the search of `contacts`: each wheel's segment, and its clearance (ClearanceOf).
  void Keep(const std::array<WheelContact, kNumWheels>& contacts) {
    for (int i = 0; i < kNumWheels; ++i) {
      segments[i] = contacts[i].segment;
      clearances[i] = ClearanceOf(contacts[i]);
    }
  }
};

}  // namespace tsa
