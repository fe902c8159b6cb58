// The course lidar: its options, the scans (rays cast into CourseGround, noise, the band's returns kept)
// and the map of the kept scans (doc/course.md, Lidar sensor).
#include "terrain_speed_arbiter/core/course/course_lidar.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <type_traits>

#include <Eigen/Geometry>

#include "terrain_speed_arbiter/core/common/check.h"
#include "terrain_speed_arbiter/core/common/units.h"
#include "terrain_speed_arbiter/core/roughness/road_generator.h"
#include "course_ground.h"

namespace tsa {
namespace {

/// Beyond a course end by more than this a return has no place on the course [m] (HeightAtXy's rule).
constexpr double kEndTolerance_m = 1e-6;

// SplitMix64's finalizer: well-spread scan seeds from (seed, index).
std::uint64_t Mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace

std::vector<double> DefaultLidarBeamElevationsDeg() {
  std::vector<double> elevations;
  constexpr int kBeams = 32;
  constexpr double kLowest_deg = -30.67, kHighest_deg = 10.67;
  for (int b = 0; b < kBeams; ++b) elevations.push_back(kLowest_deg + (kHighest_deg - kLowest_deg) * b / (kBeams - 1));
  return elevations;
}

bool CourseLidarOptions::IsValid(std::string* why) const {
  const auto check = [&](bool ok, const char* name, const char* expected, double value) {
    return ok || Invalid(why, std::string(name) + ": expected " + expected + ", got " + DescribeValue(value));
  };
  const auto positive = [&](double value, const char* name) {
    return check(std::isfinite(value) && value > 0.0, name, "a finite value > 0", value);
  };
  const auto non_negative = [&](double value, const char* name) {
    return check(std::isfinite(value) && value >= 0.0, name, "a finite value >= 0", value);
  };
  const auto finite = [&](double value, const char* name) {
    return check(std::isfinite(value), name, "a finite value", value);
  };
  if (beam_elevations_deg.empty()) return Invalid(why, "beam_elevations_deg: expected at least one beam, got none");
  for (std::size_t b = 0; b < beam_elevations_deg.size(); ++b) {
    const double e = beam_elevations_deg[b];
    if (!(e > -90.0 && e < 90.0)) {
      return Invalid(why, "beam_elevations_deg[" + std::to_string(b) + "]: expected a value in (-90, 90), got " +
                              DescribeValue(e));
    }
  }
  return check(std::isfinite(azimuth_step_deg) && azimuth_step_deg > 0.0 && azimuth_step_deg <= 360.0,
               "azimuth_step_deg", "a value in (0, 360]", azimuth_step_deg) &&
         check(std::isfinite(sector_half_deg) && sector_half_deg > 0.0 && sector_half_deg <= 180.0, "sector_half_deg",
               "a value in (0, 180]", sector_half_deg) &&
         positive(rotation_hz, "rotation_hz") && finite(mount_forward_m, "mount_forward_m") &&
         finite(mount_height_m, "mount_height_m") && positive(max_range_m, "max_range_m") &&
         check(std::isfinite(min_range_m) && min_range_m >= 0.0 && min_range_m < max_range_m, "min_range_m",
               "a value in [0, max_range_m)", min_range_m) &&
         non_negative(range_noise_sigma_m, "range_noise_sigma_m") && positive(map_history_m, "map_history_m") &&
         positive(grid_resolution_m, "grid_resolution_m") && non_negative(map_margin_m, "map_margin_m") &&
         check(fill_holes_max_cells >= 0 && fill_holes_max_cells <= kMaxFillHolesCells, "fill_holes_max_cells",
               ("an integer in [0, " + std::to_string(kMaxFillHolesCells) + "]").c_str(), fill_holes_max_cells) &&
         positive(ground_half_width_m, "ground_half_width_m");
}

CourseLidar::CourseLidar(const CourseLayout& layout, CourseLidarOptions options)
    : layout_(&layout), options_(std::move(options)) {
  RequireValid(options_, "CourseLidarOptions");
  Require(!layout.spans().empty() && layout.length_m() > 0.0 && layout.Profiles().size() >= 1, "CourseLidar layout",
          "a laid-out course", layout.length_m());
  band_m_ = 0.5 * layout.course().track_width_m + options_.map_margin_m;
  Require(options_.ground_half_width_m >= band_m_, "CourseLidarOptions.ground_half_width_m",
          "at least the map's band, track width / 2 + map_margin_m = " + DescribeValue(band_m_), options_.ground_half_width_m);
  ground_ = std::make_shared<const CourseGround>(layout, options_.max_range_m, options_.ground_half_width_m);
  for (double e_deg : options_.beam_elevations_deg) {
    beam_cos_.push_back(std::cos(DegToRad(e_deg)));
    beam_sin_.push_back(std::sin(DegToRad(e_deg)));
  }
}

Eigen::Matrix3d CourseLidar::VehicleRotation(const LidarPose& pose) {
  return (Eigen::AngleAxisd(pose.yaw_rad, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pose.pitch_rad, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(pose.roll_rad, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

LidarPose LevelPoseOnCourse(const CourseLayout& layout, double s_m, double frame_height_m) {
  const CoursePose at = layout.PoseAt(s_m);
  const TrackHeights z = layout.HeightsAt(s_m);
  LidarPose pose;
  pose.x_m = at.x_m;
  pose.y_m = at.y_m;
  pose.z_m = 0.5 * (z.left_m + z.right_m) + frame_height_m;
  pose.yaw_rad = at.heading_rad;
  pose.s_m = s_m;
  return pose;
}

Eigen::Vector3d CourseLidar::SensorOrigin(const LidarPose& pose) const {
  return Eigen::Vector3d(pose.x_m, pose.y_m, pose.z_m) +
         VehicleRotation(pose) * Eigen::Vector3d(options_.mount_forward_m, 0.0, options_.mount_height_m);
}

double CourseLidar::RayRange(const Eigen::Vector3d& origin_m, const Eigen::Vector3d& direction, double s_hint_m) const {
  Require(origin_m.allFinite() && direction.allFinite() && std::fabs(direction.norm() - 1.0) < 1e-9 && std::isfinite(s_hint_m),
          "CourseLidar::RayRange", "a finite origin and s_hint_m and a unit direction", direction.norm());
  const CourseGround::Foot start = ground_->FootNear(origin_m.x(), origin_m.y(), s_hint_m);
  CourseGround::Foot hit;
  return ground_->Cast(origin_m, direction, start, ground_->ReachAround(start.s_m), &hit);
}

void CourseLidar::Scan(double time_s, const LidarPose& pose) {
  Require(std::isfinite(time_s) && std::isfinite(pose.x_m) && std::isfinite(pose.y_m) && std::isfinite(pose.z_m) &&
              std::isfinite(pose.roll_rad) && std::isfinite(pose.pitch_rad) && std::isfinite(pose.yaw_rad) &&
              std::isfinite(pose.s_m),
          "CourseLidar::Scan time_s, pose", "finite values", time_s);
  const Eigen::Matrix3d rotation = VehicleRotation(pose);
  const Eigen::Vector3d origin_m = SensorOrigin(pose);
  const CourseGround::Foot start = ground_->FootNear(origin_m.x(), origin_m.y(), pose.s_m);
  const CourseGround::Reach reach = ground_->ReachAround(start.s_m);
  const double length_m = layout_->length_m();

  KeptScan scan;
  scan.index = counters_.scans;
  scan.time_s = time_s;
  scan.s_m = pose.s_m;
  NormalSampler normal(Mix(options_.seed ^ Mix(scan.index)));
  const long half_columns = static_cast<long>(std::floor(options_.sector_half_deg / options_.azimuth_step_deg + 1e-9));
  const std::size_t beams = beam_cos_.size();
  for (long c = -half_columns; c <= half_columns; ++c) {
    const double azimuth_rad = DegToRad(static_cast<double>(c) * options_.azimuth_step_deg);
    const double ca = std::cos(azimuth_rad), sa = std::sin(azimuth_rad);
    for (std::size_t b = 0; b < beams; ++b) {
      const double noise_m = options_.range_noise_sigma_m * normal.Next();  // one draw per ray, hit or not
      ++counters_.rays_cast;
      const Eigen::Vector3d direction =
          (rotation * Eigen::Vector3d(beam_cos_[b] * ca, beam_cos_[b] * sa, beam_sin_[b])).normalized();
      CourseGround::Foot hit;
      const double range_m = ground_->Cast(origin_m, direction, start, reach, &hit);
      if (!(range_m >= options_.min_range_m)) continue;  // NaN: no return
      ++counters_.returns;
      const Eigen::Vector3d point_m = origin_m + (range_m + noise_m) * direction;
      const CourseGround::Foot foot = ground_->FootOf(point_m.x(), point_m.y(), hit);
      if (!(foot.s_m >= -kEndTolerance_m && foot.s_m <= length_m + kEndTolerance_m && std::fabs(foot.d_m) <= band_m_)) continue;
      scan.points.push_back(
          MapPoint{point_m.x(), point_m.y(), std::clamp(foot.s_m, 0.0, length_m), static_cast<float>(point_m.z())});
    }
  }
  counters_.band_returns += scan.points.size();
  std::stable_sort(scan.points.begin(), scan.points.end(), [](const MapPoint& p, const MapPoint& q) { return p.s_m < q.s_m; });
  scans_.push_back(std::move(scan));
  ++counters_.scans;
  const double oldest_s_m = pose.s_m - options_.map_history_m;
  scans_.erase(std::remove_if(scans_.begin(), scans_.end(), [&](const KeptScan& kept) { return kept.s_m < oldest_s_m; }),
               scans_.end());
  counters_.kept_scans = scans_.size();
  counters_.map_points = 0;
  for (const KeptScan& kept : scans_) counters_.map_points += kept.points.size();
}

HeightGrid CourseLidar::Map(double s_from_m, double s_to_m) const {
  const double length_m = layout_->length_m();
  Require(std::isfinite(s_from_m) && std::isfinite(s_to_m) && s_from_m >= 0.0 && s_from_m < s_to_m && s_to_m <= length_m,
          "CourseLidar::Map s_from_m, s_to_m", "0 <= s_from_m < s_to_m <= " + DescribeValue(length_m),
          DescribeValue(s_from_m) + ", " + DescribeValue(s_to_m));
  const double resolution_m = options_.grid_resolution_m;
  const GridGeometry geometry = layout_->LocalGridGeometry(s_from_m, s_to_m, resolution_m, options_.map_margin_m);
  const double s_a = std::max(0.0, s_from_m - resolution_m), s_b = std::min(length_m, s_to_m + resolution_m);
  const TrackHeights middle = layout_->HeightsAt(0.5 * (s_from_m + s_to_m));
  const CellVariance variance =
      options_.cell_variance && options_.cell_statistic == CellStatistic::kMean ? CellVariance::kSpread : CellVariance::kNone;
  // Heights are accumulated relative to the course's level in the middle (float cells stay exact).
  HeightAccumulator accumulator(geometry, options_.cell_statistic, HeightGrid::kDefaultMaxCells,
                                0.5 * (middle.left_m + middle.right_m), variance);
  const auto add_all = [&](auto statistic) {
    for (const KeptScan& scan : scans_) {
      auto it = std::lower_bound(scan.points.begin(), scan.points.end(), s_a,
                                 [](const MapPoint& p, double s) { return p.s_m < s; });
      for (; it != scan.points.end() && it->s_m <= s_b; ++it) {
        accumulator.AddAs<decltype(statistic)::value>(it->x_m, it->y_m, it->z_m);
      }
    }
  };
  switch (options_.cell_statistic) {
    case CellStatistic::kMean: add_all(std::integral_constant<CellStatistic, CellStatistic::kMean>()); break;
    case CellStatistic::kMax: add_all(std::integral_constant<CellStatistic, CellStatistic::kMax>()); break;
    case CellStatistic::kMin: add_all(std::integral_constant<CellStatistic, CellStatistic::kMin>()); break;
  }
  HeightGrid grid = accumulator.Finish("world");
  FillHoles(&grid, options_.fill_holes_max_cells);
  return grid;
}

}  // namespace tsa
