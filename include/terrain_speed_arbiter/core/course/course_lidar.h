// A virtual spinning lidar over a course (doc/course.md, Lidar sensor): the closed-loop runner's sensor.
//
// Each Scan casts one rotation's rays (the columns within a forward sector, every beam) from the sensor
// on the vehicle into the course's height field (the field CourseLayout::LocalGrid and HeightAtXy give),
// adds Gaussian range noise and keeps the returns that fall in the band of the course the map covers.
// Map bins the kept scans' returns into a HeightGrid in the world frame the way the node bins a
// PointCloud2 (CloudToHeightGrid: cell statistic, spread variance, hole filling). Ground the rays do not
// reach (behind a bump, in a pothole, between the rings far ahead) stays unknown, as on a real sensor.
//
// The ground is the course's field within ground_half_width_m of the centreline near the sensor (the
// centreline within twice the range and that width along the course); other passes of a course that
// comes back near itself are not seen. The pose is taken as constant over a rotation (no motion
// distortion); the vehicle's body occludes nothing. Deterministic on every machine: the noise of scan k
// comes from std::mt19937_64 seeded with a SplitMix64 mix of (seed, k), through the road generator's
// NormalSampler, one draw per ray cast.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "terrain_speed_arbiter/core/course/course.h"
#include "terrain_speed_arbiter/core/terrain/height_grid.h"

namespace tsa {

class CourseGround;  // the ray caster (src/core/course/course_ground.h)

/// The 32 vertical angles of a common 32-beam sensor: -30.67 to +10.67 deg, evenly spaced (1.33 deg).
std::vector<double> DefaultLidarBeamElevationsDeg();

/// The sensor, its mount and its map.
struct CourseLidarOptions {
  std::vector<double> beam_elevations_deg = DefaultLidarBeamElevationsDeg();  ///< each in (-90, 90) [deg], dim >= 1
  /// Horizontal angle between firings [deg], in (0, 360]; the columns lie at k * azimuth_step_deg from
  /// the vehicle's heading (k integer), 0 straight ahead, counter-clockwise positive.
  double azimuth_step_deg = 0.2;
  /// Only the columns within +-sector_half_deg of the heading are cast [deg], in (0, 180]: the rest of
  /// the rotation cannot reach the preview ahead.
  double sector_half_deg = 40.0;
  double rotation_hz = 10.0;         ///< rotations per second, one Scan each [Hz], > 0 (period_s())
  double mount_forward_m = 1.0;      ///< sensor origin ahead of the vehicle frame's origin [m], finite
  /// and above it (vehicle frame z) [m], finite. The reference vehicle's chassis centre of mass is about
  /// 0.8 m above the ground: a vehicle frame there puts the sensor 2.0 m up.
  double mount_height_m = 1.2;
  double max_range_m = 60.0;         ///< no return beyond this range [m], > 0
  double min_range_m = 1.0;          ///< no return closer than this [m], in [0, max_range_m)
  double range_noise_sigma_m = 0.02; ///< Gaussian noise of each range [m], >= 0
  std::uint64_t seed = 1;            ///< seeds every scan's noise (with the scan's index)
  /// The map keeps the scans made within this travel behind the newest scan's s, and every scan ahead
  /// of it [m], > 0.
  double map_history_m = 40.0;
  double grid_resolution_m = 0.1;    ///< the map's cells [m], > 0 (the node's grid_resolution)
  double map_margin_m = 1.0;         ///< the map's band beyond each track [m], >= 0
  CellStatistic cell_statistic = CellStatistic::kMean;  ///< the node's cell_statistic
  /// With kMean, each cell states the variance of its mean from its points' spread (CellVariance::kSpread),
  /// as CloudGridOptions::cell_variance does by default.
  bool cell_variance = true;
  int fill_holes_max_cells = 2;      ///< the node's fill_holes_max_cells, in [0, kMaxFillHolesCells]
  /// The ground is modelled within this distance of the centreline (the field held beyond the tracks) [m],
  /// > 0 and at least the map's band (track width / 2 + map_margin_m); beyond it nothing stops a ray.
  /// Narrowed to a quarter of the least curvature radius within the sensor's reach.
  double ground_half_width_m = 10.0;

  double period_s() const { return 1.0 / rotation_hz; }
  /// False with `why` naming the field ("max_range_m: expected a finite value > 0, got -1").
  bool IsValid(std::string* why) const;
};

/// Where the vehicle is when it scans.
struct LidarPose {
  double x_m = 0.0;  ///< the vehicle frame's origin in the world [m]
  double y_m = 0.0;
  double z_m = 0.0;
  /// Attitude of the vehicle frame, REP-103 (x forward, y left, z up): world <- vehicle is
  /// Rz(yaw) Ry(pitch) Rx(roll) [rad]; pitch > 0 is nose down.
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
  double yaw_rad = 0.0;
  /// The vehicle's arc length along the course [m]: where the ray caster starts looking for the
  /// centreline, and the scan's place for map_history_m.
  double s_m = 0.0;
};

/// The vehicle level on the centreline at arc length s_m (0 <= s_m <= length), heading along it, its frame
/// frame_height_m above the mean of the two tracks' heights there: scans along a course without a
/// simulated vehicle.
LidarPose LevelPoseOnCourse(const CourseLayout& layout, double s_m, double frame_height_m);

/// What the lidar has done and holds.
struct CourseLidarCounters {
  std::uint64_t scans = 0;         ///< Scan calls
  std::uint64_t rays_cast = 0;     ///< rays cast, every scan (the sector's columns x beams each)
  std::uint64_t returns = 0;       ///< of them, those that met the ground between min_range_m and max_range_m
  std::uint64_t band_returns = 0;  ///< of the returns, those within the map's band (kept with their scan)
  std::size_t kept_scans = 0;      ///< scans held now
  std::size_t map_points = 0;      ///< points held now: the band returns of the kept scans
};

/// A lidar on a vehicle driving a course, and the map of its scans.
class CourseLidar {
 public:
  /// `layout` must outlive the lidar. Throws std::invalid_argument on invalid options (the field named),
  /// an empty layout, or a ground_half_width_m narrower than the map's band.
  CourseLidar(const CourseLayout& layout, CourseLidarOptions options = {});

  const CourseLidarOptions& options() const { return options_; }
  const CourseLidarCounters& counters() const { return counters_; }

  /// One rotation from `pose` (constant over it) at time_s [s]: casts the sector's rays, keeps the
  /// returns within the map's band, then drops the scans more than map_history_m behind this one's s.
  /// Throws std::invalid_argument on a non-finite time or pose.
  void Scan(double time_s, const LidarPose& pose);

  /// The map of the kept scans over the band of the course between s_from_m and s_to_m: the geometry
  /// of CourseLayout::LocalGrid(s_from_m, s_to_m, grid_resolution_m, map_margin_m) (frame "world"), each
  /// cell the statistic of the returns in it whose nearest centreline point lies in
  /// [s_from_m - resolution, s_to_m + resolution] within the band, NaN where none; then holes of up to
  /// fill_holes_max_cells filled. Throws std::invalid_argument unless 0 <= s_from_m < s_to_m <= length.
  HeightGrid Map(double s_from_m, double s_to_m) const;

  /// Distance along the ray from `origin_m` in the unit `direction` to its first meeting with the
  /// ground within max_range_m [m]; NaN when it meets none or starts below the ground. s_hint_m: the
  /// arc length near the origin. The ray never steps over ground (src/core/course/course_ground.cpp says
  /// why); the meeting is located to 0.05 mm. What Scan does for every ray, before noise.
  double RayRange(const Eigen::Vector3d& origin_m, const Eigen::Vector3d& direction, double s_hint_m) const;

  /// The world <- vehicle rotation of a pose (REP-103) and the sensor origin in the world [m].
  static Eigen::Matrix3d VehicleRotation(const LidarPose& pose);
  Eigen::Vector3d SensorOrigin(const LidarPose& pose) const;

 private:
  struct MapPoint {
    double x_m, y_m, s_m;  // world position, arc length of its nearest centreline point
    float z_m;
  };
  struct KeptScan {
    std::uint64_t index = 0;
    double time_s = 0.0;
    double s_m = 0.0;
    std::vector<MapPoint> points;  // the band's returns, sorted by s_m
  };

  const CourseLayout* layout_;
  CourseLidarOptions options_;
  std::shared_ptr<const CourseGround> ground_;  // immutable: copies of the lidar share it
  std::vector<double> beam_cos_, beam_sin_;
  double band_m_ = 0.0;
  CourseLidarCounters counters_;
  std::deque<KeptScan> scans_;
};

}  // namespace tsa
