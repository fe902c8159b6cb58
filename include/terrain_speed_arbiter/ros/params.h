// The node's parameters: the only place that reads the parameter server.
// They fill NodeOptions once at start; the node refuses to start on invalid values, saying which.
#pragma once

#include <string>

#include <ros/node_handle.h>

#include "terrain_speed_arbiter/core/arbiter.h"
#include "terrain_speed_arbiter/core/common/status.h"
#include "terrain_speed_arbiter/core/decision/driven_ride_check.h"

namespace tsa {

/// Everything the node is configured with (config/arbiter.yaml documents each parameter). The
/// arbiter's own options keep their core defaults; the parameter that sets each is named beside it.
struct NodeOptions {
  std::string map_type = "grid_map";    ///< grid_map | cloud | octomap
  std::string map_layer = "elevation";  ///< GridMap layer holding heights
  std::string variance_layer = "variance";  ///< GridMap layer holding their variances [m^2]; "" = none
  /// Holes of up to this many cells along a row or column of the converted map are filled from their
  /// neighbours (every map type), in [0, kMaxFillHolesCells]; 0 = off
  int fill_holes_max_cells = 2;
  std::string vehicle_file;             ///< vehicle YAML (required)
  std::string database_file;            ///< acceleration database YAML (required)
  std::string modes_file;               ///< operation modes YAML (required)
  std::string initial_mode = "driving"; ///< active mode at start
  double rate_hz = 10.0;                ///< publishing rate [Hz], in (0, 1000]
  double grid_resolution_m = 0.1;       ///< cell size for cloud and octomap maps [m], > 0
  std::string cell_statistic = "mean";  ///< cloud cell height: mean | max | min
  double octomap_min_z_m = -100.0;      ///< octomap columns: lowest occupied voxel considered [m]
  double octomap_max_z_m = 100.0;       ///< octomap columns: highest occupied voxel considered [m]
  /// clouds and octomaps: points and voxels higher than this above the base frame's origin are not the
  /// ground (ceilings, canopies, overhangs) [m], > 0
  double map_max_height_above_base_m = 2.0;
  double tf_timeout_s = 0.5;            ///< transforms older than this are stale [s], > 0
  std::string base_frame = "base_link"; ///< the vehicle's frame (its origin is the vehicle position)
  bool clamp_cmd_vel = false;           ///< also cap cmd_vel_in -> cmd_vel by the commanded limit
  double cmd_vel_timeout_s = 0.5;       ///< clamp: a commanded limit older than this gives zero cmd_vel [s], > 0
  /// The model check (doc/model_check.md): sensor_msgs/Imu topic, "" = off.
  std::string imu_topic;
  bool adapt_to_imu = false;            ///< decide with the model check's scale on the predictions
  double imu_timeout_s = 0.5;           ///< no accepted IMU message for this long: the IMU is stale [s], > 0
  /// model_check_stretch, model_check_run_in, model_check_window, model_check_prior_weight,
  /// model_check_warn_excess, model_check_warn_stretches, model_check_min_scale, model_check_max_scale,
  /// model_check_max_fall (per stretch)
  DrivenRideOptions model_check;
  /// track_width (0: the vehicle's), preview_length, profile_ds, max_gap (tracks); verification,
  /// time_budget, unknown_terrain_speed, a_brake (decision); map_timeout, path_timeout, fallback_speed,
  /// hold_time, rise_rate (fail_safe; a decision stands no longer than the slower input's timeout).
  ArbiterOptions arbiter;

  bool IsValid(std::string* why) const;
};

/// Reads every parameter from `private_nh` (missing ones keep their defaults; a present parameter of
/// the wrong type is an error), then validates. Never throws: the status says which parameter is wrong.
Status LoadNodeOptions(const ros::NodeHandle& private_nh, NodeOptions* options);

}  // namespace tsa
