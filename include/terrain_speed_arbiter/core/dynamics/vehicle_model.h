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
//
// The parts, each with its header and source:
//   arrowhead.h           coordinates, the arrowhead matrix and its solver (arrowhead.cpp)
//   vehicle_kinematics.h  the chassis-frame kinematics of a configuration (vehicle_model.cpp)
//   tyre_contact.h        the ground of the two tracks and the tyre state of a wheel
//   contact_search.h      what the Newton iterations keep from the contact search (the search itself:
//                         src/core/dynamics/contact_search_internal.h)
//   this header           the model: kinematics, mass matrix and inverse dynamics (vehicle_model.cpp),
//                         suspension and tyre forces (applied_forces.cpp)
#pragma once

#include <array>
#include <string>

#include <Eigen/Core>

#include "terrain_speed_arbiter/core/dynamics/arrowhead.h"
#include "terrain_speed_arbiter/core/dynamics/contact_search.h"
#include "terrain_speed_arbiter/core/dynamics/tyre_contact.h"
#include "terrain_speed_arbiter/core/dynamics/vehicle_kinematics.h"
#include "terrain_speed_arbiter/core/dynamics/vehicle_params.h"

namespace tsa {

/// What acts on the vehicle besides inertia and gravity, for one evaluation.
struct AppliedForceInputs {
  const TrackGround* ground = nullptr;  ///< nullptr: no tyre forces (free flight)
  bool suspension_damping = true;       ///< false: springs without dampers
  std::array<double, kNumWheels> drive_torque_nm{};  ///< torque of each wheel's motor, wheel on arm [N m]
  /// When given, each wheel's contact is sought as the cache says (its kept segment, or no search while its
  /// clearance holds) instead of in the whole window. nullptr: every wheel's window is searched.
  const ContactSearchCache* search_cache = nullptr;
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

  /// Q_applied: suspension springs and dampers, tyres on `inputs.ground`, drive torques. `contacts` may be
  /// nullptr. Ground heights are read around each wheel only.
  void AppliedForces(const VehicleKinematics& kin, const Vector18d& u, const AppliedForceInputs& inputs,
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
