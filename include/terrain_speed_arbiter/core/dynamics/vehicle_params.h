// Physical parameters of the 6x6 vehicle (config/vehicle_666.yaml describes every field), read from YAML
// and validated field by field.
#pragma once

#include <array>
#include <limits>
#include <string>

#include <Eigen/Core>

#include "terrain_speed_arbiter/core/common/status.h"

namespace tsa {

/// Number of arms (and wheels) of the vehicle.
constexpr int kNumWheels = 6;

/// Names of the arms and wheels in the project's order: front_left, middle_left, rear_left,
/// front_right, middle_right, rear_right (indices 0..5; 0..2 run on the left track).
extern const std::array<const char*, kNumWheels> kWheelNames;

/// True for the wheels that run on the left track (indices 0, 1, 2).
constexpr bool IsLeftWheel(int wheel) { return wheel < 3; }

/// Plausible ranges of the fields the mass matrix depends on, wide enough for any ground vehicle from a
/// toy to a heavy truck. Outside them the model's mass matrix overflows or loses so much precision
/// that the integrator cannot factorize it (found by fuzz/vehicle_yaml_fuzz.cpp: a 1e300 kg chassis).
constexpr double kMinBodyMass_kg = 1e-3;          ///< chassis, arm, wheel
constexpr double kMaxBodyMass_kg = 1e5;
constexpr double kMinPrincipalMoment_kgm2 = 1e-6;  ///< every principal moment of every inertia
constexpr double kMaxPrincipalMoment_kgm2 = 1e6;
constexpr double kMaxBodyLength_m = 10.0;         ///< arm length, wheel radius and width, spring free length
constexpr double kMaxCoordinate_m = 50.0;         ///< |coordinate| of pivots and spring mounts
constexpr double kMaxGravity_mps2 = 100.0;
constexpr double kMaxVehicleSpeed_mps = 100.0;    ///< speed_limit
constexpr double kMaxDriveAccel_mps2 = 20.0;      ///< drive.max_accel, drive.max_decel (about 2 g)

/// Parameters of the reference vehicle. Positions are in the chassis frame C (origin at the chassis
/// centre of mass, x forward, y left, z up) at the design configuration; inertias are about each body's
/// own centre of mass with axes parallel to C at the design configuration.
struct VehicleParams {
  std::string name = "vehicle";           ///< model name (informative)
  double gravity_mps2 = 9.80665;          ///< [m/s^2] along -z of the world, in [0, kMaxGravity_mps2]

  double chassis_mass_kg = 0.0;           ///< [kg] in [kMinBodyMass_kg, kMaxBodyMass_kg]
  Eigen::Matrix3d chassis_inertia_kgm2 = Eigen::Matrix3d::Zero();  ///< [kg m^2] positive definite, moments in range

  double arm_mass_kg = 0.0;               ///< [kg] in [kMinBodyMass_kg, kMaxBodyMass_kg], each arm
  Eigen::Matrix3d arm_inertia_kgm2 = Eigen::Matrix3d::Zero();      ///< [kg m^2] positive definite, moments in range
  double arm_length_m = 0.0;              ///< [m] in (0, kMaxBodyLength_m], pivot to wheel axle
  double arm_com_fraction = 0.5;          ///< in [0, 1]: arm centre of mass on the pivot-axle line from the pivot
  double arm_nominal_angle_rad = 0.0;     ///< [rad] in (-pi/2, pi/2): design angle below the chassis x-y plane
  std::array<Eigen::Vector3d, kNumWheels> pivot_m{};  ///< [m] in C, arm pivots in wheel order, |coordinates| <= kMaxCoordinate_m

  double wheel_mass_kg = 0.0;             ///< [kg] in [kMinBodyMass_kg, kMaxBodyMass_kg], each wheel
  Eigen::Matrix3d wheel_inertia_kgm2 = Eigen::Matrix3d::Zero();    ///< [kg m^2] positive definite, moments in range
  double wheel_radius_m = 0.0;            ///< [m] in (0, kMaxBodyLength_m], unloaded
  double wheel_width_m = 0.0;             ///< [m] in (0, kMaxBodyLength_m]

  double spring_stiffness_npm = 0.0;      ///< [N/m] > 0
  double spring_damping_nspm = 0.0;       ///< [N s/m] >= 0
  Eigen::Vector3d chassis_mount_from_pivot_m = Eigen::Vector3d::Zero();  ///< [m] in C, added to the pivot, |coordinates| <= kMaxCoordinate_m
  double arm_mount_fraction = 0.5;        ///< in (0, 1]: arm mount on the pivot-axle line from the pivot
  double spring_free_length_m = 0.0;      ///< [m] in (0, kMaxBodyLength_m]

  double tyre_vertical_stiffness_npm = 0.0;     ///< [N/m] > 0, radial
  double tyre_vertical_damping_nspm = 0.0;      ///< [N s/m] >= 0
  double tyre_friction = 0.0;                   ///< mu > 0: sliding friction; the peak is 1.05 mu
  double tyre_cornering_stiffness_nprad = 0.0;  ///< C_alpha [N/rad] > 0

  double drive_kp_nms = 0.0;              ///< [N m s/rad] >= 0, PI gain on the wheel spin-rate error
  double drive_ki_nm = 0.0;               ///< [N m/rad] >= 0, PI gain on the integrated error
  double drive_torque_limit_nm = 0.0;     ///< [N m] > 0, per wheel
  /// The optional `drive.max_accel` and `drive.max_decel` [m/s^2]: how fast the vehicle's longitudinal
  /// controller lets its speed command rise and fall (the closed-loop course runner follows them). NaN: not
  /// stated (the runner then takes 1 m/s^2 and the arbiter's braking deceleration). Stated: in (0, 20].
  double drive_max_accel_mps2 = std::numeric_limits<double>::quiet_NaN();
  double drive_max_decel_mps2 = std::numeric_limits<double>::quiet_NaN();

  double speed_limit_mps = 0.0;           ///< [m/s] in (0, kMaxVehicleSpeed_mps], the vehicle's top speed

  /// The optional `ride_point_m: [x, y, z]`: the point of the chassis whose vertical acceleration the ride
  /// criteria are computed at (a seat, a payload mount) [m] in C, |coordinates| <= kMaxCoordinate_m.
  /// Default: the chassis centre of mass.
  Eigen::Vector3d ride_point_m = Eigen::Vector3d::Zero();

  /// The optional `passability` section: what the vehicle can cross, as a team states it. NaN: not stated,
  /// derived from the rest of the file (core/decision/passability.h says how). Stated values are finite > 0.
  struct Passability {
    double max_step_up_m = std::numeric_limits<double>::quiet_NaN();        ///< `max_step_up_m` [m]
    double max_step_down_m = std::numeric_limits<double>::quiet_NaN();      ///< `max_step_down_m` [m]
    double max_grade_rad = std::numeric_limits<double>::quiet_NaN();        ///< `max_grade_deg` [rad] < pi/2
    double max_cross_slope_rad = std::numeric_limits<double>::quiet_NaN();  ///< `max_cross_slope_deg` [rad] < pi/2
    double ground_clearance_m = std::numeric_limits<double>::quiet_NaN();   ///< `ground_clearance_m` [m]
  } passability;

  /// Empty `why` and true when every field is in range; otherwise false and `why` names the field
  /// (as its YAML path, e.g. "arm.inertia"), what was expected and what was got.
  bool IsValid(std::string* why) const;
};

/// The vehicle's track width: the distance between its front left and front right arm pivots [m] (the
/// database's roads, the simulator's start attitude and the arbiter's wheel tracks all use it).
double VehicleTrackWidthM(const VehicleParams& vehicle);

/// Result of reading a vehicle.
struct VehicleParamsResult {
  Status status;         ///< failure naming the missing or invalid field (YAML path, expected, got)
  VehicleParams params;  ///< valid (IsValid) only when status.ok
};

/// Parses YAML text in the layout of config/vehicle_666.yaml. Never throws.
VehicleParamsResult ParseVehicleParams(const std::string& yaml_text);

/// Reads and parses a vehicle YAML file (the reason names the file). Never throws.
VehicleParamsResult LoadVehicleParams(const std::string& path);

}  // namespace tsa
