// MJCF (MuJoCo's XML) of the same 18-DOF vehicle, written from VehicleParams, for cross-checks against an
// independent engine: the mass matrix and bias forces (test/core/vehicle_mujoco_test.cpp) and the stepping
// speed (bench/dynamics_bench.cpp). Text only: the core does not link MuJoCo.
//
// Bodies: "chassis" (free joint, body frame at its centre of mass), "arm_<name>" (hinge about +y at the
// pivot), "wheel_<name>" (hinge about +y at the axle), names from kWheelNames, declared in wheel order so
// MuJoCo's dofs are [free joint 6, arm 0, wheel 0, arm 1, wheel 1, ...].
#pragma once

#include <string>

#include "terrain_speed_arbiter/core/dynamics/vehicle_params.h"

namespace tsa {

/// What the MJCF contains besides the bodies, joints and inertias.
struct MjcfOptions {
  double time_step_s = 1e-3;    ///< <option timestep> [s] > 0
  bool suspension = false;      ///< spatial tendons with the suspension's stiffness, damping and free length
  bool wheel_geoms = false;     ///< cylinder geoms of the wheels (the only colliding geoms)
  bool drive = false;           ///< velocity actuators on the wheel joints (gain kp, force limited)
  /// Ground: a height field "road" of 2 rows (right track at y = -track_half_width_m, left at +) and this
  /// many columns along x, centred at ground_centre_x_m; 0: no ground. The heights are set through
  /// mjModel::hfield_data after loading.
  int ground_columns = 0;
  double ground_length_m = 100.0;     ///< extent of the height field along x [m] > 0
  double ground_centre_x_m = 0.0;     ///< [m]
  double track_half_width_m = 0.8;    ///< [m] > 0
  double ground_max_height_m = 1.0;   ///< elevation range of the height field [m] > 0
  double chassis_start_z_m = 1.0;     ///< initial chassis height (free joint qpos0) [m]
};

/// The MJCF text of the vehicle. Numbers are written with 17 significant digits (exact round trip).
std::string VehicleMjcf(const VehicleParams& params, const MjcfOptions& options = {});

}  // namespace tsa
