// The closed loop on a short course: the vehicle drives it at the speed the arbiter commands, and the run
// reports what happened. In every mode of the paper the chassis keeps within 1.1 times the mode's peak
// limit (the target: no exceedance), and the time over the oracle's is reported; the bookkeeping of the
// run and its determinism are checked.
#include "terrain_speed_arbiter/core/course/course_drive.h"
#include "terrain_speed_arbiter/core/course/course_oracle.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace tsa {
namespace {

const std::string kRoot = TSA_SOURCE_DIR;

std::unique_ptr<Arbiter> LoadArbiter() {
  ArbiterFiles files;
  files.vehicle_file = kRoot + "/config/vehicle_666.yaml";
  files.database_file = kRoot + "/config/accel_db_vehicle_666.yaml";
  files.modes_file = kRoot + "/config/modes.yaml";
  ArbiterLoadResult loaded = Arbiter::Load(files, ArbiterOptions{});
  EXPECT_TRUE(loaded.status.ok && loaded.database.ok) << loaded.status.reason << loaded.database.reason;
  return std::move(loaded.arbiter);
}

#if defined(__SANITIZE_ADDRESS__)
// The sanitizers cost about 15 times a run: the first 100 m only, and one mode.
const char* const kRest = "";
const double kLength_m = 100.0;
const std::vector<std::string> kModes = {"attack"};
#else
const char* const kRest =
    "  - {type: road, name: rough, length_m: 100, turn_deg: 25, class: E, seed: 2}\n"
    "  - {type: road, name: medium, length_m: 100, turn_deg: -25, class: C, seed: 3}\n";
const double kLength_m = 300.0;
const std::vector<std::string> kModes = {"patrol", "driving", "attack", "retreat"};
#endif

// A course file's text with the header, laid out.
CourseLayout CourseFromStretches(const std::string& name, const std::string& stretches) {
  const CourseLoadResult loaded = ParseCourse("format: terrain_speed_arbiter/course\nformat_version: 1\nname: " + name +
                                              "\nds_m: 0.05\ntrack_width_m: 1.6\nstretches:\n" + stretches);
  EXPECT_TRUE(loaded.status.ok) << loaded.status.reason;
  const CourseLayoutResult built = CourseLayout::Build(loaded.course);
  EXPECT_TRUE(built.status.ok) << built.status.reason;
  return built.layout;
}

CourseLayout ShortCourse() {
  return CourseFromStretches("short", std::string("  - {type: road, name: smooth, length_m: 80, class: B, seed: 1}\n"
                                                  "  - {type: bump, name: bump, length_m: 20, height_m: 0.12, bump_length_m: 0.6}\n") +
                                          kRest);
}

TEST(DriveCourse, DrivesTheWholeCourseAndAccountsForItsTime) {
  const std::unique_ptr<Arbiter> arbiter = LoadArbiter();
  ASSERT_NE(arbiter, nullptr);
  const CourseLayout layout = ShortCourse();
  for (const std::string& mode : kModes) {
    const CourseDriveResult run = DriveCourse(layout, *arbiter, mode);
    ASSERT_TRUE(run.status.ok) << mode << ": " << run.status.reason;
    const CourseOracle oracle = ComputeCourseOracle(layout, Simulator(VehicleModel(arbiter->vehicle()), CourseSimulatorOptions()),
                                                    *FindMode(arbiter->modes(), mode));
    std::cout << mode << ": " << run.time_s << " s, mean " << run.mean_speed_mps << " m/s, worst a / limit " << run.worst_ratio
              << ", exceedances " << run.exceedances.size() << ", fallback " << run.fallback_time_s << " s; oracle "
              << oracle.time_s << " s, time / oracle " << run.time_s / oracle.time_s << "\n";
    // The target: the chassis never above 1.1 times the mode's limit.
    EXPECT_TRUE(run.exceedances.empty()) << mode << ": " << run.exceedances.size() << " exceedances, the first at s = "
                                         << run.exceedances.front().start_s_m << " m, " << run.exceedances.front().worst_ratio << " x the limit";
    EXPECT_LE(run.worst_ratio, 1.1) << mode;
    // Every stretch passable at a constant speed; the closed loop no faster than the oracle allows by much
    // (it may vary its speed inside a stretch, the oracle holds one).
    EXPECT_TRUE(std::isfinite(oracle.time_s)) << mode;
    EXPECT_GT(run.time_s / oracle.time_s, 0.9) << mode;
    // The other target: safe without crawling.
    EXPECT_LE(run.time_s / oracle.time_s, 1.25) << mode;
    EXPECT_DOUBLE_EQ(run.distance_m, kLength_m);
    // The reference vehicle states no drive limits: 1 m/s^2 up, and braking twice what the arbiter's envelope assumes.
    EXPECT_EQ(run.max_accel_mps2, 1.0);
    EXPECT_EQ(run.max_decel_mps2, 2.0 * arbiter->options().decision.a_brake_mps2);
    EXPECT_NEAR(run.mean_speed_mps, run.distance_m / run.time_s, 1e-12);
    // The trace covers the run: the front wheels from before the start to past the end, 0.1 s apart, the
    // speed never above the published limit by more than the drive's overshoot.
    ASSERT_FALSE(run.trace.empty());
    EXPECT_LT(run.trace.front().s_m, 0.5);
    EXPECT_GT(run.trace.back().s_m, kLength_m);
    EXPECT_GE(run.trace.back().time_s, run.time_s);
    double time_on_course_s = 0.0;
    for (std::size_t i = 1; i < run.trace.size(); ++i) {
      EXPECT_NEAR(run.trace[i].time_s - run.trace[i - 1].time_s, 0.1, 1e-9);
      if (run.trace[i].s_m > 0.0 && run.trace[i].s_m <= kLength_m) time_on_course_s += 0.1;
      // The command never rises above the limit, rises and falls at most as fast as the drive allows.
      const double before = run.trace[i - 1].command_mps, now = run.trace[i].command_mps;
      EXPECT_LE(now, std::max(before, run.trace[i].limit_mps) + 1e-9);
      EXPECT_LE(now - before, run.max_accel_mps2 * 0.1 + 1e-9);
      EXPECT_GE(now - before, -run.max_decel_mps2 * 0.1 - 1e-9);
    }
    EXPECT_NEAR(time_on_course_s, run.time_s, 0.2);
    // Each exceedance is what it says: above the margin, on the course, in the stretch it names.
    for (const Exceedance& e : run.exceedances) {
      EXPECT_GT(e.worst_ratio, 1.1);
      EXPECT_LE(e.start_s_m, e.end_s_m);
      EXPECT_GT(e.duration_s, 0.0);
      EXPECT_LE(e.duration_s, run.exceedance_time_s + 1e-12);
      EXPECT_EQ(e.stretch, layout.StretchIndexAt(e.start_s_m));
      EXPECT_LE(e.worst_ratio, run.worst_ratio);
    }
    EXPECT_EQ(run.fallback_time_s, 0.0) << mode;  // the ideal sensor: every input fresh and valid
  }
}

#if !defined(__SANITIZE_ADDRESS__)
// With the lidar sensor: the map its scans make, with their noise, rings and shadows, and the same target.
TEST(DriveCourse, WithTheLidarTheChassisKeepsWithinTheLimit) {
  const std::unique_ptr<Arbiter> arbiter = LoadArbiter();
  ASSERT_NE(arbiter, nullptr);
  const CourseLayout layout = ShortCourse();
  CourseDriveOptions options;
  options.sensor = CourseSensor::kLidar;
  for (const std::string mode : {"driving", "attack"}) {
    const CourseDriveResult run = DriveCourse(layout, *arbiter, mode, options);
    ASSERT_TRUE(run.status.ok) << mode << ": " << run.status.reason;
    std::cout << mode << " with the lidar: " << run.time_s << " s, mean " << run.mean_speed_mps << " m/s, worst a / limit "
              << run.worst_ratio << ", exceedances " << run.exceedances.size() << ", fallback " << run.fallback_time_s << " s\n";
    EXPECT_TRUE(run.exceedances.empty()) << mode;
    EXPECT_DOUBLE_EQ(run.distance_m, kLength_m);
  }
}
#endif

TEST(DriveCourse, IsDeterministic) {
  const std::unique_ptr<Arbiter> arbiter = LoadArbiter();
  ASSERT_NE(arbiter, nullptr);
  const CourseLayout layout = ShortCourse();
  const CourseDriveResult first = DriveCourse(layout, *arbiter, "attack");
  const CourseDriveResult second = DriveCourse(layout, *arbiter, "attack");
  ASSERT_TRUE(first.status.ok && second.status.ok);
  EXPECT_EQ(first.time_s, second.time_s);
  EXPECT_EQ(first.worst_ratio, second.worst_ratio);
  EXPECT_EQ(first.exceedances.size(), second.exceedances.size());
  EXPECT_EQ(first.decisions, second.decisions);
}

// A step higher than the vehicle can climb: the arbiter stops the vehicle before it, and the run ends
// there, failed and stopped, naming where and why, instead of waiting out its time limit.
TEST(DriveCourse, AVehicleTheArbiterStopsEndsTheRunSayingWhere) {
  const std::unique_ptr<Arbiter> arbiter = LoadArbiter();
  ASSERT_NE(arbiter, nullptr);
  const CourseLayout wall = CourseFromStretches("wall", "  - {type: road, name: approach, length_m: 30, class: A, seed: 1}\n"
                                                      "  - {type: step, name: wall, length_m: 20, height_m: 0.6, at_m: 5}\n");
  const CourseDriveResult run = DriveCourse(wall, *arbiter, "attack");
  EXPECT_FALSE(run.status.ok);
  EXPECT_TRUE(run.stopped);
  EXPECT_LT(run.stop_s_m, 35.0);  // the front wheels before the step
  EXPECT_GT(run.stop_s_m, 25.0);
  EXPECT_NE(run.status.reason.find("the vehicle stopped at s = "), std::string::npos) << run.status.reason;
  EXPECT_NE(run.status.reason.find("no progress for 10 s at a published limit of 0 m/s"), std::string::npos) << run.status.reason;
  EXPECT_NE(run.status.reason.find("impassable: step up"), std::string::npos) << run.status.reason;
  EXPECT_TRUE(run.exceedances.empty());
}

TEST(DriveCourse, RefusesAnUnknownModeAndBadOptions) {
  const std::unique_ptr<Arbiter> arbiter = LoadArbiter();
  ASSERT_NE(arbiter, nullptr);
  const CourseLayout layout = ShortCourse();
  EXPECT_THROW(DriveCourse(layout, *arbiter, "cruise"), std::invalid_argument);
  CourseDriveOptions options;
  options.decision_period_s = 0.1005;  // not a multiple of the 1 ms step
  EXPECT_THROW(DriveCourse(layout, *arbiter, "attack", options), std::invalid_argument);
  options = CourseDriveOptions{};
  options.max_decel_mps2 = -1.0;
  EXPECT_THROW(DriveCourse(layout, *arbiter, "attack", options), std::invalid_argument);
  options = CourseDriveOptions{};
  options.grid_piece_m = 20.0;  // shorter than the preview
  EXPECT_THROW(DriveCourse(layout, *arbiter, "attack", options), std::invalid_argument);
}

}  // namespace
}  // namespace tsa
