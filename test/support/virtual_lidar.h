// A virtual spinning lidar over a known terrain, for the tests and benchmarks that need maps made the
// way a real sensor makes them (doc/virtual_lidar.md).
//
//  - TerrainPath: a straight line or a circular arc, with path coordinates (s along it, d to its left).
//  - KnownTerrain: a continuous height field z(s, d) built from a left and a right track profile
//    (tsa::TrackProfiles, e.g. from the road generator, with obstacles added): linear in s between the
//    samples, the left track at d = +track_width/2 and the right at -track_width/2, a smoothstep across
//    between them and the nearer track's height beyond them. Exact heights anywhere and exact track
//    profiles (the ground truth), and the first intersection of a ray with the field.
//  - VirtualLidar: a multi-beam spinning sensor (beams, azimuth step, rotation rate, mount, range,
//    Gaussian range noise, per-scan pose noise), one scan per rotation, each column fired at its own
//    time from the pose the vehicle has then.
//  - LidarDrive: a vehicle driving along the path at a constant speed with the lidar on it; the map of
//    the scans of the last metres of travel as a sensor_msgs/PointCloud2.
//
// Deterministic for a seed on every machine: std::mt19937_64 with the road generator's transforms
// (tsa::NormalSampler), one generator per scan seeded from the seed and the scan's index.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <sensor_msgs/PointCloud2.h>

#include "map_messages.h"

#include "terrain_speed_arbiter/core/roughness/road_generator.h"
#include "terrain_speed_arbiter/core/terrain/track_profile.h"

namespace tsa_test {

/// A path in the map's x-y plane: a straight line, or a circular arc of constant curvature (left turns
/// positive). Path coordinates: s [m] is the arc length from the start point (negative behind it),
/// d [m] the signed distance to the left of the path (REP-103: left = +90 deg from the heading).
class TerrainPath {
 public:
  /// The line through `start_m` with heading `heading_rad` (from +x, counter-clockwise).
  static TerrainPath Straight(const Eigen::Vector2d& start_m = Eigen::Vector2d::Zero(), double heading_rad = 0.0);
  /// The arc starting at `start_m` with heading `heading_rad` and curvature `curvature_1pm` [1/m],
  /// finite and non-zero (> 0 turns left). Path coordinates are defined on the arc's circle within half
  /// a turn of the start (|s| <= pi R / 2, R = 1 / |curvature|), which is where it is meant to be used.
  /// Throws std::invalid_argument on a zero or non-finite curvature.
  static TerrainPath Arc(const Eigen::Vector2d& start_m, double heading_rad, double curvature_1pm);

  bool is_straight() const { return curvature_1pm_ == 0.0; }
  double curvature_1pm() const { return curvature_1pm_; }  ///< 0 for a straight path [1/m]

  /// The map point at path coordinates (s, d) [m].
  Eigen::Vector2d Point(double s_m, double d_m = 0.0) const;
  /// Heading of the path at arc length s [rad].
  double HeadingRad(double s_m) const;
  /// (s, d) [m] of the map point `xy_m`.
  Eigen::Vector2d Coordinates(const Eigen::Vector2d& xy_m) const;
  /// Points of the path from s_begin_m to s_end_m (included) every spacing_m (> 0) [m], for a
  /// nav_msgs/Path or tsa::ExtractTrackProfiles.
  std::vector<Eigen::Vector2d> Points(double s_begin_m, double s_end_m, double spacing_m) const;

  const Eigen::Vector2d& start_m() const { return start_m_; }
  const Eigen::Vector2d& start_tangent() const { return tangent_; }  ///< unit heading at the start
  // The arc's geometry (meaningless for a straight path).
  double radius_m() const { return radius_m_; }
  const Eigen::Vector2d& centre_m() const { return centre_m_; }
  /// +1 for a left turn (or a straight path), -1 for a right turn.
  double turn_sign() const { return turn_sign_; }

 private:
  Eigen::Vector2d start_m_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d tangent_ = Eigen::Vector2d::UnitX();  // heading at the start
  Eigen::Vector2d normal_ = Eigen::Vector2d::UnitY();   // left of the heading at the start
  double heading_rad_ = 0.0;
  double curvature_1pm_ = 0.0;
  double radius_m_ = 0.0;
  double turn_sign_ = 1.0;
  Eigen::Vector2d centre_m_ = Eigen::Vector2d::Zero();
};

/// An obstacle of the road generator (tsa::GenerateBumpRoad) placed on a road.
struct RoadObstacle {
  tsa::BumpRoadOptions shape;  ///< shape, tracks, height, length; its run-in, run-out and ds are not used
  double s_m = 0.0;            ///< arc length where the obstacle starts [m]
};

/// Adds `obstacle` to `road` (heights add; a step or ramp keeps its height to the end of the road). The
/// obstacle is generated at the road's ds and starts at the road's first sample at or after s_m.
/// Throws std::invalid_argument on an invalid shape or when s_m is outside the road.
void AddObstacle(tsa::TrackProfiles* road, const RoadObstacle& obstacle);

/// A flat road at height z_m [m]: samples at s_start_m + i ds_m up to s_start_m + length_m.
tsa::TrackProfiles FlatRoad(double s_start_m, double length_m, double ds_m, double z_m = 0.0);

/// Bounds of the field over one stretch of s, for every d (the ray caster's skipping structure).
struct HeightBounds {
  double min_m = 0.0;
  double max_m = 0.0;
};

/// A continuous terrain z(x, y) along a path from two track profiles (see the file comment). Beyond the
/// profiles' ends in s the end samples' lateral profile continues.
class KnownTerrain {
 public:
  /// `tracks`: at least 2 samples, finite heights, ds > 0, not single_track; track_width_m > 0 [m]
  /// (the profiles' tracks lie at +-track_width_m / 2). Throws std::invalid_argument otherwise.
  KnownTerrain(TerrainPath path, tsa::TrackProfiles tracks, double track_width_m = 1.6);

  const TerrainPath& path() const { return path_; }
  const tsa::TrackProfiles& tracks() const { return tracks_; }
  double track_width_m() const { return track_width_m_; }
  double min_height_m() const { return levels_.back().front().min_m; }  ///< lowest point of the field [m]
  double max_height_m() const { return levels_.back().front().max_m; }  ///< highest point of the field [m]

  /// The exact height at map point (x, y) [m].
  double Height(double x_m, double y_m) const;
  /// The exact height at path coordinates (s, d) [m].
  double HeightAtPathCoordinates(double s_m, double d_m) const;
  /// The exact heights of the tracks at d = +-track_width_m / 2 (> 0) [m], at s_start_m + i ds_m for
  /// i < samples (ds_m > 0): what an ideal track extraction along the path returns.
  tsa::TrackProfiles TrackTruth(double s_start_m, double ds_m, std::size_t samples, double track_width_m) const;

  /// Distance along the ray from `origin_m` in the unit direction `direction` to its first intersection
  /// with the field, within max_range_m [m]; NaN when it meets none (or starts below the ground). The
  /// field is bounded over every stretch of s between two samples by the four heights at its ends, so
  /// the march skips every stretch (and every block of stretches) the ray passes above and can never
  /// step over terrain; inside a stretch the ray is split in halves until the bound clears it or the
  /// piece is 10 um long (a touch thinner than that is not a hit), and a crossing is refined by
  /// bisection to 1 um.
  double RayRange(const Eigen::Vector3d& origin_m, const Eigen::Vector3d& direction, double max_range_m) const;

 private:
  // Height in stretch `stretch` (-1 before the first sample, n - 1 after the last) at (s, d).
  double HeightInStretch(long stretch, double s_m, double d_m) const;
  double Lateral(double z_left_m, double z_right_m, double d_m) const;
  // The ray over [t_begin, t_end], on which s and d are monotone in t.
  double MarchPiece(const Eigen::Vector3d& origin_m, const Eigen::Vector3d& direction, double t_begin, double t_end) const;
  bool SearchStretch(long stretch, const Eigen::Vector3d& origin_m, const Eigen::Vector3d& direction, double t_a,
                     double f_a, const Eigen::Vector2d& sd_a, double t_b, double f_b, const Eigen::Vector2d& sd_b,
                     double* t_hit) const;
  // Where the ray crosses the line of the sample's s (a radial line for an arc); +inf when it does not.
  double CrossingT(const Eigen::Vector3d& origin_m, const Eigen::Vector3d& direction, std::size_t sample) const;
  HeightBounds StretchBounds(long stretch) const;

  TerrainPath path_;
  tsa::TrackProfiles tracks_;
  double track_width_m_;
  // levels_[0][i]: bounds over stretch i (samples i, i + 1); levels_[k][j] over stretches
  // j * kBlock^k .. (j + 1) * kBlock^k - 1; the last level has one block holding everything, the
  // constant continuations beyond the ends included.
  std::vector<std::vector<HeightBounds>> levels_;
  std::vector<std::size_t> spans_;  // spans_[k]: entries of level 0 in a block of level k, kBlock^k
  std::vector<Eigen::Vector2d> radial_;  // arc: from the centre to the path point of each sample [m]
};

/// The 32 vertical angles of a common 32-beam sensor: -30.67 deg to +10.67 deg, evenly spaced (1.33 deg).
std::vector<double> DefaultBeamElevationsDeg();

/// A spinning multi-beam lidar.
struct LidarOptions {
  std::vector<double> beam_elevations_deg = DefaultBeamElevationsDeg();  ///< each in (-90, 90) [deg], dim >= 1
  double azimuth_step_deg = 0.2;   ///< horizontal angle between firings, > 0, divides 360 [deg]
  /// The firings whose azimuth (sensor frame, 0 = ahead, counter-clockwise) lies in [azimuth_min_deg,
  /// azimuth_max_deg] are cast, the others give no return; every firing draws its noise, so a narrower
  /// window gives, where it looks, the very points of the whole rotation (a cheaper scan for a test that
  /// only reads the ground ahead). -180 <= min <= max <= 180 [deg].
  double azimuth_min_deg = -180.0;
  double azimuth_max_deg = 180.0;
  double rotation_hz = 10.0;       ///< rotations per second, one scan each, > 0 [Hz]
  double mount_height_m = 1.5;     ///< sensor origin above the ground under the vehicle, > 0 [m]
  double mount_forward_m = 0.0;    ///< sensor origin ahead of the vehicle's origin [m]
  double mount_pitch_rad = 0.0;    ///< sensor pitch on the vehicle, REP-103 (> 0 tilts it nose down) [rad]
  double max_range_m = 100.0;      ///< no return beyond this range, > 0 [m]
  double min_range_m = 0.5;        ///< no return closer than this (the vehicle itself), >= 0 [m]
  double range_noise_sigma_m = 0.02;     ///< Gaussian noise of each range, >= 0 [m]
  double position_noise_sigma_m = 0.0;   ///< per scan, per axis: error of the pose the scan is placed with [m], >= 0
  double attitude_noise_sigma_rad = 0.0; ///< per scan, per axis (roll, pitch, yaw) [rad], >= 0
  std::uint64_t seed = 1;          ///< seeds every scan's noise (with the scan's index)

  /// Firings per rotation, 360 / azimuth_step_deg.
  int columns() const;
  bool IsValid(std::string* why) const;
};

/// Where the vehicle is: the origin of its frame (on the ground) in the map and its yaw; no roll or pitch.
struct VehiclePose {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
};

/// One rotation, organized: point (beam b, column c) at index c * beams + b.
struct LidarScan {
  std::uint64_t index = 0;     ///< the scan's number (seeds its noise)
  double start_time_s = 0.0;   ///< time of the first firing [s]
  int beams = 0;
  int columns = 0;
  /// dim beams * columns: the return in the map frame, placed with the scan's (noisy) pose [m]; NaN
  /// (all three) where the ray met nothing within range.
  std::vector<Eigen::Vector3f> points_m;
  /// dim columns: the true sensor origin at each firing in the map frame [m].
  std::vector<Eigen::Vector3d> sensor_origin_m;
  std::size_t returns = 0;     ///< points that are not NaN
};

/// A lidar over a known terrain. Column c of a scan fires at start_time + c / (columns * rotation_hz),
/// azimuth -180 deg + c * azimuth_step_deg in the sensor frame (counter-clockwise from behind), every
/// beam at once; its rays are cast from the sensor pose the vehicle has at that time.
class VirtualLidar {
 public:
  /// Throws std::invalid_argument on invalid options. `terrain` must outlive the lidar.
  VirtualLidar(const KnownTerrain* terrain, LidarOptions options);

  const LidarOptions& options() const { return options_; }
  /// One scan; `vehicle(t)` gives the vehicle's pose at time t [s].
  LidarScan Scan(std::uint64_t index, double start_time_s, const std::function<VehiclePose(double)>& vehicle) const;

 private:
  const KnownTerrain* terrain_;
  LidarOptions options_;
  std::vector<Eigen::Vector3d> beam_directions_;  // per beam at azimuth 0, sensor frame
};

/// The vehicle's motion and the map made of its scans.
struct DriveOptions {
  double speed_mps = 3.0;       ///< constant speed along the path, >= 0 [m/s]
  double s_start_m = 0.0;       ///< arc length at time 0 [m]
  double map_history_m = 20.0;  ///< the map holds the scans started within this travel of the vehicle, > 0 [m]
  std::size_t max_scans = 0;    ///< and at most this many of the newest scans (0: no limit)

  bool IsValid(std::string* why) const;
};

/// A vehicle driving along the terrain's path (its origin on the path, on the ground under it, heading
/// along the path) with a lidar on it, scanning once per rotation.
class LidarDrive {
 public:
  /// Throws std::invalid_argument on invalid options. `terrain` must outlive the drive.
  LidarDrive(const KnownTerrain* terrain, const LidarOptions& lidar, const DriveOptions& drive);

  /// Makes the next scan; time advances by one rotation period.
  void Step();
  /// Scans until the vehicle is at or beyond s_m.
  void DriveTo(double s_m);

  double time_s() const { return time_s_; }  ///< start of the next scan [s]
  double VehicleSAt(double time_s) const { return drive_.s_start_m + drive_.speed_mps * time_s; }
  double vehicle_s_m() const { return VehicleSAt(time_s_); }
  /// The vehicle's pose at time t [s].
  VehiclePose PoseAt(double time_s) const;
  /// The scans of the map, oldest first.
  const std::deque<LidarScan>& scans() const { return scans_; }
  std::size_t map_points() const;
  /// The map: every return of scans(), float32 x, y, z, unorganized, is_dense; stamp left zero.
  sensor_msgs::PointCloud2 Map(const std::string& frame_id = "map") const;
  const VirtualLidar& lidar() const { return lidar_; }

 private:
  const KnownTerrain* terrain_;
  VirtualLidar lidar_;
  DriveOptions drive_;
  double time_s_ = 0.0;
  std::uint64_t next_index_ = 0;
  std::deque<LidarScan> scans_;
};

/// One scan as an organized PointCloud2 (height = beams, width = columns, float32 x, y, z), NaN where no
/// return, is_dense false when any ray met nothing.
sensor_msgs::PointCloud2 OrganizedScanCloud(const LidarScan& scan, const std::string& frame_id = "map");

/// The terrain as a grid map of `geometry` (map_messages.h): layer "elevation" holds each cell's mean
/// height, the mean of the exact heights on a subsamples x subsamples lattice spread evenly over the cell
/// (1: the height at its centre), plus Gaussian noise of noise_sigma_m (>= 0) [m], drawn from `seed` (one
/// draw per cell, by columns then rows of the unwrapped grid); with a non-empty `variance_layer` that
/// layer holds noise_sigma_m^2 [m^2] in every cell.
grid_map_msgs::GridMap TerrainGridMap(const KnownTerrain& terrain, const GridMapGeometry& geometry, double noise_sigma_m = 0.0,
                                      std::uint64_t seed = 1, const std::string& variance_layer = "", int subsamples = 8);

/// Root mean square of the finite differences a - b over the samples where both are finite [m]; NaN when none.
double RmsDifference(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace tsa_test
