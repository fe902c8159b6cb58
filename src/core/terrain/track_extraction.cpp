#include "terrain_speed_arbiter/core/terrain/track_extraction.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <utility>

#include "terrain_speed_arbiter/core/common/check.h"
#include "terrain_speed_arbiter/core/common/csv.h"
#include "terrain_speed_arbiter/core/common/text_file.h"

namespace tsa {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A polyline with its cumulative arc length, evaluated at any s in [0, length].
class Polyline {
 public:
  explicit Polyline(std::vector<Eigen::Vector2d> points) : points_(std::move(points)), s_m_(points_.size(), 0.0) {
    for (std::size_t i = 1; i < points_.size(); ++i) s_m_[i] = s_m_[i - 1] + (points_[i] - points_[i - 1]).norm();
  }
  double length_m() const { return s_m_.back(); }

  // Segment index i such that s lies in [s_i, s_{i+1}].
  std::size_t SegmentAt(double s) const {
    const auto upper = std::upper_bound(s_m_.begin(), s_m_.end(), s);
    const std::size_t i = static_cast<std::size_t>(std::max<std::ptrdiff_t>(upper - s_m_.begin(), 1)) - 1;
    return std::min(i, points_.size() - 2);
  }
  // Before the start (s < 0) the first segment continues straight back; beyond the end, the end point.
  Eigen::Vector2d PointAt(double s) const {
    if (s < 0.0) return points_[0] + s * (points_[1] - points_[0]).normalized();
    s = std::min(s, length_m());
    const std::size_t i = SegmentAt(s);
    const double length = s_m_[i + 1] - s_m_[i];
    const double t = length > 0.0 ? (s - s_m_[i]) / length : 0.0;
    return points_[i] + t * (points_[i + 1] - points_[i]);
  }
  Eigen::Vector2d SegmentDirection(double s) const {
    const std::size_t i = SegmentAt(std::clamp(s, 0.0, length_m()));
    return (points_[i + 1] - points_[i]).normalized();
  }
  // Box of the polyline between arc lengths s0 <= s1: the two end points and the vertices between them.
  Bounds2d BoxBetween(double s0, double s1) const {
    const Eigen::Vector2d a = PointAt(s0);
    const Eigen::Vector2d b = PointAt(s1);
    Bounds2d box{std::min(a.x(), b.x()), std::max(a.x(), b.x()), std::min(a.y(), b.y()), std::max(a.y(), b.y())};
    for (std::size_t i = 0; i < points_.size(); ++i) {
      if (s_m_[i] <= s0 || s_m_[i] >= s1) continue;
      box.min_x_m = std::min(box.min_x_m, points_[i].x());
      box.max_x_m = std::max(box.max_x_m, points_[i].x());
      box.min_y_m = std::min(box.min_y_m, points_[i].y());
      box.max_y_m = std::max(box.max_y_m, points_[i].y());
    }
    return box;
  }
  // Arc length of the point of the polyline nearest `p`.
  double NearestS(const Eigen::Vector2d& p) const {
    double best_distance2 = std::numeric_limits<double>::infinity();
    double best_s = 0.0;
    for (std::size_t i = 0; i + 1 < points_.size(); ++i) {
      const Eigen::Vector2d d = points_[i + 1] - points_[i];
      const double t = std::clamp((p - points_[i]).dot(d) / d.squaredNorm(), 0.0, 1.0);
      const double distance2 = (points_[i] + t * d - p).squaredNorm();
      if (distance2 < best_distance2) {
        best_distance2 = distance2;
        best_s = s_m_[i] + t * (s_m_[i + 1] - s_m_[i]);
      }
    }
    return best_s;
  }

 private:
  std::vector<Eigen::Vector2d> points_;
  std::vector<double> s_m_;
};

// Fills unknown runs bracketed by known samples whose span is at most max_gap; records the others.
void FillGaps(std::vector<double>* z, Track track, const TrackProfiles& profiles, double max_gap_m,
              TrackExtractionResult* result) {
  const std::size_t n = z->size();
  std::size_t i = 0;
  while (i < n) {
    if (std::isfinite((*z)[i])) {
      ++i;
      continue;
    }
    const std::size_t first = i;
    while (i < n && !std::isfinite((*z)[i])) ++i;
    const std::size_t last = i - 1;
    const bool bracketed = first > 0 && i < n;
    const double span_m = static_cast<double>(last - first + 2) * profiles.ds_m;
    if (bracketed && span_m <= max_gap_m * (1.0 + 1e-9)) {
      const double z0 = (*z)[first - 1];
      const double z1 = (*z)[i];
      const double steps = static_cast<double>(last - first + 2);
      for (std::size_t k = first; k <= last; ++k) {
        (*z)[k] = z0 + (z1 - z0) * static_cast<double>(k - first + 1) / steps;
      }
      result->filled_samples += last - first + 1;
    } else {
      result->unknown_stretches.push_back({track, profiles.s_m(first), profiles.s_m(last), last - first + 1});
    }
  }
}

// The path's finite points with consecutive duplicates merged; failure when fewer than two remain.
Status DistinctPoints(const std::vector<Eigen::Vector2d>& path_xy_m, const TrackExtractionOptions& options,
                      std::vector<Eigen::Vector2d>* points, std::size_t* merged_duplicates) {
  points->reserve(path_xy_m.size());
  for (std::size_t i = 0; i < path_xy_m.size(); ++i) {
    const Eigen::Vector2d& p = path_xy_m[i];
    if (!p.allFinite()) {
      return Status::Failure("path point " + std::to_string(i) + " is not finite (" + DescribeValue(p.x()) + ", " +
                             DescribeValue(p.y()) + ")");
    }
    if (!points->empty() && (p - points->back()).norm() <= options.duplicate_tolerance_m) {
      ++*merged_duplicates;
      continue;
    }
    points->push_back(p);
  }
  if (points->size() < 2) {
    return Status::Failure(path_xy_m.size() == 1
                               ? std::string("the path has a single pose; at least two distinct points are needed")
                               : "the path's " + std::to_string(path_xy_m.size()) +
                                     " poses are all at one point; at least two distinct points are needed");
  }
  return Status::Ok();
}

// Finite points more than ~1e154 m apart overflow the segment norm: every arc length after them is
// infinite, and so would be the profile's s.
Status CheckLength(const Polyline& line) {
  if (std::isfinite(line.length_m())) return Status::Ok();
  return Status::Failure("the path's arc length is not finite: its points lie too far apart to measure (" +
                         DescribeValue(line.length_m()) + " m)");
}

}  // namespace

bool TrackExtractionOptions::IsValid(std::string* why) const {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  const auto non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (!positive(track_width_m)) return Invalid(why, "track_width_m must be finite and > 0, got " + DescribeValue(track_width_m));
  if (!non_negative(ds_m)) return Invalid(why, "ds_m must be finite and >= 0 (0 = automatic), got " + DescribeValue(ds_m));
  if (!positive(min_auto_ds_m)) return Invalid(why, "min_auto_ds_m must be finite and > 0, got " + DescribeValue(min_auto_ds_m));
  if (!positive(preview_length_m)) {
    return Invalid(why, "preview_length_m must be finite and > 0, got " + DescribeValue(preview_length_m));
  }
  if (!non_negative(max_gap_m)) return Invalid(why, "max_gap_m must be finite and >= 0, got " + DescribeValue(max_gap_m));
  if (!positive(heading_half_window_m)) {
    return Invalid(why, "heading_half_window_m must be finite and > 0, got " + DescribeValue(heading_half_window_m));
  }
  if (!non_negative(duplicate_tolerance_m)) {
    return Invalid(why, "duplicate_tolerance_m must be finite and >= 0, got " + DescribeValue(duplicate_tolerance_m));
  }
  const auto footprint = [](double v) { return std::isfinite(v) && v >= 0.0 && v <= HeightGrid::kMaxFootprintHalfSize_m; };
  if (!footprint(footprint_half_length_m) || !footprint(footprint_half_width_m)) {
    return Invalid(why, "footprint half sizes must be in [0, " + DescribeValue(HeightGrid::kMaxFootprintHalfSize_m) +
                            "] m, got " + DescribeValue(footprint_half_length_m) + " x " +
                            DescribeValue(footprint_half_width_m));
  }
  if (!non_negative(behind_vehicle_m)) {
    return Invalid(why, "behind_vehicle_m must be finite and >= 0, got " + DescribeValue(behind_vehicle_m));
  }
  if (ds_m > 0.0 && ds_m > preview_length_m) {
    return Invalid(why, "ds_m (" + DescribeValue(ds_m) + ") must not exceed preview_length_m (" +
                            DescribeValue(preview_length_m) + ")");
  }
  return true;
}

TrackExtractionResult ExtractTrackProfiles(const HeightGrid& grid, const std::vector<Eigen::Vector2d>& path_xy_m,
                                           const TrackExtractionOptions& options,
                                           const Eigen::Vector2d* vehicle_xy_m) {
  RequireValid(options, "TrackExtractionOptions");
  TrackExtractionResult result;
  if (grid.empty()) {
    result.status = Status::Failure("the height grid is empty");
    return result;
  }
  if (path_xy_m.empty()) {
    result.status = Status::Failure("the path is empty");
    return result;
  }
  if (vehicle_xy_m != nullptr && !vehicle_xy_m->allFinite()) {
    result.status = Status::Failure("the vehicle position is not finite");
    return result;
  }
  std::vector<Eigen::Vector2d> points;
  result.status = DistinctPoints(path_xy_m, options, &points, &result.merged_duplicates);
  if (!result.status.ok) return result;
  const Polyline line(std::move(points));
  result.status = CheckLength(line);
  if (!result.status.ok) return result;
  result.path_length_m = line.length_m();
  result.s_vehicle_m = vehicle_xy_m != nullptr ? line.NearestS(*vehicle_xy_m) : 0.0;

  const double ds = options.ds_m > 0.0 ? options.ds_m : std::max(0.5 * grid.resolution_m(), options.min_auto_ds_m);
  // On the path's lattice of ds: the first sample at or after the vehicle.
  const double s_at_vehicle = options.align_to_path ? std::ceil(result.s_vehicle_m / ds - 1e-9) * ds : result.s_vehicle_m;
  const double ahead_m = line.length_m() - s_at_vehicle;
  const double covered_m = std::min(options.preview_length_m, ahead_m);
  const double steps = std::floor(covered_m / ds + 1e-9);
  if (steps < 1.0) {
    result.status = Status::Failure("only " + DescribeValue(ahead_m) + " m of path lies ahead of the vehicle, less than ds = " +
                                    DescribeValue(ds) + " m");
    return result;
  }
  const double half_track = 0.5 * options.track_width_m;
  const double h = options.heading_half_window_m;
  // Aligned, s is its lattice index times ds: the same place gives the same s whatever the start.
  const double vehicle_index = options.align_to_path ? std::round(s_at_vehicle / ds) : 0.0;
  const auto s_of = [&](double k) { return options.align_to_path ? (vehicle_index + k) * ds : s_at_vehicle + k * ds; };
  // Behind the vehicle the path continues straight back from its start where it begins at the vehicle.
  const double s_low = std::min(0.0, s_of(-std::floor(options.behind_vehicle_m / ds + 1e-9)));
  // The track points at s and the heading there.
  const auto track_points = [&](double s, Eigen::Vector2d* left, Eigen::Vector2d* right, double* yaw) {
    const Eigen::Vector2d p = line.PointAt(s);
    // The chord stays centred on s (shrinking near the path ends) so that it stays parallel to the
    // tangent; at the very ends, or where a hairpin brings both chord ends together, the local
    // segment's direction is the heading.
    const double half_window = std::min({h, s - s_low, line.length_m() - s});
    Eigen::Vector2d tangent = line.PointAt(s + half_window) - line.PointAt(s - half_window);
    tangent = tangent.norm() > 1e-6 ? tangent.normalized() : line.SegmentDirection(s);
    const Eigen::Vector2d left_normal(-tangent.y(), tangent.x());
    *left = p + half_track * left_normal;
    *right = p - half_track * left_normal;
    *yaw = std::atan2(tangent.y(), tangent.x());
  };
  const auto height_at = [&](const Eigen::Vector2d& xy, double yaw) {
    if (options.sampling == TrackSampling::kBilinear) return grid.SampleDetailed(xy.x(), xy.y()).height_m;
    return grid.Footprint(xy.x(), xy.y(), yaw, options.footprint_half_length_m, options.footprint_half_width_m).max_m;
  };
  // The ground under the vehicle, back to behind_vehicle_m, as far as the map knows it on both tracks
  // without a break: a map without the ground under the vehicle gives the profile from the vehicle on.
  std::size_t samples_behind = 0;
  for (double k = 1.0; k * ds <= options.behind_vehicle_m * (1.0 + 1e-9); k += 1.0) {
    Eigen::Vector2d left, right;
    double yaw = 0.0;
    track_points(s_of(-k), &left, &right, &yaw);
    if (!std::isfinite(height_at(left, yaw)) || !std::isfinite(height_at(right, yaw))) break;
    ++samples_behind;
  }
  const std::size_t n = static_cast<std::size_t>(steps) + 1 + samples_behind;
  TrackProfiles& profiles = result.profiles;
  profiles.s_start_m = s_of(-static_cast<double>(samples_behind));
  profiles.behind_vehicle_m = samples_behind > 0 ? result.s_vehicle_m - profiles.s_start_m : 0.0;
  profiles.ds_m = ds;
  profiles.z_left_m.assign(n, kNaN);
  profiles.z_right_m.assign(n, kNaN);
  profiles.map_cell_m = grid.resolution_m();
  const bool stated_noise = grid.has_variance();
  if (stated_noise) {
    profiles.noise_var_left_m2.assign(n, kNaN);
    profiles.noise_var_right_m2.assign(n, kNaN);
  }
  result.left_xy_m.resize(n);
  result.right_xy_m.resize(n);
  std::size_t outside_points = 0;
  // One track point: its height, stated variance and whether it used a filled cell.
  const auto sample = [&](const Eigen::Vector2d& xy, double yaw, double* z, std::vector<double>* noise, std::size_t k) {
    double variance = kNaN;
    bool used_filled = false;
    if (options.sampling == TrackSampling::kBilinear) {
      const HeightSample at = grid.SampleDetailed(xy.x(), xy.y());
      if (!at.inside) ++outside_points;
      *z = at.height_m;
      variance = at.variance_m2;
      used_filled = at.used_filled;
    } else {
      int ix = 0;
      int iy = 0;
      if (!grid.CellAt(xy.x(), xy.y(), &ix, &iy)) ++outside_points;
      const FootprintHeights under =
          grid.Footprint(xy.x(), xy.y(), yaw, options.footprint_half_length_m, options.footprint_half_width_m);
      *z = under.max_m;
      variance = under.max_variance_m2;
      used_filled = under.max_filled;
    }
    if (stated_noise) (*noise)[k] = variance;
    if (used_filled && std::isfinite(*z)) ++result.hole_filled_samples;
  };

  for (std::size_t k = 0; k < n; ++k) {
    double yaw = 0.0;
    track_points(s_of(static_cast<double>(k) - static_cast<double>(samples_behind)), &result.left_xy_m[k], &result.right_xy_m[k], &yaw);
    sample(result.left_xy_m[k], yaw, &profiles.z_left_m[k], &profiles.noise_var_left_m2, k);
    sample(result.right_xy_m[k], yaw, &profiles.z_right_m[k], &profiles.noise_var_right_m2, k);
  }

  FillGaps(&profiles.z_left_m, Track::kLeft, profiles, options.max_gap_m, &result);
  FillGaps(&profiles.z_right_m, Track::kRight, profiles, options.max_gap_m, &result);
  result.valid_fraction = profiles.valid_fraction();

  const bool any_known =
      std::any_of(profiles.z_left_m.begin(), profiles.z_left_m.end(), [](double z) { return std::isfinite(z); }) ||
      std::any_of(profiles.z_right_m.begin(), profiles.z_right_m.end(), [](double z) { return std::isfinite(z); });
  if (!any_known) {
    const std::string bounds = "(grid x " + DescribeValue(grid.origin_x_m()) + " .. " +
                               DescribeValue(grid.origin_x_m() + grid.size_x() * grid.resolution_m()) + ", y " +
                               DescribeValue(grid.origin_y_m()) + " .. " +
                               DescribeValue(grid.origin_y_m() + grid.size_y() * grid.resolution_m()) + " m)";
    const std::size_t points = 2 * n;
    const std::size_t inside_points = points - outside_points;
    std::string why;
    if (inside_points == 0) {
      why = "all " + std::to_string(points) + " track points lie outside the map " + bounds;
    } else if (outside_points == 0) {
      why = "all " + std::to_string(points) + " track points lie inside the map " + bounds +
            " but over unknown cells (known fraction of the map " + DescribeValue(grid.KnownFraction()) + ")";
    } else {
      why = std::to_string(outside_points) + " of the " + std::to_string(points) + " track points lie outside the map " +
            bounds + ", the other " + std::to_string(inside_points) + " inside it over unknown cells";
    }
    result.status = Status::Failure("no known height along the tracks: " + why);
    return result;
  }
  std::string note;
  if (result.merged_duplicates > 0) note += "merged " + std::to_string(result.merged_duplicates) + " duplicate path points; ";
  if (ahead_m < options.preview_length_m) {
    note += "the path ends " + DescribeValue(ahead_m) + " m ahead, before the preview length " +
            DescribeValue(options.preview_length_m) + " m; ";
  }
  if (!result.unknown_stretches.empty()) {
    note += std::to_string(result.unknown_stretches.size()) + " unknown stretches; ";
  }
  if (!note.empty()) note.resize(note.size() - 2);
  result.status = Status::Ok(note);
  return result;
}

TrackCorridorResult TrackCorridorBounds(const std::vector<Eigen::Vector2d>& path_xy_m,
                                        const TrackExtractionOptions& options, const Eigen::Vector2d* vehicle_xy_m) {
  RequireValid(options, "TrackExtractionOptions");
  TrackCorridorResult result;
  if (path_xy_m.empty()) {
    result.status = Status::Failure("the path is empty");
    return result;
  }
  if (vehicle_xy_m != nullptr && !vehicle_xy_m->allFinite()) {
    result.status = Status::Failure("the vehicle position is not finite");
    return result;
  }
  std::vector<Eigen::Vector2d> points;
  std::size_t merged = 0;
  result.status = DistinctPoints(path_xy_m, options, &points, &merged);
  if (!result.status.ok) return result;
  const Polyline line(std::move(points));
  result.status = CheckLength(line);
  if (!result.status.ok) return result;
  // The samples lie at s in [s_vehicle, s_vehicle + covered] on the polyline, the tracks half a track
  // width to either side (the normal is a unit vector), the footprints around those.
  const double s_vehicle = vehicle_xy_m != nullptr ? line.NearestS(*vehicle_xy_m) : 0.0;
  // The first sample lies up to ds after the vehicle (align_to_path); with the automatic spacing (half a
  // cell) that half cell lies within the two-cell border a map producer adds. Behind the vehicle the path
  // continues straight back from its start.
  const double s0 = s_vehicle - options.behind_vehicle_m;
  const double s1 = std::min(s_vehicle + options.preview_length_m + (options.align_to_path ? options.ds_m : 0.0), line.length_m());
  double margin_m = 0.5 * options.track_width_m;
  if (options.sampling == TrackSampling::kFootprintMax) {
    margin_m += std::hypot(options.footprint_half_length_m, options.footprint_half_width_m);
  }
  result.bounds = line.BoxBetween(s0, s1);
  result.bounds.min_x_m -= margin_m;
  result.bounds.max_x_m += margin_m;
  result.bounds.min_y_m -= margin_m;
  result.bounds.max_y_m += margin_m;
  result.status = Status::Ok();
  return result;
}

PathReadResult ParsePathCsv(const std::string& text) {
  PathReadResult result;
  bool header_seen = false;
  for (const CsvRecord& record : SplitCsvRecords(text)) {
    const std::vector<std::string>& cells = record.cells;
    const std::string where = CsvWhere(record);
    if (!header_seen) {
      if (cells.size() < 2 || cells[0] != "x" || cells[1] != "y") {
        result.status = Status::Failure(where + "expected header 'x,y', got '" + record.text + "'");
        return result;
      }
      header_seen = true;
      continue;
    }
    if (cells.size() < 2) {
      result.status = Status::Failure(where + "expected at least 2 columns (x,y), got " + std::to_string(cells.size()));
      return result;
    }
    double xy[2];
    for (int c = 0; c < 2; ++c) {
      if (!ParseCsvNumber(cells[c], &xy[c])) {
        result.status = Status::Failure(where + "column " + std::to_string(c + 1) + " is not a number: '" + cells[c] + "'");
        return result;
      }
      if (!std::isfinite(xy[c])) {
        result.status = Status::Failure(where + "column " + std::to_string(c + 1) + " must be finite, got '" + cells[c] + "'");
        return result;
      }
    }
    result.path_xy_m.emplace_back(xy[0], xy[1]);
  }
  if (!header_seen) {
    result.status = Status::Failure("no header: expected 'x,y'");
    return result;
  }
  if (result.path_xy_m.empty()) {
    result.status = Status::Failure("the path file has a header but no points");
    return result;
  }
  result.status = Status::Ok();
  return result;
}

PathReadResult ReadPathCsv(const std::string& path) {
  return ParseTextFile<PathReadResult>(path, "path", [](const std::string& text) { return ParsePathCsv(text); });
}

}  // namespace tsa
