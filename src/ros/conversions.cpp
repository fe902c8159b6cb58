#include "terrain_speed_arbiter/ros/conversions.h"

#include <algorithm>
#include <climits>
#include <limits>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "terrain_speed_arbiter/core/decision/speed_profile.h"

namespace tsa {
namespace {

std::string ClassName(char road_class) { return road_class == '\0' ? std::string() : std::string(1, road_class); }

std_msgs::ColorRGBA SpeedColour(double speed_mps, double top_mps) {
  const double t = top_mps > 0.0 ? std::clamp(speed_mps / top_mps, 0.0, 1.0) : 0.0;
  std_msgs::ColorRGBA colour;
  colour.r = static_cast<float>(1.0 - t);
  colour.g = static_cast<float>(t);
  colour.b = 0.1f;
  colour.a = 1.0f;
  return colour;
}

}  // namespace

void FillRoadAssessment(const RoadAssessment& road, terrain_speed_arbiter::RoadAssessment* msg) {
  msg->preview_length = road.preview_length_m;
  msg->valid_fraction = road.valid_fraction;
  msg->hole_filled_samples = static_cast<std::uint32_t>(std::min<std::size_t>(road.hole_filled_samples, UINT32_MAX));
  msg->roughness = road.status.ok ? road.s0_micro_m3 : 0.0;
  msg->road_class = road.status.ok ? ClassName(road.road_class) : std::string();
  msg->sub_level = static_cast<std::uint8_t>(road.status.ok ? road.sub_level : 0);
  msg->iso8608_gd_n0 = road.status.ok ? road.iso8608_gd_n0_micro_m3 : 0.0;
  msg->iso8608_class = road.status.ok ? ClassName(road.iso8608_class) : std::string();
  msg->max_step_height = road.max_step_height_m;
  msg->max_grade = road.max_grade_rad;
  msg->max_cross_slope = road.max_cross_slope_rad;
  msg->noise_sigma = road.status.ok ? road.psd.noise_sigma_m : 0.0;
  msg->noise_limited = road.status.ok && road.psd.noise_limited;
  msg->noise_source = road.status.ok ? NoiseSourceName(road.psd.noise_source) : std::string();
}

void FillSpeedLimits(const SpeedDecisions& decisions, const std::string& active_mode, terrain_speed_arbiter::SpeedLimits* msg) {
  FillRoadAssessment(decisions.road, &msg->road);
  msg->limits.clear();
  for (const ModeDecision& decision : decisions.modes) {
    terrain_speed_arbiter::SpeedLimit limit;
    limit.mode = decision.mode;
    limit.max_speed = decision.max_speed_mps;
    limit.accel_limit = decision.accel_limit_mps2;
    limit.limits = DescribeLimits(decision.limits);
    limit.binding_criterion = decision.binding_criterion;
    limit.confidence = decision.confidence;
    limit.max_speed_at_point_estimate = decision.speed_at_point_estimate_mps;
    limit.predicted_accel = std::isfinite(decision.predicted_accel_mps2) ? decision.predicted_accel_mps2 : 0.0;
    limit.source = static_cast<std::uint8_t>(decision.source);
    limit.verified = decision.verified;
    limit.ride_scale = decision.ride_scale;
    limit.solve_time = decision.solve_time_s;
    msg->limits.push_back(limit);
    if (decision.mode == active_mode) {
      // Arc length from the vehicle's position (negative under the vehicle, where the preview begins).
      msg->profile_s.clear();
      const double s_vehicle = decision.profile.s_m.empty() ? 0.0 : decision.profile.s_m.front() + decisions.road.behind_vehicle_m;
      for (const double s : decision.profile.s_m) msg->profile_s.push_back(s - s_vehicle);
      msg->profile_speed = decision.profile.speed_mps;
    }
  }
}

void FillFallbackLimits(const std::vector<OperationMode>& modes, double fallback_speed_mps,
                        terrain_speed_arbiter::SpeedLimits* msg) {
  msg->limits.clear();
  for (const OperationMode& mode : modes) {
    terrain_speed_arbiter::SpeedLimit limit;
    limit.mode = mode.name;
    limit.max_speed = std::min(fallback_speed_mps, mode.speed_cap_mps);
    limit.accel_limit = mode.accel_limit_mps2;
    limit.limits = DescribeLimits(ModeLimits(mode));
    limit.max_speed_at_point_estimate = limit.max_speed;
    limit.ride_scale = 1.0;
    limit.source = terrain_speed_arbiter::SpeedLimit::SOURCE_FALLBACK;
    msg->limits.push_back(limit);
  }
  msg->profile_s.clear();
  msg->profile_speed.clear();
}

visualization_msgs::MarkerArray MakeMarkers(const terrain_speed_arbiter::SpeedLimits& limits,
                                            const std::vector<Eigen::Vector3d>& left_track,
                                            const std::vector<Eigen::Vector3d>& right_track,
                                            const std::vector<double>& track_s_m, const std::string& frame_id,
                                            const ros::Time& stamp) {
  visualization_msgs::MarkerArray markers;
  double top = 0.0;
  for (const auto& limit : limits.limits) top = std::max(top, limit.max_speed);
  for (const double v : limits.profile_speed) top = std::max(top, v);
  SpeedProfile profile{limits.profile_s, limits.profile_speed};
  const std::vector<Eigen::Vector3d>* tracks[2] = {&left_track, &right_track};
  for (int t = 0; t < 2; ++t) {
    visualization_msgs::Marker strip;
    strip.header.frame_id = frame_id;
    strip.header.stamp = stamp;
    strip.ns = t == 0 ? "left_track" : "right_track";
    strip.id = t;
    strip.type = visualization_msgs::Marker::LINE_STRIP;
    strip.action = tracks[t]->size() >= 2 ? visualization_msgs::Marker::ADD : visualization_msgs::Marker::DELETE;
    strip.pose.orientation.w = 1.0;
    strip.scale.x = 0.08;
    strip.color.a = 1.0f;
    for (std::size_t i = 0; i < tracks[t]->size() && i < track_s_m.size(); ++i) {
      geometry_msgs::Point point;
      point.x = (*tracks[t])[i].x();
      point.y = (*tracks[t])[i].y();
      point.z = std::isfinite((*tracks[t])[i].z()) ? (*tracks[t])[i].z() : 0.0;
      strip.points.push_back(point);
      const double v = profile.s_m.empty() ? limits.commanded_speed : SpeedAt(profile, track_s_m[i]);
      strip.colors.push_back(SpeedColour(v, top));
    }
    markers.markers.push_back(strip);
  }
  visualization_msgs::Marker text;
  text.header.frame_id = frame_id;
  text.header.stamp = stamp;
  text.ns = "limit";
  text.id = 2;
  text.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
  text.action = left_track.empty() ? visualization_msgs::Marker::DELETE : visualization_msgs::Marker::ADD;
  if (!left_track.empty()) {
    // Above the vehicle: the first track point at or ahead of it (the tracks begin behind it).
    std::size_t at = 0;
    while (at + 1 < left_track.size() && at + 1 < right_track.size() && at < track_s_m.size() && track_s_m[at] < 0.0) ++at;
    text.pose.position.x = 0.5 * (left_track[at].x() + right_track[at].x());
    text.pose.position.y = 0.5 * (left_track[at].y() + right_track[at].y());
    const double z = std::isfinite(left_track[at].z()) ? left_track[at].z() : 0.0;
    text.pose.position.z = z + 2.0;
  }
  text.pose.orientation.w = 1.0;
  text.scale.z = 0.6;
  text.color.r = text.color.g = text.color.b = 1.0f;
  text.color.a = 1.0f;
  char line[160];
  static const char* kStatus[] = {"OK", "DEGRADED", "FAILSAFE"};
  std::snprintf(line, sizeof line, "%s: %.2f m/s (%s)", limits.active_mode.c_str(), limits.commanded_speed,
                kStatus[std::min<int>(limits.status, 2)]);
  text.text = line;
  markers.markers.push_back(text);
  return markers;
}

visualization_msgs::Marker MakeTerrainMarker(const HeightGrid& grid, const ros::Time& stamp, std::size_t max_cells) {
  visualization_msgs::Marker marker;
  marker.header.frame_id = grid.frame_id();
  marker.header.stamp = stamp;
  marker.ns = "map";
  marker.id = 3;
  marker.type = visualization_msgs::Marker::CUBE_LIST;
  marker.pose.orientation.w = 1.0;
  if (grid.empty() || max_cells == 0) {
    marker.action = visualization_msgs::Marker::DELETE;
    return marker;
  }
  marker.action = visualization_msgs::Marker::ADD;
  const int stride = std::max(1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(grid.cell_count()) / max_cells))));
  marker.scale.x = marker.scale.y = stride * grid.resolution_m();
  marker.scale.z = 0.02;
  float low = std::numeric_limits<float>::infinity(), high = -low;
  for (const float z : grid.heights_m()) {
    if (std::isfinite(z)) {
      low = std::min(low, z);
      high = std::max(high, z);
    }
  }
  const float span = high > low ? high - low : 1.0f;
  for (int iy = 0; iy < grid.size_y(); iy += stride) {
    for (int ix = 0; ix < grid.size_x(); ix += stride) {
      const float z = grid.height(ix, iy);
      if (!std::isfinite(z)) continue;
      geometry_msgs::Point point;
      point.x = grid.CellCenterX(ix);
      point.y = grid.CellCenterY(iy);
      point.z = z - marker.scale.z;  // just below the ground: the tracks show on top
      marker.points.push_back(point);
      const float u = (z - low) / span;
      std_msgs::ColorRGBA colour;
      colour.r = u;
      colour.g = 0.3f;
      colour.b = 1.0f - u;
      colour.a = 1.0f;
      marker.colors.push_back(colour);
    }
  }
  return marker;
}

}  // namespace tsa
