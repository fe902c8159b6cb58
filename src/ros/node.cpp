#include "terrain_speed_arbiter/ros/node.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <geometry_msgs/PoseStamped.h>
#include <std_msgs/Float64.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>
#include <visualization_msgs/MarkerArray.h>

#include "terrain_speed_arbiter/adapters/frame_id.h"
#include "terrain_speed_arbiter/adapters/grid_map_height_grid.h"
#include "terrain_speed_arbiter/adapters/octomap_height_grid.h"
#include "terrain_speed_arbiter/adapters/pcl_height_grid.h"
#include "terrain_speed_arbiter/core/decision/twist_clamp.h"
#include "terrain_speed_arbiter/ros/conversions.h"

namespace tsa {
namespace {

NodeOptions ReadOptions(const ros::NodeHandle& private_nh) {
  NodeOptions options;
  const Status status = LoadNodeOptions(private_nh, &options);
  if (!status.ok) throw std::invalid_argument(status.reason);
  return options;
}

}  // namespace

SpeedArbiterNode::SpeedArbiterNode(ros::NodeHandle nh, ros::NodeHandle private_nh)
    : nh_(nh),
      private_nh_(private_nh),
      options_(ReadOptions(private_nh)),
      tf_listener_(tf_buffer_),
      supervisor_(options_.arbiter.fail_safe) {
  ArbiterFiles files;
  files.vehicle_file = options_.vehicle_file;
  files.database_file = options_.database_file;
  files.modes_file = options_.modes_file;
  ArbiterLoadResult loaded = Arbiter::Load(files, options_.arbiter);
  if (!loaded.status.ok) throw std::invalid_argument(loaded.status.reason);
  modes_ = loaded.modes;
  if (FindMode(modes_, options_.initial_mode) == nullptr) {
    throw std::invalid_argument("initial_mode: '" + options_.initial_mode + "' is not one of " + ModeNames(modes_));
  }
  active_mode_ = options_.initial_mode;
  database_status_ = loaded.database;
  arbiter_ = std::move(loaded.arbiter);
  if (arbiter_) {
    ROS_INFO_STREAM("speed_arbiter: passability of " << arbiter_->vehicle().name << ":\n"
                                                     << arbiter_->decider().passability().description);
    ROS_INFO_STREAM("speed_arbiter: track width " << arbiter_->track_width_m() << " m");
  } else {
    ROS_ERROR_STREAM("speed_arbiter: database unusable, publishing the fallback speed: " << database_status_.reason);
  }
  for (const std::string& warning : loaded.warnings) ROS_WARN_STREAM("speed_arbiter: " << warning);

  if (options_.map_type == "grid_map") {
    map_subscriber_ = GuardedSubscribe<grid_map_msgs::GridMap>("elevation_map", &SpeedArbiterNode::OnGridMap);
  } else if (options_.map_type == "cloud") {
    map_subscriber_ = GuardedSubscribe<sensor_msgs::PointCloud2>("terrain_cloud", &SpeedArbiterNode::OnCloud);
  } else {
    map_subscriber_ = GuardedSubscribe<octomap_msgs::Octomap>("octomap_binary", &SpeedArbiterNode::OnOctomap);
    map_full_subscriber_ = GuardedSubscribe<octomap_msgs::Octomap>("octomap_full", &SpeedArbiterNode::OnOctomap);
  }
  path_subscriber_ = nh_.subscribe<Guarded<nav_msgs::Path>>("plan", 1, &SpeedArbiterNode::OnGuardedPath, this);
  mode_subscriber_ = nh_.subscribe("operation_mode", 10, &SpeedArbiterNode::OnModeTopic, this);
  speed_limit_publisher_ = nh_.advertise<std_msgs::Float64>("speed_limit", 10);
  speed_limits_publisher_ = nh_.advertise<terrain_speed_arbiter::SpeedLimits>("speed_limits", 10);
  markers_publisher_ = private_nh_.advertise<visualization_msgs::MarkerArray>("markers", 2);
  set_mode_service_ = private_nh_.advertiseService("set_mode", &SpeedArbiterNode::OnSetMode, this);
  if (options_.clamp_cmd_vel) {
    cmd_vel_subscriber_ = nh_.subscribe("cmd_vel_in", 10, &SpeedArbiterNode::OnCmdVel, this);
    cmd_vel_publisher_ = nh_.advertise<geometry_msgs::Twist>("cmd_vel", 10);
  }
  if (!options_.imu_topic.empty()) {
    if (arbiter_) {
      model_check_ = std::make_unique<ImuModelCheck>(nh_, private_nh_, options_, arbiter_, tf_buffer_);
    } else {
      ROS_WARN_STREAM("speed_arbiter: no model check on " << options_.imu_topic << ": the database is unusable");
    }
  }
  diagnostics_.setHardwareID("terrain_speed_arbiter");
  diagnostics_.add("speed arbiter", this, &SpeedArbiterNode::Diagnose);

  live_.modes = modes_;
  live_.options = options_.arbiter;
  live_.active_mode = active_mode_;
  StartLiveTuning();
  timer_ = nh_.createTimer(ros::Duration(1.0 / options_.rate_hz), &SpeedArbiterNode::OnTimer, this);
  worker_ = std::thread(&SpeedArbiterNode::WorkerLoop, this);
  ROS_INFO_STREAM("speed_arbiter: map_type " << options_.map_type << ", modes " << ModeNames(modes_) << ", active "
                                              << active_mode_ << ", " << options_.rate_hz << " Hz, verification "
                                              << (options_.arbiter.decision.verify ? "on" : "off"));
}

SpeedArbiterNode::~SpeedArbiterNode() {
  reconfigure_server_.reset();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_worker_.notify_all();
  if (worker_.joinable()) worker_.join();
}

void SpeedArbiterNode::MapArrived(double stamp_s, const std::string& frame_id) {
  const Status recorded = supervisor_.MapReceived(stamp_s, ros::Time::now().toSec());
  if (!recorded.ok) {
    map_reason_ = recorded.reason;
    ROS_WARN_STREAM_THROTTLE(2.0, "speed_arbiter: map rejected: " << recorded.reason);
    return;
  }
  if (NormalizeFrameId(frame_id).empty()) {
    supervisor_.MapRejected();
    map_reason_ = "map has no frame id";
    return;
  }
  ++map_version_;
}

template <class M>
ros::Subscriber SpeedArbiterNode::GuardedSubscribe(const std::string& topic,
                                                   void (SpeedArbiterNode::*next)(const boost::shared_ptr<const M>&)) {
  // A bare lambda is ambiguous among subscribe's overloads: give it as the boost::function it becomes.
  const boost::function<void(const boost::shared_ptr<const Guarded<M>>&)> callback =
      [this, next](const boost::shared_ptr<const Guarded<M>>& guarded) { OnGuardedMap(guarded, next); };
  return nh_.subscribe<Guarded<M>>(topic, 1, callback);
}

template <class M>
void SpeedArbiterNode::OnGuardedMap(const boost::shared_ptr<const Guarded<M>>& guarded,
                                    void (SpeedArbiterNode::*next)(const boost::shared_ptr<const M>&)) {
  if (guarded->wire.ok) return (this->*next)(guarded->message);
  std::lock_guard<std::mutex> lock(mutex_);
  supervisor_.MapRejected();
  map_reason_ = guarded->wire.reason;
  ROS_WARN_STREAM_THROTTLE(2.0, "speed_arbiter: map refused before deserializing: " << guarded->wire.reason);
}

void SpeedArbiterNode::OnGuardedPath(const boost::shared_ptr<const Guarded<nav_msgs::Path>>& guarded) {
  if (guarded->wire.ok) return OnPath(guarded->message);
  std::lock_guard<std::mutex> lock(mutex_);
  supervisor_.PathRejected();
  path_reason_ = guarded->wire.reason;
  ROS_WARN_STREAM_THROTTLE(2.0, "speed_arbiter: path refused before deserializing: " << guarded->wire.reason);
}

// The map callbacks keep the message's shared pointer (no copy) and wake the worker, so that a new map
// is decided on as soon as it arrives instead of at the next tick.
void SpeedArbiterNode::OnGridMap(const grid_map_msgs::GridMap::ConstPtr& msg) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    latest_grid_map_ = msg;
    MapArrived(msg->info.header.stamp.toSec(), msg->info.header.frame_id);
    wake_pending_ = true;
  }
  wake_worker_.notify_one();
}

void SpeedArbiterNode::OnCloud(const sensor_msgs::PointCloud2::ConstPtr& msg) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    latest_cloud_ = msg;
    MapArrived(msg->header.stamp.toSec(), msg->header.frame_id);
    wake_pending_ = true;
  }
  wake_worker_.notify_one();
}

void SpeedArbiterNode::OnOctomap(const octomap_msgs::Octomap::ConstPtr& msg) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    latest_octomap_ = msg;
    MapArrived(msg->header.stamp.toSec(), msg->header.frame_id);
    wake_pending_ = true;
  }
  wake_worker_.notify_one();
}

void SpeedArbiterNode::OnPath(const nav_msgs::Path::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  const Status recorded = supervisor_.PathReceived(msg->header.stamp.toSec(), ros::Time::now().toSec());
  if (!recorded.ok) {
    path_reason_ = recorded.reason;
    ROS_WARN_STREAM_THROTTLE(2.0, "speed_arbiter: path rejected: " << recorded.reason);
    return;
  }
  latest_path_ = msg;
  path_frame_ = NormalizeFrameId(msg->header.frame_id);
}

bool SpeedArbiterNode::SwitchMode(const std::string& mode, std::string* message) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (FindMode(modes_, mode) == nullptr) {
    *message = "unknown mode '" + mode + "'; known modes: " + ModeNames(modes_) + "; active mode stays " + active_mode_;
    return false;
  }
  active_mode_ = mode;
  live_.active_mode = mode;
  // The new mode's speed from the latest decision (every mode is decided each cycle).
  supervisor_.ClearDecision();
  if (has_decisions_) {
    for (const ModeDecision& decision : latest_decisions_.modes) {
      if (decision.mode == mode) {
        supervisor_.DecisionMade(decision.status, decision.max_speed_mps, decision.degraded, decision.reason,
                                 ros::Time::now().toSec());
      }
    }
  }
  *message = "active mode: " + mode;
  return true;
}

void SpeedArbiterNode::OnModeTopic(const std_msgs::String::ConstPtr& msg) {
  std::string message;
  if (SwitchMode(msg->data, &message)) {
    PublishLiveSettings();
    ROS_INFO_STREAM("speed_arbiter: " << message);
  } else {
    ROS_WARN_STREAM("speed_arbiter: " << message);
  }
}

bool SpeedArbiterNode::OnSetMode(terrain_speed_arbiter::SetMode::Request& request,
                                 terrain_speed_arbiter::SetMode::Response& response) {
  response.success = SwitchMode(request.mode, &response.message);
  if (response.success) PublishLiveSettings();
  return true;
}

// cmd_vel_in -> cmd_vel, capped by the commanded limit (ClampLimitMps, ClampTwist).
void SpeedArbiterNode::OnCmdVel(const geometry_msgs::Twist::ConstPtr& msg) {
  double limit_mps = 0.0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const double age_s = last_publish_time_.isZero() ? std::numeric_limits<double>::quiet_NaN()
                                                      : (ros::Time::now() - last_publish_time_).toSec();
    limit_mps = ClampLimitMps(last_commanded_mps_, last_status_, age_s, options_.cmd_vel_timeout_s);
  }
  const Twist6 in{msg->linear.x, msg->linear.y, msg->linear.z, msg->angular.x, msg->angular.y, msg->angular.z};
  const Twist6 clamped = ClampTwist(in, limit_mps);
  geometry_msgs::Twist out;
  out.linear.x = clamped.linear_x;
  out.linear.y = clamped.linear_y;
  out.linear.z = clamped.linear_z;
  out.angular.x = clamped.angular_x;
  out.angular.y = clamped.angular_y;
  out.angular.z = clamped.angular_z;
  cmd_vel_publisher_.publish(out);
}

Status SpeedArbiterNode::TfHealth(const std::string& path_frame) {
  if (path_frame.empty()) return Status::Failure("no path frame yet");
  try {
    const geometry_msgs::TransformStamped base =
        tf_buffer_.lookupTransform(path_frame, options_.base_frame, ros::Time(0));
    const double age_s = (ros::Time::now() - base.header.stamp).toSec();
    if (!base.header.stamp.isZero() && age_s > options_.tf_timeout_s) {
      return Status::Failure(path_frame + " -> " + options_.base_frame + " is " + std::to_string(age_s) + " s old");
    }
  } catch (const tf2::TransformException& error) {
    return Status::Failure(error.what());
  }
  return Status::Ok();
}

void SpeedArbiterNode::OnTimer(const ros::TimerEvent&) {
  PublishCycle(false);
  {
    // Between maps the vehicle moves: decide again on the latest map, unless a decision is running.
    std::lock_guard<std::mutex> lock(mutex_);
    if (worker_busy_) return;
    wake_pending_ = true;
  }
  wake_worker_.notify_one();
}

void SpeedArbiterNode::PublishCycle(bool from_worker) {
  std::lock_guard<std::mutex> cycle(cycle_mutex_);
  ros::Time now = ros::Time::now();
  std::string path_frame;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    // A tick queued just before the worker published (and restarted the period) is not needed.
    if (!from_worker && !last_publish_time_.isZero() && now >= last_publish_time_ &&
        (now - last_publish_time_).toSec() < 0.5 / options_.rate_hz) {
      return;
    }
    path_frame = path_frame_;
  }
  const Status tf = TfHealth(path_frame);
  SupervisorOutput out;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    tf_reason_ = tf.ok ? "" : tf.reason;
    // Read under the lock DecisionMade takes: a decision the worker recorded after the read at the top
    // would otherwise be "in the future" and fail the tick.
    now = ros::Time::now();
    out = supervisor_.Step(now.toSec(), database_status_, tf);
    last_commanded_mps_ = out.commanded_speed_mps;
    last_publish_time_ = now;
    last_status_ = out.status;
  }
  Publish(out, now);
  // The fixed rate counts from this publication: a decision on a new map goes out when it is ready
  // (the end-to-end latency), and the timer publishes whenever no new map was decided for a period.
  if (from_worker) timer_.setPeriod(ros::Duration(1.0 / options_.rate_hz), true);
  diagnostics_.update();
}

void SpeedArbiterNode::WorkerLoop() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    wake_worker_.wait(lock, [this] { return stop_ || wake_pending_; });
    if (stop_) break;
    wake_pending_ = false;
    worker_busy_ = true;
    lock.unlock();
    const bool new_map = DecideOnce();
    if (new_map) PublishCycle(true);
    lock.lock();
    worker_busy_ = false;
  }
}

bool SpeedArbiterNode::DecideOnce() {
  std::shared_ptr<const Arbiter> arbiter;
  std::uint64_t generation = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    arbiter = arbiter_;
    generation = live_generation_;
  }
  if (!arbiter) return false;
  grid_map_msgs::GridMap::ConstPtr grid_map;
  sensor_msgs::PointCloud2::ConstPtr cloud;
  octomap_msgs::Octomap::ConstPtr octomap;
  nav_msgs::Path::ConstPtr path;
  std::uint64_t version = 0;
  std::string active;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    grid_map = latest_grid_map_;
    cloud = latest_cloud_;
    octomap = latest_octomap_;
    path = latest_path_;
    version = map_version_;
    active = active_mode_;
  }
  if (version == 0 || !path) return false;
  const bool new_map = version != converted_map_version_;
  // Clouds and octrees keep the ground only: nothing higher than map_max_height_above_base above the
  // vehicle (ceilings, canopies, overhangs). Where the vehicle stands comes from tf at the map's conversion.
  double band_top_z_m = std::numeric_limits<double>::infinity();
  if (!grid_map && new_map) {
    const std::string frame = NormalizeFrameId(cloud ? cloud->header.frame_id : octomap->header.frame_id);
    try {
      const geometry_msgs::TransformStamped base = tf_buffer_.lookupTransform(frame, options_.base_frame, ros::Time(0));
      band_top_z_m = base.transform.translation.z + options_.map_max_height_above_base_m;
    } catch (const tf2::TransformException& error) {
      std::lock_guard<std::mutex> lock(mutex_);
      tf_reason_ = error.what();
      supervisor_.DecisionMade(Status::Failure(std::string("tf: ") + error.what()), 0.0, false, "", ros::Time::now().toSec());
      return false;  // converted again once the vehicle's transform is there
    }
  }
  converted_map_version_ = version;
  // A map the worker rejects must fail the decision: the one made on the previous map must not stand
  // again when the next (equally bad) map refreshes the map's freshness.
  const auto reject_map = [this, version](const std::string& reason) {
    std::lock_guard<std::mutex> lock(mutex_);
    map_reason_ = reason;
    if (map_version_ == version) supervisor_.MapRejected();  // not when a newer map came meanwhile
    supervisor_.DecisionMade(Status::Failure("map: " + reason), 0.0, false, "", ros::Time::now().toSec());
    ROS_WARN_STREAM_THROTTLE(2.0, "speed_arbiter: map unusable: " << reason);
  };
  // grid_map: converted per decision over the preview corridor only (a 200 m map at 0.1 m is 4 M
  // cells, the 30 m preview a few ten thousand); cloud and octomap: binned once per map.
  if (!grid_map && new_map) {
    HeightGridResult converted;
    if (cloud) {
      CloudGridOptions options;
      options.resolution_m = options_.grid_resolution_m;
      options.statistic = ParseCellStatistic(options_.cell_statistic);
      options.z_max_m = band_top_z_m;
      options.fill_holes_max_cells = options_.fill_holes_max_cells;
      converted = CloudToHeightGrid(*cloud, options);
    } else if (octomap) {
      OctomapGridOptions options;
      // grid_resolution applies to octomaps too (config/arbiter.yaml); a tree coarser than it keeps its own.
      if (std::isfinite(octomap->resolution) && options_.grid_resolution_m >= octomap->resolution) {
        options.resolution_m = options_.grid_resolution_m;
      }
      options.statistic = ParseCellStatistic(options_.cell_statistic);
      options.z_min_m = options_.octomap_min_z_m;
      options.z_max_m = std::min(options_.octomap_max_z_m, band_top_z_m);
      if (!(options.z_min_m < options.z_max_m)) options.z_min_m = options.z_max_m - 1.0;  // the vehicle is below octomap_min_z
      options.fill_holes_max_cells = options_.fill_holes_max_cells;
      converted = OctomapToHeightGrid(*octomap, options);
    }
    if (converted.status.ok && converted.filled_cells > 0) {
      ROS_DEBUG_STREAM("speed_arbiter: " << converted.filled_cells << " cells filled across holes of up to "
                                         << options_.fill_holes_max_cells << " cells");
    }
    if (converted.status.ok && converted.above_band > 0) {
      ROS_DEBUG_STREAM("speed_arbiter: " << converted.above_band << " points or voxels above z " << band_top_z_m
                                         << " m (map_max_height_above_base over the vehicle) left out");
    }
    grid_valid_ = converted.status.ok;
    if (converted.status.ok) {
      grid_ = std::move(converted.grid);
    } else {
      reject_map(converted.status.reason);
    }
  }
  if (!grid_map && !grid_valid_) return new_map;
  const std::string map_frame = grid_map ? NormalizeFrameId(grid_map->info.header.frame_id) : grid_.frame_id();
  const ros::Time map_stamp = grid_map ? grid_map->info.header.stamp : cloud ? cloud->header.stamp : octomap->header.stamp;

  // Path and vehicle into the map frame.
  const std::string path_frame = NormalizeFrameId(path->header.frame_id);
  std::vector<Eigen::Vector2d> path_xy;
  Eigen::Vector2d vehicle_xy;
  double vehicle_stamp_s = 0.0;
  try {
    const geometry_msgs::TransformStamped path_to_map = tf_buffer_.lookupTransform(map_frame, path_frame, ros::Time(0));
    for (const geometry_msgs::PoseStamped& pose : path->poses) {
      geometry_msgs::Point point;
      tf2::doTransform(pose.pose.position, point, path_to_map);
      path_xy.emplace_back(point.x, point.y);
    }
    const geometry_msgs::TransformStamped base = tf_buffer_.lookupTransform(map_frame, options_.base_frame, ros::Time(0));
    vehicle_xy = Eigen::Vector2d(base.transform.translation.x, base.transform.translation.y);
    vehicle_stamp_s = base.header.stamp.toSec();
  } catch (const tf2::TransformException& error) {
    std::lock_guard<std::mutex> lock(mutex_);
    tf_reason_ = error.what();
    supervisor_.DecisionMade(Status::Failure(std::string("tf: ") + error.what()), 0.0, false, "", ros::Time::now().toSec());
    return new_map;
  }
  const auto fail_tracks = [this](const std::string& reason) {
    std::lock_guard<std::mutex> lock(mutex_);
    path_reason_ = reason;
    supervisor_.DecisionMade(Status::Failure("tracks: " + reason), 0.0, false, "", ros::Time::now().toSec());
  };
  if (grid_map) {
    const TrackCorridorResult corridor = arbiter->Corridor(path_xy, vehicle_xy);
    if (!corridor.status.ok) {
      fail_tracks(corridor.status.reason);
      return new_map;
    }
    GridMapOptions options;
    options.layer = options_.map_layer;
    options.variance_layer = options_.variance_layer;
    options.fill_holes_max_cells = options_.fill_holes_max_cells;
    options.region_min_x_m = corridor.bounds.min_x_m;
    options.region_max_x_m = corridor.bounds.max_x_m;
    options.region_min_y_m = corridor.bounds.min_y_m;
    options.region_max_y_m = corridor.bounds.max_y_m;
    HeightGridResult converted = GridMapToHeightGrid(*grid_map, options);
    if (converted.outside_region) {
      fail_tracks("the preview lies outside the map: " + converted.status.reason);
      return new_map;
    }
    if (!converted.status.ok) {
      reject_map(converted.status.reason);
      return new_map;
    }
    if (converted.variance_layer_absent) {
      ROS_WARN_STREAM_ONCE("speed_arbiter: the grid_map has no variance layer '"
                           << options_.variance_layer << "' (variance_layer): its heights are taken without a stated "
                                                         "noise (set variance_layer to \"\" when the map never has one)");
    }
    if (converted.invalid_variances > 0) {
      ROS_DEBUG_STREAM("speed_arbiter: " << converted.invalid_variances << " cells of layer '" << options_.variance_layer
                                         << "' are negative, NaN or infinite: their variance is unknown");
    }
    grid_ = std::move(converted.grid);
  }
  const auto start = std::chrono::steady_clock::now();
  const double ride_scale = model_check_ ? model_check_->DecisionScale() : 1.0;
  ArbiterDecision decided = arbiter->Decide(grid_, path_xy, vehicle_xy, &workspace_, ride_scale);
  const double solve_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!decided.status.ok) {
    fail_tracks(decided.tracks.status.reason);
    return new_map;
  }
  const TrackExtractionResult& tracks = decided.tracks;
  SpeedDecisions& decisions = decided.decisions;
  if (model_check_) {
    model_check_->AddPreview(tracks.profiles, tracks.profiles.s_start_m + tracks.profiles.behind_vehicle_m, vehicle_xy,
                             grid_.frame_id(), vehicle_stamp_s);
  }
  // The map for RViz, built before the lock (up to 20000 cells).
  const bool draw_map = new_map && markers_publisher_.getNumSubscribers() > 0;
  visualization_msgs::Marker terrain_marker = draw_map ? MakeTerrainMarker(grid_, map_stamp) : visualization_msgs::Marker();

  std::lock_guard<std::mutex> lock(mutex_);
  last_solve_time_s_ = solve_s;
  if (generation == live_generation_) supervisor_.ReleaseSettingsHold();  // decided with the settings in force
  for (const ModeDecision& decision : decisions.modes) {
    if (decision.mode == active_mode_) {
      supervisor_.DecisionMade(decision.status, decision.max_speed_mps, decision.degraded, decision.reason,
                               ros::Time::now().toSec());
    }
  }
  latest_decisions_ = std::move(decisions);
  has_decisions_ = true;
  if (draw_map) {
    latest_terrain_marker_ = std::move(terrain_marker);
    terrain_marker_pending_ = true;
  }
  decided_map_stamp_ = map_stamp;
  map_frame_ = grid_.frame_id();
  latest_left_track_.clear();
  latest_right_track_.clear();
  latest_track_s_.clear();
  for (std::size_t i = 0; i < tracks.profiles.size(); ++i) {
    latest_left_track_.emplace_back(tracks.left_xy_m[i].x(), tracks.left_xy_m[i].y(), tracks.profiles.z_left_m[i]);
    latest_right_track_.emplace_back(tracks.right_xy_m[i].x(), tracks.right_xy_m[i].y(), tracks.profiles.z_right_m[i]);
    latest_track_s_.push_back(tracks.profiles.s_m(i) - tracks.profiles.s_start_m - tracks.profiles.behind_vehicle_m);
  }
  return new_map;
}

void SpeedArbiterNode::Publish(const SupervisorOutput& out, const ros::Time& now) {
  std_msgs::Float64 speed;
  speed.data = out.commanded_speed_mps;
  speed_limit_publisher_.publish(speed);

  terrain_speed_arbiter::SpeedLimits limits;
  std::vector<Eigen::Vector3d> left, right;
  std::vector<double> track_s;
  std::string map_frame;
  visualization_msgs::Marker terrain;
  bool terrain_pending = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    // The stamp of the map the published decision was made on (the fallback: now).
    const bool decided = has_decisions_ && out.status != ArbiterStatus::kFailsafe;
    limits.header.stamp = decided && !decided_map_stamp_.isZero() ? decided_map_stamp_ : now;
    limits.header.frame_id = path_frame_;
    limits.active_mode = active_mode_;
    if (decided) {
      FillSpeedLimits(latest_decisions_, active_mode_, &limits);
    } else {
      FillFallbackLimits(modes_, std::min(options_.arbiter.fail_safe.fallback_speed_mps, out.commanded_speed_mps), &limits);
      if (has_decisions_) FillRoadAssessment(latest_decisions_.road, &limits.road);
    }
    left = latest_left_track_;
    right = latest_right_track_;
    terrain_pending = terrain_marker_pending_;
    if (terrain_pending) terrain = latest_terrain_marker_;
    terrain_marker_pending_ = false;
    track_s = latest_track_s_;
    map_frame = map_frame_;
  }
  limits.commanded_speed = out.commanded_speed_mps;
  limits.status = static_cast<std::uint8_t>(out.status);
  limits.reason = out.reason;
  speed_limits_publisher_.publish(limits);
  if (markers_publisher_.getNumSubscribers() > 0) {
    visualization_msgs::MarkerArray markers = MakeMarkers(limits, left, right, track_s, map_frame, now);
    if (terrain_pending) markers.markers.push_back(terrain);  // the map, once per map decided on
    markers_publisher_.publish(markers);
  }
}

void SpeedArbiterNode::Diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) {
  std::lock_guard<std::mutex> lock(mutex_);
  const double now = ros::Time::now().toSec();
  const Status map = supervisor_.map_monitor().Check(now);
  const Status path = supervisor_.path_monitor().Check(now);
  if (last_status_ == ArbiterStatus::kFailsafe) {
    status.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "FAILSAFE");
  } else if (last_status_ == ArbiterStatus::kDegraded) {
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN, "DEGRADED");
  } else {
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, "OK");
  }
  status.add("active mode", active_mode_);
  status.add("commanded speed [m/s]", last_commanded_mps_);
  status.add("map age [s]", supervisor_.map_monitor().AgeS(now));
  status.add("map", map.ok ? std::string("ok") : map.reason);
  status.add("last map problem", map_reason_);
  status.add("path age [s]", supervisor_.path_monitor().AgeS(now));
  status.add("path", path.ok ? std::string("ok") : path.reason);
  status.add("last path problem", path_reason_);
  status.add("tf", tf_reason_.empty() ? std::string("ok") : tf_reason_);
  status.add("database", database_status_.ok ? options_.database_file : database_status_.reason);
  status.add("solve time [s]", last_solve_time_s_);
  status.add("live tuning", reconfigure_reason_.empty() ? std::string("ok") : "last change refused: " + reconfigure_reason_);
  if (model_check_) model_check_->Diagnose(status, now);
}

}  // namespace tsa
