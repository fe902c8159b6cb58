// The ground a course lidar's rays meet and the ray caster over it (course_ground.h).
//
// The ground. A point's foot is its orthogonal projection on the centreline's arcs (the stretch whose
// arc it projects into, found by walking from a neighbouring point's stretch; between two arcs that
// both miss it, their junction), its lateral offset d the signed distance to it; its height is the
// field of CourseLayout::HeightAtXy there. A ray cast from arc length s meets the ground of the course
// within W = 2 (range + ground width) of s, within D of the centreline (the ground width, at most a
// quarter of the least curvature radius R in that window): elsewhere nothing stops it.
//
// Why the march never steps over ground. Within 2D of the centreline (at most R / 2) the foot's arc
// length is L-Lipschitz in the point's position, L = 1 / (1 - 2 D / R) <= 2, and d is 1-Lipschitz. A
// segment of the ray at most D long that holds a point of the modelled ground lies within 2D of the
// centreline, so its points' arc lengths lie within (s_a + s_b) / 2 +- L l / 2 (s_a, s_b its ends', l its
// horizontal length) and likewise for d; ends further apart than that mean it holds none. Over that box
// the field is below the highest track heights there (blocks of 8, 64, ... samples carry theirs), or,
// over a few samples, below its values at the samples and the box's ends (linear in s between samples,
// monotone in d). A segment whose ends pass above that bound holds no ground. The march doubles its step
// while segments pass; a segment that does not is split in halves until its bound clears it, or the
// height above the ground is monotone along it (bounds on df/ds, df/dd and the ray's ds/dt, dd/dt over
// the box: falling, the segment holds one crossing if it ends below the ground and none otherwise;
// rising, none), or it is 10 um long (a touch thinner than that is not a hit). A crossing is refined to
// 0.05 mm in its bracket (Illinois regula falsi, bisection where that stalls).
#include "course_ground.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "terrain_speed_arbiter/core/common/units.h"

namespace tsa {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr long kBlock = 8;                // samples (or blocks) per block of the next level of bounds
constexpr long kMaxExactSamples = 16;     // bounds over at most this many samples are taken sample by sample
constexpr double kSlack_m = 1e-4;         // widens the s and d ranges of a bound (rounding, junctions)
constexpr double kBoundSlack_m = 1e-9;    // raises a bound above the rounding of the field's evaluation
constexpr double kFirstStep_m = 1.0;      // the march's first step along the ray
constexpr double kBisectFrom_m = 5e-3;    // a searched piece this short that ends below ground is bisected
constexpr double kHitTolerance_m = 5e-5;  // the bisection's end
constexpr double kMinPiece_m = 1e-5;      // a piece this short above the ground at both ends is not a hit
constexpr double kEndTolerance_m = 1e-6;  // beyond a course end by more than this: no ground (HeightAtXy's rule)

// atan(x) for |x| <= 1/8 by its series to x^15 (relative error below 3e-16): the projection onto an arc
// needs the angle of points at most a few ranges along arcs of hundreds of metres, where atan2 would
// cost a fifth of a scan.
double AtanSmall(double x) {
  const double x2 = x * x;
  const double tail = 1.0 / 9 + x2 * (-1.0 / 11 + x2 * (1.0 / 13 + x2 * (-1.0 / 15)));
  return x * (1.0 + x2 * (-1.0 / 3 + x2 * (1.0 / 5 + x2 * (-1.0 / 7 + x2 * tail))));
}

}  // namespace

CourseGround::CourseGround(const CourseLayout& layout, double max_range_m, double ground_half_width_m)
    : layout_(&layout), max_range_m_(max_range_m), ground_half_width_m_(ground_half_width_m) {
  for (const StretchSpan& st : layout.spans()) {
    Span span;
    span.s_begin_m = st.s_begin_m;
    span.length_m = st.s_end_m - st.s_begin_m;
    span.x_m = st.start.x_m;
    span.y_m = st.start.y_m;
    span.cos_h = std::cos(st.start.heading_rad);
    span.sin_h = std::sin(st.start.heading_rad);
    span.curvature_per_m = st.curvature_per_m;
    span.end_sin = std::sin(st.curvature_per_m * span.length_m);
    span.end_cos = std::cos(st.curvature_per_m * span.length_m);
    spans_.push_back(span);
  }
  // Bounds of blocks of 8, 64, ... samples, each level from the one below.
  const TrackProfiles& p = layout.Profiles();
  const std::vector<double>* left = &p.z_left_m;
  const std::vector<double>* right = &p.z_right_m;
  while (left->size() > 1) {
    const std::size_t n = left->size(), blocks = (n + kBlock - 1) / kBlock;
    std::vector<double> l(blocks, -kInf), r(blocks, -kInf);
    for (std::size_t i = 0; i < n; ++i) {
      l[i / kBlock] = std::max(l[i / kBlock], (*left)[i]);
      r[i / kBlock] = std::max(r[i / kBlock], (*right)[i]);
    }
    left_levels_.push_back(std::move(l));
    right_levels_.push_back(std::move(r));
    left = &left_levels_.back();
    right = &right_levels_.back();
  }
}

CourseGround::Foot CourseGround::FootOf(double x_m, double y_m, const Foot& hint) const {
  // The angle about an arc's centre is taken from a reference on the arc (the hint's foot, or the end
  // the walk enters by), so that it is small and its atan cheap, and unwrapped on arcs of any turn.
  std::size_t k = hint.span;
  double u_ref = hint.s_m - spans_[k].s_begin_m, sin_ref = hint.sin_phi, cos_ref = hint.cos_phi;
  std::size_t came_from = spans_.size();  // none
  const auto lateral_at_start = [&](std::size_t j) {
    const Span& sp = spans_[j];
    return -(x_m - sp.x_m) * sp.sin_h + (y_m - sp.y_m) * sp.cos_h;
  };
  for (std::size_t step = 0; step <= spans_.size(); ++step) {
    const Span& sp = spans_[k];
    const double dx = x_m - sp.x_m, dy = y_m - sp.y_m;
    const double a = dx * sp.cos_h + dy * sp.sin_h;   // along the start's heading
    const double b = -dx * sp.sin_h + dy * sp.cos_h;  // to its left
    const double kappa = sp.curvature_per_m;
    Foot foot{0.0, b, k, 0.0, 1.0};
    double u = a;
    if (kappa != 0.0) {
      // About the centre (0, 1/kappa) of the start's frame, scaled by kappa: the point lies at
      // root (sin phi, cos phi) with phi = kappa u; the distance to the circle in a form exact as kappa -> 0.
      const double ka = kappa * a, kb = 1.0 - kappa * b;
      const double root = std::sqrt(ka * ka + kb * kb);
      const double cross = ka * cos_ref - kb * sin_ref, dot = kb * cos_ref + ka * sin_ref;
      const double turn = dot > 0.0 && std::fabs(cross) <= 0.125 * dot ? AtanSmall(cross / dot) : std::atan2(cross, dot);
      u = u_ref + turn / kappa;
      if (root > 0.0) {
        foot.sin_phi = ka / root;
        foot.cos_phi = kb / root;
      }
      foot.d_m = (2.0 * b - kappa * (a * a + b * b)) / (1.0 + root);
    }
    if (u < 0.0 && k > 0) {
      if (came_from == k - 1) return Foot{sp.s_begin_m, b, k, 0.0, 1.0};  // between two arcs that miss it: their junction
      came_from = k;
      --k;
      u_ref = spans_[k].length_m;
      sin_ref = spans_[k].end_sin;
      cos_ref = spans_[k].end_cos;
      continue;
    }
    if (u > sp.length_m && k + 1 < spans_.size()) {
      if (came_from == k + 1) return Foot{spans_[k + 1].s_begin_m, lateral_at_start(k + 1), k + 1, 0.0, 1.0};
      came_from = k;
      ++k;
      u_ref = 0.0;
      sin_ref = 0.0;
      cos_ref = 1.0;
      continue;
    }
    foot.s_m = sp.s_begin_m + u;
    return foot;
  }
  return Foot{spans_[k].s_begin_m, lateral_at_start(k), k, 0.0, 1.0};  // not reached: the walk visits each stretch once
}

CourseGround::Foot CourseGround::FootNear(double x_m, double y_m, double s_m) const {
  const double s = std::clamp(s_m, 0.0, layout_->length_m());
  const std::size_t k = layout_->StretchIndexAt(s);
  const double phi = spans_[k].curvature_per_m * (s - spans_[k].s_begin_m);
  return FootOf(x_m, y_m, Foot{s, 0.0, k, std::sin(phi), std::cos(phi)});
}

void CourseGround::TracksAt(double s_m, double* left_m, double* right_m) const {
  // CourseLayout::HeightsAt's arithmetic: linear between samples, the ends held.
  const TrackProfiles& p = layout_->Profiles();
  const double f = s_m / p.ds_m;
  if (!(f > 0.0)) {
    *left_m = p.z_left_m.front();
    *right_m = p.z_right_m.front();
    return;
  }
  const std::size_t i = static_cast<std::size_t>(f);
  if (i + 1 >= p.size()) {
    *left_m = p.z_left_m.back();
    *right_m = p.z_right_m.back();
    return;
  }
  const double t = f - static_cast<double>(i);
  *left_m = p.z_left_m[i] + t * (p.z_left_m[i + 1] - p.z_left_m[i]);
  *right_m = p.z_right_m[i] + t * (p.z_right_m[i + 1] - p.z_right_m[i]);
}

double CourseGround::Ground(const Foot& foot, const Reach& reach) const {
  if (!(foot.s_m >= reach.s_lo_m && foot.s_m <= reach.s_hi_m && std::fabs(foot.d_m) <= reach.half_width_m)) return kNaN;
  // CourseLayout's field (HeightAtXy): linear across between the tracks, held beyond them.
  double left = 0.0, right = 0.0;
  TracksAt(std::max(foot.s_m, 0.0), &left, &right);
  const double width = layout_->course().track_width_m;
  const double tau = std::clamp((foot.d_m + 0.5 * width) / width, 0.0, 1.0);
  return right + tau * (left - right);
}

void CourseGround::TrackMax(long i0, long i1, double* left_m, double* right_m) const {
  const TrackProfiles& p = layout_->Profiles();
  const double* left = p.z_left_m.data();
  const double* right = p.z_right_m.data();
  double l = -kInf, r = -kInf;
  const auto take = [&](long i) {
    l = std::max(l, left[i]);
    r = std::max(r, right[i]);
  };
  std::size_t level = 0;  // the level of `left` and `right`: 0 the samples, k the blocks of 8^k
  while (i0 <= i1) {
    if (level == left_levels_.size() || i1 - i0 < 2 * kBlock) {
      for (long i = i0; i <= i1; ++i) take(i);
      break;
    }
    while (i0 % kBlock != 0) take(i0++);
    while ((i1 + 1) % kBlock != 0) take(i1--);
    i0 /= kBlock;
    i1 = (i1 + 1) / kBlock - 1;
    left = left_levels_[level].data();
    right = right_levels_[level].data();
    ++level;
  }
  *left_m = l;
  *right_m = r;
}

double CourseGround::Bound(double s_lo_m, double s_hi_m, double d_lo_m, double d_hi_m, const Reach& reach) const {
  s_lo_m = std::max(s_lo_m, reach.s_lo_m);
  s_hi_m = std::min(s_hi_m, reach.s_hi_m);
  d_lo_m = std::max(d_lo_m, -reach.half_width_m);
  d_hi_m = std::min(d_hi_m, reach.half_width_m);
  if (!(s_lo_m <= s_hi_m && d_lo_m <= d_hi_m)) return -kInf;  // no modelled ground there
  const TrackProfiles& p = layout_->Profiles();
  const double width = layout_->course().track_width_m;
  const double tau_lo = std::clamp((d_lo_m + 0.5 * width) / width, 0.0, 1.0);
  const double tau_hi = std::clamp((d_hi_m + 0.5 * width) / width, 0.0, 1.0);
  const long last = static_cast<long>(p.size()) - 1;
  const long i0 = std::min(last, static_cast<long>(std::floor(std::max(0.0, s_lo_m) / p.ds_m)));
  const long i1 = std::min(last, static_cast<long>(std::ceil(std::max(0.0, s_hi_m) / p.ds_m)));
  if (i1 - i0 > kMaxExactSamples) {
    // At every s the field is (1 - tau) right + tau left, below (1 - tau) max(right) + tau max(left), which
    // is linear in tau: highest at an end of the tau range.
    double max_left = 0.0, max_right = 0.0;
    TrackMax(i0, i1, &max_left, &max_right);
    return std::max(max_right + tau_lo * (max_left - max_right), max_right + tau_hi * (max_left - max_right)) +
           kBoundSlack_m;
  }
  // Over a few samples: for each tau the field is linear in s between samples, highest at a sample
  // inside the range or at one of its ends.
  double top = -kInf;
  const auto consider = [&](double left, double right) {
    top = std::max({top, right + tau_lo * (left - right), right + tau_hi * (left - right)});
  };
  for (const double s : {s_lo_m, s_hi_m}) {
    double left = 0.0, right = 0.0;
    TracksAt(std::max(s, 0.0), &left, &right);
    consider(left, right);
  }
  for (long i = i0; i <= i1; ++i) {
    const double s_i = static_cast<double>(i) * p.ds_m;
    const std::size_t k = static_cast<std::size_t>(i);
    if (s_i > s_lo_m && s_i < s_hi_m) consider(p.z_left_m[k], p.z_right_m[k]);
  }
  return top + kBoundSlack_m;
}

CourseGround::RayPoint CourseGround::PointAt(const Eigen::Vector3d& origin_m, const Eigen::Vector3d& direction, double t_m,
                                           const Foot& hint, const Reach& reach) const {
  RayPoint point;
  point.t_m = t_m;
  point.z_m = origin_m.z() + t_m * direction.z();
  point.foot = FootOf(origin_m.x() + t_m * direction.x(), origin_m.y() + t_m * direction.y(), hint);
  const double ground_m = Ground(point.foot, reach);
  point.above_m = std::isnan(ground_m) ? kInf : point.z_m - ground_m;
  return point;
}

double CourseGround::SegmentBound(const RayPoint& a, const RayPoint& b, double horizontal, const Reach& reach) const {
  const double length_m = (b.t_m - a.t_m) * horizontal;
  if (length_m > reach.half_width_m) return kInf;  // too long for the Lipschitz bounds: never skipped
  const double s_mid = 0.5 * (a.foot.s_m + b.foot.s_m), s_half = 0.5 * reach.lipschitz * length_m + kSlack_m;
  const double d_mid = 0.5 * (a.foot.d_m + b.foot.d_m), d_half = 0.5 * length_m + kSlack_m;
  // Ends further apart than the Lipschitz bounds allow: the segment holds no modelled ground (file comment).
  if (std::fabs(a.foot.s_m - b.foot.s_m) > 2.0 * s_half || std::fabs(a.foot.d_m - b.foot.d_m) > 2.0 * d_half) return -kInf;
  return Bound(s_mid - s_half, s_mid + s_half, d_mid - d_half, d_mid + d_half, reach);
}

bool CourseGround::Monotone(const Eigen::Vector3d& direction, double horizontal, const RayPoint& a, const RayPoint& b,
                           const Reach& reach, int* sign) const {
  // The box the piece's feet lie in (as SegmentBound), entirely on modelled ground.
  const double length_m = (b.t_m - a.t_m) * horizontal;
  if (length_m > reach.half_width_m) return false;
  const double s_half = 0.5 * reach.lipschitz * length_m + kSlack_m, d_half = 0.5 * length_m + kSlack_m;
  if (std::fabs(a.foot.s_m - b.foot.s_m) > 2.0 * s_half || std::fabs(a.foot.d_m - b.foot.d_m) > 2.0 * d_half) return false;
  const double s_lo = 0.5 * (a.foot.s_m + b.foot.s_m) - s_half, s_hi = s_lo + 2.0 * s_half;
  const double d_lo = 0.5 * (a.foot.d_m + b.foot.d_m) - d_half, d_hi = d_lo + 2.0 * d_half;
  if (!(s_lo >= reach.s_lo_m && s_hi <= reach.s_hi_m && d_lo >= -reach.half_width_m && d_hi <= reach.half_width_m)) {
    return false;
  }
  const TrackProfiles& p = layout_->Profiles();
  const long last = static_cast<long>(p.size()) - 1;
  const long i0 = std::min(last, static_cast<long>(std::floor(std::max(0.0, s_lo) / p.ds_m)));
  const long i1 = std::min(last, static_cast<long>(std::ceil(std::max(0.0, s_hi) / p.ds_m)));
  if (i1 - i0 > kMaxExactSamples) return false;
  const double width = layout_->course().track_width_m;
  const double tau_lo = std::clamp((d_lo + 0.5 * width) / width, 0.0, 1.0);
  const double tau_hi = std::clamp((d_hi + 0.5 * width) / width, 0.0, 1.0);
  // df/ds over the box: on each stretch between samples linear in tau, so at tau_lo or tau_hi; 0 where
  // the ends are held.
  double ds_lo = kInf, ds_hi = -kInf;
  const auto slope = [&](double value) {
    ds_lo = std::min(ds_lo, value);
    ds_hi = std::max(ds_hi, value);
  };
  if (s_lo < 0.0 || s_hi > static_cast<double>(last) * p.ds_m) slope(0.0);
  for (long i = std::max(0L, i0 - 1); i < std::min(last, i1 + 1); ++i) {
    const double s_i = static_cast<double>(i) * p.ds_m;
    if (s_i + p.ds_m < s_lo || s_i > s_hi) continue;
    const std::size_t k = static_cast<std::size_t>(i);
    const double dl = (p.z_left_m[k + 1] - p.z_left_m[k]) / p.ds_m, dr = (p.z_right_m[k + 1] - p.z_right_m[k]) / p.ds_m;
    slope(dr + tau_lo * (dl - dr));
    slope(dr + tau_hi * (dl - dr));
  }
  // df/dd: (left - right) / width between the tracks (linear in s between samples: at the samples or the
  // box's ends), 0 beyond them.
  double dd_lo = kInf, dd_hi = -kInf;
  const auto across = [&](double value) {
    dd_lo = std::min(dd_lo, value);
    dd_hi = std::max(dd_hi, value);
  };
  if (d_lo < -0.5 * width || d_hi > 0.5 * width) across(0.0);
  if (d_hi > -0.5 * width && d_lo < 0.5 * width) {
    for (const double s_end : {s_lo, s_hi}) {
      double left = 0.0, right = 0.0;
      TracksAt(std::max(s_end, 0.0), &left, &right);
      across((left - right) / width);
    }
    for (long i = i0; i <= i1; ++i) {
      const double s_i = static_cast<double>(i) * p.ds_m;
      const std::size_t k = static_cast<std::size_t>(i);
      if (s_i > s_lo && s_i < s_hi) across((p.z_left_m[k] - p.z_right_m[k]) / width);
    }
  }
  // ds/dt and dd/dt along the ray: their means over the piece from its ends, varying by at most the turn of
  // the centreline's heading over the box (and, where the box holds a junction of two arcs, the jump of
  // 1 / (1 - kappa d) there).
  const double dt = b.t_m - a.t_m;
  const double kappa = reach.kappa_max_per_m, lipschitz = reach.lipschitz;
  const Span& span = spans_[a.foot.span];
  const bool junction = a.foot.span != b.foot.span || s_lo < span.s_begin_m || s_hi > span.s_begin_m + span.length_m;
  const double spread_s =
      horizontal * kappa * lipschitz * lipschitz * (2.0 * length_m + (junction ? 8.0 * reach.half_width_m : 0.0)) + 1e-12;
  const double spread_d = horizontal * kappa * lipschitz * length_m + 1e-12;
  const double vs = (b.foot.s_m - a.foot.s_m) / dt, vd = (b.foot.d_m - a.foot.d_m) / dt;
  const auto product_range = [](double lo1, double hi1, double lo2, double hi2, double* lo, double* hi) {
    const double c[4] = {lo1 * lo2, lo1 * hi2, hi1 * lo2, hi1 * hi2};
    *lo = std::min({c[0], c[1], c[2], c[3]});
    *hi = std::max({c[0], c[1], c[2], c[3]});
  };
  double fs_lo = 0.0, fs_hi = 0.0, fd_lo = 0.0, fd_hi = 0.0;
  product_range(ds_lo, ds_hi, vs - spread_s, vs + spread_s, &fs_lo, &fs_hi);
  product_range(dd_lo, dd_hi, vd - spread_d, vd + spread_d, &fd_lo, &fd_hi);
  // The height above the ground changes at direction.z - df/dt.
  constexpr double kMargin = 1e-9;
  if (fs_lo + fd_lo > direction.z() + kMargin) {
    *sign = -1;
    return true;
  }
  if (fs_hi + fd_hi < direction.z() - kMargin) {
    *sign = 1;
    return true;
  }
  return false;
}

double CourseGround::Crossing(const Eigen::Vector3d& origin_m, const Eigen::Vector3d& direction, const RayPoint& a,
                             const RayPoint& b, const Reach& reach) const {
  // A bracket [above, below] of a crossing, narrowed by the Illinois variant of regula falsi (the height
  // above the ground is close to linear along a piece); once a step lands within kHitTolerance_m / 2 of
  // the crossing as the bracket's slope puts it, a probe that far beyond closes the bracket. Bisection
  // where the bracket does not at least halve in three steps.
  RayPoint above = a, below = b;
  double f_above = above.above_m, f_below = below.above_m;  // the Illinois method's weighted values
  int side = 0, slow = 0;
  double width_before = below.t_m - above.t_m;
  while (below.t_m - above.t_m > kHitTolerance_m) {
    const double width_m = below.t_m - above.t_m;
    double t = 0.5 * (above.t_m + below.t_m);
    if (slow < 3 && std::isfinite(f_above)) {
      t = std::clamp(above.t_m + f_above / (f_above - f_below) * width_m, above.t_m + 0.25 * kHitTolerance_m,
                     below.t_m - 0.25 * kHitTolerance_m);
    }
    const RayPoint mid = PointAt(origin_m, direction, t, above.foot, reach);
    const double slope_per_m = (above.above_m - below.above_m) / width_m;
    if (mid.above_m > 0.0) {
      above = mid;
      f_above = mid.above_m;
      if (side > 0) f_below *= 0.5;
      side = 1;
    } else {
      below = mid;
      f_below = mid.above_m;
      if (side < 0) f_above *= 0.5;
      side = -1;
    }
    if (below.t_m - above.t_m <= kHitTolerance_m) break;
    if (std::isfinite(slope_per_m) && slope_per_m > 0.0 && std::fabs(mid.above_m) < 0.5 * kHitTolerance_m * slope_per_m) {
      const double probe_t = mid.above_m > 0.0 ? std::min(t + 0.5 * kHitTolerance_m, below.t_m)
                                               : std::max(t - 0.5 * kHitTolerance_m, above.t_m);
      const RayPoint probe = PointAt(origin_m, direction, probe_t, mid.foot, reach);
      if (probe.above_m > 0.0) {
        above = probe;
        f_above = probe.above_m;
      } else {
        below = probe;
        f_below = probe.above_m;
      }
    }
    const double width_after = below.t_m - above.t_m;
    if (width_after > 0.5 * width_before) ++slow;
    else slow = 0, width_before = width_after;
  }
  return below.t_m;
}

bool CourseGround::Search(const Eigen::Vector3d& origin_m, const Eigen::Vector3d& direction, double horizontal,
                         const RayPoint& a, const RayPoint& b, const Reach& reach, double* t_hit_m) const {
  // Where the height above the ground is monotone over the piece: falling, the piece holds a crossing only
  // when it ends below the ground, and that one alone; rising (it starts above), none.
  int sign = 0;
  if (Monotone(direction, horizontal, a, b, reach, &sign)) {
    if (sign > 0 || b.above_m > 0.0) return false;
    *t_hit_m = Crossing(origin_m, direction, a, b, reach);
    return true;
  }
  if (b.above_m <= 0.0 && b.t_m - a.t_m <= kBisectFrom_m) {
    *t_hit_m = Crossing(origin_m, direction, a, b, reach);
    return true;
  }
  if (std::min(a.z_m, b.z_m) > SegmentBound(a, b, horizontal, reach)) return false;
  if (b.t_m - a.t_m <= kMinPiece_m) return false;
  const RayPoint mid = PointAt(origin_m, direction, 0.5 * (a.t_m + b.t_m), a.foot, reach);
  return Search(origin_m, direction, horizontal, a, mid, reach, t_hit_m) ||
         Search(origin_m, direction, horizontal, mid, b, reach, t_hit_m);
}

double CourseGround::Cast(const Eigen::Vector3d& origin_m, const Eigen::Vector3d& direction, const Foot& start,
                         const Reach& reach, Foot* hit_foot) const {
  const double max_t = max_range_m_;
  const double horizontal = std::hypot(direction.x(), direction.y());
  RayPoint a = PointAt(origin_m, direction, 0.0, start, reach);
  if (a.above_m <= 0.0) return kNaN;  // starts below the ground
  // Nothing to meet while the ray is above the highest ground of the window.
  if (std::min(a.z_m, origin_m.z() + max_t * direction.z()) > reach.top_m) return kNaN;
  if (direction.z() < 0.0 && a.z_m > reach.top_m) {
    a = PointAt(origin_m, direction, (a.z_m - reach.top_m) / -direction.z(), start, reach);
  }
  const double max_step = horizontal > 0.0 ? reach.half_width_m / horizontal : kInf;
  double step = std::min(kFirstStep_m, max_step);
  while (a.t_m < max_t) {
    if (direction.z() >= 0.0 && a.z_m > reach.top_m) return kNaN;  // rising above every ground
    const RayPoint b = PointAt(origin_m, direction, std::min(a.t_m + step, max_t), a.foot, reach);
    if (std::min(a.z_m, b.z_m) > SegmentBound(a, b, horizontal, reach)) {
      a = b;
      step = std::min(2.0 * step, max_step);
      continue;
    }
    double t_hit = kNaN;
    if (Search(origin_m, direction, horizontal, a, b, reach, &t_hit)) {
      *hit_foot = b.foot;
      return t_hit;
    }
    a = b;
  }
  return kNaN;
}

CourseGround::Reach CourseGround::ReachAround(double s_m) const {
  Reach reach;
  const double window_m = 2.0 * (max_range_m_ + ground_half_width_m_);
  const double length_m = layout_->length_m();
  reach.s_lo_m = std::max(-kEndTolerance_m, s_m - window_m);
  reach.s_hi_m = std::min(length_m + kEndTolerance_m, s_m + window_m);
  double kappa_max = 0.0;
  if (reach.s_lo_m <= reach.s_hi_m) {
    const std::size_t k0 = layout_->StretchIndexAt(std::clamp(reach.s_lo_m, 0.0, length_m));
    const std::size_t k1 = layout_->StretchIndexAt(std::clamp(reach.s_hi_m, 0.0, length_m));
    for (std::size_t k = k0; k <= k1; ++k) kappa_max = std::max(kappa_max, std::fabs(spans_[k].curvature_per_m));
  }
  reach.kappa_max_per_m = kappa_max;
  reach.half_width_m = ground_half_width_m_;
  if (kappa_max > 0.0) reach.half_width_m = std::min(reach.half_width_m, 0.25 / kappa_max);
  reach.lipschitz = 1.0 / (1.0 - 2.0 * reach.half_width_m * kappa_max);
  const TrackProfiles& p = layout_->Profiles();
  const long last = static_cast<long>(p.size()) - 1;
  const long i0 = std::min(last, static_cast<long>(std::floor(std::max(0.0, reach.s_lo_m) / p.ds_m)));
  const long i1 = std::min(last, static_cast<long>(std::ceil(std::max(0.0, reach.s_hi_m) / p.ds_m)));
  double max_left = 0.0, max_right = 0.0;
  TrackMax(i0, i1, &max_left, &max_right);
  reach.top_m = std::max(max_left, max_right) + kBoundSlack_m;
  return reach;
}

}  // namespace tsa
