// Laying a course out: centreline arcs, the track heights with their carried levels, the self-crossing
// check and the local height grid of a preview (doc/course.md, Layout).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <iomanip>
#include <limits>
#include <sstream>
#include <unordered_map>

#include "terrain_speed_arbiter/core/common/check.h"
#include "terrain_speed_arbiter/core/common/units.h"
#include "terrain_speed_arbiter/core/course/course.h"
#include "terrain_speed_arbiter/core/database/database_builder.h"

namespace tsa {
namespace {

/// sin(a) / a, exact to rounding near 0 too.
double Sinc(double a) {
  if (std::fabs(a) < 1e-4) return 1.0 - a * a / 6.0;
  return std::sin(a) / a;
}

/// The pose u [m] along an arc of curvature kappa [1/m] from `start`: the chord 2 sin(kappa u / 2) / kappa
/// in the direction of the mean heading, which is exact on the arc and stays accurate as kappa -> 0.
CoursePose AlongArc(const CoursePose& start, double kappa_per_m, double u_m) {
  const double half_turn = 0.5 * kappa_per_m * u_m;
  const double chord_m = u_m * Sinc(half_turn);
  const double mean_heading = start.heading_rad + half_turn;
  return CoursePose{start.x_m + chord_m * std::cos(mean_heading), start.y_m + chord_m * std::sin(mean_heading),
                    start.heading_rad + 2.0 * half_turn};
}

/// Samples nearer than this fraction of ds to a feature edge or a stretch boundary count as past it, so
/// edges placed on the sample lattice act on the sample at the edge whatever the rounding of s.
constexpr double kEdgeTolerance = 1e-6;

/// A foot point held at an end of its range with the point still ahead of or behind it by more than this
/// [m]: the point lies beyond that end.
constexpr double kFootTolerance_m = 1e-6;

/// Height of a stretch's feature x [m] from its start on each track, relative to the carried level.
TrackHeights FeatureHeights(const CourseStretch& st, double x_m, double eps_m) {
  double z = 0.0;
  switch (st.type) {
    case StretchType::kRoad:
      break;
    case StretchType::kGrade:
      return TrackHeights{0.01 * st.grade_percent * x_m, 0.01 * st.grade_percent * x_m};
    case StretchType::kBump: {
      const double u = (x_m - st.at_m) / st.feature_length_m;
      if (u >= 0.0 && u <= 1.0) {
        if (st.shape == BumpShape::kHalfRound) {
          const double c = 2.0 * u - 1.0;
          z = st.height_m * std::sqrt(std::max(0.0, 1.0 - c * c));
        } else {
          z = 0.5 * st.height_m * (1.0 - std::cos(2.0 * kPi * u));
        }
      }
      break;
    }
    case StretchType::kStep:
      if (x_m >= st.at_m - eps_m) z = st.height_m;
      break;
    case StretchType::kPothole:
      if (x_m >= st.at_m - eps_m && x_m < st.at_m + st.feature_length_m - eps_m) z = -st.depth_m;
      break;
  }
  return TrackHeights{st.side == BumpTracks::kRight ? 0.0 : z, st.side == BumpTracks::kLeft ? 0.0 : z};
}

/// The random surface of a stretch, faded in from 0, sampled at 0, ds, ... up to at least its length.
TrackProfiles StretchRoad(const Course& course, const CourseStretch& st) {
  RoadGeneratorOptions options;
  options.ds_m = course.ds_m;
  options.length_m = std::ceil(st.length_m / course.ds_m - kEdgeTolerance) * course.ds_m;
  options.track_width_m = course.track_width_m;
  options.coherence = course.coherence;
  TrackProfiles road = GenerateRandomRoad(RoadPsdModel::Paper(st.surface.s0_micro_m3), options, st.surface.seed);
  FadeInFromLevel(std::min(kCourseFadeIn_m, st.length_m), &road);
  return road;
}

/// Linear interpolation of profiles at offset x [m] from their first sample, the ends held.
TrackHeights Interpolate(const TrackProfiles& p, double x_m) {
  const double f = x_m / p.ds_m;
  if (!(f > 0.0)) return TrackHeights{p.z_left_m.front(), p.z_right_m.front()};
  const std::size_t i = static_cast<std::size_t>(f);
  if (i + 1 >= p.size()) return TrackHeights{p.z_left_m.back(), p.z_right_m.back()};
  const double t = f - static_cast<double>(i);
  return TrackHeights{p.z_left_m[i] + t * (p.z_left_m[i + 1] - p.z_left_m[i]),
                      p.z_right_m[i] + t * (p.z_right_m[i + 1] - p.z_right_m[i])};
}

std::string StretchName(const Course& course, std::size_t k) {
  const CourseStretch& st = course.stretches[k];
  return "stretch " + std::to_string(k) + " (" + StretchTypeName(st.type) +
         (st.name.empty() ? "" : " '" + st.name + "'") + ")";
}

/// A distance for a message, to the millimetre.
std::string Millimetres(double value_m) {
  std::ostringstream out;
  out << std::setprecision(3) << std::round(value_m * 1000.0) / 1000.0;
  return out.str();
}

std::uint64_t CellKey(std::int64_t cx, std::int64_t cy) {
  return (static_cast<std::uint64_t>(cx) << 32) ^ (static_cast<std::uint64_t>(cy) & 0xffffffffULL);
}

}  // namespace

CourseLayoutResult CourseLayout::Build(const Course& course) {
  CourseLayoutResult result;
  try {
    std::string why;
    if (!course.IsValid(&why)) {
      result.status = Status::Failure(why);
      return result;
    }
    CourseLayout& layout = result.layout;
    layout.course_ = course;
    const std::size_t count = course.stretches.size();
    layout.spans_.resize(count);
    CoursePose pose{course.start_x_m, course.start_y_m, course.start_heading_rad};
    double s_m = 0.0;
    for (std::size_t k = 0; k < count; ++k) {
      const CourseStretch& st = course.stretches[k];
      StretchSpan& span = layout.spans_[k];
      span.s_begin_m = s_m;
      span.start = pose;
      span.curvature_per_m = st.turn_rad / st.length_m;
      pose = AlongArc(pose, span.curvature_per_m, st.length_m);
      s_m += st.length_m;
      span.s_end_m = s_m;
    }
    layout.length_m_ = s_m;

    // Track heights, stretch by stretch, each starting at the level where the one before ended.
    const double ds = course.ds_m;
    const double eps = kEdgeTolerance * ds;
    const std::size_t samples = static_cast<std::size_t>(std::floor(s_m / ds + kEdgeTolerance)) + 1;
    TrackProfiles& profiles = layout.profiles_;
    profiles.s_start_m = 0.0;
    profiles.ds_m = ds;
    profiles.z_left_m.assign(samples, 0.0);
    profiles.z_right_m.assign(samples, 0.0);
    double level_left = 0.0, level_right = 0.0;
    std::size_t i = 0;
    for (std::size_t k = 0; k < count; ++k) {
      const CourseStretch& st = course.stretches[k];
      StretchSpan& span = layout.spans_[k];
      span.level_left_m = level_left;
      span.level_right_m = level_right;
      TrackProfiles road;
      if (st.surface.random) road = StretchRoad(course, st);
      const auto local = [&](double x_m) {
        TrackHeights z = FeatureHeights(st, x_m, eps);
        if (st.surface.random) {
          const TrackHeights r = Interpolate(road, x_m);
          z.left_m += r.left_m;
          z.right_m += r.right_m;
        }
        return z;
      };
      const bool last = k + 1 == count;
      for (; i < samples; ++i) {
        const double s = static_cast<double>(i) * ds;
        if (!last && s >= span.s_end_m - eps) break;
        const TrackHeights z = local(std::max(0.0, s - span.s_begin_m));
        profiles.z_left_m[i] = level_left + z.left_m;
        profiles.z_right_m[i] = level_right + z.right_m;
      }
      const TrackHeights end = local(st.length_m);
      level_left += end.left_m;
      level_right += end.right_m;
    }

    // Self-crossing: points every h; pairs more than pi * track width apart in s must be at least a
    // track width apart in the plane. A hash of cells one track width wide finds the near pairs.
    const double width = course.track_width_m;
    const double h = std::min(kSelfCrossingSpacing_m, 0.25 * width);
    const std::size_t points = static_cast<std::size_t>(std::ceil(s_m / h)) + 1;
    std::vector<double> px(points), py(points), ps(points);
    std::vector<std::size_t> pk(points);
    std::unordered_map<std::uint64_t, std::vector<std::size_t>> cells;
    for (std::size_t p = 0; p < points; ++p) {
      ps[p] = std::min(static_cast<double>(p) * h, s_m);
      const CoursePose at = layout.PoseAt(ps[p]);
      px[p] = at.x_m;
      py[p] = at.y_m;
      pk[p] = layout.StretchIndexAt(ps[p]);
      cells[CellKey(static_cast<std::int64_t>(std::floor(px[p] / width)),
                    static_cast<std::int64_t>(std::floor(py[p] / width)))]
          .push_back(p);
    }
    const double min_separation_s = kPi * width;
    bool crossed = false;
    std::size_t closest_p = 0, closest_q = 0;
    double closest_m = std::numeric_limits<double>::infinity();
    for (std::size_t p = 0; p < points; ++p) {
      const std::int64_t cx = static_cast<std::int64_t>(std::floor(px[p] / width));
      const std::int64_t cy = static_cast<std::int64_t>(std::floor(py[p] / width));
      for (std::int64_t dx = -1; dx <= 1; ++dx) {
        for (std::int64_t dy = -1; dy <= 1; ++dy) {
          const auto found = cells.find(CellKey(cx + dx, cy + dy));
          if (found == cells.end()) continue;
          for (const std::size_t q : found->second) {
            if (!(ps[p] - ps[q] > min_separation_s)) continue;
            const double d = std::hypot(px[p] - px[q], py[p] - py[q]);
            if (!(d < width)) continue;
            if (d < closest_m) {  // the closest pass is the one named
              crossed = true;
              closest_m = d;
              closest_p = p;
              closest_q = q;
            }
          }
        }
      }
    }
    if (crossed) {
      // The samples' distance, refined by projecting each side's point onto the other side's centreline
      // in turn (near the two samples): exact for a parallel pass, converging on the crossing otherwise.
      double sp = ps[closest_p], sq = ps[closest_q];
      for (int round = 0; round < 50; ++round) {
        const CoursePose on_p = layout.PoseAt(sp);
        sq = layout.FootPoint(on_p.x_m, on_p.y_m, sq, std::max(0.0, ps[closest_q] - h),
                              std::min(s_m, ps[closest_q] + h));
        const CoursePose on_q = layout.PoseAt(sq);
        sp = layout.FootPoint(on_q.x_m, on_q.y_m, sp, std::max(0.0, ps[closest_p] - h),
                              std::min(s_m, ps[closest_p] + h));
        const CoursePose again = layout.PoseAt(sp);
        closest_m = std::min(closest_m, std::hypot(again.x_m - on_q.x_m, again.y_m - on_q.y_m));
      }
      const std::size_t later = pk[closest_p], earlier = pk[closest_q];
      result.status =
          Status::Failure("course: " + StretchName(course, later) + " passes within " + Millimetres(closest_m) +
                          " m of " + StretchName(course, earlier) +
                          ": the path crosses itself closer than the track width " + Millimetres(width) + " m");
      result.layout = CourseLayout{};
      return result;
    }
    result.status = Status::Ok();
  } catch (const std::exception& e) {
    result.layout = CourseLayout{};
    result.status = Status::Failure(std::string("course: ") + e.what());
  }
  return result;
}

std::size_t CourseLayout::StretchIndexAt(double s_m) const {
  if (!(!spans_.empty() && s_m >= 0.0 && s_m <= length_m_)) {  // the message is built only when needed
    Require(false, "CourseLayout s_m", "a value in [0, " + DescribeValue(length_m_) + "] on a laid-out course", s_m);
  }
  const auto after = std::upper_bound(spans_.begin(), spans_.end(), s_m,
                                      [](double s, const StretchSpan& span) { return s < span.s_begin_m; });
  return static_cast<std::size_t>(after - spans_.begin()) - 1;
}

CoursePose CourseLayout::PoseAt(double s_m) const {
  const StretchSpan& span = spans_[StretchIndexAt(s_m)];
  return AlongArc(span.start, span.curvature_per_m, s_m - span.s_begin_m);
}

TrackHeights CourseLayout::HeightsAt(double s_m) const {
  StretchIndexAt(s_m);  // checks s
  return Interpolate(profiles_, s_m);
}

double CourseLayout::FootPoint(double x_m, double y_m, double s_guess_m, double s_low_m, double s_high_m,
                               double* along_m, double* lateral_m, int iterations) const {
  // Newton on the along-track offset a(s) of the point: da/ds = -(1 - kappa y) on an arc of curvature kappa
  // with the point y to the left, so s += a / (1 - kappa y); the step is bounded where the point lies
  // near or beyond the centre of curvature.
  constexpr double kConverged_m = 1e-9;
  double s = std::clamp(s_guess_m, s_low_m, s_high_m);
  double along = 0.0, lateral = 0.0;
  for (int iteration = 0; iteration <= iterations; ++iteration) {
    const CoursePose pose = PoseAt(s);
    const double c = std::cos(pose.heading_rad), sn = std::sin(pose.heading_rad);
    along = (x_m - pose.x_m) * c + (y_m - pose.y_m) * sn;
    lateral = -(x_m - pose.x_m) * sn + (y_m - pose.y_m) * c;
    if (iteration == iterations || std::fabs(along) < kConverged_m) break;
    const double kappa = spans_[StretchIndexAt(s)].curvature_per_m;
    s = std::clamp(s + along / std::max(0.2, 1.0 - kappa * lateral), s_low_m, s_high_m);
  }
  if (along_m != nullptr) *along_m = along;
  if (lateral_m != nullptr) *lateral_m = lateral;
  return s;
}

double CourseLayout::FieldHeight(double s_m, double lateral_m) const {
  const TrackHeights z = Interpolate(profiles_, s_m);
  const double t = std::clamp((lateral_m + 0.5 * course_.track_width_m) / course_.track_width_m, 0.0, 1.0);
  return z.right_m + t * (z.left_m - z.right_m);
}

double CourseLayout::HeightAtXy(double x_m, double y_m, double s_guess_m) const {
  Require(!spans_.empty() && std::isfinite(x_m) && std::isfinite(y_m) && std::isfinite(s_guess_m),
          "CourseLayout::HeightAtXy x_m, y_m, s_guess_m", "finite values on a laid-out course",
          DescribeValue(x_m) + ", " + DescribeValue(y_m) + ", " + DescribeValue(s_guess_m));
  // More steps than LocalGrid's (whose guesses lie within a quarter metre): the guess may be metres off.
  constexpr int kIterations = 30;
  double along = 0.0, lateral = 0.0;
  const double s = FootPoint(x_m, y_m, s_guess_m, 0.0, length_m_, &along, &lateral, kIterations);
  if ((s == 0.0 || s == length_m_) && std::fabs(along) > kFootTolerance_m) return std::numeric_limits<double>::quiet_NaN();
  return FieldHeight(s, lateral);
}

struct CourseLayout::BandSamples {
  double s_a_m = 0.0, s_b_m = 0.0;  // the arc lengths covered: one cell beyond each end, within the course
  double step_m = 0.0;              // spacing of the samples [m]
  double band_m = 0.0;              // half width of the band [m]
  std::vector<double> cs, cx, cy;   // arc length and world position of each sample
  GridGeometry geometry;
};

CourseLayout::BandSamples CourseLayout::SampleBand(double s_from_m, double s_to_m, double resolution_m,
                                                   double margin_m) const {
  Require(!spans_.empty() && std::isfinite(s_from_m) && std::isfinite(s_to_m) && s_from_m >= 0.0 && s_from_m < s_to_m &&
              s_to_m <= length_m_,
          "CourseLayout::LocalGrid s_from_m, s_to_m", "0 <= s_from_m < s_to_m <= " + DescribeValue(length_m_),
          DescribeValue(s_from_m) + ", " + DescribeValue(s_to_m));
  RequirePositive(resolution_m, "CourseLayout::LocalGrid resolution_m");
  RequireNonNegative(margin_m, "CourseLayout::LocalGrid margin_m");
  BandSamples band;
  band.band_m = 0.5 * course_.track_width_m + margin_m;
  band.s_a_m = std::max(0.0, s_from_m - resolution_m);
  band.s_b_m = std::min(length_m_, s_to_m + resolution_m);

  // Centreline samples every quarter metre (quarter track width at most); each cell takes the nearest of
  // them as the start of its foot point search.
  band.step_m = std::min(kSelfCrossingSpacing_m, 0.25 * course_.track_width_m);
  const std::size_t n = static_cast<std::size_t>(std::ceil((band.s_b_m - band.s_a_m) / band.step_m)) + 1;
  band.cs.resize(n);
  band.cx.resize(n);
  band.cy.resize(n);
  double min_x = std::numeric_limits<double>::infinity(), max_x = -min_x, min_y = min_x, max_y = -min_x;
  for (std::size_t k = 0; k < n; ++k) {
    band.cs[k] = std::min(band.s_a_m + static_cast<double>(k) * band.step_m, band.s_b_m);
    const CoursePose pose = PoseAt(band.cs[k]);
    band.cx[k] = pose.x_m;
    band.cy[k] = pose.y_m;
    min_x = std::min(min_x, band.cx[k]);
    max_x = std::max(max_x, band.cx[k]);
    min_y = std::min(min_y, band.cy[k]);
    max_y = std::max(max_y, band.cy[k]);
  }
  const double reach_m = band.band_m + band.step_m;
  band.geometry = AlignedGeometry(min_x - reach_m, max_x + reach_m, min_y - reach_m, max_y + reach_m, resolution_m);
  Require(band.geometry.CellCount() <= static_cast<double>(HeightGrid::kDefaultMaxCells), "CourseLayout::LocalGrid",
          "at most " + DescribeValue(HeightGrid::kDefaultMaxCells) + " cells", band.geometry.CellCount());
  return band;
}

GridGeometry CourseLayout::LocalGridGeometry(double s_from_m, double s_to_m, double resolution_m, double margin_m) const {
  return SampleBand(s_from_m, s_to_m, resolution_m, margin_m).geometry;
}

HeightGrid CourseLayout::LocalGrid(double s_from_m, double s_to_m, double resolution_m, double margin_m) const {
  const BandSamples band = SampleBand(s_from_m, s_to_m, resolution_m, margin_m);
  const GridGeometry& geometry = band.geometry;
  const double s_a = band.s_a_m, s_b = band.s_b_m, band_m = band.band_m;
  const std::vector<double>&cs = band.cs, &cx = band.cx, &cy = band.cy;
  const std::size_t n = cs.size();
  const double reach_m = band_m + band.step_m;
  HeightGrid grid("world", geometry.origin_x_m, geometry.origin_y_m, resolution_m, static_cast<int>(geometry.size_x),
                  static_cast<int>(geometry.size_y));
  const int size_x = grid.size_x(), size_y = grid.size_y();
  struct Nearest {
    double d2_m2 = std::numeric_limits<double>::infinity();  // squared distance to the nearest sample
    std::int64_t k = -1;                                     // that sample, -1 = none within reach
  };
  std::vector<Nearest> nearest(grid.cell_count());
  const double reach2 = reach_m * reach_m;
  for (std::size_t k = 0; k < n; ++k) {
    const int ix0 = std::max(0, static_cast<int>(std::floor((cx[k] - reach_m - geometry.origin_x_m) / resolution_m)));
    const int ix1 =
        std::min(size_x - 1, static_cast<int>(std::floor((cx[k] + reach_m - geometry.origin_x_m) / resolution_m)));
    const int iy0 = std::max(0, static_cast<int>(std::floor((cy[k] - reach_m - geometry.origin_y_m) / resolution_m)));
    const int iy1 =
        std::min(size_y - 1, static_cast<int>(std::floor((cy[k] + reach_m - geometry.origin_y_m) / resolution_m)));
    for (int iy = iy0; iy <= iy1; ++iy) {
      const double dy = grid.CellCenterY(iy) - cy[k];
      for (int ix = ix0; ix <= ix1; ++ix) {
        const double dx = grid.CellCenterX(ix) - cx[k];
        const double d2 = dx * dx + dy * dy;
        const std::size_t index =
            static_cast<std::size_t>(iy) * static_cast<std::size_t>(size_x) + static_cast<std::size_t>(ix);
        if (d2 <= reach2 && d2 < nearest[index].d2_m2) nearest[index] = Nearest{d2, static_cast<std::int64_t>(k)};
      }
    }
  }

  // From the nearest sample to the foot point on the centreline, then the height across from the two tracks.
  std::vector<float>& heights = grid.mutable_heights_m();
  for (int iy = 0; iy < size_y; ++iy) {
    for (int ix = 0; ix < size_x; ++ix) {
      const std::size_t index =
          static_cast<std::size_t>(iy) * static_cast<std::size_t>(size_x) + static_cast<std::size_t>(ix);
      if (nearest[index].k < 0) continue;
      const double x = grid.CellCenterX(ix), y = grid.CellCenterY(iy);
      double along = 0.0, lateral = 0.0;
      const double s = FootPoint(x, y, cs[static_cast<std::size_t>(nearest[index].k)], s_a, s_b, &along, &lateral);
      // A foot point held at an end with the cell still ahead of or behind it: the cell lies beyond the band's end.
      const bool beyond_end = (s == s_a || s == s_b) && std::fabs(along) > kFootTolerance_m;
      if (beyond_end || std::fabs(lateral) > band_m) continue;
      heights[index] = static_cast<float>(FieldHeight(s, lateral));
    }
  }
  return grid;
}

}  // namespace tsa
