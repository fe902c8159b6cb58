#include "terrain_speed_arbiter/core/decision/speed_profile.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tsa {
namespace {

TrackProfiles FlatProfiles(double length_m, double ds_m) {
  TrackProfiles profiles;
  profiles.ds_m = ds_m;
  const std::size_t n = static_cast<std::size_t>(std::llround(length_m / ds_m)) + 1;
  profiles.z_left_m.assign(n, 0.0);
  profiles.z_right_m.assign(n, 0.0);
  return profiles;
}

TEST(SplitIntoWindows, OverlappingWindowsCoverThePreview) {
  const auto windows = SplitIntoWindows(FlatProfiles(30.0, 0.05), {10.0, 5.0});
  ASSERT_EQ(windows.size(), 5u);  // starts 0, 5, 10, 15, 20; the last ends at 30
  EXPECT_NEAR(windows[0].s_end_m, 10.0, 1e-9);
  EXPECT_NEAR(windows[1].s_start_m, 5.0, 1e-9);
  EXPECT_NEAR(windows.back().s_end_m, 30.0, 1e-9);
  EXPECT_EQ(windows.back().first_sample + windows.back().sample_count, 601u);
}

TEST(SplitIntoWindows, AShortRemainderJoinsThePreviousWindow) {
  const auto windows = SplitIntoWindows(FlatProfiles(12.0, 0.1), {10.0, 10.0});
  ASSERT_EQ(windows.size(), 1u);
  EXPECT_NEAR(windows[0].s_end_m, 12.0, 1e-9);
  EXPECT_TRUE(SplitIntoWindows(FlatProfiles(0.0, 0.1), {}).empty());
  EXPECT_THROW(SplitIntoWindows(FlatProfiles(10.0, 0.1), {10.0, 11.0}), std::invalid_argument);
}

TEST(BrakingEnvelope, SlowsDownBeforeASlowWindowAtTheBrakingDeceleration) {
  WindowSpeeds windows;
  windows.s_start_m = {0.0, 20.0};
  windows.s_end_m = {20.0, 30.0};
  windows.speed_mps = {9.0, 2.0};
  const double a_brake = 2.0;
  const SpeedProfile profile = BrakingEnvelope(windows, a_brake, 0.5);
  for (std::size_t i = 0; i < profile.s_m.size(); ++i) {
    const double s = profile.s_m[i];
    const double expected = s >= 20.0 ? 2.0 : std::min(9.0, std::sqrt(4.0 + 2.0 * a_brake * (20.0 - s)));
    EXPECT_NEAR(profile.speed_mps[i], expected, 1e-12) << "s = " << s;
  }
  // Physical check: from any point, braking at a_brake reaches the slow window at or below its speed.
  for (std::size_t i = 0; i < profile.s_m.size(); ++i) {
    const double v = profile.speed_mps[i], distance = 20.0 - profile.s_m[i];
    if (distance > 0) EXPECT_LE(v * v - 2.0 * a_brake * distance, 4.0 + 1e-9);
  }
  EXPECT_NEAR(SpeedAt(profile, 0.0), std::min(9.0, std::sqrt(4.0 + 80.0)), 1e-12);
  EXPECT_NEAR(SpeedAt(profile, 25.0), 2.0, 1e-12);
}

TEST(BrakingEnvelope, WindowsBehindDoNotConstrainAndOverlapTakesTheMinimum) {
  WindowSpeeds windows;
  windows.s_start_m = {0.0, 5.0, 10.0};
  windows.s_end_m = {10.0, 15.0, 20.0};
  windows.speed_mps = {1.0, 6.0, 8.0};
  const SpeedProfile profile = BrakingEnvelope(windows, 3.0, 1.0);
  EXPECT_NEAR(SpeedAt(profile, 7.0), 1.0, 1e-12);   // inside windows 0 and 1: the slower
  EXPECT_NEAR(SpeedAt(profile, 12.0), 6.0, 1e-12);  // window 0 is behind
  EXPECT_NEAR(SpeedAt(profile, 18.0), 8.0, 1e-12);
}

TEST(BrakingEnvelope, ZeroSpeedAheadMeansStopBeforeIt) {
  WindowSpeeds windows;
  windows.s_start_m = {0.0, 8.0};
  windows.s_end_m = {8.0, 18.0};
  windows.speed_mps = {9.0, 0.0};
  const SpeedProfile profile = BrakingEnvelope(windows, 2.0, 0.25);
  EXPECT_NEAR(SpeedAt(profile, 0.0), std::sqrt(2.0 * 2.0 * 8.0), 1e-12);
  EXPECT_NEAR(SpeedAt(profile, 8.0), 0.0, 1e-12);
}

TEST(BrakingEnvelope, RejectsInvalidInput) {
  WindowSpeeds windows;
  windows.s_start_m = {0.0};
  windows.s_end_m = {10.0};
  windows.speed_mps = {std::nan("")};
  EXPECT_THROW(BrakingEnvelope(windows, 2.0, 0.5), std::invalid_argument);
  windows.speed_mps = {-1.0};
  EXPECT_THROW(BrakingEnvelope(windows, 2.0, 0.5), std::invalid_argument);
  windows.speed_mps = {1.0};
  EXPECT_THROW(BrakingEnvelope(windows, 0.0, 0.5), std::invalid_argument);
  EXPECT_THROW(BrakingEnvelope(windows, 2.0, 0.0), std::invalid_argument);
  windows.s_end_m = {};
  EXPECT_THROW(BrakingEnvelope(windows, 2.0, 0.5), std::invalid_argument);
}

}  // namespace
}  // namespace tsa
