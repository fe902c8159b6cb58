// clamp_cmd_vel: with it on, cmd_vel_in above the commanded limit comes out on cmd_vel capped
// at the limit with every component scaled by the same factor (so angular with linear), below the limit
// unchanged, reverse capped in magnitude; zero when the node is FAILSAFE (inputs timed out, or an
// unreadable database although fallback_speed is 0.5 m/s) and on non-finite input. With it off (the
// default) the node neither subscribes cmd_vel_in nor advertises cmd_vel. Nodes and parameters in
// clamp_cmd_vel.test.
#include <geometry_msgs/Twist.h>
#include <ros/master.h>

#include "rostest_support.h"

namespace {

using terrain_speed_arbiter::SpeedLimits;
using tsa_test::Feeder;
using tsa_test::IsFailsafe;
using tsa_test::IsOk;
using tsa_test::Recorder;

constexpr double kFallback = 0.5;  // fallback_speed in arbiter_test.yaml [m/s]

Feeder* feeder = nullptr;
Recorder* clamp_node = nullptr;
Recorder* baddb_node = nullptr;

// Publishes to <ns>/cmd_vel_in and keeps what comes out of <ns>/cmd_vel.
class CmdVelProbe {
 public:
  CmdVelProbe(ros::NodeHandle nh, const std::string& ns) {
    publisher_ = nh.advertise<geometry_msgs::Twist>(ns + "/cmd_vel_in", 10);
    subscriber_ = tsa_test::Subscribe<geometry_msgs::Twist>(nh, ns + "/cmd_vel", 10, [this](const geometry_msgs::Twist::ConstPtr& msg) {
      std::lock_guard<std::mutex> lock(mutex_);
      last_ = *msg;
      ++count_;
    });
  }
  /// Sends `in` until an output arrives (the first may be lost while the connection forms); false
  /// when none came within timeout_s.
  bool Send(const geometry_msgs::Twist& in, geometry_msgs::Twist* out, double timeout_s = 5.0) {
    const double start = ros::WallTime::now().toSec();
    std::size_t seen = Count();
    while (ros::ok() && ros::WallTime::now().toSec() - start < timeout_s) {
      publisher_.publish(in);
      for (int i = 0; i < 25; ++i) {
        ros::WallDuration(0.02).sleep();
        std::lock_guard<std::mutex> lock(mutex_);
        if (count_ > seen) {
          *out = last_;
          return true;
        }
      }
      seen = Count();
    }
    return false;
  }
  std::size_t Count() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return count_;
  }
  ros::Publisher& publisher() { return publisher_; }
  ros::Subscriber& subscriber() { return subscriber_; }

 private:
  mutable std::mutex mutex_;
  ros::Publisher publisher_;
  ros::Subscriber subscriber_;
  geometry_msgs::Twist last_;
  std::size_t count_ = 0;
};

CmdVelProbe* clamp_probe = nullptr;
CmdVelProbe* noclamp_probe = nullptr;
CmdVelProbe* baddb_probe = nullptr;

geometry_msgs::Twist MakeTwist(double vx, double vy, double wz, double wx = 0.0) {
  geometry_msgs::Twist t;
  t.linear.x = vx;
  t.linear.y = vy;
  t.angular.x = wx;
  t.angular.z = wz;
  return t;
}

void ExpectZero(const geometry_msgs::Twist& t) {
  EXPECT_EQ(t.linear.x, 0.0);
  EXPECT_EQ(t.linear.y, 0.0);
  EXPECT_EQ(t.linear.z, 0.0);
  EXPECT_EQ(t.angular.x, 0.0);
  EXPECT_EQ(t.angular.y, 0.0);
  EXPECT_EQ(t.angular.z, 0.0);
}

// The decided limit of the clamp node once it is steady (the same map and pose give the same decision).
double SteadyLimit() {
  SpeedLimits m;
  EXPECT_TRUE(clamp_node->WaitFor([](const SpeedLimits& x) { return IsOk(x) && x.commanded_speed > kFallback + 0.5; }, 30.0, &m))
      << "no decided limit above the fallback";
  for (int i = 0; i < 50; ++i) {
    const double a = clamp_node->last_speed_limit();
    ros::WallDuration(0.3).sleep();
    if (clamp_node->last_speed_limit() == a && a > kFallback) return a;
  }
  ADD_FAILURE() << "the limit did not settle";
  return clamp_node->last_speed_limit();
}

// Sends `in` while the limit stays `limit` (retries if a decision changed it meanwhile).
geometry_msgs::Twist Clamp(const geometry_msgs::Twist& in, double* limit) {
  geometry_msgs::Twist out;
  for (int attempt = 0; attempt < 5; ++attempt) {
    *limit = SteadyLimit();
    EXPECT_TRUE(clamp_probe->Send(in, &out)) << "nothing on /clamp/cmd_vel";
    if (clamp_node->last_speed_limit() == *limit) return out;
  }
  ADD_FAILURE() << "the limit kept changing";
  return out;
}

TEST(ClampCmdVel, AboveTheLimitIsCappedAndAngularScaledWithIt) {
  double limit = 0.0;
  const double vx = 3.0 * SteadyLimit() + 1.0;
  const geometry_msgs::Twist out = Clamp(MakeTwist(vx, 0.0, 0.8, 0.1), &limit);
  const double factor = limit / vx;
  EXPECT_NEAR(out.linear.x, limit, 1e-9);
  EXPECT_EQ(out.linear.y, 0.0);
  EXPECT_NEAR(out.angular.z, 0.8 * factor, 1e-9) << "the turn rate must fall with the speed (same curvature)";
  EXPECT_NEAR(out.angular.x, 0.1 * factor, 1e-9);
  // A planar velocity: its magnitude is capped, its direction kept.
  const geometry_msgs::Twist planar = Clamp(MakeTwist(3.0 * limit, 4.0 * limit, -0.5), &limit);
  EXPECT_NEAR(std::hypot(planar.linear.x, planar.linear.y), limit, 1e-9);
  EXPECT_NEAR(planar.linear.y / planar.linear.x, 4.0 / 3.0, 1e-9);
  EXPECT_NEAR(planar.angular.z, -0.5 / 5.0, 1e-9);
}

TEST(ClampCmdVel, BelowTheLimitIsUnchanged) {
  double limit = SteadyLimit();
  const geometry_msgs::Twist in = MakeTwist(0.6 * limit, -0.3 * limit, 0.4, 0.05);
  const geometry_msgs::Twist out = Clamp(in, &limit);
  EXPECT_EQ(out.linear.x, in.linear.x);
  EXPECT_EQ(out.linear.y, in.linear.y);
  EXPECT_EQ(out.angular.z, in.angular.z);
  EXPECT_EQ(out.angular.x, in.angular.x);
}

TEST(ClampCmdVel, ReverseIsCappedInMagnitude) {
  double limit = 0.0;
  const double vx = -(2.0 * SteadyLimit() + 1.0);
  const geometry_msgs::Twist out = Clamp(MakeTwist(vx, 0.0, -0.6), &limit);
  EXPECT_NEAR(out.linear.x, -limit, 1e-9);
  EXPECT_NEAR(out.angular.z, -0.6 * limit / -vx, 1e-9);
  // Slow reverse passes unchanged.
  const geometry_msgs::Twist slow = Clamp(MakeTwist(-0.5 * limit, 0.0, 0.2), &limit);
  EXPECT_EQ(slow.linear.x, -0.5 * limit);
  EXPECT_EQ(slow.angular.z, 0.2);
}

TEST(ClampCmdVel, NonFiniteInputGivesZero) {
  SteadyLimit();
  geometry_msgs::Twist out;
  ASSERT_TRUE(clamp_probe->Send(MakeTwist(std::nan(""), 0.0, 0.3), &out));
  ExpectZero(out);
  ASSERT_TRUE(clamp_probe->Send(MakeTwist(0.2, 0.0, std::numeric_limits<double>::infinity()), &out));
  ExpectZero(out);
}

TEST(ClampCmdVel, ZeroWhenTheInputsTimedOut) {
  SteadyLimit();
  feeder->publish_map = false;  // map_timeout 1 s
  SpeedLimits m;
  ASSERT_TRUE(clamp_node->WaitFor([](const SpeedLimits& x) { return IsFailsafe(x); }, 5.0, &m)) << "no FAILSAFE";
  EXPECT_EQ(m.commanded_speed, kFallback);
  geometry_msgs::Twist out;
  ASSERT_TRUE(clamp_probe->Send(MakeTwist(0.3, 0.0, 0.2), &out));  // below the fallback speed too
  ExpectZero(out);
  ASSERT_TRUE(clamp_probe->Send(MakeTwist(-4.0, 1.0, 0.5), &out));
  ExpectZero(out);
  feeder->publish_map = true;
  double limit = 0.0;
  const geometry_msgs::Twist back = Clamp(MakeTwist(0.3, 0.0, 0.2), &limit);
  EXPECT_EQ(back.linear.x, 0.3) << "forwarded again once the limit is decided";
}

TEST(ClampCmdVel, ZeroWhenFailsafeForAnUnreadableDatabase) {
  SpeedLimits m;
  ASSERT_TRUE(baddb_node->WaitFor([](const SpeedLimits& x) { return x.limits.size() == 4; }, 30.0, &m));
  ASSERT_TRUE(IsFailsafe(m));
  EXPECT_EQ(m.commanded_speed, kFallback);
  geometry_msgs::Twist out;
  ASSERT_TRUE(baddb_probe->Send(MakeTwist(0.2, 0.0, 0.1), &out)) << "nothing on /baddb/cmd_vel";
  ExpectZero(out);
}

TEST(ClampCmdVel, OffByDefaultNoTopics) {
  SteadyLimit();
  // The clamp node is connected both ways (the positive control); the default node neither way.
  const double start = ros::WallTime::now().toSec();
  while (ros::WallTime::now().toSec() - start < 10.0 &&
         (clamp_probe->publisher().getNumSubscribers() == 0 || clamp_probe->subscriber().getNumPublishers() == 0)) {
    ros::WallDuration(0.1).sleep();
  }
  EXPECT_EQ(clamp_probe->publisher().getNumSubscribers(), 1u);
  EXPECT_EQ(clamp_probe->subscriber().getNumPublishers(), 1u);
  EXPECT_EQ(noclamp_probe->publisher().getNumSubscribers(), 0u);
  EXPECT_EQ(noclamp_probe->subscriber().getNumPublishers(), 0u);
  ros::master::V_TopicInfo topics;
  ASSERT_TRUE(ros::master::getTopics(topics));
  for (const auto& topic : topics) EXPECT_NE(topic.name, "/noclamp/cmd_vel") << "advertised with clamp_cmd_vel off";
  geometry_msgs::Twist out;
  EXPECT_FALSE(noclamp_probe->Send(MakeTwist(0.5, 0.0, 0.1), &out, 1.5)) << "cmd_vel came out with clamp_cmd_vel off";
}

}  // namespace

int main(int argc, char** argv) {
  return tsa_test::RostestMain(argc, argv, "clamp_cmd_vel_rostest", [](ros::NodeHandle& nh) {
    tsa_test::Terrain terrain(256.0, 81);  // class D: limits above the fallback in every mode
    Feeder feeder_instance(nh);
    feeder_instance.AddGridMap("/elevation_map", tsa_test::MakeGridMap(terrain));
    Recorder clamp_recorder(nh, "/clamp"), baddb_recorder(nh, "/baddb");
    CmdVelProbe clamp(nh, "/clamp"), noclamp(nh, "/noclamp"), baddb(nh, "/baddb");
    feeder = &feeder_instance;
    clamp_node = &clamp_recorder;
    baddb_node = &baddb_recorder;
    clamp_probe = &clamp;
    noclamp_probe = &noclamp;
    baddb_probe = &baddb;
    feeder_instance.Start();
    return RUN_ALL_TESTS();
  });
}
