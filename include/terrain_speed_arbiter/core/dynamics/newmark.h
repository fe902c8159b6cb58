// Newmark integration of the vehicle's equations of motion, M(q) du/dt + h(q, u) = Q_applied(q, u, t), with
// Newton iterations on the residual for the new accelerations. The chassis attitude is advanced on the
// rotation group (R_{n+1} = R_n exp(dtheta), dtheta the Newmark increment of the chassis-frame angular
// velocity) and the centre of mass with world-frame Newmark, so both stay second order for
// beta = 1/4, gamma = 1/2. The Newton matrix dr/da is an arrowhead matrix (each arm-wheel pair couples only
// to the chassis): it is built by finite differences, factorized once by the Schur complement and reused
// across steps until convergence slows.
#pragma once

#include <array>
#include <string>

#include <Eigen/Core>

#include "terrain_speed_arbiter/core/common/status.h"
#include "terrain_speed_arbiter/core/dynamics/vehicle_model.h"

namespace tsa {

/// Newmark and Newton settings.
struct NewmarkOptions {
  double beta = 0.25;            ///< Newmark beta, in (0, 0.5]
  double gamma = 0.5;            ///< Newmark gamma, in [0.5, 1]
  double time_step_s = 1e-3;     ///< dt [s] > 0
  int max_iterations = 50;       ///< Newton iterations per step (the damped phase included) before the run fails, >= 1
  /// A step has converged when the estimated remaining error of every acceleration, from the last
  /// correction and the observed contraction rate theta (theta / (1 - theta) * |correction|), is at most tolerance * (1 + max |a|) [m/s^2 or rad/s^2]; > 0.
  /// The default keeps the Newton error of a_max well below the time-discretization error at dt = 1 ms
  /// (doc/dynamics.md, tolerance study).
  double tolerance = 1e-3;
  /// Rebuild the Newton matrix when the contraction rate of the iterations exceeds this, in (0, 1).
  double refresh_rate = 0.3;
  /// Rebuild it also when a step needs more than this many iterations, >= 1.
  int refresh_after_iterations = 6;
  double max_speed = 1e3;        ///< any |u_j| above this [m/s or rad/s] is divergence, > 0

  bool IsValid(std::string* why) const;
};

/// Mutable state of one simulated vehicle.
struct VehicleState {
  double time_s = 0.0;
  Vector18d q = Vector18d::Zero();  ///< dim 18, the convention of vehicle_model.h
  Vector18d u = Vector18d::Zero();  ///< dim 18, the convention of vehicle_model.h
  Vector18d a = Vector18d::Zero();  ///< dim 18: du/dt
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< R, consistent with q[3..5]
  std::array<double, kNumWheels> drive_integral_rad{};     ///< integral of each wheel's spin-rate error [rad]
  std::array<double, kNumWheels> drive_torque_nm{};        ///< drive torque applied at this state [N m]
  double speed_error_integral_m = 0.0;  ///< integral of the chassis speed error (SpeedControl) [m]

  /// Sets q (and R from its angles), u, zero accelerations and zero drive state.
  void Set(const Vector18d& q_in, const Vector18d& u_in);
  /// World-vertical acceleration of the chassis centre of mass [m/s^2], gravity excluded.
  double VerticalAccelerationW() const;
  /// World-vertical acceleration of the chassis point `point_c` (in C, from the centre of mass), gravity
  /// excluded [m/s^2]: that of the centre of mass plus dw/dt x r + w x (w x r). Equal to
  /// VerticalAccelerationW() at the centre of mass.
  double VerticalAccelerationAtW(const Eigen::Vector3d& point_c) const;
  /// World velocity of the chassis centre of mass [m/s].
  Eigen::Vector3d VelocityW() const { return rotation * u.head<3>(); }
};

/// The drive's outer loop: it holds the chassis speed over the ground, not the wheels' spin rate.
///
/// The drive is a cascade. The inner loop is each wheel's motor, a PI controller on the wheel's spin rate
/// (gains and torque limit from the vehicle file). The outer loop, this one, sets the inner loops' common
/// rate reference from the chassis speed error e = V - v, v the world forward (x) velocity of the chassis
/// centre of mass:
///     omega_ref = (V + c) / r,   c = kp e + ki integral(e dt),   |c| <= max_correction_fraction V
/// (r the unloaded wheel radius). A wheel-rate loop alone holds the wheels at V / r, and on a rough road the
/// vehicle then runs faster than V (wheels that land after a hop push it forward; 3-8 % on class F roads).
/// The outer loop is sampled once per time step from the state at the start of the step, so the Newton
/// iterations of a step see a constant reference, as a digital controller would give. Its integral is
/// clamped with the correction (anti-windup). A wheel off the ground keeps following omega_ref through its
/// own rate loop, so no wheel spin rate can run away: every reference lies within
/// (1 +- max_correction_fraction) V / r.
///
/// Gains: at 9 m/s the speed follows a change of the wheels' rate reference with a time constant of about
/// 0.2 s (the vehicle's mass against the six tyres' slip stiffness), shorter at lower speeds; kp = 0.5 and
/// ki = 2 /s keep the outer loop well below that, without overshoot, and bring the mean speed over a
/// 100 m class F road within 1 % of V (doc/dynamics.md, the drive).
struct SpeedControl {
  double kp = 0.5;                        ///< correction per unit speed error [1] >= 0
  double ki_per_s = 2.0;                  ///< correction per unit integrated speed error [1/s] >= 0
  double max_correction_fraction = 0.5;   ///< |c| <= this times V, in [0, 1)

  bool IsValid(std::string* why) const;
};

/// Skid steering that keeps the vehicle on its course (the x axis): a side's wheels turn faster than the
/// other's by dv = half track x r_cmd, the yaw rate r_cmd = yaw_gain (psi_ref - psi) toward the heading
/// psi_ref = -lateral_gain y (clamped to +-max_heading_rad) that brings the chassis back to y = 0;
/// |dv| <= max_differential_fraction x V. Off by default: the runs of the database and of the decisions
/// are a few tens of metres, over which an unsteered vehicle's heading hardly drifts; over kilometres of
/// uneven road it turns away (a closed-loop course run, SimulationSession).
struct HeadingHold {
  bool enabled = false;
  double yaw_gain_per_s = 2.0;            ///< [1/s] >= 0
  double lateral_gain_rad_per_m = 0.2;    ///< [rad/m] >= 0
  double max_heading_rad = 0.2;           ///< [rad] >= 0
  double max_differential_fraction = 0.2;  ///< in [0, 1)

  bool IsValid(std::string* why) const;
};

/// What acts on the vehicle during the integration.
struct IntegratorEnvironment {
  const TrackGround* ground = nullptr;  ///< nullptr: free flight, no tyre forces
  bool suspension_damping = true;       ///< false: springs only
  bool drive = true;                    ///< false: no drive torques
  double speed_target_mps = 0.0;        ///< V, the commanded chassis speed over the ground [m/s] >= 0
  SpeedControl speed_control;           ///< the outer loop's gains
  HeadingHold heading_hold;             ///< skid steering toward y = 0, heading 0 (off by default)
};

/// Integrates one vehicle; holds the Newton matrix and scratch space, no allocation per step.
class NewmarkIntegrator {
 public:
  /// Throws std::invalid_argument when `options` is invalid. `model` must outlive the integrator.
  NewmarkIntegrator(const VehicleModel& model, const NewmarkOptions& options);

  /// Throws std::invalid_argument when its speed control or speed target is invalid.
  void SetEnvironment(const IntegratorEnvironment& environment);
  const NewmarkOptions& options() const { return options_; }

  /// Solves the accelerations of `state` from the equations of motion (updating state->a and the drive
  /// torques) and builds the Newton matrix. Fails when M is singular or the state is not finite.
  Status Initialize(VehicleState* state);

  /// Advances `state` by one time step. On failure (non-finite values, divergence, Newton not converging)
  /// the state is left at the last good step and the status says why.
  Status Step(VehicleState* state);

  /// Residual r = M a + h - Q of the equations at `state` (with its own a): zero at a solution.
  void EquationResidual(const VehicleState& state, Vector18d* residual,
                        std::array<WheelContact, kNumWheels>* contacts = nullptr) const;

  /// Tyre states at the state of the last accepted step (or of Initialize).
  const std::array<WheelContact, kNumWheels>& contacts() const { return contacts_; }
  /// Newton iterations of the last step.
  int last_iterations() const { return last_iterations_; }
  /// Newton iterations and Newton-matrix rebuilds since construction.
  long total_iterations() const { return total_iterations_; }
  long matrix_updates() const { return matrix_updates_; }

 private:
  // The inner loops' wheel-rate reference at state `s` (SpeedControl) [rad/s].
  double WheelRateReference(const VehicleState& s) const;
  // The right wheels' rate above the reference and the left wheels' below it (HeadingHold) [rad/s].
  double SteeringRate(const VehicleState& s) const;
  // The state after one step with new accelerations `a` (positions, velocities, drive state).
  void Advance(const VehicleState& from, const Vector18d& a, VehicleState* to) const;
  // r = M a + h - Q at `state` (its a), with the drive torques already in the state.
  // `fixed`: search each wheel's contact as contact_search_ says (ContactSearchCache).
  void Residual(const VehicleState& state, Vector18d* r, std::array<WheelContact, kNumWheels>* contacts,
                bool fixed) const;
  bool UpdateNewtonMatrix(const VehicleState& from, const Vector18d& a);
  // Takes the converged accelerations `a`: the new state into *state after the divergence checks.
  Status Accept(const VehicleState& from, const Vector18d& a, int iterations, VehicleState* state);
  static constexpr double kMinDamping = 1.0 / 1024.0;  // shortest damped Newton step
  static constexpr int kMaxRefreshesPerStep = 4;        // Newton-matrix rebuilds within one step

  const VehicleModel& model_;
  NewmarkOptions options_;
  IntegratorEnvironment environment_;
  ArrowheadSolver newton_;
  bool newton_ready_ = false;
  VehicleState trial_;
  std::array<WheelContact, kNumWheels> contacts_{};
  // The contact search of contacts_ (each wheel's segment, or its clearance when out of reach), kept for the
  // later iterations of the step.
  ContactSearchCache contact_search_{};
  Vector18d previous_a_ = Vector18d::Zero();  // accelerations one step back, for the predictor
  bool have_previous_a_ = false;
  mutable VehicleKinematics kin_;
  mutable ArrowheadMatrix mass_;
  int last_iterations_ = 0;
  long total_iterations_ = 0;
  long matrix_updates_ = 0;
};

}  // namespace tsa
