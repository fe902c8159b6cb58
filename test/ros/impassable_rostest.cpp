// Impassable terrain is a stop: a wall (1.5 m, far beyond the 0.36 m the reference vehicle climbs)
// appears 20 m ahead in the preview of a smooth road. The first decision on that map stops the vehicle before it:
// every mode's published profile is 0 from the stop on and the commanded speed is within the braking
// envelope to it; with the wall right ahead of the front wheels the commanded speed is 0. The reason
// names the stretch. When the wall goes, the limits come back.
#include "rostest_support.h"

#include <cmath>

namespace {

using terrain_speed_arbiter::SpeedLimits;
using tsa_test::IsOk;
using tsa_test::ModeLimit;

constexpr double kVehicleX = 2.0;  // Feeder's base_link x [m]
constexpr double kABrake = 2.0;    // a_brake of config/arbiter.yaml [m/s^2]

tsa_test::Recorder* node = nullptr;
tsa_test::Feeder* feeder = nullptr;
tsa_test::Terrain* terrain = nullptr;

// The terrain's GridMap with a wall 1.5 m high over x in [x0, x0 + 1] across the whole map.
grid_map_msgs::GridMap WithWall(double x0) {
  grid_map_msgs::GridMap map = tsa_test::MakeGridMap(*terrain);
  auto& data = map.data[0].data;
  const int rows = static_cast<int>(map.data[0].layout.dim[1].size);
  for (std::size_t k = 0; k < data.size(); ++k) {
    const double x = tsa_test::kMaxX - (static_cast<double>(k % rows) + 0.5) * tsa_test::kResolution;
    if (x >= x0 && x <= x0 + 1.0) data[k] += 1.5f;
  }
  return map;
}

double ProfileAt(const SpeedLimits& m, double s) {
  for (std::size_t i = 0; i < m.profile_s.size(); ++i) {
    if (m.profile_s[i] >= s) return m.profile_speed[i];
  }
  return m.profile_speed.empty() ? NAN : m.profile_speed.back();
}

bool Impassable(const SpeedLimits& m) { return m.reason.find("impassable: ") != std::string::npos; }

TEST(Impassable, AWallAheadStopsTheVehicleBeforeItWithinOnePeriod) {
  SpeedLimits before;
  ASSERT_TRUE(node->WaitFor([](const SpeedLimits& x) { return IsOk(x) && x.commanded_speed > 2.0; }, 40.0, &before))
      << "no decided limit on the open road";
  const double wall_x = 22.0;  // 20 m ahead: the ground before it is long enough to assess
  const grid_map_msgs::GridMap wall = WithWall(wall_x);
  const double t0 = ros::WallTime::now().toSec();
  feeder->SetGridMapOverride(&wall);
  SpeedLimits stopped;
  ASSERT_TRUE(node->WaitFor(Impassable, 5.0, &stopped)) << "the wall was never seen";
  const double seen_after_s = ros::WallTime::now().toSec() - t0;
  // The next map comes within 0.1 s (10 Hz) and its decision is published as soon as it is made, within one
  // 0.1 s period; 0.1 s more for transport on a loaded machine.
  EXPECT_LT(seen_after_s, 0.3) << "the stop came later than the next map and one period";
  EXPECT_NE(stopped.reason.find("limit 0.36 m"), std::string::npos) << stopped.reason;
  EXPECT_NE(stopped.reason.find("stop before s = "), std::string::npos) << stopped.reason;
  const double wall_s = wall_x - kVehicleX;
  ASSERT_FALSE(stopped.profile_s.empty());
  // Stopped before the wall, and never faster than braking at a_brake to a stop at its face.
  EXPECT_DOUBLE_EQ(ProfileAt(stopped, wall_s - 1.5), 0.0) << "the front wheels reach the wall";
  EXPECT_DOUBLE_EQ(ProfileAt(stopped, wall_s + 0.5), 0.0);
  EXPECT_LE(stopped.commanded_speed, std::sqrt(2.0 * kABrake * wall_s) + 1e-9);
  EXPECT_GT(stopped.commanded_speed, 0.0);  // 20 m away: the vehicle may still roll towards it
  for (const auto& limit : stopped.limits) {
    EXPECT_LE(limit.max_speed, std::sqrt(2.0 * kABrake * wall_s) + 1e-9) << limit.mode;
  }

  // The wall right in front of the wheels: 0 at once, every mode.
  const grid_map_msgs::GridMap close = WithWall(kVehicleX + 1.4);
  const double t1 = ros::WallTime::now().toSec();
  feeder->SetGridMapOverride(&close);
  SpeedLimits at_wall;
  ASSERT_TRUE(node->WaitFor([](const SpeedLimits& x) { return Impassable(x) && x.commanded_speed == 0.0; }, 5.0, &at_wall));
  EXPECT_LT(ros::WallTime::now().toSec() - t1, 0.3);
  for (const auto& limit : at_wall.limits) EXPECT_DOUBLE_EQ(limit.max_speed, 0.0) << limit.mode;
  EXPECT_DOUBLE_EQ(node->last_speed_limit(), 0.0);

  // The wall goes: the limits come back.
  feeder->SetGridMapOverride(nullptr);
  SpeedLimits again;
  EXPECT_TRUE(node->WaitFor([](const SpeedLimits& x) { return IsOk(x) && x.commanded_speed > 2.0; }, 10.0, &again));
  EXPECT_FALSE(Impassable(again)) << again.reason;
}

}  // namespace

int main(int argc, char** argv) {
  return tsa_test::RostestMain(argc, argv, "impassable_rostest", [](ros::NodeHandle& nh) {
    tsa_test::Terrain terrain_instance(16.0, 7);
    terrain = &terrain_instance;
    tsa_test::Feeder feeder_instance(nh);
    feeder_instance.AddGridMap("/elevation_map", tsa_test::MakeGridMap(terrain_instance));
    tsa_test::Recorder recorder(nh, "");
    node = &recorder;
    feeder = &feeder_instance;
    feeder_instance.Start(10.0);
    return RUN_ALL_TESTS();
  });
}
