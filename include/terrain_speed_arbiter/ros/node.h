// The speed_arbiter node (doc/design.md, Thin node): callbacks store the latest input, a worker
// thread converts and decides, a timer publishes at a fixed rate whatever happens. Fail-safe logic
// lives in the core (FailSafeSupervisor); this class only wires ROS to it.
#pragma once

#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include <boost/thread/recursive_mutex.hpp>
#include <diagnostic_updater/diagnostic_updater.h>
#include <dynamic_reconfigure/server.h>
#include <geometry_msgs/Twist.h>
#include <grid_map_msgs/GridMap.h>
#include <nav_msgs/Path.h>
#include <octomap_msgs/Octomap.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/String.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/Marker.h>

#include "terrain_speed_arbiter/SetMode.h"
#include "terrain_speed_arbiter/SpeedArbiterConfig.h"
#include "terrain_speed_arbiter/SpeedLimits.h"
#include "terrain_speed_arbiter/core/arbiter.h"
#include "terrain_speed_arbiter/core/decision/fail_safe_supervisor.h"
#include "terrain_speed_arbiter/core/decision/operation_modes.h"
#include "terrain_speed_arbiter/core/live_settings.h"
#include "terrain_speed_arbiter/core/terrain/height_grid.h"
#include "terrain_speed_arbiter/ros/guarded_message.h"
#include "terrain_speed_arbiter/ros/imu_model_check.h"
#include "terrain_speed_arbiter/ros/params.h"

namespace tsa {

/// The node. Construction reads and validates the parameters and loads the vehicle, modes and database;
/// it throws std::invalid_argument on invalid configuration (the main() reports it and exits).
/// A database that fails to load is not fatal: the node runs and publishes FAILSAFE with the reason.
class SpeedArbiterNode {
 public:
  SpeedArbiterNode(ros::NodeHandle nh, ros::NodeHandle private_nh);
  ~SpeedArbiterNode();
  SpeedArbiterNode(const SpeedArbiterNode&) = delete;
  SpeedArbiterNode& operator=(const SpeedArbiterNode&) = delete;

 private:
  // Callbacks: store and stamp, nothing heavy.
  void OnGridMap(const grid_map_msgs::GridMap::ConstPtr& msg);
  void OnCloud(const sensor_msgs::PointCloud2::ConstPtr& msg);
  void OnOctomap(const octomap_msgs::Octomap::ConstPtr& msg);
  void OnPath(const nav_msgs::Path::ConstPtr& msg);
  // The map and path topics arrive through the wire check (guarded_message.h): refused bytes reject
  // the input with the reason, checked ones go on to the callbacks above.
  template <class M>
  ros::Subscriber GuardedSubscribe(const std::string& topic, void (SpeedArbiterNode::*next)(const boost::shared_ptr<const M>&));
  template <class M>
  void OnGuardedMap(const boost::shared_ptr<const Guarded<M>>& guarded, void (SpeedArbiterNode::*next)(const boost::shared_ptr<const M>&));
  void OnGuardedPath(const boost::shared_ptr<const Guarded<nav_msgs::Path>>& guarded);
  void OnModeTopic(const std_msgs::String::ConstPtr& msg);
  bool OnSetMode(terrain_speed_arbiter::SetMode::Request& request, terrain_speed_arbiter::SetMode::Response& response);
  void OnCmdVel(const geometry_msgs::Twist::ConstPtr& msg);
  void OnTimer(const ros::TimerEvent& event);

  // Worker: map conversion, track extraction and the decision, off the callback thread. DecideOnce
  // returns true when it handled a map not handled before (its outcome is published at once).
  void WorkerLoop();
  bool DecideOnce();
  // One publishing cycle: tf health, the supervisor's step, speed_limit(s), markers, diagnostics.
  // The timer's cycle is skipped when the worker published less than half a period ago.
  void PublishCycle(bool from_worker);
  bool SwitchMode(const std::string& mode, std::string* message);
  void MapArrived(double stamp_s, const std::string& frame_id);
  Status TfHealth(const std::string& path_frame);
  void Publish(const SupervisorOutput& out, const ros::Time& now);
  void Diagnose(diagnostic_updater::DiagnosticStatusWrapper& status);
  // Live tuning (node_live_tuning.cpp): the dynamic_reconfigure server, started last in the constructor;
  // a change is validated (ApplyLiveSettings), refused whole or applied: the arbiter rebuilt when the modes
  // or the decision's options change, the supervisor retuned, the active mode switched; the commanded limit
  // cannot rise until a decision made with the change.
  void StartLiveTuning();
  void OnReconfigure(terrain_speed_arbiter::SpeedArbiterConfig& config, std::uint32_t level);
  // The server's config from the settings in force (after a mode switch by topic or service).
  void PublishLiveSettings();

  ros::NodeHandle nh_;
  ros::NodeHandle private_nh_;
  NodeOptions options_;
  std::vector<OperationMode> modes_;
  Status database_status_;
  std::shared_ptr<const Arbiter> arbiter_;  // empty when the database is unusable; replaced by live tuning (mutex_)

  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  ros::Subscriber map_subscriber_, map_full_subscriber_, path_subscriber_, mode_subscriber_, cmd_vel_subscriber_;
  ros::Publisher speed_limit_publisher_, speed_limits_publisher_, markers_publisher_, cmd_vel_publisher_;
  ros::ServiceServer set_mode_service_;
  ros::Timer timer_;
  diagnostic_updater::Updater diagnostics_;
  std::unique_ptr<ImuModelCheck> model_check_;  // with imu_topic and a usable database
  boost::recursive_mutex reconfigure_mutex_;  // dynamic_reconfigure's, held while its callback runs
  std::unique_ptr<dynamic_reconfigure::Server<terrain_speed_arbiter::SpeedArbiterConfig>> reconfigure_server_;

  // Shared between callbacks, timer and worker; guarded by mutex_.
  std::mutex mutex_;
  std::condition_variable wake_worker_;
  bool stop_ = false;
  bool wake_pending_ = false;  // a map arrived or a tick asked for a decision
  bool worker_busy_ = false;
  FailSafeSupervisor supervisor_;
  grid_map_msgs::GridMap::ConstPtr latest_grid_map_;
  sensor_msgs::PointCloud2::ConstPtr latest_cloud_;
  octomap_msgs::Octomap::ConstPtr latest_octomap_;
  nav_msgs::Path::ConstPtr latest_path_;
  std::uint64_t map_version_ = 0;
  std::string active_mode_;
  std::string map_reason_;   // last map conversion failure, for diagnostics
  std::string path_reason_;  // last path / extraction failure
  std::string tf_reason_;
  SpeedDecisions latest_decisions_;
  std::vector<Eigen::Vector3d> latest_left_track_, latest_right_track_;  // map frame, for the markers
  std::vector<double> latest_track_s_;  // each track point's arc length from the vehicle [m]
  visualization_msgs::Marker latest_terrain_marker_;  // the map decided on, for ~markers (MakeTerrainMarker)
  bool terrain_marker_pending_ = false;               // not published yet
  std::string map_frame_;
  bool has_decisions_ = false;
  ros::Time decided_map_stamp_;  // header stamp of the map latest_decisions_ were made on
  std::string path_frame_;
  double last_solve_time_s_ = 0.0;
  double last_commanded_mps_ = 0.0;
  ros::Time last_publish_time_;
  ArbiterStatus last_status_ = ArbiterStatus::kFailsafe;
  std::mutex cycle_mutex_;  // one publishing cycle at a time (timer and worker); taken before mutex_
  LiveConfiguration live_;          // the settings in force (modes, options, active mode)
  std::uint64_t live_generation_ = 0;  // counts the changes taken
  bool live_started_ = false;       // the server's first call (the start-up settings) is not a change
  std::string reconfigure_reason_;  // why the latest change was refused, for diagnostics

  // Worker-only state.
  std::uint64_t converted_map_version_ = 0;
  HeightGrid grid_;  // cloud and octomap: the whole converted map; grid_map: the preview corridor
  DecisionWorkspace workspace_{DecisionClock::Steady()};
  bool grid_valid_ = false;
  std::thread worker_;
};

}  // namespace tsa
