#include "terrain_speed_arbiter/core/dynamics/simulator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <iostream>
#include <limits>
#include <vector>

#include <Eigen/Dense>

#include "harmonic_road.h"
#include "terrain_speed_arbiter/core/common/units.h"
#include "terrain_speed_arbiter/core/database/standard_build.h"
#include "terrain_speed_arbiter/core/roughness/road_generator.h"

namespace tsa {
namespace {

VehicleParams Reference() { return LoadVehicleParams(std::string(TSA_SOURCE_DIR) + "/config/vehicle_666.yaml").params; }

TrackGround FlatGround(const TrackProfiles& flat, double x_start) {
  return TrackGround{x_start, flat.ds_m, flat.z_left_m.data(), flat.z_right_m.data(), static_cast<int>(flat.size())};
}

// h - Q at a state (zero at an equilibrium with zero accelerations).
Vector18d Imbalance(const VehicleModel& model, const TrackGround& ground, const VehicleState& s) {
  VehicleKinematics kin;
  model.ComputeKinematics(s.q, &kin);
  ArrowheadMatrix m;
  Vector18d h, q_applied;
  model.MassAndBias(kin, s.u, &m, &h);
  AppliedForceInputs inputs;
  inputs.ground = &ground;
  model.AppliedForces(kin, s.u, inputs, &q_applied, nullptr);
  return h - q_applied;
}

TEST(StaticEquilibrium, ReferenceVehicleRestsInExactEquilibrium) {
  const VehicleModel model(Reference());
  const TrackProfiles flat = testing_roads::FlatRoad(20.0, 0.05);
  const TrackGround ground = FlatGround(flat, -10.0);
  VehicleState state;
  ASSERT_TRUE(SolveStaticEquilibrium(model, ground, 0.0, 0.0, &state).ok);
  const double weight = model.total_mass_kg() * model.params().gravity_mps2;
  EXPECT_LT(Imbalance(model, ground, state).cwiseAbs().maxCoeff(), 1e-6 * weight);
  // The tyres carry the weight, each an equal share: the mean wheel x lies under the vehicle's centre of mass.
  std::array<WheelContact, kNumWheels> contacts;
  VehicleKinematics kin;
  model.ComputeKinematics(state.q, &kin);
  Vector18d q_applied;
  AppliedForceInputs inputs;
  inputs.ground = &ground;
  model.AppliedForces(kin, state.u, inputs, &q_applied, &contacts);
  double load = 0.0;
  for (const WheelContact& c : contacts) {
    EXPECT_TRUE(c.in_contact);
    EXPECT_NEAR(c.normal_force_n, weight / kNumWheels, 0.01 * weight / kNumWheels);
    load += c.normal_force_n;
  }
  EXPECT_NEAR(load, weight, 1e-6 * weight);
  EXPECT_NEAR(state.q[3], 0.0, 1e-12);  // symmetric left/right: no roll
}

TEST(StaticEquilibrium, ReferenceVehicleRestsAtItsStatedFigures) {
  // The vehicle file's rest figures: CoM 0.7931 m above the ground, level, arms at their nominal angle,
  // springs 3205.0 N, tyre loads 2696.8 N.
  const RestResult rest = SolveRestOnFlatGround(VehicleModel(Reference()));
  ASSERT_TRUE(rest.status.ok) << rest.status.reason;
  EXPECT_NEAR(rest.com_height_m, 0.7931, 1e-3);
  EXPECT_LE(std::abs(RadToDeg(rest.pitch_rad)), 0.1);
  EXPECT_LE(std::abs(RadToDeg(rest.roll_rad)), 0.1);
  for (int i = 0; i < kNumWheels; ++i) {
    EXPECT_NEAR(RadToDeg(rest.arm_angle_rad[i]), 0.0, 0.1) << kWheelNames[i];
    EXPECT_NEAR(rest.tyre_load_n[i], 2696.8, 0.01 * 2696.8) << kWheelNames[i];
    EXPECT_NEAR(rest.spring_compression_force_n[i], 3205.0, 0.01 * 3205.0) << kWheelNames[i];
  }
  EXPECT_LT(rest.residual, 1e-6 * 2696.8 * kNumWheels);
}

TEST(StaticEquilibrium, RestRefusesAWheelOffTheGroundAndAnUnstableVehicle) {
  // One arm's pivot 0.3 m higher than the others: its wheel hangs in the air, the other five carry the vehicle.
  VehicleParams raised = Reference();
  raised.pivot_m[0].z() += 0.3;
  const RestResult hanging = SolveRestOnFlatGround(VehicleModel(raised));
  EXPECT_FALSE(hanging.status.ok);
  EXPECT_NE(hanging.status.reason.find("front_left"), std::string::npos) << hanging.status.reason;
  EXPECT_NE(hanging.status.reason.find("off the ground"), std::string::npos) << hanging.status.reason;
  // A track of 0.1 m under a centre of mass 0.8 m high: level is an equilibrium, but it falls over in roll.
  VehicleParams narrow = Reference();
  for (auto& pivot : narrow.pivot_m) pivot.y() = pivot.y() > 0.0 ? 0.05 : -0.05;
  const RestResult tipping = SolveRestOnFlatGround(VehicleModel(narrow));
  EXPECT_FALSE(tipping.status.ok);
  EXPECT_NE(tipping.status.reason.find("unstable"), std::string::npos) << tipping.status.reason;
  // Springs too soft to hold the chassis off the ground within any reasonable arm travel.
  VehicleParams soft = Reference();
  soft.spring_stiffness_npm = 10.0;
  const RestResult sagging = SolveRestOnFlatGround(VehicleModel(soft));
  EXPECT_FALSE(sagging.status.ok) << "com " << sagging.com_height_m;
  std::cout << "raised pivot: " << hanging.status.reason << "\nnarrow track: " << tipping.status.reason
            << "\nsoft springs: " << sagging.status.reason << "\n";
}

TEST(Simulator, StaysInEquilibriumOnFlatGroundAndHoldsItsSpeed) {
  const VehicleModel model(Reference());
  const Simulator simulator(model, SimulatorOptions{});
  SimulationWorkspace workspace;
  const SimulationResult result = simulator.Run(testing_roads::FlatRoad(30.0, 0.05), 5.0, &workspace);
  ASSERT_TRUE(result.status.ok) << result.status.reason;
  EXPECT_LT(result.a_max_mps2, 1e-3);
  EXPECT_NEAR(result.mean_speed_mps, 5.0, 1e-3);
  EXPECT_DOUBLE_EQ(result.contact_loss_fraction, 0.0);
  EXPECT_GT(result.sim_time_s, 30.0 / 5.0);
}

// The commanded speed is the chassis speed over the ground: on the database's own class F roads (its
// generator and recipe, 100 m) the mean speed over the measured run is within 1.5 % of the command at
// every speed of the paper's grid, and no wheel spins beyond the outer loop's bounded reference.
TEST(Simulator, HoldsTheCommandedChassisSpeedOnClassFRoads) {
  const VehicleModel model(Reference());
  const StandardBuildSettings settings;
  const Simulator simulator(model, settings.simulator);
  const RoadForSeed road_for_seed = StandardRoadForSeed(settings);
  SimulationWorkspace workspace;
  const double radius = model.params().wheel_radius_m;
  const double bound = 1.0 + settings.simulator.speed_control.max_correction_fraction;
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    const TrackProfiles road = road_for_seed(4096.0, seed);
    for (const double speed_mps : {1.0, 3.0, 5.0, 7.0, 9.0}) {
      const SimulationResult run = simulator.Run(road, speed_mps, &workspace);
      ASSERT_TRUE(run.status.ok) << "seed " << seed << " at " << speed_mps << " m/s: " << run.status.reason;
      EXPECT_NEAR(run.mean_speed_mps, speed_mps, 0.015 * speed_mps) << "seed " << seed;
      EXPECT_LE(run.max_wheel_rate_radps, bound * speed_mps / radius) << "seed " << seed << " at " << speed_mps;
      std::cout << "seed " << seed << " " << speed_mps << " m/s: mean " << run.mean_speed_mps << " m/s, contact loss "
                << run.contact_loss_fraction << ", max wheel rate " << run.max_wheel_rate_radps * radius / speed_mps
                << " V/r\n";
    }
  }
}

// Without the outer loop (the wheels' rate held at V / r) the vehicle runs faster than commanded on the
// same roads: the effect the outer loop removes.
TEST(Simulator, WheelRateLoopAloneOverrunsTheCommandOnClassFRoads) {
  const VehicleModel model(Reference());
  StandardBuildSettings settings;
  const RoadForSeed road_for_seed = StandardRoadForSeed(settings);
  settings.simulator.speed_control.kp = 0.0;
  settings.simulator.speed_control.ki_per_s = 0.0;
  const Simulator simulator(model, settings.simulator);
  SimulationWorkspace workspace;
  const SimulationResult run = simulator.Run(road_for_seed(4096.0, 1), 9.0, &workspace);
  ASSERT_TRUE(run.status.ok) << run.status.reason;
  EXPECT_GT(run.mean_speed_mps, 1.02 * 9.0);
}

TEST(Simulator, HoldsTheCommandedSpeedOnFlatGroundAtEverySpeed) {
  const VehicleModel model(Reference());
  const Simulator simulator(model, SimulatorOptions{});
  SimulationWorkspace workspace;
  for (const double speed_mps : {1.0, 3.0, 5.0, 7.0, 9.0}) {
    const SimulationResult run = simulator.Run(testing_roads::FlatRoad(30.0, 0.05), speed_mps, &workspace);
    ASSERT_TRUE(run.status.ok) << run.status.reason;
    EXPECT_NEAR(run.mean_speed_mps, speed_mps, 0.001 * speed_mps);
  }
}

TEST(Simulator, SymmetricInputGivesNoRollOrYaw) {
  const VehicleModel model(Reference());
  SimulatorOptions options;
  options.record_trace = true;
  const Simulator simulator(model, options);
  TrackProfiles road = testing_roads::HarmonicRoad(1024.0, 30.0, 0.05, 5);
  road.z_right_m = road.z_left_m;
  SimulationWorkspace workspace;
  const SimulationResult result = simulator.Run(road, 7.0, &workspace);
  ASSERT_TRUE(result.status.ok) << result.status.reason;
  EXPECT_GT(result.a_max_mps2, 1.0);  // the road does shake the vehicle
  EXPECT_GT(result.max_pitch_rad, 0.01);
  EXPECT_LT(result.max_roll_rad, 1e-9);
  EXPECT_LT(std::abs(workspace.state.q[5]), 1e-9);  // yaw
  EXPECT_LT(std::abs(workspace.state.q[1]), 1e-9);  // lateral drift
  ASSERT_FALSE(result.trace.empty());
  EXPECT_NEAR(result.trace.back().time_s, result.sim_time_s, 1e-12);
}

TEST(Simulator, MaxAccelerationAt1msMatches0point1msOnAnFGradeRoad) {
  const VehicleModel model(Reference());
  const TrackProfiles road = testing_roads::HarmonicRoad(4096.0, 40.0, 0.05, 11);
  SimulationWorkspace workspace;
  SimulatorOptions coarse_options, fine_options;
  coarse_options.newmark.time_step_s = 1e-3;
  fine_options.newmark.time_step_s = 1e-4;
  const SimulationResult coarse = Simulator(model, coarse_options).Run(road, 9.0, &workspace);
  const SimulationResult fine = Simulator(model, fine_options).Run(road, 9.0, &workspace);
  ASSERT_TRUE(coarse.status.ok) << coarse.status.reason;
  ASSERT_TRUE(fine.status.ok) << fine.status.reason;
  std::printf("a_max at 1 ms %.4f, at 0.1 ms %.4f m/s^2 (a_rms %.4f, %.4f)\n", coarse.a_max_mps2, fine.a_max_mps2,
              coarse.a_rms_mps2, fine.a_rms_mps2);
  EXPECT_GT(fine.a_max_mps2, 5.0);
  EXPECT_NEAR(coarse.a_max_mps2, fine.a_max_mps2, 0.03 * fine.a_max_mps2);
}

// First-order form x = [q, u] of the equations without drive: dx/dt = [qdot(q, u), M^-1 (Q - h)].
Eigen::Matrix<double, 36, 1> StateDerivative(const VehicleModel& model, const TrackGround& ground,
                                             const Eigen::Matrix<double, 36, 1>& x) {
  const Vector18d q = x.head<18>(), u = x.tail<18>();
  VehicleKinematics kin;
  model.ComputeKinematics(q, &kin);
  ArrowheadMatrix m;
  Vector18d h, applied;
  model.MassAndBias(kin, u, &m, &h);
  AppliedForceInputs inputs;
  inputs.ground = &ground;
  model.AppliedForces(kin, u, inputs, &applied, nullptr);
  ArrowheadSolver solver;
  EXPECT_TRUE(solver.Factorize(m));
  Vector18d u_dot;
  solver.Solve(applied - h, &u_dot);
  Eigen::Matrix<double, 36, 1> dx;
  dx.head<3>() = kin.rotation * u.head<3>();
  const double roll = q[3], pitch = q[4];
  const Eigen::Vector3d w = u.segment<3>(3);
  const double a = w.y() * std::sin(roll) + w.z() * std::cos(roll);  // Euler-angle rates of R = Rz Ry Rx
  dx[3] = w.x() + a * std::tan(pitch);
  dx[4] = w.y() * std::cos(roll) - w.z() * std::sin(roll);
  dx[5] = a / std::cos(pitch);
  dx.segment<12>(6) = u.tail<12>();
  dx.tail<18>() = u_dot;
  return dx;
}

TEST(Simulator, BounceFrequencyMatchesTheLinearisedEigenAnalysis) {
  const VehicleModel model(Reference());
  const TrackProfiles flat = testing_roads::FlatRoad(200.0, 0.05);
  const TrackGround ground = FlatGround(flat, -20.0);
  const double speed = 5.0;
  VehicleState equilibrium;
  ASSERT_TRUE(SolveStaticEquilibrium(model, ground, 0.0, speed, &equilibrium).ok);
  Eigen::Matrix<double, 36, 1> x0;
  x0 << equilibrium.q, equilibrium.u;

  // Linearise by central differences and find the bounce mode: the oscillatory mode whose shape moves
  // the chassis height most against its other displacements.
  Eigen::Matrix<double, 36, 36> a;
  for (int j = 0; j < 36; ++j) {
    const double h = 1e-6;
    Eigen::Matrix<double, 36, 1> xp = x0, xm = x0;
    xp[j] += h;
    xm[j] -= h;
    a.col(j) = (StateDerivative(model, ground, xp) - StateDerivative(model, ground, xm)) / (2.0 * h);
  }
  const Eigen::EigenSolver<Eigen::Matrix<double, 36, 36>> eigen(a);
  int bounce = -1;
  double best = 0.0;
  for (int k = 0; k < 36; ++k) {
    const std::complex<double> lambda = eigen.eigenvalues()[k];
    if (lambda.imag() <= 1e-3) continue;
    const auto v = eigen.eigenvectors().col(k);
    const double others = std::abs(v[3]) + std::abs(v[4]) + v.segment<6>(6).cwiseAbs().sum();
    const double share = std::abs(v[2]) / (others + 1e-300);
    if (share > best) {
      best = share;
      bounce = k;
    }
  }
  ASSERT_GE(bounce, 0);
  const std::complex<double> lambda = eigen.eigenvalues()[bounce];
  const double f_linear = lambda.imag() / (2.0 * kPi);
  const double zeta = -lambda.real() / std::abs(lambda);
  std::printf("bounce mode: %.4f Hz, damping ratio %.3f\n", f_linear, zeta);
  EXPECT_GT(f_linear, 0.5);
  EXPECT_LT(f_linear, 5.0);

  // Free decay from the equilibrium displaced along the mode's real part, 5 mm of chassis height.
  const Eigen::Matrix<std::complex<double>, 36, 1> v = eigen.eigenvectors().col(bounce);
  const std::complex<double> c = 0.005 / v[2];
  Eigen::Matrix<double, 36, 1> start;
  for (int j = 0; j < 36; ++j) start[j] = x0[j] + (c * v[j]).real();
  VehicleState state;
  state.Set(start.head<18>(), start.tail<18>());
  NewmarkOptions options;
  NewmarkIntegrator integrator(model, options);
  IntegratorEnvironment environment;
  environment.ground = &ground;
  environment.drive = false;
  integrator.SetEnvironment(environment);
  ASSERT_TRUE(integrator.Initialize(&state).ok);
  std::vector<double> crossings;
  double previous = state.q[2] - x0[2], previous_t = 0.0;
  while (state.time_s < 4.0 && crossings.size() < 5) {
    ASSERT_TRUE(integrator.Step(&state).ok);
    const double dz = state.q[2] - x0[2];
    if ((dz > 0.0) != (previous > 0.0)) {
      crossings.push_back(previous_t + (state.time_s - previous_t) * previous / (previous - dz));
    }
    previous = dz;
    previous_t = state.time_s;
  }
  ASSERT_GE(crossings.size(), 4u);
  const double half_period = (crossings.back() - crossings.front()) / (crossings.size() - 1);
  const double f_simulated = 1.0 / (2.0 * half_period);
  std::printf("simulated free decay: %.4f Hz from %zu zero crossings\n", f_simulated, crossings.size());
  EXPECT_NEAR(f_simulated, f_linear, 0.02 * f_linear);
}

// Every accepted step solves the equations of motion: the acceleration error M^-1 r left by the Newton
// iterations stays within a small multiple of the tolerance, on a class G road at 1 m/s where the wheels
// cross the kinks of the friction curve and the iterations cycle unless damped. (An earlier version
// accepted the first iterate after a Newton-matrix rebuild unchecked: errors of 1e3 rad/s^2 there.)
TEST(Simulator, EveryAcceptedStepSolvesTheEquationsOnAVeryRoughRoad) {
  const VehicleModel model(Reference());
  RoadGeneratorOptions road_options;
  road_options.length_m = 25.0;
  road_options.s_start_m = 0.0;
  TrackProfiles road = GenerateRandomRoad(RoadPsdModel::Paper(29193.0), road_options, 5);
  // A flat run-in of 10 m before the road, at the road's first heights.
  const int lead = 200;
  std::vector<double> z_left(lead, road.z_left_m.front()), z_right(lead, road.z_right_m.front());
  z_left.insert(z_left.end(), road.z_left_m.begin(), road.z_left_m.end());
  z_right.insert(z_right.end(), road.z_right_m.begin(), road.z_right_m.end());
  const TrackGround ground{-lead * road.ds_m, road.ds_m, z_left.data(), z_right.data(), static_cast<int>(z_left.size())};
  const double speed_mps = 1.0;
  VehicleState state;
  ASSERT_TRUE(SolveStaticEquilibrium(model, ground, -6.0, speed_mps, &state).ok);
  NewmarkOptions options;
  NewmarkIntegrator integrator(model, options);
  IntegratorEnvironment environment;
  environment.ground = &ground;
  environment.speed_target_mps = speed_mps;
  integrator.SetEnvironment(environment);
  ASSERT_TRUE(integrator.Initialize(&state).ok);
  double worst_ratio = 0.0;
  long damped_or_refreshed_steps = 0;
  while (state.q[0] < 22.0) {
    const Status step = integrator.Step(&state);
    ASSERT_TRUE(step.ok) << step.reason;
    if (integrator.last_iterations() > 2) ++damped_or_refreshed_steps;
    Vector18d residual;
    integrator.EquationResidual(state, &residual);
    VehicleKinematics kin;
    model.ComputeKinematics(state.q, state.rotation, &kin);
    ArrowheadMatrix mass;
    Vector18d bias;
    model.MassAndBias(kin, state.u, &mass, &bias);
    ArrowheadSolver solver;
    ASSERT_TRUE(solver.Factorize(mass));
    Vector18d accel_error;
    solver.Solve(residual, &accel_error);
    const double allowed = options.tolerance * (1.0 + state.a.cwiseAbs().maxCoeff());
    worst_ratio = std::max(worst_ratio, accel_error.cwiseAbs().maxCoeff() / allowed);
  }
  EXPECT_GT(damped_or_refreshed_steps, 0);  // the road does exercise the hard steps
  // The estimate behind the convergence test assumes linear contraction, which a kink can fool by about an
  // order of magnitude (17x measured here); accepting unconverged iterates gives thousands.
  EXPECT_LT(worst_ratio, 50.0);
  RecordProperty("worst_error_over_tolerance", std::to_string(worst_ratio));
  std::cout << "worst Newton error / tolerance: " << worst_ratio << ", hard steps: " << damped_or_refreshed_steps << "\n";
}

TEST(Simulator, BadInputGivesAClearErrorOrAFailedStatus) {
  const VehicleModel model(Reference());
  const Simulator simulator(model, SimulatorOptions{});
  SimulationWorkspace workspace;
  const TrackProfiles road = testing_roads::FlatRoad(30.0, 0.05);
  EXPECT_THROW(simulator.Run(road, 0.0, &workspace), std::invalid_argument);
  EXPECT_THROW(simulator.Run(road, -1.0, &workspace), std::invalid_argument);
  EXPECT_THROW(simulator.Run(road, 9.5, &workspace), std::invalid_argument);
  EXPECT_THROW(simulator.Run(road, std::numeric_limits<double>::quiet_NaN(), &workspace), std::invalid_argument);

  const SimulationResult short_result = simulator.Run(testing_roads::FlatRoad(3.0, 0.05), 5.0, &workspace);
  EXPECT_FALSE(short_result.status.ok);
  EXPECT_NE(short_result.status.reason.find("shorter than the run-in"), std::string::npos) << short_result.status.reason;

  TrackProfiles holes = road;
  holes.z_right_m[100] = std::numeric_limits<double>::quiet_NaN();
  const SimulationResult nan_result = simulator.Run(holes, 5.0, &workspace);
  EXPECT_FALSE(nan_result.status.ok);
  EXPECT_NE(nan_result.status.reason.find("NaN"), std::string::npos) << nan_result.status.reason;

  TrackProfiles broken = road;
  broken.z_left_m.pop_back();
  EXPECT_FALSE(simulator.Run(broken, 5.0, &workspace).status.ok);

  SimulatorOptions bad;
  bad.newmark.time_step_s = 0.0;
  EXPECT_THROW(Simulator(model, bad), std::invalid_argument);
  bad = SimulatorOptions{};
  bad.run_in_length_m = 0.1;  // less than the wheel radius
  EXPECT_THROW(Simulator(model, bad), std::invalid_argument);
}

TEST(Simulator, ReusesItsWorkspaceWithIdenticalResults) {
  const VehicleModel model(Reference());
  const Simulator simulator(model, SimulatorOptions{});
  SimulationWorkspace workspace;
  const TrackProfiles road = testing_roads::HarmonicRoad(256.0, 20.0, 0.05, 3);
  const SimulationResult first = simulator.Run(road, 4.0, &workspace);
  simulator.Run(testing_roads::FlatRoad(25.0, 0.1), 8.0, &workspace);
  const SimulationResult again = simulator.Run(road, 4.0, &workspace);
  ASSERT_TRUE(first.status.ok) << first.status.reason;
  EXPECT_EQ(first.a_max_mps2, again.a_max_mps2);
  EXPECT_EQ(first.steps, again.steps);
}

}  // namespace
}  // namespace tsa
