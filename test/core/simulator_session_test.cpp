// SimulationSession: the step-by-step run a closed loop drives. At a constant command it is Run; the
// commanded speed may change between steps and the vehicle follows it, down to standing still.
#include "terrain_speed_arbiter/core/dynamics/simulator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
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

// Over a long uneven road an unsteered vehicle turns away from its course: the left and right tracks
// differ, and so do the wheels' grips. The heading hold's skid steering keeps it on the x axis.
TEST(SimulationSession, TheHeadingHoldKeepsTheVehicleOnItsCourse) {
  const VehicleModel model(Reference());
  RoadGeneratorOptions options;
  options.length_m = 600.0;
  options.ds_m = 0.05;
  TrackProfiles road = GenerateRandomRoad(RoadPsdModel::Paper(PaperClass('F').average_micro_m3), options, 11);
  for (std::size_t i = 0; i < road.size(); ++i) road.z_right_m[i] -= 0.15 * std::min(1.0, road.s_m(i) / 20.0);  // a cross slope
  const auto drive = [&](bool hold, double* worst_yaw_rad, double* worst_y_m) {
    SimulatorOptions simulator_options;
    simulator_options.heading_hold.enabled = hold;
    const Simulator simulator(model, simulator_options);
    SimulationWorkspace workspace;
    SimulationSession session(simulator, road, 3.0, &workspace);
    *worst_yaw_rad = *worst_y_m = 0.0;
    while (session.Step(3.0) && session.front_wheel_s_m() < 500.0) {
      const Eigen::Matrix3d& rotation = session.state().rotation;
      *worst_yaw_rad = std::max(*worst_yaw_rad, std::abs(std::atan2(rotation(1, 0), rotation(0, 0))));
      *worst_y_m = std::max(*worst_y_m, std::abs(session.state().q[1]));
    }
    return session.front_wheel_s_m();
  };
  double free_yaw_rad = 0.0, free_y_m = 0.0, held_yaw_rad = 0.0, held_y_m = 0.0;
  drive(false, &free_yaw_rad, &free_y_m);
  EXPECT_GE(drive(true, &held_yaw_rad, &held_y_m), 500.0);
  std::cout << "over 500 m of class F with a 0.15 m cross level: |yaw| up to " << free_yaw_rad << " rad, |y| up to " << free_y_m
            << " m unsteered; " << held_yaw_rad << " rad, " << held_y_m << " m with the heading hold\n";
  EXPECT_GT(free_yaw_rad, 0.2);
  EXPECT_LT(held_yaw_rad, 0.05);
  EXPECT_LT(held_y_m, 0.3);
}

TEST(HeadingHold, RefusesBadGains) {
  HeadingHold hold;
  std::string why;
  EXPECT_TRUE(hold.IsValid(&why)) << why;
  hold.max_differential_fraction = 1.0;
  EXPECT_FALSE(hold.IsValid(&why));
  EXPECT_NE(why.find("max_differential_fraction"), std::string::npos) << why;
  hold = HeadingHold{};
  hold.yaw_gain_per_s = -1.0;
  EXPECT_FALSE(hold.IsValid(&why));
  EXPECT_NE(why.find("yaw_gain_per_s"), std::string::npos) << why;
  SimulatorOptions options;
  options.heading_hold.lateral_gain_rad_per_m = std::nan("");
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_NE(why.find("heading_hold.lateral_gain_rad_per_m"), std::string::npos) << why;
}

}  // namespace
}  // namespace tsa
