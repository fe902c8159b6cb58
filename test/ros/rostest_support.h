// Shared pieces of the rostest gtest nodes (test/ros/*_rostest.cpp): a synthetic terrain given as
// each map message type, a feeder that publishes map, path and tf with controllable stamps, and a
// recorder of the node's SpeedLimits. Wall time (these tests do not use sim time).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <functional>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include <geometry_msgs/TransformStamped.h>
#include <grid_map_msgs/GridMap.h>
#include <nav_msgs/Path.h>
#include <octomap/OcTree.h>
#include <octomap_msgs/Octomap.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Float64.h>
#include <tf2_ros/transform_broadcaster.h>

#include "../support/map_messages.h"
#include "terrain_speed_arbiter/SpeedLimits.h"
#include "terrain_speed_arbiter/core/roughness/road_generator.h"

namespace tsa_test {

/// The main() of a rostest gtest node: gtest's and ROS's arguments, a node handle and a two-thread
/// spinner for the whole run. `run(nh)` sets the test's publishers and recorders up (they live as long
/// as it runs) and returns RUN_ALL_TESTS().
template <typename Run>
int RostestMain(int argc, char** argv, const char* node_name, Run run) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, node_name);
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int result = run(nh);
  spinner.stop();
  return result;
}

/// nh.subscribe with a lambda (the overloads are ambiguous for a bare lambda).
template <typename M, typename F>
ros::Subscriber Subscribe(ros::NodeHandle& nh, const std::string& topic, std::uint32_t queue, F callback) {
  return nh.subscribe<M>(topic, queue, boost::function<void(const boost::shared_ptr<const M>&)>(callback));
}

constexpr double kResolution = 0.1;  // grid_map and cloud binning resolution [m]
constexpr double kVoxel = 0.02;      // octree voxel [m]
constexpr double kTrackHalfWidth = 0.8;
constexpr double kMinX = -5.0, kMaxX = 45.0, kMinY = -1.6, kMaxY = 1.6;  // terrain extent [m]

/// A random road of the paper's PSD under the two wheel tracks (y = +-0.8 m, the left at +y), linear
/// across y between them and constant outside: the tracks read exactly the generated profiles.
class Terrain {
 public:
  Terrain(double s0_micro_m3, std::uint64_t seed) {
    tsa::RoadGeneratorOptions options;
    options.length_m = kMaxX - kMinX;
    options.ds_m = 0.05;
    options.s_start_m = kMinX;
    road_ = tsa::GenerateRandomRoad(tsa::RoadPsdModel::Paper(s0_micro_m3), options, seed);
  }
  double Height(double x, double y) const {
    const double u = std::clamp((x - road_.s_start_m) / road_.ds_m, 0.0, static_cast<double>(road_.size() - 1));
    const std::size_t i = std::min(static_cast<std::size_t>(u), road_.size() - 2);
    const double f = u - static_cast<double>(i);
    const double left = (1.0 - f) * road_.z_left_m[i] + f * road_.z_left_m[i + 1];
    const double right = (1.0 - f) * road_.z_right_m[i] + f * road_.z_right_m[i + 1];
    const double w = std::clamp((y + kTrackHalfWidth) / (2.0 * kTrackHalfWidth), 0.0, 1.0);
    return (1.0 - w) * right + w * left;
  }

 private:
  tsa::TrackProfiles road_;
};

inline grid_map_msgs::GridMap MakeGridMap(const Terrain& terrain) {
  GridMapGeometry geometry;
  geometry.rows = static_cast<int>(std::lround((kMaxX - kMinX) / kResolution));
  geometry.cols = static_cast<int>(std::lround((kMaxY - kMinY) / kResolution));
  geometry.resolution_m = kResolution;
  geometry.center_x_m = 0.5 * (kMinX + kMaxX);
  geometry.center_y_m = 0.5 * (kMinY + kMaxY);
  grid_map_msgs::GridMap map = GridMapWithoutLayers(geometry);
  AddGridMapLayer(&map, geometry, "elevation", [&terrain](int r, int c) {
    const double x = kMaxX - (r + 0.5) * kResolution;
    const double y = kMaxY - (c + 0.5) * kResolution;
    return static_cast<float>(terrain.Height(x, y));
  });
  return map;
}

/// Height of a ceiling over every map, as in a building or under a canopy [m]: the node keeps points
/// and voxels more than map_max_height_above_base (2 m) above base_link (0.7 m up) out of the ground.
constexpr double kCeilingZ = 2.8;

/// Points on a lattice of half the grid resolution (4 per cell), exact heights, and the ceiling above.
inline sensor_msgs::PointCloud2 MakeCloud(const Terrain& terrain) {
  const double step = 0.5 * kResolution;
  const int nx = static_cast<int>(std::lround((kMaxX - kMinX) / step));
  const int ny = static_cast<int>(std::lround((kMaxY - kMinY) / step));
  sensor_msgs::PointCloud2 cloud = XyzCloud(static_cast<std::size_t>(2 * nx * ny), 12);
  cloud.is_dense = true;
  std::size_t k = 0;
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j, ++k) {
      const double x = kMinX + (i + 0.5) * step;
      const double y = kMinY + (j + 0.5) * step;
      SetCloudPoint(&cloud, k, static_cast<float>(x), static_cast<float>(y), static_cast<float>(terrain.Height(x, y)));
      SetCloudPoint(&cloud, k + static_cast<std::size_t>(nx * ny), static_cast<float>(x), static_cast<float>(y),
                    static_cast<float>(kCeilingZ));
    }
  }
  return cloud;
}

/// Solid ground as an OcTree of kVoxel: each column's top voxel and the one under it are occupied, and the
/// ceiling's voxel above.
inline octomap_msgs::Octomap MakeOctomap(const Terrain& terrain) {
  octomap::OcTree tree(kVoxel);
  AddSolidGround(&tree, kMinX, kMaxX, kMinY, kMaxY, [&terrain](double x, double y) { return terrain.Height(x, y); }, kCeilingZ);
  return OctomapMessage(tree);
}

/// A straight path along +x at y = 0 from kMinX + 1 to kMaxX - 1, a pose every 0.5 m.
inline nav_msgs::Path MakePath() {
  nav_msgs::Path path;
  path.header.frame_id = "map";
  for (double x = kMinX + 1.0; x <= kMaxX - 1.0 + 1e-9; x += 0.5) {
    geometry_msgs::PoseStamped pose;
    pose.header.frame_id = "map";
    pose.pose.position.x = x;
    pose.pose.orientation.w = 1.0;
    path.poses.push_back(pose);
  }
  return path;
}

/// Publishes map (any of the three types), path and tf map -> base_link from a wall timer. Each input
/// can be switched off, given a stamp offset, or replaced by a malformed message.
class Feeder {
 public:
  explicit Feeder(ros::NodeHandle nh, double vehicle_x_m = 2.0) : nh_(nh), vehicle_x_m_(vehicle_x_m) {
    path_publisher_ = nh_.advertise<nav_msgs::Path>("/plan", 2);
  }
  void AddGridMap(const std::string& topic, grid_map_msgs::GridMap map) {
    auto publisher = std::make_shared<ros::Publisher>(nh_.advertise<grid_map_msgs::GridMap>(topic, 2));
    auto message = std::make_shared<grid_map_msgs::GridMap>(std::move(map));
    maps_.push_back([this, publisher, message](const ros::Time& stamp) {
      message->info.header.stamp = stamp;
      std::lock_guard<std::mutex> lock(mutex_);
      if (!grid_map_override_) return publisher->publish(*message);
      grid_map_msgs::GridMap bad = *grid_map_override_;
      bad.info.header.stamp = stamp;
      publisher->publish(bad);
    });
    grid_map_template_ = *message;
  }
  void AddCloud(const std::string& topic, sensor_msgs::PointCloud2 cloud) {
    auto publisher = std::make_shared<ros::Publisher>(nh_.advertise<sensor_msgs::PointCloud2>(topic, 2));
    auto message = std::make_shared<sensor_msgs::PointCloud2>(std::move(cloud));
    maps_.push_back([this, publisher, message](const ros::Time& stamp) {
      message->header.stamp = stamp;
      std::lock_guard<std::mutex> lock(mutex_);
      if (!cloud_override_) return publisher->publish(*message);
      sensor_msgs::PointCloud2 bad = *cloud_override_;
      bad.header.stamp = stamp;
      publisher->publish(bad);
    });
  }
  void AddOctomap(const std::string& topic, octomap_msgs::Octomap map) {
    auto publisher = std::make_shared<ros::Publisher>(nh_.advertise<octomap_msgs::Octomap>(topic, 2));
    auto message = std::make_shared<octomap_msgs::Octomap>(std::move(map));
    maps_.push_back([this, publisher, message](const ros::Time& stamp) {
      message->header.stamp = stamp;
      std::lock_guard<std::mutex> lock(mutex_);
      if (!octomap_override_) return publisher->publish(*message);
      octomap_msgs::Octomap bad = *octomap_override_;
      bad.header.stamp = stamp;
      publisher->publish(bad);
    });
  }
  /// Starts publishing: maps at map_hz, path at 2 Hz, tf at 20 Hz.
  void Start(double map_hz = 2.0) {
    map_timer_ = nh_.createWallTimer(ros::WallDuration(1.0 / map_hz), [this](const ros::WallTimerEvent&) {
      if (!publish_map) return;
      const ros::Time stamp = ros::Time::now() + ros::Duration(map_stamp_offset_s.load());
      for (auto& publish : maps_) publish(stamp);
    });
    path_timer_ = nh_.createWallTimer(ros::WallDuration(0.5), [this](const ros::WallTimerEvent&) {
      if (!publish_path) return;
      std::lock_guard<std::mutex> lock(mutex_);
      nav_msgs::Path path = path_override_ ? *path_override_ : path_;
      if (!path_override_ || !keep_override_stamp_) path.header.stamp = ros::Time::now();
      path_publisher_.publish(path);
    });
    tf_timer_ = nh_.createWallTimer(ros::WallDuration(0.05), [this](const ros::WallTimerEvent&) {
      if (!publish_tf) return;
      geometry_msgs::TransformStamped t;
      t.header.stamp = ros::Time::now();
      t.header.frame_id = "map";
      t.child_frame_id = "base_link";
      t.transform.translation.x = vehicle_x_m_;
      t.transform.translation.z = 0.7;
      t.transform.rotation.w = 1.0;
      broadcaster_.sendTransform(t);
    });
  }
  void SetGridMapOverride(const grid_map_msgs::GridMap* map) { Set(&grid_map_override_, map); }
  void SetCloudOverride(const sensor_msgs::PointCloud2* cloud) { Set(&cloud_override_, cloud); }
  void SetOctomapOverride(const octomap_msgs::Octomap* map) { Set(&octomap_override_, map); }
  /// A replacement path; `keep_stamp` publishes its own stamp instead of now.
  void SetPathOverride(const nav_msgs::Path* path, bool keep_stamp = false) {
    Set(&path_override_, path);
    keep_override_stamp_ = keep_stamp;
  }
  const grid_map_msgs::GridMap& grid_map_template() const { return grid_map_template_; }

  std::atomic<bool> publish_map{true}, publish_path{true}, publish_tf{true};
  std::atomic<double> map_stamp_offset_s{0.0};

 private:
  template <typename T>
  void Set(std::shared_ptr<T>* slot, const T* value) {
    std::lock_guard<std::mutex> lock(mutex_);
    *slot = value ? std::make_shared<T>(*value) : nullptr;
  }

  ros::NodeHandle nh_;
  double vehicle_x_m_;
  std::mutex mutex_;
  std::vector<std::function<void(const ros::Time&)>> maps_;
  nav_msgs::Path path_ = MakePath();
  ros::Publisher path_publisher_;
  tf2_ros::TransformBroadcaster broadcaster_;
  ros::WallTimer map_timer_, path_timer_, tf_timer_;
  grid_map_msgs::GridMap grid_map_template_;
  std::shared_ptr<grid_map_msgs::GridMap> grid_map_override_;
  std::shared_ptr<sensor_msgs::PointCloud2> cloud_override_;
  std::shared_ptr<octomap_msgs::Octomap> octomap_override_;
  std::shared_ptr<nav_msgs::Path> path_override_;
  bool keep_override_stamp_ = false;
};

/// One received SpeedLimits with its wall receive time.
struct Received {
  double wall_s;
  terrain_speed_arbiter::SpeedLimits msg;
};

/// Records a node's speed_limits (and speed_limit) messages.
class Recorder {
 public:
  Recorder(ros::NodeHandle nh, const std::string& ns) {
    limits_subscriber_ = Subscribe<terrain_speed_arbiter::SpeedLimits>(
        nh, ns + "/speed_limits", 50, [this](const terrain_speed_arbiter::SpeedLimits::ConstPtr& msg) {
          std::lock_guard<std::mutex> lock(mutex_);
          received_.push_back({ros::WallTime::now().toSec(), *msg});
        });
    limit_subscriber_ = Subscribe<std_msgs::Float64>(nh, ns + "/speed_limit", 50, [this](const std_msgs::Float64::ConstPtr& msg) {
      std::lock_guard<std::mutex> lock(mutex_);
      last_speed_limit_ = msg->data;
      ++speed_limit_count_;
    });
  }
  /// Messages received at or after wall time t0_s.
  std::vector<Received> Since(double t0_s) const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<Received> out;
    for (const Received& r : received_) {
      if (r.wall_s >= t0_s) out.push_back(r);
    }
    return out;
  }
  /// Waits (wall time) until a message received after now satisfies `condition`; returns it, or
  /// nullptr-equivalent false on timeout.
  bool WaitFor(const std::function<bool(const terrain_speed_arbiter::SpeedLimits&)>& condition, double timeout_s,
               terrain_speed_arbiter::SpeedLimits* found = nullptr) {
    const double start = ros::WallTime::now().toSec();
    std::size_t seen = Size();
    while (ros::ok() && ros::WallTime::now().toSec() - start < timeout_s) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        for (; seen < received_.size(); ++seen) {
          if (condition(received_[seen].msg)) {
            if (found) *found = received_[seen].msg;
            return true;
          }
        }
      }
      ros::WallDuration(0.02).sleep();
    }
    return false;
  }
  std::size_t Size() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return received_.size();
  }
  double last_speed_limit() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return last_speed_limit_;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<Received> received_;
  double last_speed_limit_ = -1.0;
  std::size_t speed_limit_count_ = 0;
  ros::Subscriber limits_subscriber_, limit_subscriber_;
};

inline bool IsOk(const terrain_speed_arbiter::SpeedLimits& m) {
  return m.status != terrain_speed_arbiter::SpeedLimits::STATUS_FAILSAFE;
}
inline bool IsFailsafe(const terrain_speed_arbiter::SpeedLimits& m) {
  return m.status == terrain_speed_arbiter::SpeedLimits::STATUS_FAILSAFE;
}

/// The limit of `mode` in the message, NaN when absent.
inline double ModeLimit(const terrain_speed_arbiter::SpeedLimits& m, const std::string& mode) {
  for (const auto& limit : m.limits) {
    if (limit.mode == mode) return limit.max_speed;
  }
  return std::nan("");
}

/// Messages per second over the messages received in [t0_s, t1_s].
inline double Rate(const std::vector<Received>& received, double t0_s, double t1_s) {
  std::size_t n = 0;
  for (const Received& r : received) {
    if (r.wall_s >= t0_s && r.wall_s <= t1_s) ++n;
  }
  return static_cast<double>(n) / (t1_s - t0_s);
}

}  // namespace tsa_test
