// The 18-degree-of-freedom multibody model of the 6x6 vehicle (Cho et al. 2009, section 2): chassis,
// six trailing arms on revolute joints about +y of the chassis, six wheels on revolute joints at the
// arms' ends. Equations of motion by the velocity transformation in chassis coordinates:
//     M(q) du/dt + h(q, u) = Q_applied(q, u, t)
// with h the velocity (Coriolis, centrifugal, gyroscopic) terms and gravity, and Q_applied the
// suspension, tyre and drive forces.
//
// q (dim 18): [x y z of the chassis centre of mass in the world [m], roll pitch yaw [rad] with
//              R = Rz(yaw) Ry(pitch) Rx(roll) (chassis to world), 6 arm angles from nominal [rad],
//              6 wheel spin angles relative to their arms [rad]]
// u (dim 18): [chassis centre-of-mass velocity in C [m/s], chassis angular velocity in C [rad/s],
//              6 arm rates [rad/s], 6 wheel rates relative to their arms [rad/s]]
// Arms and wheels in the order of kWheelNames. Each arm-wheel pair couples only to the chassis, so
// M and the Newton matrices are arrowhead matrices (ArrowheadMatrix), which the fast path exploits.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "terrain_speed_arbiter/core/dynamics/vehicle_params.h"

namespace tsa {

constexpr int kNumDof = 18;
using Vector18d = Eigen::Matrix<double, kNumDof, 1>;
using Matrix18d = Eigen::Matrix<double, kNumDof, kNumDof>;
using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Matrix62d = Eigen::Matrix<double, 6, 2>;
using Matrix26d = Eigen::Matrix<double, 2, 6>;

/// Index of arm i's coordinate in q and u.
constexpr int ArmDof(int wheel) { return 6 + wheel; }
/// Index of wheel i's spin coordinate in q and u.
constexpr int WheelDof(int wheel) { return 12 + wheel; }

/// R = Rz(yaw) Ry(pitch) Rx(roll): chassis frame to world.
Eigen::Matrix3d ChassisRotation(double roll_rad, double pitch_rad, double yaw_rad);
/// Inverse of ChassisRotation: [roll, pitch, yaw] [rad], pitch in [-pi/2, pi/2].
Eigen::Vector3d RollPitchYaw(const Eigen::Matrix3d& rotation);

/// An 18x18 matrix whose only non-zero blocks couple the chassis (rows/columns 0..5) with itself and
/// with each arm-wheel pair i (rows/columns ArmDof(i), WheelDof(i)), and each pair with itself.
struct ArrowheadMatrix {
  Matrix6d cc;                          ///< chassis x chassis
  std::array<Matrix62d, kNumWheels> cp;  ///< chassis rows x pair i columns (arm, wheel)
  std::array<Matrix26d, kNumWheels> pc;  ///< pair i rows x chassis columns
  std::array<Eigen::Matrix2d, kNumWheels> pp;  ///< pair i x pair i

  /// y = A x without forming the dense matrix.
  void Multiply(const Vector18d& x, Vector18d* y) const;
  /// The dense matrix (zeros outside the blocks).
  Matrix18d ToDense() const;
  /// The arrowhead blocks of a dense matrix (entries outside them are dropped).
  static ArrowheadMatrix FromDense(const Matrix18d& dense);
};

/// Solves A x = b for an arrowhead A by the Schur complement on the chassis block: each 2x2 pair block is
/// inverted, the 6x6 reduced chassis system is factorized once, and every solve is back substitution.
class ArrowheadSolver {
 public:
  /// Factorizes `a`; false when a pair block or the reduced chassis block is singular.
  bool Factorize(const ArrowheadMatrix& a);
  /// x = A^-1 b; `x` may alias `b`.
  void Solve(const Vector18d& b, Vector18d* x) const;

 private:
  std::array<Eigen::Matrix2d, kNumWheels> pair_inverse_;
  std::array<Matrix26d, kNumWheels> pair_inverse_times_pc_;
  std::array<Matrix62d, kNumWheels> cp_;
  Matrix6d schur_inverse_;
};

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
  /// centre, as its search proved [m] >= 0 (0: not known). See AppliedForceInputs::clearances.
  double clearance_m = 0.0;
};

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

/// What acts on the vehicle besides inertia and gravity, for one evaluation.
struct AppliedForceInputs {
  const TrackGround* ground = nullptr;  ///< nullptr: no tyre forces (free flight)
  bool suspension_damping = true;       ///< false: springs without dampers
  std::array<double, kNumWheels> drive_torque_nm{};  ///< torque of each wheel's motor, wheel on arm [N m]
  /// When given, wheel i's contact is sought on segment (*fixed_segments)[i] only (when >= 0) instead of
  /// the whole window: the Newton iterations of one step keep the segment found at their first iteration,
  /// so the residual stays smooth while the nearest point would jump between the two sides of a hollow.
  const std::array<int, kNumWheels>* fixed_segments = nullptr;
  /// With fixed_segments, for the wheels whose fixed segment is -1 (none in reach at the first iteration):
  /// while the wheel centre is nearer than the clearance to where that was found, no segment can be within
  /// the radius, so the search is skipped (it would find none: the forces are the same). Farther, the
  /// window is searched. nullptr: always searched. The reference path ignores it.
  const std::array<WheelClearance, kNumWheels>* clearances = nullptr;
};

/// Options of the model that the YAML does not carry.
struct VehicleModelOptions {
  double slip_speed_floor_mps = 0.1;  ///< eps of the slip ratio and slip angle denominators [m/s] > 0
  /// The tyre's damping force grows linearly from zero over this first part of the deflection [m] >= 0, so
  /// the normal force k d + c dd/dt does not jump from 0 to c dd/dt at touch-down (a jump the Newton
  /// iterations cannot converge across). 0: no ramp.
  double tyre_damping_ramp_m = 1e-3;

  bool IsValid(std::string* why) const;
};

/// The fixed model, built once from VehicleParams; every method is const and thread-safe.
class VehicleModel {
 public:
  /// Throws std::invalid_argument when `params` or `options` is invalid (the message names the field).
  explicit VehicleModel(const VehicleParams& params, const VehicleModelOptions& options = {});

  const VehicleParams& params() const { return params_; }
  const VehicleModelOptions& options() const { return options_; }
  /// Total mass of the 13 bodies [kg].
  double total_mass_kg() const { return total_mass_kg_; }

  /// Chassis-frame kinematics at q with the rotation R already known (R must match q's angles).
  void ComputeKinematics(const Vector18d& q, const Eigen::Matrix3d& rotation, VehicleKinematics* kin) const;
  /// Same, computing R from q.
  void ComputeKinematics(const Vector18d& q, VehicleKinematics* kin) const;

  /// Fast path: the mass matrix blocks M(q) and h(q, u) (velocity terms and gravity) from the
  /// kinematics, with fixed-size blocks and no allocation.
  void MassAndBias(const VehicleKinematics& kin, const Vector18d& u, ArrowheadMatrix* mass, Vector18d* bias) const;

  /// Fast inverse dynamics: `tau` = M(q) du + h(q, u) for accelerations `du` (dim 18), body by body
  /// (Newton-Euler on each body's acceleration) without forming M. The integrator's residual uses it at
  /// every Newton iteration; equal to MassAndBias's M du + h up to rounding.
  void InverseDynamics(const VehicleKinematics& kin, const Vector18d& u, const Vector18d& du, Vector18d* tau) const;

  /// Reference path, written plainly for testing the fast path: Cartesian velocities of the 13 bodies in
  /// the world, Ydot = B(q) u, then M = B^T Mc B and h = B^T (Mc Bdot u + gyroscopic - gravity) with full
  /// dynamic-size matrices. Allocates; not for the integration loop.
  void ReferenceMassAndBias(const Vector18d& q, const Vector18d& u, Matrix18d* mass, Vector18d* bias) const;

  /// Q_applied: suspension springs and dampers, tyres on `inputs.ground`, drive torques. `contacts` may be
  /// nullptr. Ground heights are read around each wheel only.
  void AppliedForces(const VehicleKinematics& kin, const Vector18d& u, const AppliedForceInputs& inputs,
                     Vector18d* generalized_force, std::array<WheelContact, kNumWheels>* contacts) const;

  /// Reference of AppliedForces, written plainly for testing it: every segment in the wheel's reach is
  /// projected on, the tyre frame is built in the world. Same results up to rounding.
  void ReferenceAppliedForces(const VehicleKinematics& kin, const Vector18d& u, const AppliedForceInputs& inputs,
                              Vector18d* generalized_force, std::array<WheelContact, kNumWheels>* contacts) const;

  /// World velocity of the chassis centre of mass [m/s] and of wheel i's centre.
  Eigen::Vector3d WheelCentreVelocityW(const VehicleKinematics& kin, const Vector18d& u, int wheel) const;

  /// Suspension spring length [m] of arm i.
  double SpringLength(const VehicleKinematics& kin, int wheel) const;
  /// Spring force of arm i, positive in tension (k (l - l0) + c dl/dt) [N].
  double SpringForce(const VehicleKinematics& kin, const Vector18d& u, int wheel, bool damping) const;

  /// Kinetic energy 1/2 u^T M u [J].
  double KineticEnergy(const Vector18d& q, const Vector18d& u) const;
  /// Gravitational (zero at world z = 0) plus spring potential energy [J].
  double PotentialEnergy(const Vector18d& q) const;

 private:
  VehicleParams params_;
  VehicleModelOptions options_;
  double total_mass_kg_ = 0.0;
  std::array<Eigen::Vector3d, kNumWheels> axle_nominal_from_pivot_{};  // pivot to axle at the design angle
  std::array<double, kNumWheels> axle_nominal_x_{}, axle_nominal_z_{};  // the same, x and z (y is 0)
  std::array<double, kNumWheels> pivot_x_{}, pivot_y_{}, pivot_z_{};    // pivots in C [m]
  std::array<double, kNumBodies> body_mass_kg_{};                       // mass of each arm and wheel body [kg]
  bool wheel_inertia_axisymmetric_ = false;  // invariant under rotation about y: skip the spin angle
};

}  // namespace tsa
