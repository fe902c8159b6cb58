// The timeout matrix (doc/reliability.md): no map, stale map (by receive time and by stamp), stale path, missing
// tf, future-stamped map, unreadable database. Each case: the exact fallback speed on speed_limit and
// in every mode, status FAILSAFE with a reason naming the input, and the publishing rate kept; then
// the node recovers when the input comes back. Nodes: /main/speed_arbiter (fed here), /nomap/speed_arbiter (never gets a
// map), /baddb/speed_arbiter (database file missing); parameters in timeouts.test (fallback_speed 0.5, hold_time 0).
#include "rostest_support.h"

namespace {

using tsa_test::Feeder;
using tsa_test::IsFailsafe;
using tsa_test::IsOk;
using tsa_test::Recorder;
using terrain_speed_arbiter::SpeedLimits;

constexpr double kFallback = 0.5;  // fallback_speed in timeouts.test [m/s]
constexpr double kRateHz = 10.0;

Feeder* feeder = nullptr;
Recorder* main_node = nullptr;
Recorder* nomap_node = nullptr;
Recorder* baddb_node = nullptr;

bool HasText(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// Every field of a fail-safe message at the exact fallback speed.
void ExpectFallback(const SpeedLimits& m, const std::string& reason_part) {
  EXPECT_EQ(m.status, SpeedLimits::STATUS_FAILSAFE);
  EXPECT_EQ(m.commanded_speed, kFallback);
  EXPECT_TRUE(HasText(m.reason, reason_part)) << "reason '" << m.reason << "' should name '" << reason_part << "'";
  ASSERT_EQ(m.limits.size(), 4u);
  for (const auto& limit : m.limits) {
    EXPECT_EQ(limit.max_speed, kFallback) << limit.mode;
    EXPECT_EQ(limit.source, terrain_speed_arbiter::SpeedLimit::SOURCE_FALLBACK) << limit.mode;
  }
}

// Waits for a decided limit above the fallback on the main node.
void WaitRecovered() {
  SpeedLimits m;
  ASSERT_TRUE(main_node->WaitFor([](const SpeedLimits& x) { return IsOk(x) && x.commanded_speed > kFallback + 0.5; }, 20.0, &m))
      << "the node did not come back to a decided limit";
}

// The input is withdrawn or spoiled by `spoil`; within `within_s` the main node must be fail-safe
// with `reason_part`, at the rate, and stay there `hold_s` more; `restore` puts the input back.
void Case(const std::function<void()>& spoil, const std::function<void()>& restore, const std::string& reason_part,
          double within_s) {
  WaitRecovered();
  const double t0 = ros::WallTime::now().toSec();
  spoil();
  SpeedLimits m;
  ASSERT_TRUE(main_node->WaitFor([&](const SpeedLimits& x) { return IsFailsafe(x) && HasText(x.reason, reason_part); },
                                 within_s, &m))
      << "no FAILSAFE naming '" << reason_part << "' within " << within_s << " s";
  ExpectFallback(m, reason_part);
  ros::WallDuration(1.0).sleep();
  const double t1 = ros::WallTime::now().toSec();
  const auto received = main_node->Since(t0);
  // Once fail-safe, it stays there (same input spoiled) at exactly the fallback speed.
  bool after = false;
  for (const auto& r : received) {
    if (IsFailsafe(r.msg) && HasText(r.msg.reason, reason_part)) after = true;
    if (after) ExpectFallback(r.msg, reason_part);
  }
  EXPECT_EQ(main_node->last_speed_limit(), kFallback) << "speed_limit topic";
  EXPECT_GT(tsa_test::Rate(received, t0, t1), 0.6 * kRateHz) << "publishing rate while fail-safe";
  restore();
  WaitRecovered();
}

TEST(Timeouts, NoMapEver) {
  SpeedLimits m;
  ASSERT_TRUE(nomap_node->WaitFor([](const SpeedLimits& x) { return x.limits.size() == 4; }, 30.0, &m));
  ros::WallDuration(1.5).sleep();  // path and tf have arrived by now
  const double t1 = ros::WallTime::now().toSec();
  const auto received = nomap_node->Since(t1 - 1.5);
  ASSERT_FALSE(received.empty());
  for (const auto& r : received) ExpectFallback(r.msg, "map: no valid data received");
  EXPECT_GT(tsa_test::Rate(received, t1 - 1.5, t1), 0.6 * kRateHz);
  EXPECT_EQ(nomap_node->last_speed_limit(), kFallback);
}

TEST(Timeouts, UnreadableDatabase) {
  SpeedLimits m;
  ASSERT_TRUE(baddb_node->WaitFor([](const SpeedLimits& x) { return x.limits.size() == 4; }, 30.0, &m));
  ros::WallDuration(1.5).sleep();  // map, path and tf all fresh: only the database is wrong
  const double t1 = ros::WallTime::now().toSec();
  const auto received = baddb_node->Since(t1 - 1.5);
  ASSERT_FALSE(received.empty());
  for (const auto& r : received) ExpectFallback(r.msg, "database: ");
  EXPECT_TRUE(HasText(received.back().msg.reason, "no_such_database.yaml")) << received.back().msg.reason;
  EXPECT_GT(tsa_test::Rate(received, t1 - 1.5, t1), 0.6 * kRateHz);
}

TEST(Timeouts, StaleMapByReceiveTime) {
  Case([] { feeder->publish_map = false; }, [] { feeder->publish_map = true; }, "map: last received", 5.0);
}

TEST(Timeouts, StaleMapByStamp) {
  // Maps keep arriving, stamped 3 s in the past (map_timeout 1 s).
  Case([] { feeder->map_stamp_offset_s = -3.0; }, [] { feeder->map_stamp_offset_s = 0.0; }, "map: data stamped", 5.0);
}

TEST(Timeouts, FutureStampedMap) {
  // Maps stamped 10 s ahead of the clock are invalid: the last good map ages out, and the published
  // reason says why the new maps were refused.
  Case([] { feeder->map_stamp_offset_s = 10.0; }, [] { feeder->map_stamp_offset_s = 0.0; }, "is in the future", 5.0);
  const auto received = main_node->Since(ros::WallTime::now().toSec() - 30.0);
  bool named = false;
  for (const auto& r : received) {
    if (IsFailsafe(r.msg) && HasText(r.msg.reason, "map: last received") &&
        HasText(r.msg.reason, "the last one was rejected: header stamp") && HasText(r.msg.reason, "is in the future")) {
      named = true;
    }
  }
  EXPECT_TRUE(named) << "no FAILSAFE reason naming the future stamp";
}

TEST(Timeouts, StalePath) {
  Case([] { feeder->publish_path = false; }, [] { feeder->publish_path = true; }, "path: last received", 6.0);
}

TEST(Timeouts, MissingTf) {
  Case([] { feeder->publish_tf = false; }, [] { feeder->publish_tf = true; }, "tf: ", 5.0);
}

}  // namespace

int main(int argc, char** argv) {
  return tsa_test::RostestMain(argc, argv, "timeouts_rostest", [](ros::NodeHandle& nh) {
    tsa_test::Terrain terrain(256.0, 81);  // class D: limits above the fallback in every mode
    Feeder feeder_instance(nh);
    feeder_instance.AddGridMap("/elevation_map", tsa_test::MakeGridMap(terrain));
    Recorder main_recorder(nh, "/main"), nomap_recorder(nh, "/nomap"), baddb_recorder(nh, "/baddb");
    feeder = &feeder_instance;
    main_node = &main_recorder;
    nomap_node = &nomap_recorder;
    baddb_node = &baddb_recorder;
    feeder_instance.Start();
    return RUN_ALL_TESTS();
  });
}
