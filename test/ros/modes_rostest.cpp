// Mode switching: by the operation_mode topic and by the ~set_mode service the active mode
// changes and speed_limit follows that mode's decided limit; an unknown mode is refused (the service
// says so and lists the modes) and the active mode stays.
#include "rostest_support.h"

#include <std_msgs/String.h>

#include "terrain_speed_arbiter/SetMode.h"

namespace {

using terrain_speed_arbiter::SpeedLimits;
using tsa_test::IsOk;
using tsa_test::ModeLimit;

tsa_test::Recorder* node = nullptr;
ros::Publisher* mode_publisher = nullptr;

// Waits until `mode` is active and commanded at its own decided limit.
bool Commands(const std::string& mode, SpeedLimits* m) {
  return node->WaitFor(
      [&](const SpeedLimits& x) {
        return IsOk(x) && x.active_mode == mode && std::abs(x.commanded_speed - ModeLimit(x, mode)) < 1e-9;
      },
      15.0, m);
}

bool CallSetMode(const std::string& mode, terrain_speed_arbiter::SetMode* srv) {
  srv->request.mode = mode;
  return ros::service::call("/speed_arbiter/set_mode", *srv);
}

TEST(Modes, StartsInTheConfiguredMode) {
  SpeedLimits m;
  ASSERT_TRUE(Commands("driving", &m)) << "no decided limit in the initial mode";
  // The modes differ on this terrain, so a switch is visible in speed_limit.
  EXPECT_LT(ModeLimit(m, "patrol"), ModeLimit(m, "driving"));
  EXPECT_LT(ModeLimit(m, "driving"), ModeLimit(m, "attack"));
}

TEST(Modes, TopicSwitchesAndTheLimitFallsAtOnce) {
  std_msgs::String msg;
  msg.data = "patrol";
  mode_publisher->publish(msg);
  SpeedLimits m;
  ASSERT_TRUE(Commands("patrol", &m));
  EXPECT_LT(m.commanded_speed, ModeLimit(m, "driving"));
}

TEST(Modes, ServiceSwitches) {
  terrain_speed_arbiter::SetMode srv;
  ASSERT_TRUE(ros::service::waitForService("/speed_arbiter/set_mode", ros::Duration(10.0)));
  ASSERT_TRUE(CallSetMode("attack", &srv));
  EXPECT_TRUE(srv.response.success) << srv.response.message;
  SpeedLimits m;
  ASSERT_TRUE(Commands("attack", &m));
  EXPECT_GT(m.commanded_speed, ModeLimit(m, "patrol"));
}

TEST(Modes, UnknownModeRefusedByServiceAndTopic) {
  terrain_speed_arbiter::SetMode srv;
  ASSERT_TRUE(CallSetMode("warp_speed", &srv));
  EXPECT_FALSE(srv.response.success);
  EXPECT_NE(srv.response.message.find("unknown mode 'warp_speed'"), std::string::npos) << srv.response.message;
  EXPECT_NE(srv.response.message.find("patrol"), std::string::npos) << srv.response.message;
  std_msgs::String msg;
  msg.data = "warp_speed";
  mode_publisher->publish(msg);
  msg.data = "";
  mode_publisher->publish(msg);
  ros::WallDuration(1.0).sleep();
  const double t0 = ros::WallTime::now().toSec();
  ros::WallDuration(1.0).sleep();
  const auto received = node->Since(t0);
  ASSERT_FALSE(received.empty());
  for (const auto& r : received) {
    EXPECT_EQ(r.msg.active_mode, "attack");
    EXPECT_EQ(r.msg.commanded_speed, ModeLimit(r.msg, "attack"));
  }
  // And a known mode still switches afterwards.
  ASSERT_TRUE(CallSetMode("driving", &srv));
  EXPECT_TRUE(srv.response.success);
  SpeedLimits m;
  EXPECT_TRUE(Commands("driving", &m));
}

}  // namespace

int main(int argc, char** argv) {
  return tsa_test::RostestMain(argc, argv, "modes_rostest", [](ros::NodeHandle& nh) {
    tsa_test::Terrain terrain(256.0, 82);
    tsa_test::Feeder feeder(nh);
    feeder.AddGridMap("/elevation_map", tsa_test::MakeGridMap(terrain));
    tsa_test::Recorder recorder(nh, "");
    ros::Publisher publisher = nh.advertise<std_msgs::String>("/operation_mode", 10, true);
    node = &recorder;
    mode_publisher = &publisher;
    feeder.Start();
    return RUN_ALL_TESTS();
  });
}
