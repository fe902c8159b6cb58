#include "terrain_speed_arbiter/core/dynamics/simulator.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <memory>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "terrain_speed_arbiter/core/common/check.h"

namespace tsa {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Vector9d = Eigen::Matrix<double, 9, 1>;
using Matrix9d = Eigen::Matrix<double, 9, 9>;

// Ground height of a track at world x (linear interpolation, clamped to the ends).
double GroundHeight(const TrackGround& g, const double* z, double x) {
  const double f = (x - g.x_start_m) / g.dx_m;
  if (f <= 0.0) return z[0];
  const int k = static_cast<int>(f);
  if (k >= g.count - 1) return z[g.count - 1];
  const double t = f - k;
  return (1.0 - t) * z[k] + t * z[k + 1];
}

struct EquilibriumProblem {
  const VehicleModel& model;
  const TrackGround& ground;
  double x_m;
  double speed_mps;

  void State(const Vector9d& x, Vector18d* q, Vector18d* u) const {
    q->setZero();
    (*q)[0] = x_m;
    (*q)[2] = x[0];
    (*q)[3] = x[1];
    (*q)[4] = x[2];
    for (int i = 0; i < kNumWheels; ++i) (*q)[ArmDof(i)] = x[3 + i];
    const Matrix3d r = ChassisRotation(x[1], x[2], 0.0);
    u->setZero();
    u->head<3>() = r.transpose() * Vector3d(speed_mps, 0.0, 0.0);
    for (int i = 0; i < kNumWheels; ++i) (*u)[WheelDof(i)] = speed_mps / model.params().wheel_radius_m;
  }

  // h - Q at rest in the chassis (no acceleration): world vertical force, world roll and pitch moments
  // about the centre of mass, and the six arm moments.
  Vector9d Residual(const Vector9d& x, Vector18d* full) const {
    Vector18d q, u, h, applied;
    State(x, &q, &u);
    VehicleKinematics kin;
    model.ComputeKinematics(q, &kin);
    ArrowheadMatrix mass;
    model.MassAndBias(kin, u, &mass, &h);
    AppliedForceInputs inputs;
    inputs.ground = &ground;
    model.AppliedForces(kin, u, inputs, &applied, nullptr);
    const Vector18d g = h - applied;
    if (full != nullptr) *full = g;
    const Vector3d force_w = kin.rotation * g.head<3>();
    const Vector3d moment_w = kin.rotation * g.segment<3>(3);
    Vector9d r;
    r << force_w.z(), moment_w.x(), moment_w.y(), g.segment<6>(6);
    return r;
  }

  // d Residual / dx by central differences.
  Matrix9d Jacobian(const Vector9d& x) const {
    Matrix9d jacobian;
    for (int j = 0; j < 9; ++j) {
      const double h = 1e-7;
      Vector9d xp = x, xm = x;
      xp[j] += h;
      xm[j] -= h;
      jacobian.col(j) = (Residual(xp, nullptr) - Residual(xm, nullptr)) / (2.0 * h);
    }
    return jacobian;
  }

  // The unknowns of a state: height, roll, pitch, the six arm angles.
  static Vector9d Unknowns(const Vector18d& q) {
    Vector9d x;
    x << q[2], q[3], q[4], q.segment<6>(6);
    return x;
  }
};

// Forward positions of the front-most and rear-most design wheel centres in the chassis frame [m].
void WheelExtentM(const VehicleParams& p, double* front, double* rear) {
  *front = -1e9;
  *rear = 1e9;
  for (int i = 0; i < kNumWheels; ++i) {
    const double x = p.pivot_m[i].x() - p.arm_length_m * std::cos(p.arm_nominal_angle_rad);
    *front = std::max(*front, x);
    *rear = std::min(*rear, x);
  }
}

}  // namespace

Status SolveStaticEquilibrium(const VehicleModel& model, const TrackGround& ground, double x_m, double speed_mps,
                              VehicleState* state) {
  const VehicleParams& p = model.params();
  const EquilibriumProblem problem{model, ground, x_m, speed_mps};
  // Start from the design configuration on the plane through the ground under the wheels (mean height,
  // left-right and front-rear slopes), at the height where every tyre carries an equal share of the
  // weight: on a cross-sloped start a level guess leaves one side's wheels in the air.
  double ground_mean = 0.0, left_minus_right = 0.0, front_minus_rear = 0.0;
  for (int i = 0; i < kNumWheels; ++i) {
    const double wheel_x = x_m + p.pivot_m[i].x() - p.arm_length_m * std::cos(p.arm_nominal_angle_rad);
    const double z = GroundHeight(ground, IsLeftWheel(i) ? ground.z_left_m : ground.z_right_m, wheel_x);
    ground_mean += z / kNumWheels;
    left_minus_right += (IsLeftWheel(i) ? z : -z) / 3.0;
    const int position = i % 3;  // 0 front, 1 middle, 2 rear
    if (position != 1) front_minus_rear += (position == 0 ? z : -z) / 2.0;
  }
  const double track_width_m = VehicleTrackWidthM(p);
  const double wheelbase_m = std::abs(p.pivot_m[0].x() - p.pivot_m[2].x());
  const double axle_z = p.pivot_m[0].z() - p.arm_length_m * std::sin(p.arm_nominal_angle_rad);
  const double deflection = model.total_mass_kg() * p.gravity_mps2 / (kNumWheels * p.tyre_vertical_stiffness_npm);
  Vector9d x = Vector9d::Zero();
  x[0] = ground_mean + p.wheel_radius_m - deflection - axle_z;
  if (track_width_m > 0.0) x[1] = std::atan2(left_minus_right, track_width_m);
  if (wheelbase_m > 0.0) x[2] = -std::atan2(front_minus_rear, wheelbase_m);

  const double force_scale = model.total_mass_kg() * std::max(p.gravity_mps2, 1.0);
  bool converged = false;
  for (int iteration = 0; iteration < 60 && !converged; ++iteration) {
    const Vector9d r = problem.Residual(x, nullptr);
    if (!r.allFinite()) return Status::Failure("static equilibrium: non-finite forces");
    const Matrix9d jacobian = problem.Jacobian(x);
    const Eigen::FullPivLU<Matrix9d> lu(jacobian);
    Vector9d dx;
    if (lu.isInvertible()) {
      dx = lu.solve(r);
    } else {
      // A wheel in the air leaves a direction without stiffness: a damped least-squares step moves on.
      const double damping = 1e-6 * jacobian.cwiseAbs().maxCoeff() + 1e-12;
      dx = (jacobian.transpose() * jacobian + damping * damping * Matrix9d::Identity()).ldlt().solve(jacobian.transpose() * r);
    }
    if (!dx.allFinite()) return Status::Failure("static equilibrium: Newton step is not finite");
    // Limit the step: at most 2 cm of height and 0.05 rad of any angle per iteration.
    const double limit = std::max(std::abs(dx[0]) / 0.02, dx.tail<8>().cwiseAbs().maxCoeff() / 0.05);
    if (limit > 1.0) dx /= limit;
    x -= dx;
    converged = dx.cwiseAbs().maxCoeff() < 1e-12 || r.cwiseAbs().maxCoeff() < 1e-9 * force_scale;
  }
  Vector18d full;
  const Vector9d r = problem.Residual(x, &full);
  if (!converged || !(r.cwiseAbs().maxCoeff() < 1e-6 * force_scale)) {
    return Status::Failure("static equilibrium: Newton did not converge (residual " +
                           DescribeValue(r.cwiseAbs().maxCoeff()) + " N)");
  }
  Vector18d q, u;
  problem.State(x, &q, &u);
  state->Set(q, u);
  return Status::Ok();
}

RestResult SolveRestOnFlatGround(const VehicleModel& model) {
  RestResult result;
  const VehicleParams& p = model.params();
  // Level ground at z = 0 reaching well beyond every wheel.
  double reach = p.wheel_radius_m + p.arm_length_m;
  for (const Eigen::Vector3d& pivot : p.pivot_m) reach = std::max(reach, std::abs(pivot.x()) + p.arm_length_m + p.wheel_radius_m);
  const double dx = 0.05;
  const int count = 2 * static_cast<int>(std::ceil((reach + 5.0) / dx)) + 1;
  const std::vector<double> flat(count, 0.0);
  const TrackGround ground{-0.5 * (count - 1) * dx, dx, flat.data(), flat.data(), count};
  VehicleState state;
  const Status solved = SolveStaticEquilibrium(model, ground, 0.0, 0.0, &state);
  if (!solved.ok) {
    result.status = Status::Failure("no equilibrium on flat ground: " + solved.reason);
    return result;
  }
  const EquilibriumProblem problem{model, ground, 0.0, 0.0};
  const Vector9d x = EquilibriumProblem::Unknowns(state.q);
  result.residual = problem.Residual(x, nullptr).cwiseAbs().maxCoeff();

  VehicleKinematics kin;
  model.ComputeKinematics(state.q, &kin);
  Vector18d applied;
  AppliedForceInputs inputs;
  inputs.ground = &ground;
  std::array<WheelContact, kNumWheels> contacts;
  model.AppliedForces(kin, state.u, inputs, &applied, &contacts);
  for (int i = 0; i < kNumWheels; ++i) {
    if (!contacts[i].in_contact || !(contacts[i].normal_force_n > 0.0)) {
      result.status = Status::Failure(std::string("wheel ") + kWheelNames[i] +
                                      " is off the ground at the equilibrium found (the others carry the vehicle)");
      return result;
    }
  }
  // Stable when every small displacement is resisted: every eigenvalue of the stiffness d(h - Q)/dx has a
  // positive real part (a narrow track under a high centre of mass, for one, fails in roll).
  const Eigen::EigenSolver<Matrix9d> stiffness(problem.Jacobian(x), false);
  if (stiffness.info() != Eigen::Success) {
    result.status = Status::Failure("equilibrium found, but its stiffness could not be analysed");
    return result;
  }
  const double weight = model.total_mass_kg() * p.gravity_mps2;
  for (int k = 0; k < 9; ++k) {
    if (!(stiffness.eigenvalues()[k].real() > 1e-9 * weight)) {
      result.status = Status::Failure("equilibrium on flat ground is unstable: its stiffness has the eigenvalue " +
                                      DescribeValue(stiffness.eigenvalues()[k].real()) +
                                      " (N/m or N m/rad), not positive");
      return result;
    }
  }
  result.com_height_m = state.q[2];
  result.roll_rad = state.q[3];
  result.pitch_rad = state.q[4];
  for (int i = 0; i < kNumWheels; ++i) {
    result.arm_angle_rad[i] = state.q[ArmDof(i)];
    result.spring_compression_force_n[i] = -model.SpringForce(kin, state.u, i, true);
    result.tyre_load_n[i] = contacts[i].normal_force_n;
  }
  result.status = Status::Ok();
  return result;
}

bool SimulatorOptions::IsValid(std::string* why) const {
  std::string inner;
  if (!newmark.IsValid(&inner)) return Invalid(why, "newmark." + inner);
  if (!speed_control.IsValid(&inner)) return Invalid(why, "speed_control." + inner);
  if (!heading_hold.IsValid(&inner)) return Invalid(why, "heading_hold." + inner);
  if (!(std::isfinite(run_in_length_m) && run_in_length_m > 0.0)) {
    return Invalid(why, "run_in_length_m: expected a finite value > 0, got " + DescribeValue(run_in_length_m));
  }
  if (!(max_tilt_rad > 0.0 && max_tilt_rad <= 1.5)) {
    return Invalid(why, "max_tilt_rad: expected a value in (0, 1.5], got " + DescribeValue(max_tilt_rad));
  }
  if (trace_every < 1) return Invalid(why, "trace_every: expected >= 1, got " + DescribeValue(trace_every));
  return true;
}

Simulator::Simulator(const VehicleModel& model, const SimulatorOptions& options) : model_(model), options_(options) {
  RequireValid(options, "SimulatorOptions");
  Require(options.run_in_length_m > model.params().wheel_radius_m, "SimulatorOptions.run_in_length_m",
          "more than the wheel radius " + DescribeValue(model.params().wheel_radius_m) + " m", options.run_in_length_m);
}

double Simulator::CourseLengthM(double profile_length_m) const {
  double front = 0.0, rear = 0.0;
  WheelExtentM(model_.params(), &front, &rear);
  return options_.run_in_length_m + profile_length_m + model_.params().wheel_radius_m + (front - rear);
}

SimulationSession::SimulationSession(const Simulator& simulator, const TrackProfiles& profiles, double initial_speed_mps,
                                     SimulationWorkspace* workspace, double measure_from_s_m)
    : simulator_(simulator), ws_(workspace), meter_(simulator.options().newmark.time_step_s),
      wall_start_(std::chrono::steady_clock::now()) {
  const VehicleModel& model = simulator.model();
  const SimulatorOptions& options = simulator.options();
  const VehicleParams& p = model.params();
  Require(std::isfinite(initial_speed_mps) && initial_speed_mps > 0.0 && initial_speed_mps <= p.speed_limit_mps, "speed",
          "a value in (0, " + DescribeValue(p.speed_limit_mps) + "] m/s (the vehicle's speed limit)", initial_speed_mps);
  Require(workspace != nullptr, "SimulationSession workspace", "a workspace", "nullptr");
  speed_target_mps_ = initial_speed_mps;
  ride_point_m_ = p.ride_point_m;

  const std::string inconsistency = profiles.Inconsistency();
  if (!inconsistency.empty()) {
    result_.status = Status::Failure("profile: " + inconsistency);
    return;
  }
  if (profiles.size() < 2) {
    result_.status = Status::Failure("profile: expected at least 2 samples, got " + DescribeValue(profiles.size()));
    return;
  }
  for (std::size_t k = 0; k < profiles.size(); ++k) {
    if (!std::isfinite(profiles.z_left_m[k]) || !std::isfinite(profiles.z_right_m[k])) {
      result_.status = Status::Failure("profile: unknown (NaN) or non-finite height at s = " +
                                       DescribeValue(profiles.s_m(k)) + " m");
      return;
    }
  }
  if (profiles.length_m() < options.run_in_length_m) {
    result_.status = Status::Failure("profile: " + DescribeValue(profiles.length_m()) +
                                     " m long, shorter than the run-in of " +
                                     DescribeValue(options.run_in_length_m) + " m");
    return;
  }

  // Course geometry from the design positions of the wheel centres.
  double front = 0.0, rear = 0.0;
  WheelExtentM(p, &front, &rear);
  front_wheel_x_m_ = front;
  const double r = p.wheel_radius_m;
  const double s0 = profiles.s_start_m;
  const double s1 = profiles.s_m(profiles.size() - 1);
  const double x_start = s0 - options.run_in_length_m - front;
  if (std::isnan(measure_from_s_m) || measure_from_s_m > s1) {
    result_.status = Status::Failure("measurement start " + DescribeValue(measure_from_s_m) + " m is not on the profile (ends at " +
                                     DescribeValue(s1) + " m)");
    return;
  }
  x_measure_m_ = std::max(s0, measure_from_s_m) - r - front;
  x_end_m_ = s1 + r - rear;
  const double ds = profiles.ds_m;
  const double margin = 2.0 * r + 1.0;
  const int before = static_cast<int>(std::ceil((s0 - (x_start + rear - margin)) / ds));
  const int after = static_cast<int>(std::ceil(((x_end_m_ + front + margin) - s1) / ds));
  const int n = static_cast<int>(profiles.size());
  const int total = before + n + after;
  SimulationWorkspace* ws = ws_;
  ws->z_left_m.resize(total);
  ws->z_right_m.resize(total);
  for (int k = 0; k < total; ++k) {
    const int j = std::min(std::max(k - before, 0), n - 1);
    ws->z_left_m[k] = profiles.z_left_m[j];
    ws->z_right_m[k] = profiles.z_right_m[j];
  }
  ws->ground.x_start_m = s0 - before * ds;
  ws->ground.dx_m = ds;
  ws->ground.z_left_m = ws->z_left_m.data();
  ws->ground.z_right_m = ws->z_right_m.data();
  ws->ground.count = total;
  ComputeInverseSegmentLength2(ws->z_left_m.data(), total, ds, &ws->inverse_length2_left);
  ComputeInverseSegmentLength2(ws->z_right_m.data(), total, ds, &ws->inverse_length2_right);
  ws->ground.inverse_length2_left = ws->inverse_length2_left.data();
  ws->ground.inverse_length2_right = ws->inverse_length2_right.data();

  Status equilibrium = SolveStaticEquilibrium(model, ws->ground, x_start, initial_speed_mps, &ws->state);
  if (!equilibrium.ok) {
    result_.status = equilibrium;
    return;
  }
  integrator_ = std::make_unique<NewmarkIntegrator>(model, options.newmark);
  environment_.ground = &ws->ground;
  environment_.speed_target_mps = initial_speed_mps;
  environment_.speed_control = options.speed_control;
  environment_.heading_hold = options.heading_hold;
  integrator_->SetEnvironment(environment_);
  Status init = integrator_->Initialize(&ws->state);
  if (!init.ok) {
    result_.status = init;
    return;
  }
  const double expected_steps = (x_end_m_ - x_start) / initial_speed_mps / options.newmark.time_step_s;
  if (options.record_trace) result_.trace.reserve(static_cast<std::size_t>(expected_steps * 1.2 / options.trace_every) + 16);
  running_ = true;
}

SimulationSession::~SimulationSession() = default;

bool SimulationSession::Step(double speed_target_mps) {
  if (!running_) return false;
  const SimulatorOptions& options = simulator_.options();
  const double speed_limit_mps = simulator_.model().params().speed_limit_mps;
  if (speed_target_mps != speed_target_mps_) {  // checked, and handed to the drive, only when it changes
    if (!(std::isfinite(speed_target_mps) && speed_target_mps >= 0.0 && speed_target_mps <= speed_limit_mps)) {
      Require(false, "SimulationSession::Step speed_target_mps",
              "a value in [0, " + DescribeValue(speed_limit_mps) + "] m/s (the vehicle's speed limit)", speed_target_mps);
    }
    speed_target_mps_ = speed_target_mps;
    environment_.speed_target_mps = speed_target_mps;
    integrator_->SetEnvironment(environment_);
  }
  VehicleState& state = ws_->state;
  const Status step = integrator_->Step(&state);
  ++result_.steps;
  if (!step.ok) return Fail(step);
  const double roll = state.q[3], pitch = state.q[4];
  if (std::abs(roll) > options.max_tilt_rad || std::abs(pitch) > options.max_tilt_rad) {
    return Fail(Status::Failure("vehicle overturned: roll " + DescribeValue(roll) + " rad, pitch " + DescribeValue(pitch) +
                                " rad at t = " + DescribeValue(state.time_s) + " s"));
  }
  for (int i = 0; i < kNumWheels; ++i) {
    result_.max_wheel_rate_radps = std::max(result_.max_wheel_rate_radps, std::abs(state.u[WheelDof(i)]));
  }
  vertical_accel_mps2_ = state.VerticalAccelerationAtW(ride_point_m_);
  const double speed = state.VelocityW().x();
  measuring_ = state.q[0] >= x_measure_m_;
  meter_.Add(vertical_accel_mps2_, measuring_);
  if (measuring_) {
    ++measured_;
    sum_speed_mps_ += speed;
    result_.max_pitch_rad = std::max(result_.max_pitch_rad, std::abs(pitch));
    result_.max_roll_rad = std::max(result_.max_roll_rad, std::abs(roll));
    for (const WheelContact& c : integrator_->contacts()) lost_ += c.in_contact ? 0 : 1;
  }
  if (options.record_trace && result_.steps % options.trace_every == 0) {
    TraceSample sample;
    sample.time_s = state.time_s;
    sample.x_m = state.q[0];
    sample.z_m = state.q[2];
    sample.roll_rad = roll;
    sample.pitch_rad = pitch;
    sample.speed_mps = speed;
    sample.vertical_accel_mps2 = vertical_accel_mps2_;
    for (int i = 0; i < kNumWheels; ++i) sample.normal_force_n[i] = integrator_->contacts()[i].normal_force_n;
    result_.trace.push_back(sample);
  }
  if (state.q[0] >= x_end_m_) {
    running_ = false;
    finished_ = true;
  }
  return running_;
}

bool SimulationSession::Fail(const Status& why) {
  result_.status = why;
  running_ = false;
  failed_ = true;
  return false;
}

void SimulationSession::Abort(const std::string& reason) {
  if (running_ || finished_) Fail(Status::Failure(reason));
}

const VehicleState& SimulationSession::state() const { return ws_->state; }

double SimulationSession::front_wheel_s_m() const { return ws_->state.q[0] + front_wheel_x_m_; }

SimulationResult SimulationSession::Result() {
  SimulationResult result = std::move(result_);
  result_ = SimulationResult{};
  running_ = false;
  if (integrator_ == nullptr) return result;  // never started: the reason is in result.status
  result.sim_time_s = ws_->state.time_s;
  result.newton_iterations = integrator_->total_iterations();
  result.newton_matrix_updates = integrator_->matrix_updates();
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
  result.real_time_factor = result.wall_time_s > 0.0 ? result.sim_time_s / result.wall_time_s : 0.0;
  if (failed_) return result;
  if (!finished_) {
    result.status = Status::Failure("the run ended before the rear wheels left the profile");
    return result;
  }
  if (measured_ == 0) {
    result.status = Status::Failure("no step was measured on the profile");
    return result;
  }
  result.criteria = meter_.Values();
  result.a_max_mps2 = result.criteria.Get(RideCriterion::kPeak);
  result.a_rms_mps2 = result.criteria.Get(RideCriterion::kRms);
  result.mean_speed_mps = sum_speed_mps_ / measured_;
  result.contact_loss_fraction = static_cast<double>(lost_) / (kNumWheels * measured_);
  result.status = Status::Ok();
  return result;
}

SimulationResult Simulator::Run(const TrackProfiles& profiles, double speed_mps, SimulationWorkspace* ws,
                               double measure_from_s_m) const {
  SimulationSession session(*this, profiles, speed_mps, ws, measure_from_s_m);
  if (session.running()) {
    const double expected_steps = (session.x_end_m() - ws->state.q[0]) / speed_mps / options_.newmark.time_step_s;
    const long max_steps = static_cast<long>(3.0 * expected_steps) + 1000;
    while (session.running()) {
      if (session.steps() >= max_steps) {
        session.Abort("vehicle did not hold its speed: end of the profile not reached after " +
                      DescribeValue(session.steps() * options_.newmark.time_step_s) + " s");
        break;
      }
      session.Step(speed_mps);
    }
  }
  return session.Result();
}

}  // namespace tsa
