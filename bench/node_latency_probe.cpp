// End-to-end latency of the running speed_arbiter_node (doc/performance.md, End to end), run by
// scripts/measure_end_to_end.sh: publishes the 2000 x 2000 cell grid_map of bench/large_terrain.h on
// /elevation_map, its path on /plan and tf map -> base_link at the same rate (the vehicle driving along
// the path at 3 m/s), and times each map from the stamp it was published with (ros::Time::now() just
// before publish: serialization, transport, deserialization, conversion, decision and publication
// all count) to the first /speed_limits whose header.stamp is that map's stamp (the map the decision
// used). Prints the median, 95th percentile and maximum over --maps maps after --warmup, the maps that
// never got a decision of their own, and the node's decision time (the modes' solve_time: they are decided together).
// Wall time: no sim time.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <tf2_ros/transform_broadcaster.h>

#include "large_terrain.h"
#include "terrain_speed_arbiter/SpeedLimits.h"

namespace {

double Percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double position = q * static_cast<double>(values.size() - 1);
  const std::size_t i = static_cast<std::size_t>(position);
  const std::size_t j = std::min(i + 1, values.size() - 1);
  return values[i] + (position - static_cast<double>(i)) * (values[j] - values[i]);
}

int Argument(int argc, char** argv, const std::string& name, int fallback) {
  for (int i = 1; i + 1 < argc; ++i) {
    if (argv[i] == name) return std::atoi(argv[i + 1]);
  }
  return fallback;
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "node_latency_probe", ros::init_options::AnonymousName);
  const int maps = Argument(argc, argv, "--maps", 100);
  const int warmup = Argument(argc, argv, "--warmup", 10);
  const int bump_height_mm = Argument(argc, argv, "--bump-height-mm", 0);  // bumps every 10 m (large_terrain.h)
  const double rate_hz = 10.0;
  ros::NodeHandle nh;
  ros::Publisher map_publisher = nh.advertise<grid_map_msgs::GridMap>("/elevation_map", 1);
  ros::Publisher path_publisher = nh.advertise<nav_msgs::Path>("/plan", 1);
  tf2_ros::TransformBroadcaster broadcaster;

  std::mutex mutex;
  std::map<double, double> published;  // map stamp [s] -> nothing yet (NaN) or latency [s]
  std::vector<double> latencies_s, decision_s;
  int verified_messages = 0, failsafe_messages = 0;
  std::vector<std::string> unverified_reasons;  // the first few messages not every mode verified
  // After its last map the probe stops publishing (tf included) and waits for the last decisions; the node
  // then falls to FAILSAFE once its tf is older than tf_timeout, as it should: counted apart.
  int failsafe_after_inputs = 0;
  bool inputs_flowing = true;
  std::string last_reason;  // of the last decided message: what the node said about the decision
  std::string failsafe_reason;  // of the first FAILSAFE message while measuring, the inputs flowing
  bool measuring = false;
  ros::Subscriber subscriber = nh.subscribe<terrain_speed_arbiter::SpeedLimits>(
      "/speed_limits", 20,
      boost::function<void(const terrain_speed_arbiter::SpeedLimits::ConstPtr&)>(
          [&](const terrain_speed_arbiter::SpeedLimits::ConstPtr& msg) {
            const double received_s = ros::WallTime::now().toSec();
            std::lock_guard<std::mutex> lock(mutex);
            if (!measuring) return;
            if (msg->status == terrain_speed_arbiter::SpeedLimits::STATUS_FAILSAFE) {
              if (!inputs_flowing) {
                ++failsafe_after_inputs;
              } else if (failsafe_messages++ == 0) {
                failsafe_reason = msg->reason;
              }
            }
            const auto found = published.find(msg->header.stamp.toSec());
            if (found == published.end() || !std::isnan(found->second)) return;
            found->second = received_s - found->first;
            latencies_s.push_back(found->second);
            double solve_s = 0.0;
            bool all_verified = !msg->limits.empty();
            for (const auto& limit : msg->limits) {
              solve_s = std::max(solve_s, limit.solve_time);
              all_verified = all_verified && limit.verified;
            }
            decision_s.push_back(solve_s);
            last_reason = "status " + std::to_string(msg->status) + ", " + msg->active_mode + " " +
                          std::to_string(msg->commanded_speed) + " m/s, road class '" + msg->road.road_class +
                          "', reason: '" + msg->reason + "'";
            for (const auto& limit : msg->limits) {
              last_reason += "; " + limit.mode + " " + std::to_string(limit.max_speed) + " m/s source " +
                             std::to_string(limit.source) + (limit.verified ? " verified " : " unverified ") +
                             std::to_string(1e3 * limit.solve_time) + " ms";
            }
            if (all_verified) ++verified_messages;
            if (!all_verified && unverified_reasons.size() < 3) unverified_reasons.push_back(last_reason);
          }));
  ros::AsyncSpinner spinner(1);
  spinner.start();

  std::printf("node_latency_probe: making the %d x %d cell map...\n", tsa_bench::kCells, tsa_bench::kCells);
  std::fflush(stdout);
  grid_map_msgs::GridMap map = tsa_bench::MakeLargeGridMap(1e-3 * bump_height_mm);
  nav_msgs::Path path;
  path.header.frame_id = "map";
  for (const Eigen::Vector2d& p : tsa_bench::MakePathXy()) {
    geometry_msgs::PoseStamped pose;
    pose.header.frame_id = "map";
    pose.pose.position.x = p.x();
    pose.pose.position.y = p.y();
    pose.pose.orientation.w = 1.0;
    path.poses.push_back(pose);
  }
  const ros::WallTime wait_start = ros::WallTime::now();
  while (ros::ok() && (map_publisher.getNumSubscribers() == 0 || subscriber.getNumPublishers() == 0)) {
    if ((ros::WallTime::now() - wait_start).toSec() > 60.0) {
      std::fprintf(stderr, "node_latency_probe: no speed_arbiter on /elevation_map and /speed_limits after 60 s\n");
      return 1;
    }
    ros::WallDuration(0.1).sleep();
  }

  ros::WallRate rate(rate_hz);
  const int total = warmup + maps;
  double max_period_s = 0.0, max_publish_s = 0.0;  // the probe's own timing: a stalled probe is not the node
  double last_start_s = ros::WallTime::now().toSec();
  for (int k = 0; k < total && ros::ok(); ++k) {
    const double start_s = ros::WallTime::now().toSec();
    if (k > warmup) max_period_s = std::max(max_period_s, start_s - last_start_s);
    last_start_s = start_s;
    const double x_m = -5.0 + 3.0 * k / rate_hz;  // 3 m/s: the preview reaches the rough stretch (x >= 20 m)
    geometry_msgs::TransformStamped base;
    base.header.stamp = ros::Time::now();
    base.header.frame_id = "map";
    base.child_frame_id = "base_link";
    base.transform.translation.x = x_m;
    base.transform.translation.y = tsa_bench::PathY(x_m);
    base.transform.translation.z = 0.7;
    base.transform.rotation.w = 1.0;
    broadcaster.sendTransform(base);
    path.header.stamp = ros::Time::now();
    path_publisher.publish(path);
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (k == warmup) measuring = true;
    }
    const ros::Time stamp = ros::Time::now();
    map.info.header.stamp = stamp;
    if (k >= warmup) {
      std::lock_guard<std::mutex> lock(mutex);
      published[stamp.toSec()] = std::nan("");
    }
    map_publisher.publish(map);
    if (k >= warmup) max_publish_s = std::max(max_publish_s, ros::WallTime::now().toSec() - stamp.toSec());
    rate.sleep();
  }
  {
    std::lock_guard<std::mutex> lock(mutex);
    inputs_flowing = false;
  }
  ros::WallDuration(1.0).sleep();  // the last decisions
  spinner.stop();

  std::lock_guard<std::mutex> lock(mutex);
  const std::size_t missed = published.size() - latencies_s.size();
  std::printf("maps %zu, decided %zu, never decided on their own %zu (superseded by the next map or dropped)\n",
              published.size(), latencies_s.size(), missed);
  std::printf("map publish -> speed_limits with its stamp [ms]: median %.1f, p95 %.1f, max %.1f\n",
              1e3 * Percentile(latencies_s, 0.5), 1e3 * Percentile(latencies_s, 0.95),
              latencies_s.empty() ? 0.0 : 1e3 * *std::max_element(latencies_s.begin(), latencies_s.end()));
  std::printf("node decision time (solve_time, every mode together) [ms]: median %.1f, p95 %.1f\n",
              1e3 * Percentile(decision_s, 0.5), 1e3 * Percentile(decision_s, 0.95));
  std::printf("messages with every mode verified: %d of %zu; FAILSAFE messages while the inputs flowed: %d\n",
              verified_messages, latencies_s.size(), failsafe_messages);
  for (const std::string& reason : unverified_reasons) std::printf("not every mode verified: %s\n", reason.c_str());
  std::printf("probe: longest loop period %.1f ms (nominal %.1f), longest map publish() call %.1f ms\n",
              1e3 * max_period_s, 1e3 / rate_hz, 1e3 * max_publish_s);
  if (failsafe_messages > 0) std::printf("first FAILSAFE reason: %s\n", failsafe_reason.c_str());
  std::printf("FAILSAFE messages in the last second, the probe's inputs (tf included) stopped: %d\n",
              failsafe_after_inputs);
  std::printf("last decision: %s\n", last_reason.c_str());
  return latencies_s.empty() ? 1 : 0;
}
