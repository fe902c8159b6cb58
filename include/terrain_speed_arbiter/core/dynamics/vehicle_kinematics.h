// Chassis-frame kinematics of one configuration of the vehicle model (vehicle_model.h): the chassis attitude
// and, for each arm and wheel body, where it is and its inertia in chassis axes.
#pragma once

#include <array>

#include <Eigen/Core>

#include "terrain_speed_arbiter/core/dynamics/vehicle_params.h"

namespace tsa {

/// R = Rz(yaw) Ry(pitch) Rx(roll): chassis frame to world.
Eigen::Matrix3d ChassisRotation(double roll_rad, double pitch_rad, double yaw_rad);
/// Inverse of ChassisRotation: [roll, pitch, yaw] [rad], pitch in [-pi/2, pi/2].
Eigen::Vector3d RollPitchYaw(const Eigen::Matrix3d& rotation);

/// Number of moving bodies besides the chassis: body k < kNumWheels is arm k, body kNumWheels + i wheel i.
constexpr int kNumBodies = 2 * kNumWheels;
constexpr int ArmBody(int wheel) { return wheel; }
constexpr int WheelBody(int wheel) { return kNumWheels + wheel; }

/// Chassis-frame kinematics of one configuration, computed once and shared by the mass matrix, the
/// velocity terms and the applied forces. The per-body quantities are stored as arrays over the bodies
/// (structure of arrays): the fast paths evaluate all bodies or wheels at once, and the compiler
/// vectorizes those loops. Every point of an arm or wheel lies in its arm's plane (no y offset from the pivot).
struct VehicleKinematics {
  Eigen::Matrix3d rotation;        ///< R, chassis to world
  Eigen::Vector3d position_W_m;    ///< chassis centre of mass in the world [m]
  Eigen::Vector3d gravity_C_mps2;  ///< gravity in C [m/s^2]
  /// rho: body centre of mass from the chassis centre of mass, in C [m].
  alignas(16) std::array<double, kNumBodies> rho_x, rho_y, rho_z;
  /// e: body centre of mass from its arm's pivot, in C (x and z; y is 0) [m]. For a wheel, the axle.
  alignas(16) std::array<double, kNumBodies> e_x, e_z;
  /// Inertia about the body's centre of mass in C axes (the six entries of the symmetric tensor) [kg m^2].
  alignas(16) std::array<double, kNumBodies> i_xx, i_yy, i_zz, i_xy, i_xz, i_yz;
  /// Arm i's spring mount from its pivot, in C (x and z; y is 0) [m].
  alignas(16) std::array<double, kNumWheels> mount_x, mount_z;

  Eigen::Vector3d Rho(int body) const { return {rho_x[body], rho_y[body], rho_z[body]}; }
  Eigen::Vector3d FromPivot(int body) const { return {e_x[body], 0.0, e_z[body]}; }
  Eigen::Matrix3d Inertia(int body) const;
  /// Wheel i's centre from the chassis centre of mass and from its pivot, in C [m].
  Eigen::Vector3d AxleC(int wheel) const { return Rho(WheelBody(wheel)); }
  Eigen::Vector3d AxleFromPivotC(int wheel) const { return FromPivot(WheelBody(wheel)); }
  Eigen::Vector3d MountFromPivotC(int wheel) const { return {mount_x[wheel], 0.0, mount_z[wheel]}; }
};

}  // namespace tsa
