// The fast contact search of VehicleModel::AppliedForces (private to src/core/dynamics): for each wheel, the
// nearest point of its track's profile to the wheel centre, within the radius.
#pragma once

#include <array>

#include "terrain_speed_arbiter/core/dynamics/contact_search.h"
#include "terrain_speed_arbiter/core/dynamics/tyre_contact.h"
#include "terrain_speed_arbiter/core/dynamics/vehicle_kinematics.h"

namespace tsa {

/// What the search found for one wheel, in the world's x-z plane of the profile.
struct WheelSearch {
  double dist2_m2 = 0.0;    ///< squared centre-to-ground distance, radius^2 when out of reach [m^2]
  double point_x_m = 0.0;   ///< nearest ground point, x [m]; out of reach the centre's x
  double point_z_m = 0.0;   ///< nearest ground point, z [m]; out of reach the centre's z minus the radius
  double centre_x_m = 0.0, centre_y_m = 0.0, centre_z_m = 0.0;  ///< wheel centre in the world [m]
  double clearance_m = 0.0;  ///< for a wheel out of reach, the clearance its search proved [m] >= 0
  int segment = -1;          ///< segment of the nearest point; -1: none within the radius
};

/// The search of every wheel, at `kin` over `ground` for wheels of `radius_m`. `cache` (may be nullptr)
/// fixes segments and skips the searches its clearances rule out (ContactSearchCache).
void SearchContacts(const VehicleKinematics& kin, const TrackGround& ground, double radius_m,
                    const ContactSearchCache* cache, std::array<WheelSearch, kNumWheels>* wheels);

}  // namespace tsa
