// The ground a course lidar's rays meet (core/course/course_lidar.h): the course's height field near the
// sensor, and a ray caster over it that never steps over ground (course_ground.cpp says why). Internal
// to the core; CourseLidar holds one.
#pragma once

#include <cstddef>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "terrain_speed_arbiter/core/course/course.h"

namespace tsa {

class CourseGround {
 public:
  /// A point's nearest centreline point: its arc length (continued beyond the course's ends along the
  /// first and last arcs), its lateral offset (left positive), the stretch it lies in and its angle there.
  struct Foot {
    double s_m = 0.0;
    double d_m = 0.0;
    std::size_t span = 0;
    double sin_phi = 0.0, cos_phi = 1.0;  // on an arc: of its angle kappa (s - s_begin) about the centre
  };
  /// Where the rays cast from one arc length find ground (course_ground.cpp).
  struct Reach {
    double s_lo_m = 0.0, s_hi_m = 0.0;  // the window of arc lengths, within the course
    double half_width_m = 0.0;          // D
    double lipschitz = 1.0;             // L
    double kappa_max_per_m = 0.0;       // the largest |curvature| in the window
    double top_m = 0.0;                 // highest ground in the window
  };

  /// `layout` must outlive the ground; max_range_m > 0 and ground_half_width_m > 0 [m] (not checked).
  CourseGround(const CourseLayout& layout, double max_range_m, double ground_half_width_m);

  /// The foot of (x, y) [m], looked for from the stretch holding s_m (clamped to the course).
  Foot FootNear(double x_m, double y_m, double s_m) const;
  /// The foot of (x, y) [m], looked for from the foot of a point near it.
  Foot FootOf(double x_m, double y_m, const Foot& hint) const;
  /// The modelled ground for rays cast from a point whose foot is at s_m.
  Reach ReachAround(double s_m) const;
  /// Distance along the ray from `origin_m` (whose foot is `start`) in the unit `direction` to its first
  /// meeting with the ground of `reach` within the range [m], NaN when none or when it starts below the
  /// ground; `hit_foot` a foot near the meeting.
  double Cast(const Eigen::Vector3d& origin_m, const Eigen::Vector3d& direction, const Foot& start, const Reach& reach,
              Foot* hit_foot) const;

 private:
  // A stretch's centreline in the form the ray caster projects points onto.
  struct Span {
    double s_begin_m = 0.0, length_m = 0.0;
    double x_m = 0.0, y_m = 0.0, cos_h = 1.0, sin_h = 0.0;  // start point and heading
    double curvature_per_m = 0.0;
    double end_sin = 0.0, end_cos = 1.0;  // of the turn over the stretch
  };
  // A point of a ray: distance along it, height, foot and height above the ground (+inf: no ground).
  struct RayPoint {
    double t_m = 0.0;
    double z_m = 0.0;
    Foot foot;
    double above_m = std::numeric_limits<double>::infinity();
  };

  void TracksAt(double s_m, double* left_m, double* right_m) const;
  double Ground(const Foot& foot, const Reach& reach) const;
  void TrackMax(long i0, long i1, double* left_m, double* right_m) const;
  double Bound(double s_lo_m, double s_hi_m, double d_lo_m, double d_hi_m, const Reach& reach) const;
  RayPoint PointAt(const Eigen::Vector3d& origin_m, const Eigen::Vector3d& direction, double t_m, const Foot& hint,
                   const Reach& reach) const;
  double SegmentBound(const RayPoint& a, const RayPoint& b, double horizontal, const Reach& reach) const;
  bool Monotone(const Eigen::Vector3d& direction, double horizontal, const RayPoint& a, const RayPoint& b,
                const Reach& reach, int* sign) const;
  double Crossing(const Eigen::Vector3d& origin_m, const Eigen::Vector3d& direction, const RayPoint& a, const RayPoint& b,
                  const Reach& reach) const;
  bool Search(const Eigen::Vector3d& origin_m, const Eigen::Vector3d& direction, double horizontal, const RayPoint& a,
              const RayPoint& b, const Reach& reach, double* t_hit_m) const;

  const CourseLayout* layout_;
  double max_range_m_;
  double ground_half_width_m_;
  std::vector<Span> spans_;
  // left_levels_[k][j]: the highest left track height over samples j * 8^(k+1) .. (j + 1) * 8^(k+1) - 1; right alike.
  std::vector<std::vector<double>> left_levels_, right_levels_;
};

}  // namespace tsa
