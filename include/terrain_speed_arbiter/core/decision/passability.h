// Geometric passability: what the vehicle cannot cross at any speed, decided from its geometry before any
// database lookup or simulation. A stretch of the preview beyond a limit is impassable: the decision gives
// it speed 0 and the braking envelope stops the vehicle before it.
//
// Limits, each stated in the vehicle file's optional `passability` section or derived from the rest of it
// (r wheel radius, mu tyre friction, W weight, the rest solved on flat ground):
//  - step up, max_step_up_m: a wheel rolls onto a step only while the step's edge lies below its centre
//    (the push needed grows without bound as the edge nears the centre height). The edge's reaction at
//    contact angle theta from the vertical (cos theta = 1 - h / r) needs a horizontal push
//    N (tan theta - mu) / (1 + mu tan theta) on a wheel of load N, with its own traction at the edge; the
//    other wheels give at most mu (W - N). Derived: 0.9 r (a tenth of the radius kept for tyre deflection
//    and rounded edges), lowered to the largest h where that push is available (on the reference vehicle it
//    always is: 0.36 m).
//  - step down, max_step_down_m: a wheel rolls down an edge in contact while the edge lies below its centre
//    when it touches the lower ground; beyond, it falls off the edge. Derived: 0.9 r, as for the step up.
//  - grade, max_grade_rad: climbing or descending, the tyres must hold the weight's component along the
//    slope (tan <= mu), the motors must drive it (sin <= total torque / (r W)), and the whole vehicle's
//    centre of mass must stay between the front and rear axles (tan <= distance to the axle / CoM height).
//    Derived: the smallest of the three (reference: atan 0.8 = 38.7 deg, friction).
//  - cross slope, max_cross_slope_rad: sliding (tan <= mu) and tipping (tan <= half track / CoM height).
//    Derived: the smaller (reference: 38.7 deg, friction; tipping at 49.1 deg).
//  - ground clearance, ground_clearance_m (high-centering): between two consecutive axles of a track, the
//    ground must not rise above the line through the ground under those axles by more than the clearance
//    (the tyres' own footprints, a wheel radius either side of each axle, excluded). Derived: the lowest
//    chassis point the file gives, the arm pivots, at rest (reference: 0.543 m). A vehicle with a lower belly
//    states it.
#pragma once

#include <string>
#include <vector>

#include "terrain_speed_arbiter/core/common/status.h"
#include "terrain_speed_arbiter/core/dynamics/vehicle_model.h"
#include "terrain_speed_arbiter/core/roughness/features.h"
#include "terrain_speed_arbiter/core/terrain/track_profile.h"

namespace tsa {

/// What the vehicle can cross, with the geometry the checks need.
struct PassabilityLimits {
  double max_step_up_m = 0.0;        ///< largest step up, bump height or pothole exit [m] > 0
  double max_step_down_m = 0.0;      ///< largest step down or pothole depth [m] > 0
  double max_grade_rad = 0.0;        ///< largest |grade| along the path [rad] in (0, pi/2)
  double max_cross_slope_rad = 0.0;  ///< largest |cross slope| [rad] in (0, pi/2)
  double ground_clearance_m = 0.0;   ///< belly height over the line between consecutive axles [m] > 0
  double wheel_radius_m = 0.0;       ///< [m] > 0
  double axle_spacing_m = 0.0;       ///< largest distance between consecutive axles of a track [m] > 0
  double front_axle_ahead_m = 0.0;   ///< front axle ahead of the vehicle's reference point (the chassis CoM) [m]
  double rear_axle_behind_m = 0.0;   ///< rear axle behind the vehicle's reference point [m]
  double slope_window_m = 0.0;       ///< front-to-rear axle distance, the window the slopes are measured over [m] > 0
  /// One line per limit: its value and whether it was stated in the vehicle file or derived (and from what).
  std::string description;
};

/// Result of DerivePassabilityLimits.
struct PassabilityLimitsResult {
  Status status;  ///< failure when the vehicle has no stable rest on flat ground (the derivation needs it)
  PassabilityLimits limits;
};

/// The vehicle's limits: the stated ones of its file, the others derived (see the header comment).
PassabilityLimitsResult DerivePassabilityLimits(const VehicleModel& model);

/// A stretch of the preview the vehicle cannot cross.
struct ImpassableStretch {
  double s_start_m = 0.0, s_end_m = 0.0;  ///< where, in the preview's arc length [m]
  std::string quantity;                   ///< "step up", "step down", "bump", "pothole", "grade", "cross slope", "ground clearance"
  double value = 0.0;                     ///< its largest value there [m, or rad for the slopes]
  double limit = 0.0;                     ///< the limit it exceeds [m or rad]

  /// "step up of 1.00 m at s = 11.6-12.4 m (limit 0.36 m)"; slopes in degrees.
  std::string Describe() const;
};

/// The stretches of `profiles` beyond `limits`, by increasing s_start_m. `features` must come from the
/// same profiles (RoadFeatureExtractor). Unknown (NaN) samples are not judged here.
std::vector<ImpassableStretch> FindImpassableStretches(const TrackProfiles& profiles, const RoadFeatures& features,
                                                       const PassabilityLimits& limits);

}  // namespace tsa
