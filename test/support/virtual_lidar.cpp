#include "virtual_lidar.h"

#include "terrain_speed_arbiter/core/course/course_lidar.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>

#include "terrain_speed_arbiter/core/common/units.h"

namespace tsa_test {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::size_t kBlock = 8;     // stretches per block of the next level of bounds
constexpr double kMinPiece_m = 1e-5;  // a ray piece this short whose ends are above the ground is not a hit
constexpr double kBisectFrom_m = 1e-3;  // a piece this short with a crossing is bisected without bounds
constexpr double kHitTolerance_m = 1e-6;

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

Eigen::Vector2d Rotate(const Eigen::Vector2d& v, double angle_rad) {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

// SplitMix64's finalizer: well-spread scan seeds from (seed, index).
std::uint64_t Mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

Eigen::Matrix3d RotationZ(double angle_rad) { return Eigen::AngleAxisd(angle_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }
Eigen::Matrix3d RotationY(double angle_rad) { return Eigen::AngleAxisd(angle_rad, Eigen::Vector3d::UnitY()).toRotationMatrix(); }
Eigen::Matrix3d RotationX(double angle_rad) { return Eigen::AngleAxisd(angle_rad, Eigen::Vector3d::UnitX()).toRotationMatrix(); }

void Require(bool condition, const std::string& what) {
  if (!condition) throw std::invalid_argument(what);
}

}  // namespace

// ---------------------------------------------------------------------------------------------------------
// TerrainPath

TerrainPath TerrainPath::Straight(const Eigen::Vector2d& start_m, double heading_rad) {
  Require(start_m.allFinite() && std::isfinite(heading_rad), "TerrainPath::Straight: start and heading must be finite");
  TerrainPath path;
  path.start_m_ = start_m;
  path.heading_rad_ = heading_rad;
  path.tangent_ = {std::cos(heading_rad), std::sin(heading_rad)};
  path.normal_ = {-path.tangent_.y(), path.tangent_.x()};
  return path;
}

TerrainPath TerrainPath::Arc(const Eigen::Vector2d& start_m, double heading_rad, double curvature_1pm) {
  Require(std::isfinite(curvature_1pm) && curvature_1pm != 0.0,
          "TerrainPath::Arc: curvature_1pm must be finite and non-zero (a straight path is TerrainPath::Straight)");
  TerrainPath path = Straight(start_m, heading_rad);
  path.curvature_1pm_ = curvature_1pm;
  path.radius_m_ = 1.0 / std::abs(curvature_1pm);
  path.turn_sign_ = curvature_1pm > 0.0 ? 1.0 : -1.0;
  path.centre_m_ = start_m + path.turn_sign_ * path.radius_m_ * path.normal_;
  return path;
}

Eigen::Vector2d TerrainPath::Point(double s_m, double d_m) const {
  if (is_straight()) return start_m_ + s_m * tangent_ + d_m * normal_;
  const Eigen::Vector2d normal = Rotate(normal_, turn_sign_ * s_m / radius_m_);
  return centre_m_ - (turn_sign_ * radius_m_ - d_m) * normal;
}

double TerrainPath::HeadingRad(double s_m) const {
  return is_straight() ? heading_rad_ : heading_rad_ + turn_sign_ * s_m / radius_m_;
}

Eigen::Vector2d TerrainPath::Coordinates(const Eigen::Vector2d& xy_m) const {
  if (is_straight()) {
    const Eigen::Vector2d q = xy_m - start_m_;
    return {q.dot(tangent_), q.dot(normal_)};
  }
  const Eigen::Vector2d q0 = start_m_ - centre_m_;
  const Eigen::Vector2d q = xy_m - centre_m_;
  const double angle_rad = std::atan2(Cross(q0, q), q0.dot(q));
  return {turn_sign_ * angle_rad * radius_m_, turn_sign_ * (radius_m_ - q.norm())};
}

std::vector<Eigen::Vector2d> TerrainPath::Points(double s_begin_m, double s_end_m, double spacing_m) const {
  Require(spacing_m > 0.0 && std::isfinite(s_begin_m) && std::isfinite(s_end_m) && s_end_m >= s_begin_m,
          "TerrainPath::Points: finite s_begin <= s_end and spacing > 0 expected");
  std::vector<Eigen::Vector2d> points;
  const long count = static_cast<long>(std::floor((s_end_m - s_begin_m) / spacing_m + 1e-9));
  for (long i = 0; i <= count; ++i) points.push_back(Point(s_begin_m + static_cast<double>(i) * spacing_m));
  if (s_end_m - (s_begin_m + static_cast<double>(count) * spacing_m) > 1e-9) points.push_back(Point(s_end_m));
  return points;
}

// ---------------------------------------------------------------------------------------------------------
// Roads

void AddObstacle(tsa::TrackProfiles* road, const RoadObstacle& obstacle) {
  Require(road != nullptr && road->size() >= 2 && road->ds_m > 0.0, "AddObstacle: a road of at least two samples expected");
  tsa::BumpRoadOptions shape = obstacle.shape;
  shape.run_in_m = 0.0;
  shape.run_out_m = 0.0;
  shape.ds_m = road->ds_m;
  const tsa::TrackProfiles bump = tsa::GenerateBumpRoad(shape);
  const double first = std::ceil((obstacle.s_m - road->s_start_m) / road->ds_m - 1e-9);
  Require(std::isfinite(first) && first >= 0.0 && first < static_cast<double>(road->size()),
          "AddObstacle: the obstacle's s_m must lie on the road");
  const std::size_t start = static_cast<std::size_t>(first);
  for (std::size_t i = start; i < road->size(); ++i) {
    const std::size_t j = std::min(i - start, bump.size() - 1);  // the last sample continues (a step's height)
    road->z_left_m[i] += bump.z_left_m[j];
    road->z_right_m[i] += bump.z_right_m[j];
  }
}

tsa::TrackProfiles FlatRoad(double s_start_m, double length_m, double ds_m, double z_m) {
  Require(ds_m > 0.0 && length_m >= ds_m && std::isfinite(s_start_m) && std::isfinite(z_m),
          "FlatRoad: ds > 0, length >= ds, finite start and height expected");
  tsa::TrackProfiles road;
  road.s_start_m = s_start_m;
  road.ds_m = ds_m;
  const std::size_t n = static_cast<std::size_t>(std::llround(length_m / ds_m)) + 1;
  road.z_left_m.assign(n, z_m);
  road.z_right_m.assign(n, z_m);
  return road;
}

// ---------------------------------------------------------------------------------------------------------
// KnownTerrain

KnownTerrain::KnownTerrain(TerrainPath path, tsa::TrackProfiles tracks, double track_width_m)
    : path_(std::move(path)), tracks_(std::move(tracks)), track_width_m_(track_width_m) {
  Require(std::isfinite(track_width_m_) && track_width_m_ > 0.0, "KnownTerrain: track_width_m must be finite and > 0");
  Require(tracks_.Inconsistency().empty(), "KnownTerrain: inconsistent tracks: " + tracks_.Inconsistency());
  Require(tracks_.size() >= 2 && !tracks_.single_track, "KnownTerrain: two tracks of at least two samples expected");
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    Require(std::isfinite(tracks_.z_left_m[i]) && std::isfinite(tracks_.z_right_m[i]),
            "KnownTerrain: every track height must be finite (sample " + std::to_string(i) + ")");
  }
  const std::size_t n = tracks_.size();
  if (!path_.is_straight()) {
    for (std::size_t i = 0; i < n; ++i) radial_.push_back(path_.Point(tracks_.s_m(i)) - path_.centre_m());
  }
  std::vector<HeightBounds> base(n + 1);
  for (std::size_t e = 0; e <= n; ++e) base[e] = StretchBounds(static_cast<long>(e) - 1);
  levels_.push_back(std::move(base));
  while (levels_.back().size() > 1) {
    const std::vector<HeightBounds>& below = levels_.back();
    std::vector<HeightBounds> level((below.size() + kBlock - 1) / kBlock, HeightBounds{kInf, -kInf});
    for (std::size_t e = 0; e < below.size(); ++e) {
      HeightBounds& b = level[e / kBlock];
      b.min_m = std::min(b.min_m, below[e].min_m);
      b.max_m = std::max(b.max_m, below[e].max_m);
    }
    levels_.push_back(std::move(level));
  }
  spans_.assign(levels_.size(), 1);
  for (std::size_t level = 1; level < levels_.size(); ++level) spans_[level] = spans_[level - 1] * kBlock;
}

HeightBounds KnownTerrain::StretchBounds(long stretch) const {
  const long last = static_cast<long>(tracks_.size()) - 1;
  const std::size_t i0 = static_cast<std::size_t>(std::clamp(stretch, 0L, last));
  const std::size_t i1 = static_cast<std::size_t>(std::clamp(stretch + 1, 0L, last));
  const double values[4] = {tracks_.z_left_m[i0], tracks_.z_left_m[i1], tracks_.z_right_m[i0], tracks_.z_right_m[i1]};
  return {*std::min_element(values, values + 4), *std::max_element(values, values + 4)};
}

double KnownTerrain::Lateral(double z_left_m, double z_right_m, double d_m) const {
  const double u = d_m / track_width_m_ + 0.5;  // 0 on the right track, 1 on the left
  if (u <= 0.0) return z_right_m;
  if (u >= 1.0) return z_left_m;
  return z_right_m + (z_left_m - z_right_m) * (u * u * (3.0 - 2.0 * u));
}

double KnownTerrain::HeightInStretch(long stretch, double s_m, double d_m) const {
  const long last = static_cast<long>(tracks_.size()) - 1;
  if (stretch < 0 || stretch >= last) {
    const std::size_t i = stretch < 0 ? 0 : static_cast<std::size_t>(last);
    return Lateral(tracks_.z_left_m[i], tracks_.z_right_m[i], d_m);
  }
  const std::size_t i = static_cast<std::size_t>(stretch);
  const double f = std::clamp((s_m - tracks_.s_m(i)) / tracks_.ds_m, 0.0, 1.0);
  const double z_left = tracks_.z_left_m[i] + f * (tracks_.z_left_m[i + 1] - tracks_.z_left_m[i]);
  const double z_right = tracks_.z_right_m[i] + f * (tracks_.z_right_m[i + 1] - tracks_.z_right_m[i]);
  return Lateral(z_left, z_right, d_m);
}

double KnownTerrain::HeightAtPathCoordinates(double s_m, double d_m) const {
  const double u = std::floor((s_m - tracks_.s_start_m) / tracks_.ds_m);
  const double last = static_cast<double>(tracks_.size()) - 1.0;
  return HeightInStretch(static_cast<long>(std::clamp(u, -1.0, last)), s_m, d_m);
}

double KnownTerrain::Height(double x_m, double y_m) const {
  const Eigen::Vector2d sd = path_.Coordinates({x_m, y_m});
  return HeightAtPathCoordinates(sd.x(), sd.y());
}

tsa::TrackProfiles KnownTerrain::TrackTruth(double s_start_m, double ds_m, std::size_t samples, double track_width_m) const {
  Require(ds_m > 0.0 && track_width_m > 0.0 && std::isfinite(s_start_m), "TrackTruth: finite s_start, ds > 0, width > 0 expected");
  tsa::TrackProfiles truth;
  truth.s_start_m = s_start_m;
  truth.ds_m = ds_m;
  for (std::size_t i = 0; i < samples; ++i) {
    const double s = s_start_m + static_cast<double>(i) * ds_m;
    truth.z_left_m.push_back(HeightAtPathCoordinates(s, 0.5 * track_width_m));
    truth.z_right_m.push_back(HeightAtPathCoordinates(s, -0.5 * track_width_m));
  }
  return truth;
}

double KnownTerrain::CrossingT(const Eigen::Vector3d& origin_m, const Eigen::Vector3d& direction, std::size_t sample) const {
  const Eigen::Vector2d o = origin_m.head<2>();
  const Eigen::Vector2d h = direction.head<2>();
  if (path_.is_straight()) {
    const Eigen::Vector2d& tangent = path_.start_tangent();
    return (tracks_.s_m(sample) - (o - path_.start_m()).dot(tangent)) / h.dot(tangent);
  }
  // The half-line from the circle's centre through the path point of that sample (the ray meets the
  // whole line once; on its other half it is at the opposite angle, which is not a crossing of s).
  const Eigen::Vector2d& radial = radial_[sample];
  const Eigen::Vector2d q = o - path_.centre_m();
  const double t = -Cross(q, radial) / Cross(h, radial);
  return std::isfinite(t) && (q + t * h).dot(radial) > 0.0 ? t : kInf;
}

bool KnownTerrain::SearchStretch(long stretch, const Eigen::Vector3d& origin_m, const Eigen::Vector3d& direction,
                                 double t_a, double f_a, const Eigen::Vector2d& sd_a, double t_b, double f_b,
                                 const Eigen::Vector2d& sd_b, double* t_hit) const {
  const auto ray_z = [&](double t) { return origin_m.z() + t * direction.z(); };
  const auto coordinates = [&](double t) { return path_.Coordinates(origin_m.head<2>() + t * direction.head<2>()); };
  if (f_b <= 0.0 && t_b - t_a <= kBisectFrom_m) {
    while (t_b - t_a > kHitTolerance_m) {
      const double t_m = 0.5 * (t_a + t_b);
      const Eigen::Vector2d sd = coordinates(t_m);
      if (ray_z(t_m) - HeightInStretch(stretch, sd.x(), sd.y()) > 0.0) {
        t_a = t_m;
      } else {
        t_b = t_m;
      }
    }
    *t_hit = t_b;
    return true;
  }
  // s and d are monotone over the piece and the field is linear in s, monotone in d within a stretch,
  // so its highest point over the piece's (s, d) box is at one of the box's corners.
  const double z_a = ray_z(t_a), z_b = ray_z(t_b);
  const double top_m = std::max({z_a - f_a, z_b - f_b, HeightInStretch(stretch, sd_a.x(), sd_b.y()),
                                 HeightInStretch(stretch, sd_b.x(), sd_a.y())});
  if (std::min(z_a, z_b) > top_m) return false;
  if (t_b - t_a <= kMinPiece_m) return false;
  const double t_m = 0.5 * (t_a + t_b);
  const Eigen::Vector2d sd_m = coordinates(t_m);
  const double f_m = ray_z(t_m) - HeightInStretch(stretch, sd_m.x(), sd_m.y());
  if (f_m <= 0.0) return SearchStretch(stretch, origin_m, direction, t_a, f_a, sd_a, t_m, f_m, sd_m, t_hit);
  if (SearchStretch(stretch, origin_m, direction, t_a, f_a, sd_a, t_m, f_m, sd_m, t_hit)) return true;
  return SearchStretch(stretch, origin_m, direction, t_m, f_m, sd_m, t_b, f_b, sd_b, t_hit);
}

double KnownTerrain::MarchPiece(const Eigen::Vector3d& origin_m, const Eigen::Vector3d& direction, double t_begin,
                                double t_end) const {
  const auto ray_z = [&](double t) { return origin_m.z() + t * direction.z(); };
  const auto coordinates = [&](double t) { return path_.Coordinates(origin_m.head<2>() + t * direction.head<2>()); };
  const std::size_t n = tracks_.size();
  const double s0 = tracks_.s_start_m, ds = tracks_.ds_m;
  const Eigen::Vector2d sd_begin = coordinates(t_begin);
  const Eigen::Vector2d sd_end = coordinates(t_end);
  const double ds_total = sd_end.x() - sd_begin.x();
  const int direction_s = std::abs(ds_total) <= 1e-12 ? 0 : (ds_total > 0.0 ? 1 : -1);
  // Entry e of level 0 is stretch e - 1: entry 0 is s < s0, entry n is s beyond the last sample.
  const double u = std::floor((sd_begin.x() - s0) / ds);
  long entry = static_cast<long>(std::clamp(u, -1.0, static_cast<double>(n) - 1.0)) + 1;
  const std::size_t top = levels_.size() - 1;
  // From the top level down until a block the ray passes above (skipped, then one level up again) or a
  // single stretch that needs the search.
  std::size_t level = top;
  double t = t_begin;
  // The field is continuous across the stretches' ends: where the search of one stretch ended, the next begins.
  double cached_t = kNaN, cached_f = kNaN;
  Eigen::Vector2d cached_sd = Eigen::Vector2d::Zero();
  while (t < t_end && entry >= 0 && entry <= static_cast<long>(n)) {
    const std::size_t span = spans_[level];
    const std::size_t block = static_cast<std::size_t>(entry) / span;
    const long first = static_cast<long>(block * span);
    const long past = first + static_cast<long>(span);  // one past the block's last entry
    // The block's ends in s are samples first - 1 and past - 1 (entries 0 and n reach to infinity).
    double t_exit = t_end;
    if (direction_s > 0 && past <= static_cast<long>(n)) t_exit = CrossingT(origin_m, direction, static_cast<std::size_t>(past - 1));
    if (direction_s < 0 && first > 0) t_exit = CrossingT(origin_m, direction, static_cast<std::size_t>(first - 1));
    if (!std::isfinite(t_exit)) t_exit = t_end;
    t_exit = std::clamp(t_exit, t, t_end);
    if (std::min(ray_z(t), ray_z(t_exit)) > levels_[level][block].max_m) {
      if (direction_s == 0) return kNaN;
      t = t_exit;
      entry = direction_s > 0 ? past : first - 1;
      level = std::min(level + 1, top);
      continue;
    }
    if (level > 0) {
      --level;
      continue;
    }
    const long stretch = entry - 1;
    const bool cached = t == cached_t;
    const Eigen::Vector2d sd_a = cached ? cached_sd : coordinates(t);
    const double f_a = cached ? cached_f : ray_z(t) - HeightInStretch(stretch, sd_a.x(), sd_a.y());
    if (f_a <= 0.0) return t;
    const Eigen::Vector2d sd_b = coordinates(t_exit);
    const double f_b = ray_z(t_exit) - HeightInStretch(stretch, sd_b.x(), sd_b.y());
    double t_hit = kNaN;
    if (SearchStretch(stretch, origin_m, direction, t, f_a, sd_a, t_exit, f_b, sd_b, &t_hit)) return t_hit;
    cached_t = t_exit;
    cached_sd = sd_b;
    cached_f = f_b;
    if (direction_s == 0) return kNaN;
    t = t_exit;
    entry += direction_s;
    level = std::min<std::size_t>(1, top);
  }
  return kNaN;
}

double KnownTerrain::RayRange(const Eigen::Vector3d& origin_m, const Eigen::Vector3d& direction, double max_range_m) const {
  Require(origin_m.allFinite() && direction.allFinite() && std::abs(direction.norm() - 1.0) < 1e-9 && max_range_m > 0.0,
          "KnownTerrain::RayRange: finite origin, unit direction and max_range > 0 expected");
  const Eigen::Vector2d sd_origin = path_.Coordinates(origin_m.head<2>());
  if (origin_m.z() <= HeightAtPathCoordinates(sd_origin.x(), sd_origin.y())) return kNaN;
  // Pieces of the ray on which s and d are monotone: a line's distance to the arc's centre falls and
  // rises once, and its angle about the centre jumps where it crosses the half-line opposite the start.
  std::vector<double> cuts = {0.0, max_range_m};
  if (!path_.is_straight()) {
    const Eigen::Vector2d h = direction.head<2>();
    const Eigen::Vector2d q = origin_m.head<2>() - path_.centre_m();
    if (h.squaredNorm() > 0.0) {
      const double t_closest = -q.dot(h) / h.squaredNorm();
      if (t_closest > 0.0 && t_closest < max_range_m) cuts.push_back(t_closest);
      const Eigen::Vector2d opposite = path_.centre_m() - path_.Point(0.0);
      const double denominator = Cross(h, opposite);
      if (denominator != 0.0) {
        const double t_wrap = -Cross(q, opposite) / denominator;
        if (t_wrap > 0.0 && t_wrap < max_range_m && (q + t_wrap * h).dot(opposite) > 0.0) cuts.push_back(t_wrap);
      }
    }
    std::sort(cuts.begin(), cuts.end());
  }
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double t = MarchPiece(origin_m, direction, cuts[k], cuts[k + 1]);
    if (std::isfinite(t)) return t;
  }
  return kNaN;
}

// ---------------------------------------------------------------------------------------------------------
// VirtualLidar

std::vector<double> DefaultBeamElevationsDeg() { return tsa::DefaultLidarBeamElevationsDeg(); }

int LidarOptions::columns() const { return static_cast<int>(std::lround(360.0 / azimuth_step_deg)); }

bool LidarOptions::IsValid(std::string* why) const {
  std::ostringstream reason;
  if (beam_elevations_deg.empty()) reason << "beam_elevations_deg is empty; ";
  for (double e : beam_elevations_deg) {
    if (!(e > -90.0 && e < 90.0)) reason << "beam elevation " << e << " deg is not in (-90, 90); ";
  }
  if (!(azimuth_step_deg > 0.0 && azimuth_step_deg <= 360.0) ||
      std::abs(columns() * azimuth_step_deg - 360.0) > 1e-6) {
    reason << "azimuth_step_deg " << azimuth_step_deg << " must be > 0 and divide 360; ";
  }
  if (!(azimuth_min_deg >= -180.0 && azimuth_min_deg <= azimuth_max_deg && azimuth_max_deg <= 180.0)) {
    reason << "azimuth window [" << azimuth_min_deg << ", " << azimuth_max_deg << "] deg must lie in [-180, 180], min <= max; ";
  }
  if (!(rotation_hz > 0.0 && std::isfinite(rotation_hz))) reason << "rotation_hz must be > 0; ";
  if (!(mount_height_m > 0.0 && std::isfinite(mount_height_m))) reason << "mount_height_m must be > 0; ";
  if (!std::isfinite(mount_forward_m)) reason << "mount_forward_m must be finite; ";
  if (!(std::abs(mount_pitch_rad) < 0.5 * tsa::kPi)) reason << "mount_pitch_rad must be within +-pi/2; ";
  if (!(max_range_m > 0.0 && std::isfinite(max_range_m))) reason << "max_range_m must be > 0; ";
  if (!(min_range_m >= 0.0 && min_range_m < max_range_m)) reason << "min_range_m must be in [0, max_range_m); ";
  if (!(range_noise_sigma_m >= 0.0 && std::isfinite(range_noise_sigma_m))) reason << "range_noise_sigma_m must be >= 0; ";
  if (!(position_noise_sigma_m >= 0.0 && std::isfinite(position_noise_sigma_m))) reason << "position_noise_sigma_m must be >= 0; ";
  if (!(attitude_noise_sigma_rad >= 0.0 && std::isfinite(attitude_noise_sigma_rad))) reason << "attitude_noise_sigma_rad must be >= 0; ";
  if (why) *why = reason.str();
  return reason.str().empty();
}

VirtualLidar::VirtualLidar(const KnownTerrain* terrain, LidarOptions options) : terrain_(terrain), options_(std::move(options)) {
  std::string why;
  Require(terrain_ != nullptr, "VirtualLidar: a terrain is required");
  Require(options_.IsValid(&why), "VirtualLidar: invalid options: " + why);
  for (double elevation_deg : options_.beam_elevations_deg) {
    const double e = tsa::DegToRad(elevation_deg);
    beam_directions_.emplace_back(std::cos(e), 0.0, std::sin(e));
  }
}

LidarScan VirtualLidar::Scan(std::uint64_t index, double start_time_s, const std::function<VehiclePose(double)>& vehicle) const {
  LidarScan scan;
  scan.index = index;
  scan.start_time_s = start_time_s;
  scan.beams = static_cast<int>(beam_directions_.size());
  scan.columns = options_.columns();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  scan.points_m.assign(static_cast<std::size_t>(scan.beams) * scan.columns, Eigen::Vector3f(nan, nan, nan));
  scan.sensor_origin_m.resize(static_cast<std::size_t>(scan.columns));

  tsa::NormalSampler normal(Mix(options_.seed ^ Mix(index)));
  // The pose the scan is placed with: the true pose with one error for the whole rotation.
  Eigen::Vector3d position_error_m, attitude_error_rad;
  for (int k = 0; k < 3; ++k) position_error_m[k] = options_.position_noise_sigma_m * normal.Next();
  for (int k = 0; k < 3; ++k) attitude_error_rad[k] = options_.attitude_noise_sigma_rad * normal.Next();
  const Eigen::Matrix3d rotation_error =
      RotationZ(attitude_error_rad.z()) * RotationY(attitude_error_rad.y()) * RotationX(attitude_error_rad.x());

  const double firing_period_s = 1.0 / (options_.rotation_hz * scan.columns);
  const Eigen::Matrix3d mount_rotation = RotationY(options_.mount_pitch_rad);
  for (int c = 0; c < scan.columns; ++c) {
    const VehiclePose pose = vehicle(start_time_s + c * firing_period_s);
    const Eigen::Matrix3d base_rotation = RotationZ(pose.yaw_rad);
    const Eigen::Vector3d origin_m =
        pose.position_m + base_rotation * Eigen::Vector3d(options_.mount_forward_m, 0.0, options_.mount_height_m);
    scan.sensor_origin_m[static_cast<std::size_t>(c)] = origin_m;
    const double azimuth_deg = -180.0 + c * options_.azimuth_step_deg;
    const bool cast = azimuth_deg >= options_.azimuth_min_deg && azimuth_deg <= options_.azimuth_max_deg;
    const Eigen::Matrix3d firing_rotation = base_rotation * mount_rotation * RotationZ(tsa::DegToRad(azimuth_deg));
    for (int b = 0; b < scan.beams; ++b) {
      const double noise_m = options_.range_noise_sigma_m * normal.Next();  // drawn for every ray: streams stay aligned
      if (!cast) continue;
      const Eigen::Vector3d direction = (firing_rotation * beam_directions_[static_cast<std::size_t>(b)]).normalized();
      const double range_m = terrain_->RayRange(origin_m, direction, options_.max_range_m);
      if (!std::isfinite(range_m) || range_m < options_.min_range_m) continue;
      const Eigen::Vector3d point_m = origin_m + position_error_m + rotation_error * (direction * (range_m + noise_m));
      scan.points_m[static_cast<std::size_t>(c) * scan.beams + b] = point_m.cast<float>();
      ++scan.returns;
    }
  }
  return scan;
}

// ---------------------------------------------------------------------------------------------------------
// LidarDrive

bool DriveOptions::IsValid(std::string* why) const {
  std::ostringstream reason;
  if (!(speed_mps >= 0.0 && std::isfinite(speed_mps))) reason << "speed_mps must be >= 0; ";
  if (!std::isfinite(s_start_m)) reason << "s_start_m must be finite; ";
  if (!(map_history_m > 0.0 && std::isfinite(map_history_m))) reason << "map_history_m must be > 0; ";
  if (speed_mps == 0.0 && max_scans == 0) reason << "a standing vehicle needs max_scans > 0 to bound its map; ";
  if (why) *why = reason.str();
  return reason.str().empty();
}

LidarDrive::LidarDrive(const KnownTerrain* terrain, const LidarOptions& lidar, const DriveOptions& drive)
    : terrain_(terrain), lidar_(terrain, lidar), drive_(drive) {
  std::string why;
  Require(drive_.IsValid(&why), "LidarDrive: invalid options: " + why);
}

VehiclePose LidarDrive::PoseAt(double time_s) const {
  const double s_m = VehicleSAt(time_s);
  VehiclePose pose;
  const Eigen::Vector2d xy = terrain_->path().Point(s_m);
  pose.position_m = {xy.x(), xy.y(), terrain_->HeightAtPathCoordinates(s_m, 0.0)};
  pose.yaw_rad = terrain_->path().HeadingRad(s_m);
  return pose;
}

void LidarDrive::Step() {
  scans_.push_back(lidar_.Scan(next_index_++, time_s_, [this](double t) { return PoseAt(t); }));
  time_s_ = static_cast<double>(next_index_) / lidar_.options().rotation_hz;
  const double oldest_s_m = vehicle_s_m() - drive_.map_history_m;
  while (!scans_.empty() && (VehicleSAt(scans_.front().start_time_s) < oldest_s_m - 1e-9 ||
                             (drive_.max_scans > 0 && scans_.size() > drive_.max_scans))) {
    scans_.pop_front();
  }
}

void LidarDrive::DriveTo(double s_m) {
  Require(drive_.speed_mps > 0.0 || vehicle_s_m() >= s_m, "LidarDrive::DriveTo: a standing vehicle cannot get there");
  while (vehicle_s_m() < s_m) Step();
}

std::size_t LidarDrive::map_points() const {
  std::size_t n = 0;
  for (const LidarScan& scan : scans_) n += scan.returns;
  return n;
}

sensor_msgs::PointCloud2 LidarDrive::Map(const std::string& frame_id) const {
  sensor_msgs::PointCloud2 cloud = XyzCloud(map_points(), 12, frame_id);
  cloud.is_dense = true;
  std::size_t k = 0;
  for (const LidarScan& scan : scans_) {
    for (const Eigen::Vector3f& p : scan.points_m) {
      if (std::isnan(p.x())) continue;
      SetCloudPoint(&cloud, k++, p.x(), p.y(), p.z());
    }
  }
  return cloud;
}

sensor_msgs::PointCloud2 OrganizedScanCloud(const LidarScan& scan, const std::string& frame_id) {
  sensor_msgs::PointCloud2 cloud = XyzCloud(scan.points_m.size(), 12, frame_id);
  cloud.height = static_cast<std::uint32_t>(scan.beams);
  cloud.width = static_cast<std::uint32_t>(scan.columns);
  cloud.row_step = cloud.width * cloud.point_step;
  cloud.is_dense = scan.returns == scan.points_m.size();
  for (int b = 0; b < scan.beams; ++b) {
    for (int c = 0; c < scan.columns; ++c) {
      const Eigen::Vector3f& p = scan.points_m[static_cast<std::size_t>(c) * scan.beams + b];
      SetCloudPoint(&cloud, static_cast<std::size_t>(b) * scan.columns + c, p.x(), p.y(), p.z());
    }
  }
  return cloud;
}

grid_map_msgs::GridMap TerrainGridMap(const KnownTerrain& terrain, const GridMapGeometry& geometry, double noise_sigma_m,
                                      std::uint64_t seed, const std::string& variance_layer, int subsamples) {
  Require(noise_sigma_m >= 0.0 && std::isfinite(noise_sigma_m), "TerrainGridMap: noise_sigma_m must be finite and >= 0");
  Require(subsamples >= 1, "TerrainGridMap: subsamples must be >= 1");
  grid_map_msgs::GridMap map = GridMapWithoutLayers(geometry);
  const double half_x_m = 0.5 * geometry.rows * geometry.resolution_m;
  const double half_y_m = 0.5 * geometry.cols * geometry.resolution_m;
  const double step_m = geometry.resolution_m / subsamples;
  tsa::NormalSampler normal(Mix(seed));
  AddGridMapLayer(&map, geometry, "elevation", [&](int r, int c) {
    // The cell's corner at its lowest x and y (row and column indices grow toward -x and -y).
    const double x0 = geometry.center_x_m + half_x_m - (r + 1) * geometry.resolution_m;
    const double y0 = geometry.center_y_m + half_y_m - (c + 1) * geometry.resolution_m;
    double sum_m = 0.0;
    for (int i = 0; i < subsamples; ++i) {
      for (int j = 0; j < subsamples; ++j) sum_m += terrain.Height(x0 + (i + 0.5) * step_m, y0 + (j + 0.5) * step_m);
    }
    return static_cast<float>(sum_m / (subsamples * subsamples) + noise_sigma_m * normal.Next());
  });
  if (!variance_layer.empty()) {
    const float variance_m2 = static_cast<float>(noise_sigma_m * noise_sigma_m);
    AddGridMapLayer(&map, geometry, variance_layer, [variance_m2](int, int) { return variance_m2; });
  }
  return map;
}

double RmsDifference(const std::vector<double>& a, const std::vector<double>& b) {
  Require(a.size() == b.size(), "RmsDifference: vectors of one size expected");
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!std::isfinite(a[i]) || !std::isfinite(b[i])) continue;
    sum += (a[i] - b[i]) * (a[i] - b[i]);
    ++n;
  }
  return n == 0 ? kNaN : std::sqrt(sum / static_cast<double>(n));
}

}  // namespace tsa_test
