// The course oracle: per stretch, the highest constant speed that keeps a mode's limits on it alone.
#include "terrain_speed_arbiter/core/course/course_oracle.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace tsa {
namespace {

VehicleParams Reference() { return LoadVehicleParams(std::string(TSA_SOURCE_DIR) + "/config/vehicle_666.yaml").params; }

CourseLayout TestCourse() {
  const CourseLoadResult loaded = ParseCourse(
      "format: terrain_speed_arbiter/course\nformat_version: 1\nname: oracle test\nds_m: 0.05\ntrack_width_m: 1.6\n"
      "stretches:\n"
      "  - {type: road, name: smooth, length_m: 60, class: A, seed: 1}\n"
      "  - {type: bump, name: bump, length_m: 20, height_m: 0.15, bump_length_m: 0.6}\n"
      "  - {type: road, name: rough, length_m: 60, turn_deg: 20, class: E, seed: 2}\n");
  EXPECT_TRUE(loaded.status.ok) << loaded.status.reason;
  const CourseLayoutResult built = CourseLayout::Build(loaded.course);
  EXPECT_TRUE(built.status.ok) << built.status.reason;
  return built.layout;
}

OperationMode Mode(double accel_limit_mps2) {
  OperationMode mode;
  mode.name = "test";
  mode.accel_limit_mps2 = accel_limit_mps2;
  mode.speed_cap_mps = 9.0;
  return mode;
}

// The ride index of the stretch's own simulation at a speed, as the oracle makes it.
double IndexAt(const CourseLayout& layout, const Simulator& simulator, std::size_t k, double speed_mps,
               const OperationMode& mode) {
  const StretchSpan& span = layout.spans()[k];
  const TrackProfiles& all = layout.Profiles();
  const auto first = static_cast<std::size_t>(std::round(std::max(0.0, span.s_begin_m - 10.0) / all.ds_m));
  const auto last = static_cast<std::size_t>(std::round(span.s_end_m / all.ds_m));
  TrackProfiles stretch;
  CopySamples(all, first, last, &stretch);
  SimulationWorkspace workspace;
  return RideIndexOfRun(simulator.Run(stretch, speed_mps, &workspace, span.s_begin_m), ModeLimits(mode));
}

TEST(CourseOracle, FindsTheHighestSpeedWithinTheLimitPerStretch) {
  const CourseLayout layout = TestCourse();
  const VehicleModel model(Reference());
  const Simulator simulator(model, SimulatorOptions{});
  const OperationMode mode = Mode(10.0);
  const CourseOracle oracle = ComputeCourseOracle(layout, simulator, mode);
  ASSERT_EQ(oracle.stretches.size(), 3u);
  // The smooth road does not limit the mode; the bump and the rough road do.
  EXPECT_TRUE(oracle.stretches[0].at_top_speed);
  EXPECT_EQ(oracle.stretches[0].speed_mps, 9.0);
  double time_s = 0.0;
  for (std::size_t k = 0; k < 3; ++k) {
    const StretchOracle& answer = oracle.stretches[k];
    ASSERT_TRUE(answer.status.ok) << k << ": " << answer.status.reason;
    EXPECT_LE(answer.ride_index, 1.0);
    EXPECT_NEAR(IndexAt(layout, simulator, k, answer.speed_mps, mode), answer.ride_index, 1e-12) << k;
    time_s += (layout.spans()[k].s_end_m - layout.spans()[k].s_begin_m) / answer.speed_mps;
    if (k == 0) continue;
    EXPECT_FALSE(answer.at_top_speed) << k;
    EXPECT_EQ(answer.binding_criterion, "a_max_mps2");
    EXPECT_GT(answer.speed_mps, 0.5) << k;
    EXPECT_LT(answer.speed_mps, 9.0) << k;
    // Within the tolerance above it the limit breaks, and from there up to the top speed in the scan's
    // steps nothing keeps it: the speed found is the highest, not just one that holds.
    EXPECT_GT(answer.breaking_speed_mps, answer.speed_mps) << k;
    EXPECT_LE(answer.breaking_speed_mps - answer.speed_mps, CourseOracleOptions{}.tolerance_mps) << k;
    EXPECT_GT(IndexAt(layout, simulator, k, answer.breaking_speed_mps, mode), 1.0) << k;
    for (double v = 9.0; v > answer.breaking_speed_mps + 1e-9; v -= CourseOracleOptions{}.speed_step_mps) {
      EXPECT_GT(IndexAt(layout, simulator, k, v, mode), 1.0) << k << " at " << v;
    }
  }
  EXPECT_DOUBLE_EQ(oracle.time_s, time_s);
  // Deterministic.
  const CourseOracle again = ComputeCourseOracle(layout, simulator, mode);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(again.stretches[k].speed_mps, oracle.stretches[k].speed_mps);
}

TEST(CourseOracle, AStretchNoSpeedCanDriveWithinTheLimitIsImpassable) {
  const CourseLayout layout = TestCourse();
  const VehicleModel model(Reference());
  const Simulator simulator(model, SimulatorOptions{});
  CourseOracleOptions options;
  options.min_speed_mps = 2.0;
  options.speed_step_mps = 1.0;
  const CourseOracle oracle = ComputeCourseOracle(layout, simulator, Mode(0.05), options);
  for (const StretchOracle& answer : oracle.stretches) {
    EXPECT_TRUE(answer.impassable);
    EXPECT_EQ(answer.speed_mps, 0.0);
    EXPECT_NE(answer.status.reason.find("no speed from 2 m/s up keeps the limits; at 2 m/s a_max_mps2 <= 0.05 exceeded"),
              std::string::npos)
        << answer.status.reason;
  }
  EXPECT_TRUE(std::isinf(oracle.time_s));
}

TEST(CourseOracle, RefusesInvalidOptions) {
  const CourseLayout layout = TestCourse();
  const VehicleModel model(Reference());
  const Simulator simulator(model, SimulatorOptions{});
  CourseOracleOptions options;
  options.tolerance_mps = 0.5;  // above the step
  EXPECT_THROW(ComputeCourseOracle(layout, simulator, Mode(6.0), options), std::invalid_argument);
  options = CourseOracleOptions{};
  options.lead_in_m = -1.0;
  EXPECT_THROW(ComputeCourseOracle(layout, simulator, Mode(6.0), options), std::invalid_argument);
  OperationMode slow = Mode(6.0);
  slow.speed_cap_mps = 0.1;  // below min_speed_mps
  EXPECT_THROW(ComputeCourseOracle(layout, simulator, slow, CourseOracleOptions{}), std::invalid_argument);
}

}  // namespace
}  // namespace tsa
