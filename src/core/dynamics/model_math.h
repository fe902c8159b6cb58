// Small geometric helpers of the vehicle model's sources (private to src/core/dynamics).
#pragma once

#include <cmath>

#include <Eigen/Core>

#include "terrain_speed_arbiter/core/common/cpu_dispatch.h"

namespace tsa {
namespace model_math {

TSA_ALWAYS_INLINE
Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

// y x w, y = +y of C: the velocity of a point at w from an axis along y per unit rate.
TSA_ALWAYS_INLINE
Eigen::Vector3d YCross(const Eigen::Vector3d& w) { return Eigen::Vector3d(w.z(), 0.0, -w.x()); }

inline Eigen::Matrix3d RotationY(double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  Eigen::Matrix3d r;
  r << c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c;
  return r;
}

}  // namespace model_math
}  // namespace tsa
