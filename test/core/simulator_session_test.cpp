// SimulationSession: the step-by-step run a closed loop drives. At a constant command it is Run; the
// commanded speed may change between steps and the vehicle follows it, down to standing still.
#include "terrain_speed_arbiter/core/dynamics/simulator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "harmonic_road.h"
#include "terrain_speed_arbiter/core/roughness/road_generator.h"
#include "terrain_speed_arbiter/core/roughness/road_psd.h"

namespace tsa {
namespace {

VehicleParams Reference() { return LoadVehicleParams(std::string(TSA_SOURCE_DIR) + "/config/vehicle_666.yaml").params; }

TrackProfiles ClassDRoad(double length_m, std::uint64_t seed) {
  RoadGeneratorOptions options;
  options.length_m = length_m;
  options.ds_m = 0.05;
  return GenerateRandomRoad(RoadPsdModel::Paper(PaperClass('D').average_micro_m3), options, seed);
}

TEST(SimulationSession, AtAConstantCommandItIsRun) {
  const VehicleModel model(Reference());
  const Simulator simulator(model, SimulatorOptions{});
  const TrackProfiles road = ClassDRoad(40.0, 7);
  SimulationWorkspace run_workspace, session_workspace;
  const SimulationResult run = simulator.Run(road, 5.0, &run_workspace);
  ASSERT_TRUE(run.status.ok) << run.status.reason;
  SimulationSession session(simulator, road, 5.0, &session_workspace);
  ASSERT_TRUE(session.running());
  double peak_mps2 = 0.0;
  while (session.Step(5.0)) {
    if (session.measuring()) peak_mps2 = std::max(peak_mps2, std::abs(session.vertical_accel_mps2()));
  }
  const SimulationResult stepped = session.Result();
  ASSERT_TRUE(stepped.status.ok) << stepped.status.reason;
  EXPECT_EQ(stepped.steps, run.steps);
  EXPECT_EQ(stepped.a_max_mps2, run.a_max_mps2);
  for (const RideCriterion c : AllRideCriteria()) EXPECT_EQ(stepped.criteria.Get(c), run.criteria.Get(c)) << CriterionKey(c);
  EXPECT_EQ(stepped.mean_speed_mps, run.mean_speed_mps);
  EXPECT_EQ(stepped.sim_time_s, run.sim_time_s);
  EXPECT_NEAR(peak_mps2, run.a_max_mps2, 1e-12);
  EXPECT_FALSE(session.Step(5.0));  // ended: further steps do nothing
}

TEST(SimulationSession, TheVehicleFollowsACommandThatChanges) {
  const VehicleModel model(Reference());
  const Simulator simulator(model, SimulatorOptions{});
  const TrackProfiles flat = testing_roads::FlatRoad(200.0, 0.05);
  SimulationWorkspace workspace;
  SimulationSession session(simulator, flat, 6.0, &workspace);
  const double dt = simulator.options().newmark.time_step_s;
  // 6 m/s for 5 s, then a ramp down to 2 m/s at 1 m/s^2, held for 8 s.
  double command = 6.0;
  for (int k = 0; k < static_cast<int>(17.0 / dt) && session.running(); ++k) {
    const double t = k * dt;
    command = t < 5.0 ? 6.0 : std::max(2.0, 6.0 - (t - 5.0));
    ASSERT_TRUE(session.Step(command)) << session.Result().status.reason;
    if (std::abs(t - 4.9) < 0.5 * dt) EXPECT_NEAR(session.state().VelocityW().x(), 6.0, 0.05);
  }
  EXPECT_NEAR(session.state().VelocityW().x(), 2.0, 0.05);
  const double s_before = session.front_wheel_s_m();
  // Standing still: a command of 0 stops the vehicle, and the run does not end.
  for (int k = 0; k < static_cast<int>(6.0 / dt); ++k) ASSERT_TRUE(session.Step(std::max(0.0, 2.0 - k * dt)));
  const double s_stopped = session.front_wheel_s_m();
  EXPECT_LT(std::abs(session.state().VelocityW().x()), 0.05);
  for (int k = 0; k < static_cast<int>(2.0 / dt); ++k) ASSERT_TRUE(session.Step(0.0));
  EXPECT_LT(std::abs(session.front_wheel_s_m() - s_stopped), 0.05);
  EXPECT_GT(s_stopped, s_before);
  EXPECT_TRUE(session.running());
  session.Abort("stood still: the caller's own time limit");
  const SimulationResult result = session.Result();
  EXPECT_FALSE(result.status.ok);
  EXPECT_EQ(result.status.reason, "stood still: the caller's own time limit");
}

TEST(SimulationSession, RefusesWhatRunRefuses) {
  const VehicleModel model(Reference());
  const Simulator simulator(model, SimulatorOptions{});
  SimulationWorkspace workspace;
  TrackProfiles road = ClassDRoad(40.0, 3);
  EXPECT_THROW(SimulationSession(simulator, road, 0.0, &workspace), std::invalid_argument);
  EXPECT_THROW(SimulationSession(simulator, road, 99.0, &workspace), std::invalid_argument);
  road.z_left_m[100] = std::nan("");
  SimulationSession holed(simulator, road, 4.0, &workspace);
  EXPECT_FALSE(holed.running());
  EXPECT_FALSE(holed.Step(4.0));
  EXPECT_NE(holed.Result().status.reason.find("unknown (NaN)"), std::string::npos);
  SimulationSession session(simulator, ClassDRoad(40.0, 3), 4.0, &workspace);
  EXPECT_THROW(session.Step(-1.0), std::invalid_argument);
  EXPECT_THROW(session.Step(std::nan("")), std::invalid_argument);
  EXPECT_THROW(session.Step(model.params().speed_limit_mps + 1.0), std::invalid_argument);
  EXPECT_TRUE(session.running());
}

}  // namespace
}  // namespace tsa
