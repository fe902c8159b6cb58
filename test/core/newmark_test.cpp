#include "terrain_speed_arbiter/core/dynamics/newmark.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace tsa {
namespace {

VehicleParams Reference() { return LoadVehicleParams(std::string(TSA_SOURCE_DIR) + "/config/vehicle_666.yaml").params; }

// A tumbling free-flight state: arms swinging, wheels spinning, chassis rotating about all axes.
void FreeFlightState(VehicleState* state) {
  Vector18d q = Vector18d::Zero(), u = Vector18d::Zero();
  q[2] = 2.0;
  q[3] = 0.1;
  q[4] = -0.05;
  u[0] = 3.0;
  u[2] = 0.5;
  u[3] = 0.4;
  u[4] = -0.3;
  u[5] = 0.6;
  for (int i = 0; i < kNumWheels; ++i) {
    q[ArmDof(i)] = 0.05 * (i - 2.5);
    u[ArmDof(i)] = 0.8 * (i % 2 == 0 ? 1.0 : -1.0);
    u[WheelDof(i)] = 5.0 + i;
  }
  state->Set(q, u);
}

double Energy(const VehicleModel& model, const VehicleState& s) {
  return model.KineticEnergy(s.q, s.u) + model.PotentialEnergy(s.q);
}

// Worst relative energy error and the final one (the drift) over 10 s of free flight, springs only.
struct EnergyError {
  double worst = 0.0;
  double final = 0.0;
};

EnergyError FreeFlightEnergyError(double dt) {
  VehicleParams p = Reference();
  p.gravity_mps2 = 0.0;  // free flight, springs only
  const VehicleModel model(p);
  NewmarkOptions options;
  options.time_step_s = dt;
  options.tolerance = 1e-12;
  NewmarkIntegrator integrator(model, options);
  IntegratorEnvironment environment;
  environment.suspension_damping = false;
  environment.drive = false;
  integrator.SetEnvironment(environment);
  VehicleState state;
  FreeFlightState(&state);
  EXPECT_TRUE(integrator.Initialize(&state).ok);
  const double e0 = Energy(model, state);
  EnergyError error;
  const int steps = static_cast<int>(std::lround(10.0 / dt));
  for (int step = 1; step <= steps; ++step) {
    const Status status = integrator.Step(&state);
    EXPECT_TRUE(status.ok) << status.reason;
    if (!status.ok) break;
    if (step % 20 == 0) error.worst = std::max(error.worst, std::abs(Energy(model, state) - e0) / e0);
  }
  EXPECT_NEAR(state.time_s, 10.0, 1e-9);
  error.final = std::abs(Energy(model, state) - e0) / e0;
  return error;
}

TEST(Newmark, EnergyIsConservedInFreeFlightWithSpringsOnly) {
  // The trapezoidal rule conserves energy up to a bounded O(dt^2) oscillation: no drift.
  const EnergyError coarse = FreeFlightEnergyError(1e-3);
  const EnergyError fine = FreeFlightEnergyError(0.25e-3);
  std::printf("relative energy error over 10 s: dt 1 ms worst %.3g final %.3g; dt 0.25 ms worst %.3g final %.3g\n",
              coarse.worst, coarse.final, fine.worst, fine.final);
  EXPECT_LE(fine.worst, 1e-6);
  EXPECT_LE(coarse.worst, 1e-5);
  // The error is the O(dt^2) oscillation, not a drift: a quarter of the step gives about 1/16 of it.
  EXPECT_LT(fine.worst, coarse.worst / 10.0);
}

TEST(Newmark, ConvergesAtSecondOrderAsTheStepHalves) {
  const VehicleModel model(Reference());  // gravity, springs and dampers: smooth, no contact
  auto run = [&](double dt) {
    NewmarkOptions options;
    options.time_step_s = dt;
    options.tolerance = 1e-13;
    NewmarkIntegrator integrator(model, options);
    IntegratorEnvironment environment;
    environment.drive = false;
    integrator.SetEnvironment(environment);
    VehicleState state;
    FreeFlightState(&state);
    EXPECT_TRUE(integrator.Initialize(&state).ok);
    const int steps = static_cast<int>(std::lround(0.5 / dt));
    for (int k = 0; k < steps; ++k) EXPECT_TRUE(integrator.Step(&state).ok);
    Eigen::Matrix<double, 15, 1> x;  // position, attitude, arm angles
    x << state.q.head<3>(), state.q.segment<3>(3), state.q.segment<6>(6), state.u.segment<3>(3);
    return x;
  };
  const auto reference = run(0.5e-3 / 16.0);
  const double e1 = (run(4e-3) - reference).norm();
  const double e2 = (run(2e-3) - reference).norm();
  const double e3 = (run(1e-3) - reference).norm();
  const double order12 = std::log2(e1 / e2), order23 = std::log2(e2 / e3);
  std::printf("errors %.3g %.3g %.3g, observed orders %.3f %.3f\n", e1, e2, e3, order12, order23);
  EXPECT_NEAR(order12, 2.0, 0.15);
  EXPECT_NEAR(order23, 2.0, 0.15);
}

TEST(Newmark, NonFiniteStateFailsWithAReason) {
  const VehicleModel model(Reference());
  NewmarkIntegrator integrator(model, NewmarkOptions{});
  VehicleState state;
  FreeFlightState(&state);
  state.u[4] = std::numeric_limits<double>::quiet_NaN();
  const Status status = integrator.Initialize(&state);
  EXPECT_FALSE(status.ok);
  EXPECT_NE(status.reason.find("not finite"), std::string::npos) << status.reason;
}

// A state that turns non-finite between steps (NaN or an infinity in a coordinate, a velocity or an
// acceleration) ends the next step with a failed status that says so, and the state is not advanced.
TEST(Newmark, NonFiniteValuesInAStepFailWithAReason) {
  const VehicleModel model(Reference());
  const double values[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity()};
  for (const double value : values) {
    for (int field = 0; field < 3; ++field) {
      for (const int dof : {2, 4, ArmDof(1), WheelDof(5)}) {
        if (field == 0 && dof == 4) continue;  // q's roll, pitch and yaw follow the rotation (the model reads R)
        NewmarkIntegrator integrator(model, NewmarkOptions{});
        VehicleState state;
        FreeFlightState(&state);
        ASSERT_TRUE(integrator.Initialize(&state).ok);
        ASSERT_TRUE(integrator.Step(&state).ok);
        Vector18d& corrupted = field == 0 ? state.q : field == 1 ? state.u : state.a;
        corrupted[dof] = value;
        const double time_before = state.time_s;
        const Status status = integrator.Step(&state);
        EXPECT_FALSE(status.ok) << value << " in field " << field << ", dof " << dof;
        EXPECT_NE(status.reason.find("non-finite"), std::string::npos) << status.reason;
        EXPECT_EQ(state.time_s, time_before);
      }
    }
  }
}

TEST(Newmark, DivergenceEndsTheRun) {
  const VehicleModel model(Reference());
  NewmarkOptions options;
  options.max_speed = 6.0;  // the wheels spin at up to 10 rad/s: "diverged" at once
  NewmarkIntegrator integrator(model, options);
  VehicleState state;
  FreeFlightState(&state);
  ASSERT_TRUE(integrator.Initialize(&state).ok);
  const Status status = integrator.Step(&state);
  EXPECT_FALSE(status.ok);
  EXPECT_NE(status.reason.find("diverged"), std::string::npos) << status.reason;
}

TEST(Newmark, NonConvergenceEndsTheRunAndKeepsTheLastGoodState) {
  const VehicleModel model(Reference());
  NewmarkOptions options;
  options.max_iterations = 1;
  options.tolerance = 1e-300;
  NewmarkIntegrator integrator(model, options);
  VehicleState state;
  FreeFlightState(&state);
  ASSERT_TRUE(integrator.Initialize(&state).ok);
  const Vector18d q_before = state.q;
  const Status status = integrator.Step(&state);
  EXPECT_FALSE(status.ok);
  EXPECT_NE(status.reason.find("did not converge"), std::string::npos) << status.reason;
  EXPECT_EQ(state.q, q_before);
}

TEST(NewmarkOptions, RejectsOutOfRangeValues) {
  NewmarkOptions options;
  options.beta = 0.0;
  std::string why;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_NE(why.find("beta"), std::string::npos);
  options = NewmarkOptions{};
  options.time_step_s = -1e-3;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_NE(why.find("time_step_s"), std::string::npos);
  const VehicleModel model(Reference());
  EXPECT_THROW(NewmarkIntegrator(model, options), std::invalid_argument);
}

}  // namespace
}  // namespace tsa
