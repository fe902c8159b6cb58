// The fast contact search of VehicleModel::AppliedForces (private to src/core/dynamics): for each wheel, the
// nearest point of its track's profile to the wheel centre, within the radius.
#pragma once

#include <array>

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

/// The search of every wheel, at `kin` over `ground` for wheels of `radius_m`. `cache` (may be nullptr)
/// fixes segments and skips the searches its clearances rule out (ContactSearchCache).
void SearchContacts(const VehicleKinematics& kin, const TrackGround& ground, double radius_m,
                    const ContactSearchCache* cache, WheelSearches* wheels);

}  // namespace tsa
