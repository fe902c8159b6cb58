// The node's parameters: the only place that reads the parameter server.
// They fill NodeOptions once at start; the node refuses to start on invalid values, saying which.
#pragma once

#include <string>

#include <ros/node_handle.h>

#include "terrain_speed_arbiter/core/common/status.h"

namespace tsa {

/// Everything the node is configured with (config/arbiter.yaml documents each parameter).
struct NodeOptions {
  std::string map_type = "grid_map";    ///< grid_map | cloud | octomap
  std::string map_layer = "elevation";  ///< GridMap layer holding heights
  std::string vehicle_file;             ///< vehicle YAML (required)
  std::string database_file;            ///< acceleration database YAML (required)
  std::string modes_file;               ///< operation modes YAML (required)
  std::string initial_mode = "driving"; ///< active mode at start
  double rate_hz = 10.0;                ///< publishing rate [Hz], in (0, 1000]
  double preview_length_m = 30.0;       ///< previewed path length [m], > 0
  double track_width_m = 1.6;           ///< distance between the wheel tracks [m], > 0
  double profile_ds_m = 0.0;            ///< track sample spacing [m]; 0 = half the grid resolution (>= 0.02)
  double max_gap_m = 0.5;               ///< unknown gaps up to this are filled linearly [m], >= 0
  double grid_resolution_m = 0.1;       ///< cell size for cloud and octomap maps [m], > 0
  std::string cell_statistic = "mean";  ///< cloud cell height: mean | max | min
  double octomap_min_z_m = -100.0;      ///< octomap columns: lowest occupied voxel considered [m]
  double octomap_max_z_m = 100.0;       ///< octomap columns: highest occupied voxel considered [m]
  /// clouds and octomaps: points and voxels higher than this above the base frame's origin are not the
  /// ground (ceilings, canopies, overhangs) [m], > 0
  double map_max_height_above_base_m = 2.0;
  bool verification = false;            ///< simulate the preview to verify every decision
  double time_budget_s = 0.03;          ///< wall time for one mode's simulation search [s], > 0
  double map_timeout_s = 1.0;           ///< map older than this is stale [s], > 0
  double path_timeout_s = 2.0;          ///< path older than this is stale [s], > 0
  double tf_timeout_s = 0.5;            ///< transforms older than this are stale [s], > 0
  double fallback_speed_mps = 0.0;      ///< commanded when inputs are missing, stale or invalid [m/s], >= 0
  double unknown_terrain_speed_mps = 1.0;  ///< speed over unknown stretches of the preview [m/s], >= 0
  double hold_time_s = 1.0;             ///< the limit rises only this long after it last fell [s], >= 0
  double rise_rate_mps2 = 1.0;          ///< and at most this fast [m/s per s], > 0
  double a_brake_mps2 = 2.0;            ///< braking deceleration of the speed profile [m/s^2], > 0
  std::string base_frame = "base_link"; ///< the vehicle's frame (its origin is the vehicle position)
  bool clamp_cmd_vel = false;           ///< also cap cmd_vel_in -> cmd_vel by the commanded limit
  double cmd_vel_timeout_s = 0.5;       ///< clamp: a commanded limit older than this gives zero cmd_vel [s], > 0

  bool IsValid(std::string* why) const;
};

/// Reads every parameter from `private_nh` (missing ones keep their defaults; a present parameter of
/// the wrong type is an error), then validates. Never throws: the status says which parameter is wrong.
Status LoadNodeOptions(const ros::NodeHandle& private_nh, NodeOptions* options);

}  // namespace tsa
