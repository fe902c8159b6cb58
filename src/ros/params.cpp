#include "terrain_speed_arbiter/ros/params.h"

#include <algorithm>
#include <cmath>

#include <xmlrpcpp/XmlRpcValue.h>

#include "terrain_speed_arbiter/core/common/check.h"
#include "terrain_speed_arbiter/core/terrain/height_grid.h"

namespace tsa {
namespace {

// Reads `name` into `value` if present. False (with `why`) when present with another type.
bool ReadDouble(const ros::NodeHandle& nh, const std::string& name, double* value, std::string* why) {
  if (!nh.hasParam(name)) return true;
  double number = 0.0;
  if (nh.getParam(name, number)) {
    *value = number;
    return true;
  }
  int integer = 0;
  if (nh.getParam(name, integer)) {
    *value = integer;
    return true;
  }
  return Invalid(why, "parameter ~" + name + ": expected a number");
}

// Only an integer: roscpp's getParam(int) would round a number such as 2.5 silently.
bool ReadInt(const ros::NodeHandle& nh, const std::string& name, int* value, std::string* why) {
  if (!nh.hasParam(name)) return true;
  XmlRpc::XmlRpcValue raw;
  if (nh.getParam(name, raw) && raw.getType() == XmlRpc::XmlRpcValue::TypeInt) {
    *value = static_cast<int>(raw);
    return true;
  }
  return Invalid(why, "parameter ~" + name + ": expected an integer");
}

bool ReadBool(const ros::NodeHandle& nh, const std::string& name, bool* value, std::string* why) {
  if (!nh.hasParam(name)) return true;
  if (nh.getParam(name, *value)) return true;
  return Invalid(why, "parameter ~" + name + ": expected true or false");
}

bool ReadString(const ros::NodeHandle& nh, const std::string& name, std::string* value, std::string* why) {
  if (!nh.hasParam(name)) return true;
  if (nh.getParam(name, *value)) return true;
  return Invalid(why, "parameter ~" + name + ": expected a string");
}

bool Positive(double value) { return std::isfinite(value) && value > 0.0; }
bool NonNegative(double value) { return std::isfinite(value) && value >= 0.0; }

}  // namespace

bool NodeOptions::IsValid(std::string* why) const {
  if (map_type != "grid_map" && map_type != "cloud" && map_type != "octomap") {
    return Invalid(why, "map_type: expected grid_map, cloud or octomap, got '" + map_type + "'");
  }
  if (map_layer.empty()) return Invalid(why, "map_layer: expected a layer name");
  if (variance_layer == map_layer) {
    return Invalid(why, "variance_layer: expected another layer than map_layer '" + map_layer + "' (or \"\" for none)");
  }
  if (fill_holes_max_cells < 0 || fill_holes_max_cells > kMaxFillHolesCells) {
    return Invalid(why, "fill_holes_max_cells: expected an integer in [0, " + std::to_string(kMaxFillHolesCells) +
                            "] cells, got " + std::to_string(fill_holes_max_cells));
  }
  if (vehicle_file.empty()) return Invalid(why, "vehicle_file: expected the path of a vehicle YAML");
  if (database_file.empty()) return Invalid(why, "database_file: expected the path of an acceleration database");
  if (modes_file.empty()) return Invalid(why, "modes_file: expected the path of a modes YAML");
  if (initial_mode.empty()) return Invalid(why, "initial_mode: expected a mode name");
  if (!(Positive(rate_hz) && rate_hz <= 1000.0)) return Invalid(why, "rate: expected a value in (0, 1000] Hz, got " + DescribeValue(rate_hz));
  const ArbiterOptions& a = arbiter;
  const std::pair<const char*, double> positives[] = {
      {"preview_length", a.tracks.preview_length_m},
      {"grid_resolution", grid_resolution_m},
      {"time_budget", a.decision.decision_budget_s},
      {"map_timeout", a.fail_safe.map_timeout_s},
      {"path_timeout", a.fail_safe.path_timeout_s},
      {"tf_timeout", tf_timeout_s},
      {"rise_rate", a.fail_safe.governor.rise_rate_mps2},
      {"a_brake", a.decision.a_brake_mps2},
      {"cmd_vel_timeout", cmd_vel_timeout_s},
      {"map_max_height_above_base", map_max_height_above_base_m}};
  for (const auto& entry : positives) {
    if (!Positive(entry.second)) return Invalid(why, std::string(entry.first) + ": expected a finite value > 0, got " + DescribeValue(entry.second));
  }
  const std::pair<const char*, double> non_negatives[] = {{"track_width", a.track_width_m},
                                                           {"profile_ds", a.tracks.ds_m},
                                                           {"max_gap", a.tracks.max_gap_m},
                                                           {"fallback_speed", a.fail_safe.fallback_speed_mps},
                                                           {"unknown_terrain_speed", a.decision.unknown_terrain_speed_mps},
                                                           {"hold_time", a.fail_safe.governor.hold_time_s}};
  for (const auto& entry : non_negatives) {
    if (!NonNegative(entry.second)) return Invalid(why, std::string(entry.first) + ": expected a finite value >= 0, got " + DescribeValue(entry.second));
  }
  if (!(a.decision.confidence > 0.5 && a.decision.confidence < 0.999)) {
    return Invalid(why, "confidence: expected a probability in (0.5, 0.999), got " + DescribeValue(a.decision.confidence));
  }
  if (cell_statistic != "mean" && cell_statistic != "max" && cell_statistic != "min") {
    return Invalid(why, "cell_statistic: expected mean, max or min, got '" + cell_statistic + "'");
  }
  if (!(std::isfinite(octomap_min_z_m) && std::isfinite(octomap_max_z_m) && octomap_min_z_m < octomap_max_z_m)) {
    return Invalid(why, "octomap_min_z/octomap_max_z: expected finite values with min < max");
  }
  if (base_frame.empty()) return Invalid(why, "base_frame: expected a frame id");
  if (!Positive(imu_timeout_s)) return Invalid(why, "imu_timeout: expected a finite value > 0, got " + DescribeValue(imu_timeout_s));
  if (adapt_to_imu && imu_topic.empty()) return Invalid(why, "adapt_to_imu: needs imu_topic");
  std::string check;
  if (!model_check.IsValid(&check)) return Invalid(why, "model_check_*: " + check);
  std::string inner;
  if (!arbiter.IsValid(&inner)) return Invalid(why, "arbiter options: " + inner);
  return true;
}

Status LoadNodeOptions(const ros::NodeHandle& nh, NodeOptions* options) {
  std::string why;
  ArbiterOptions& a = options->arbiter;
  DrivenRideOptions& c = options->model_check;
  const bool read =
      ReadString(nh, "map_type", &options->map_type, &why) && ReadString(nh, "map_layer", &options->map_layer, &why) &&
      ReadString(nh, "variance_layer", &options->variance_layer, &why) &&
      ReadInt(nh, "fill_holes_max_cells", &options->fill_holes_max_cells, &why) &&
      ReadString(nh, "vehicle_file", &options->vehicle_file, &why) &&
      ReadString(nh, "database_file", &options->database_file, &why) &&
      ReadString(nh, "modes_file", &options->modes_file, &why) &&
      ReadString(nh, "initial_mode", &options->initial_mode, &why) && ReadDouble(nh, "rate", &options->rate_hz, &why) &&
      ReadDouble(nh, "preview_length", &a.tracks.preview_length_m, &why) &&
      ReadDouble(nh, "track_width", &a.track_width_m, &why) && ReadDouble(nh, "profile_ds", &a.tracks.ds_m, &why) &&
      ReadDouble(nh, "max_gap", &a.tracks.max_gap_m, &why) &&
      ReadDouble(nh, "grid_resolution", &options->grid_resolution_m, &why) &&
      ReadString(nh, "cell_statistic", &options->cell_statistic, &why) &&
      ReadDouble(nh, "octomap_min_z", &options->octomap_min_z_m, &why) &&
      ReadDouble(nh, "octomap_max_z", &options->octomap_max_z_m, &why) &&
      ReadDouble(nh, "map_max_height_above_base", &options->map_max_height_above_base_m, &why) &&
      ReadBool(nh, "verification", &a.decision.verify, &why) &&
      ReadDouble(nh, "time_budget", &a.decision.decision_budget_s, &why) &&
      ReadDouble(nh, "confidence", &a.decision.confidence, &why) &&
      ReadInt(nh, "simulation_threads", &a.decision.simulation_threads, &why) &&
      ReadDouble(nh, "map_timeout", &a.fail_safe.map_timeout_s, &why) &&
      ReadDouble(nh, "path_timeout", &a.fail_safe.path_timeout_s, &why) &&
      ReadDouble(nh, "tf_timeout", &options->tf_timeout_s, &why) &&
      ReadDouble(nh, "fallback_speed", &a.fail_safe.fallback_speed_mps, &why) &&
      ReadDouble(nh, "unknown_terrain_speed", &a.decision.unknown_terrain_speed_mps, &why) &&
      ReadDouble(nh, "hold_time", &a.fail_safe.governor.hold_time_s, &why) &&
      ReadDouble(nh, "rise_rate", &a.fail_safe.governor.rise_rate_mps2, &why) &&
      ReadDouble(nh, "a_brake", &a.decision.a_brake_mps2, &why) && ReadString(nh, "base_frame", &options->base_frame, &why) &&
      ReadBool(nh, "clamp_cmd_vel", &options->clamp_cmd_vel, &why) &&
      ReadDouble(nh, "cmd_vel_timeout", &options->cmd_vel_timeout_s, &why) &&
      ReadString(nh, "imu_topic", &options->imu_topic, &why) && ReadBool(nh, "adapt_to_imu", &options->adapt_to_imu, &why) &&
      ReadDouble(nh, "imu_timeout", &options->imu_timeout_s, &why) &&
      ReadDouble(nh, "model_check_stretch", &c.stretch_length_m, &why) &&
      ReadDouble(nh, "model_check_run_in", &c.run_in_m, &why) &&
      ReadInt(nh, "model_check_window", &c.estimator.window_stretches, &why) &&
      ReadDouble(nh, "model_check_prior_weight", &c.estimator.prior_weight, &why) &&
      ReadDouble(nh, "model_check_warn_excess", &c.estimator.warn_excess, &why) &&
      ReadInt(nh, "model_check_warn_stretches", &c.estimator.warn_stretches, &why) &&
      ReadDouble(nh, "model_check_min_scale", &c.estimator.min_scale, &why) &&
      ReadDouble(nh, "model_check_max_scale", &c.estimator.max_scale, &why) &&
      ReadDouble(nh, "model_check_max_fall", &c.estimator.max_fall_per_stretch, &why);
  // A decision stands while its inputs are fresh; it must not outlive the slower of them.
  a.fail_safe.decision_timeout_s = std::max(a.fail_safe.map_timeout_s, a.fail_safe.path_timeout_s);
  if (!read) return Status::Failure(why);
  if (!options->IsValid(&why)) return Status::Failure("parameter ~" + why);
  return Status::Ok();
}

}  // namespace tsa
