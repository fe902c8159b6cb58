#include "terrain_speed_arbiter/core/dynamics/newmark.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <Eigen/Geometry>

#include "terrain_speed_arbiter/core/common/check.h"
#include "terrain_speed_arbiter/core/common/cpu_dispatch.h"

namespace tsa {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// Rodrigues: exp([v]x) = I + a [v]x + b [v]x^2, a = sin|v| / |v|, b = (1 - cos|v|) / |v|^2. A time step turns
// the chassis by far less than 0.01 rad, where the series of a and b (exact to rounding there, and without
// the cancellation of 1 - cos) replace the library calls.
TSA_ALWAYS_INLINE
Matrix3d ExpSo3(const Vector3d& v) {
  const double x2 = v.squaredNorm();
  double a, b;
  if (x2 < 1e-4) {
    a = 1.0 - x2 * (1.0 / 6.0) * (1.0 - x2 * (1.0 / 20.0) * (1.0 - x2 * (1.0 / 42.0) * (1.0 - x2 * (1.0 / 72.0))));
    b = 0.5 * (1.0 - x2 * (1.0 / 12.0) * (1.0 - x2 * (1.0 / 30.0) * (1.0 - x2 * (1.0 / 56.0) * (1.0 - x2 * (1.0 / 90.0)))));
  } else {
    const double angle = std::sqrt(x2);
    a = std::sin(angle) / angle;
    b = (1.0 - std::cos(angle)) / x2;
  }
  // [v]x^2 = v v^T - |v|^2 I.
  const double bxy = b * v.x() * v.y(), bxz = b * v.x() * v.z(), byz = b * v.y() * v.z();
  const double ax = a * v.x(), ay = a * v.y(), az = a * v.z();
  Matrix3d r;
  r << 1.0 - b * (v.y() * v.y() + v.z() * v.z()), bxy - az, bxz + ay,  //
      bxy + az, 1.0 - b * (v.x() * v.x() + v.z() * v.z()), byz - ax,   //
      bxz - ay, byz + ax, 1.0 - b * (v.x() * v.x() + v.y() * v.y());
  return r;
}

// Every coefficient finite, with one test instead of a branch per coefficient: x - x is 0 for a finite x and
// NaN otherwise, and a sum with a NaN is NaN.
template <typename Vector>
TSA_ALWAYS_INLINE bool AllFinite(const Vector& v) {
  return (v - v).sum() == 0.0;
}

std::string AtTime(double t) {
  std::ostringstream out;
  out << " at t = " << t << " s";
  return out.str();
}

}  // namespace

bool NewmarkOptions::IsValid(std::string* why) const {
  if (!(beta > 0.0 && beta <= 0.5)) return Invalid(why, "beta: expected a value in (0, 0.5], got " + DescribeValue(beta));
  if (!(gamma >= 0.5 && gamma <= 1.0)) {
    return Invalid(why, "gamma: expected a value in [0.5, 1], got " + DescribeValue(gamma));
  }
  if (!(std::isfinite(time_step_s) && time_step_s > 0.0)) {
    return Invalid(why, "time_step_s: expected a finite value > 0, got " + DescribeValue(time_step_s));
  }
  if (max_iterations < 1) return Invalid(why, "max_iterations: expected >= 1, got " + DescribeValue(max_iterations));
  if (!(std::isfinite(tolerance) && tolerance > 0.0)) {
    return Invalid(why, "tolerance: expected a finite value > 0, got " + DescribeValue(tolerance));
  }
  if (!(refresh_rate > 0.0 && refresh_rate < 1.0)) {
    return Invalid(why, "refresh_rate: expected a value in (0, 1), got " + DescribeValue(refresh_rate));
  }
  if (refresh_after_iterations < 1) {
    return Invalid(why, "refresh_after_iterations: expected >= 1, got " + DescribeValue(refresh_after_iterations));
  }
  if (!(std::isfinite(max_speed) && max_speed > 0.0)) {
    return Invalid(why, "max_speed: expected a finite value > 0, got " + DescribeValue(max_speed));
  }
  return true;
}

bool SpeedControl::IsValid(std::string* why) const {
  if (!(std::isfinite(kp) && kp >= 0.0)) return Invalid(why, "kp: expected a finite value >= 0, got " + DescribeValue(kp));
  if (!(std::isfinite(ki_per_s) && ki_per_s >= 0.0)) {
    return Invalid(why, "ki_per_s: expected a finite value >= 0, got " + DescribeValue(ki_per_s));
  }
  if (!(max_correction_fraction >= 0.0 && max_correction_fraction < 1.0)) {
    return Invalid(why, "max_correction_fraction: expected a value in [0, 1), got " + DescribeValue(max_correction_fraction));
  }
  return true;
}

void VehicleState::Set(const Vector18d& q_in, const Vector18d& u_in) {
  time_s = 0.0;
  q = q_in;
  u = u_in;
  a.setZero();
  rotation = ChassisRotation(q[3], q[4], q[5]);
  drive_integral_rad.fill(0.0);
  drive_torque_nm.fill(0.0);
  speed_error_integral_m = 0.0;
}

double VehicleState::VerticalAccelerationW() const {
  const Vector3d accel_c = a.head<3>() + u.segment<3>(3).cross(u.head<3>());
  return rotation.row(2).dot(accel_c);
}

double VehicleState::VerticalAccelerationAtW(const Vector3d& point_c) const {
  if (point_c.isZero(0.0)) return VerticalAccelerationW();
  const Vector3d omega = u.segment<3>(3);
  const Vector3d accel_c = a.head<3>() + omega.cross(u.head<3>()) + a.segment<3>(3).cross(point_c) +
                           omega.cross(omega.cross(point_c));
  return rotation.row(2).dot(accel_c);
}

NewmarkIntegrator::NewmarkIntegrator(const VehicleModel& model, const NewmarkOptions& options)
    : model_(model), options_(options) {
  RequireValid(options, "NewmarkOptions");
}

bool HeadingHold::IsValid(std::string* why) const {
  const auto non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (!non_negative(yaw_gain_per_s)) return Invalid(why, "yaw_gain_per_s: expected a finite value >= 0, got " + DescribeValue(yaw_gain_per_s));
  if (!non_negative(lateral_gain_rad_per_m)) {
    return Invalid(why, "lateral_gain_rad_per_m: expected a finite value >= 0, got " + DescribeValue(lateral_gain_rad_per_m));
  }
  if (!non_negative(max_heading_rad)) return Invalid(why, "max_heading_rad: expected a finite value >= 0, got " + DescribeValue(max_heading_rad));
  if (!(max_differential_fraction >= 0.0 && max_differential_fraction < 1.0)) {
    return Invalid(why, "max_differential_fraction: expected a value in [0, 1), got " + DescribeValue(max_differential_fraction));
  }
  return true;
}

void NewmarkIntegrator::SetEnvironment(const IntegratorEnvironment& environment) {
  RequireValid(environment.speed_control, "IntegratorEnvironment.speed_control");
  RequireValid(environment.heading_hold, "IntegratorEnvironment.heading_hold");
  Require(std::isfinite(environment.speed_target_mps) && environment.speed_target_mps >= 0.0,
          "IntegratorEnvironment.speed_target_mps", "a finite value >= 0", environment.speed_target_mps);
  environment_ = environment;
}

double NewmarkIntegrator::WheelRateReference(const VehicleState& s) const {
  const SpeedControl& control = environment_.speed_control;
  const double speed = environment_.speed_target_mps;
  const double error = speed - s.rotation.row(0).dot(s.u.head<3>());
  const double limit = control.max_correction_fraction * speed;
  const double correction = std::min(limit, std::max(-limit, control.kp * error + control.ki_per_s * s.speed_error_integral_m));
  return (speed + correction) / model_.params().wheel_radius_m;
}

double NewmarkIntegrator::SteeringRate(const VehicleState& s) const {
  const HeadingHold& hold = environment_.heading_hold;
  if (!hold.enabled) return 0.0;
  const double yaw_rad = std::atan2(s.rotation(1, 0), s.rotation(0, 0));
  const double heading_ref_rad = std::clamp(-hold.lateral_gain_rad_per_m * s.q[1], -hold.max_heading_rad, hold.max_heading_rad);
  const double half_track_m = 0.5 * std::abs(model_.params().pivot_m[0].y() - model_.params().pivot_m[3].y());
  const double limit_mps = hold.max_differential_fraction * environment_.speed_target_mps;
  const double differential_mps = std::clamp(half_track_m * hold.yaw_gain_per_s * (heading_ref_rad - yaw_rad), -limit_mps, limit_mps);
  return differential_mps / model_.params().wheel_radius_m;
}

TSA_HOT_PATH
void NewmarkIntegrator::Residual(const VehicleState& s, Vector18d* r, std::array<WheelContact, kNumWheels>* contacts,
                                 bool fixed) const {
  model_.ComputeKinematics(s.q, s.rotation, &kin_);
  Vector18d applied;
  model_.InverseDynamics(kin_, s.u, s.a, r);
  AppliedForceInputs inputs;
  inputs.ground = environment_.ground;
  inputs.suspension_damping = environment_.suspension_damping;
  inputs.drive_torque_nm = s.drive_torque_nm;
  if (fixed) inputs.search_cache = &contact_search_;
  model_.AppliedForces(kin_, s.u, inputs, &applied, contacts);
  *r -= applied;
}

void NewmarkIntegrator::EquationResidual(const VehicleState& state, Vector18d* residual,
                                         std::array<WheelContact, kNumWheels>* contacts) const {
  Residual(state, residual, contacts, false);
}

TSA_HOT_PATH
void NewmarkIntegrator::Advance(const VehicleState& s0, const Vector18d& a, VehicleState* s1) const {
  const double dt = options_.time_step_s, beta = options_.beta, gamma = options_.gamma;
  const double c_q0 = dt * dt * (0.5 - beta), c_q1 = dt * dt * beta;
  const double c_u0 = dt * (1.0 - gamma), c_u1 = dt * gamma;
  s1->time_s = s0.time_s + dt;
  s1->a = a;
  // Arms and wheels: plain Newmark.
  s1->q.tail<12>() = s0.q.tail<12>() + dt * s0.u.tail<12>() + c_q0 * s0.a.tail<12>() + c_q1 * a.tail<12>();
  s1->u.tail<12>() = s0.u.tail<12>() + c_u0 * s0.a.tail<12>() + c_u1 * a.tail<12>();
  // Chassis attitude on the rotation group, with the chassis-frame angular velocity.
  const Vector3d w0 = s0.u.segment<3>(3);
  const Vector3d w1 = w0 + c_u0 * s0.a.segment<3>(3) + c_u1 * a.segment<3>(3);
  const Vector3d dtheta = dt * w0 + c_q0 * s0.a.segment<3>(3) + c_q1 * a.segment<3>(3);
  s1->rotation.noalias() = s0.rotation * ExpSo3(dtheta);
  s1->q.segment<3>(3) = s0.q.segment<3>(3);  // stale until the step is accepted; the model reads the rotation
  s1->u.segment<3>(3) = w1;
  // Centre of mass: Newmark on the world velocity V = R v. The new world acceleration
  // A1 = R1 dv/dt + Omega1 x V1 depends on V1, so V1 solves (I - dt gamma [Omega1]x) V1 = b in closed form.
  const Vector3d v0_w = s0.rotation * s0.u.head<3>();
  const Vector3d a0_w = s0.rotation * (s0.a.head<3>() + w0.cross(s0.u.head<3>()));
  const Vector3d r1_a = s1->rotation * a.head<3>();
  const Vector3d omega1 = s1->rotation * w1;
  const Vector3d b = v0_w + c_u0 * a0_w + c_u1 * r1_a;
  const double s = c_u1;
  const Vector3d v1_w = (b + s * omega1.cross(b) + (s * s * omega1.dot(b)) * omega1) / (1.0 + s * s * omega1.squaredNorm());
  const Vector3d a1_w = r1_a + omega1.cross(v1_w);
  s1->q.head<3>() = s0.q.head<3>() + dt * v0_w + c_q0 * a0_w + c_q1 * a1_w;
  s1->u.head<3>() = s1->rotation.transpose() * v1_w;
  // Drive: PI on each wheel's rate, trapezoidal integral clamped to the torque limit (anti-windup), towards
  // the outer loop's reference sampled at the start of the step; the outer loop's integral advances by the
  // speed error at the start of the step, clamped with the correction (SpeedControl).
  if (!environment_.drive) {
    s1->drive_integral_rad.fill(0.0);
    s1->drive_torque_nm.fill(0.0);
    s1->speed_error_integral_m = 0.0;
    return;
  }
  const SpeedControl& control = environment_.speed_control;
  const double speed_error = environment_.speed_target_mps - s0.rotation.row(0).dot(s0.u.head<3>());
  const double speed_bound = control.ki_per_s > 0.0
                                 ? control.max_correction_fraction * environment_.speed_target_mps / control.ki_per_s
                                 : 0.0;
  s1->speed_error_integral_m = std::min(speed_bound, std::max(-speed_bound, s0.speed_error_integral_m + dt * speed_error));
  const VehicleParams& p = model_.params();
  const double target = WheelRateReference(s0), steering = SteeringRate(s0), half_dt = 0.5 * dt;
  const double kp = p.drive_kp_nms, ki = p.drive_ki_nm, limit = p.drive_torque_limit_nm;
  const bool clamp = ki > 0.0;
  const double bound = clamp ? limit / ki : 0.0;
  // Into locals first, stored after the loop: for the compiler a store into *s1 could change s0, and each
  // one would make it load the inputs again.
  alignas(16) double integral_out[kNumWheels], torque_out[kNumWheels];
  for (int i = 0; i < kNumWheels; ++i) {
    const double wheel_target = IsLeftWheel(i) ? target - steering : target + steering;
    const double e0 = wheel_target - s0.u[WheelDof(i)];
    const double e1 = wheel_target - s1->u[WheelDof(i)];
    const double integral = s0.drive_integral_rad[i] + half_dt * (e0 + e1);
    const double clamped = clamp ? std::min(bound, std::max(-bound, integral)) : integral;
    integral_out[i] = clamped;
    torque_out[i] = std::min(limit, std::max(-limit, kp * e1 + ki * clamped));
  }
  for (int i = 0; i < kNumWheels; ++i) {
    s1->drive_integral_rad[i] = integral_out[i];
    s1->drive_torque_nm[i] = torque_out[i];
  }
}

bool NewmarkIntegrator::UpdateNewtonMatrix(const VehicleState& s0, const Vector18d& a) {
  Vector18d r0, r1;
  Advance(s0, a, &trial_);
  Residual(trial_, &r0, nullptr, true);
  Matrix18d jacobian;
  Vector18d a_perturbed = a;
  for (int j = 0; j < kNumDof; ++j) {
    const double step = 1e-4 * (1.0 + std::abs(a[j]));
    a_perturbed[j] = a[j] + step;
    Advance(s0, a_perturbed, &trial_);
    Residual(trial_, &r1, nullptr, true);
    jacobian.col(j) = (r1 - r0) / step;
    a_perturbed[j] = a[j];
  }
  ++matrix_updates_;
  newton_ready_ = jacobian.allFinite() && newton_.Factorize(ArrowheadMatrix::FromDense(jacobian));
  return newton_ready_;
}

Status NewmarkIntegrator::Initialize(VehicleState* state) {
  if (!state->q.allFinite() || !state->u.allFinite()) return Status::Failure("initial state is not finite");
  state->rotation = ChassisRotation(state->q[3], state->q[4], state->q[5]);
  const VehicleParams& p = model_.params();
  const double target = WheelRateReference(*state);
  for (int i = 0; i < kNumWheels; ++i) {
    double torque = 0.0;
    if (environment_.drive) {
      const double e = target - state->u[WheelDof(i)];
      torque = p.drive_kp_nms * e + p.drive_ki_nm * state->drive_integral_rad[i];
      torque = std::min(p.drive_torque_limit_nm, std::max(-p.drive_torque_limit_nm, torque));
    }
    state->drive_torque_nm[i] = torque;
  }
  // a = M^-1 (Q - h): the residual at a = 0 is h - Q.
  state->a.setZero();
  Vector18d r;
  Residual(*state, &r, &contacts_, false);
  contact_search_.Keep(contacts_);
  Vector18d bias;
  model_.MassAndBias(kin_, state->u, &mass_, &bias);
  ArrowheadSolver mass_solver;
  if (!mass_solver.Factorize(mass_)) return Status::Failure("mass matrix is singular at the initial state");
  Vector18d a;
  mass_solver.Solve(-r, &a);
  if (!a.allFinite()) return Status::Failure("initial accelerations are not finite");
  state->a = a;
  have_previous_a_ = false;
  // Build the Newton matrix for the first step (accelerations extrapolated as constant).
  if (!UpdateNewtonMatrix(*state, state->a)) return Status::Failure("Newton matrix is singular at the initial state");
  return Status::Ok();
}

TSA_HOT_PATH
Status NewmarkIntegrator::Step(VehicleState* state) {
  const VehicleState& s0 = *state;
  // Predictor: accelerations extrapolated linearly from the last two steps.
  Vector18d a = have_previous_a_ ? Vector18d(2.0 * s0.a - previous_a_) : s0.a;
  Vector18d r, da;
  int refreshes = 0;  // Newton-matrix rebuilds in this step
  if (!newton_ready_ && !UpdateNewtonMatrix(s0, a)) {  // uses the segments of the last step
    return Status::Failure("Newton matrix is singular" + AtTime(s0.time_s));
  }
  double last_correction = 0.0;
  // Damped phase: when the iterations stop contracting even with a fresh Newton matrix (they cycle across a
  // kink of the tyre's friction curve or of the drive's torque limit), the step from the last iterate that
  // contracted is shortened until the correction falls (Deuflhard's monotonicity test), then lengthened again.
  bool damped = false;
  double damping = 1.0;
  Vector18d a_from = a, da_from = Vector18d::Zero();  // the iterate the step starts from and its correction
  for (int iteration = 1; iteration <= options_.max_iterations; ++iteration) {
    Advance(s0, a, &trial_);
    // Contact detection at the first iteration; the later ones keep the segments found (smooth residual) and
    // search for a wheel out of reach only once it has moved beyond the clearance found.
    Residual(trial_, &r, &contacts_, iteration > 1);
    if (iteration == 1) contact_search_.Keep(contacts_);
    if (!AllFinite(r)) return Status::Failure("non-finite residual (NaN/Inf)" + AtTime(trial_.time_s));
    newton_.Solve(r, &da);
    ++total_iterations_;
    if (!AllFinite(da)) return Status::Failure("non-finite accelerations (NaN/Inf)" + AtTime(trial_.time_s));
    const double correction = da.cwiseAbs().maxCoeff();
    const double allowed = options_.tolerance * (1.0 + (a - da).cwiseAbs().maxCoeff());
    if (damped) {
      if (correction > (1.0 - 0.5 * damping) * last_correction && damping > kMinDamping) {
        damping *= 0.5;  // no decrease: a shorter step from the same iterate
        a = a_from - damping * da_from;
        continue;
      }
      a_from = a;
      da_from = da;
      last_correction = correction;
      if (correction <= allowed) {
        a -= da;
        return Accept(s0, a, iteration, state);
      }
      if (damping < 1.0 && refreshes < kMaxRefreshesPerStep) {
        // The matrix's slope is far from the residual's here: rebuild it at this iterate and iterate on.
        ++refreshes;
        damped = false;
        last_correction = 0.0;
        if (!UpdateNewtonMatrix(s0, a)) return Status::Failure("Newton matrix is singular" + AtTime(trial_.time_s));
        continue;
      }
      damping = std::min(1.0, 2.0 * damping);
      a = a_from - damping * da_from;
      continue;
    }
    const Vector18d a_evaluated = a;
    a -= da;
    // The contraction rate is measured from the second iteration after the last rebuild on; the first
    // passes only when its own correction is within the tolerance (a rate carried over from earlier steps
    // underestimates the error where a wheel crosses a kink of the friction curve).
    const bool measured = iteration > 1 && last_correction > 0.0;
    const double rate = measured ? correction / last_correction : 1.0;
    const double previous_correction = last_correction;
    last_correction = correction;
    const bool converged = correction <= allowed || (rate < 1.0 && rate / (1.0 - rate) * correction <= allowed);
    if (converged) return Accept(s0, a, iteration, state);
    if (refreshes > 0 && measured && rate > options_.refresh_rate) {
      // Back to the iterate before this one, half its step.
      damped = true;
      damping = 0.5;
      last_correction = previous_correction;
      a = a_from - damping * da_from;
      continue;
    }
    a_from = a_evaluated;
    da_from = da;
    const bool slow = (measured && rate > options_.refresh_rate) || iteration >= options_.refresh_after_iterations;
    if (slow && refreshes == 0) {  // rebuilt with this step's contact segments
      ++refreshes;
      last_correction = 0.0;
      if (!UpdateNewtonMatrix(s0, a)) return Status::Failure("Newton matrix is singular" + AtTime(trial_.time_s));
    }
  }
  last_iterations_ = options_.max_iterations;
  return Status::Failure("Newton iterations did not converge in " + DescribeValue(options_.max_iterations) +
                         " iterations" + AtTime(s0.time_s + options_.time_step_s));
}

TSA_HOT_PATH
Status NewmarkIntegrator::Accept(const VehicleState& s0, const Vector18d& a, int iterations, VehicleState* state) {
  Advance(s0, a, &trial_);
  last_iterations_ = iterations;
  if (!AllFinite(trial_.q) || !AllFinite(trial_.u)) {
    return Status::Failure("non-finite state (NaN/Inf)" + AtTime(trial_.time_s));
  }
  if (trial_.u.cwiseAbs().maxCoeff() > options_.max_speed) {
    return Status::Failure("diverged: a velocity exceeds " + DescribeValue(options_.max_speed) + AtTime(trial_.time_s));
  }
  trial_.q.segment<3>(3) = RollPitchYaw(trial_.rotation);
  previous_a_ = s0.a;
  have_previous_a_ = true;
  *state = trial_;
  return Status::Ok();
}

}  // namespace tsa
