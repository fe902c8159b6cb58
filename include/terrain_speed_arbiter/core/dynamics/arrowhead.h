// The generalized coordinates of the 18-degree-of-freedom vehicle model (vehicle_model.h) and the arrowhead
// structure of its mass and Newton matrices: each arm-wheel pair couples only to the chassis.
#pragma once

#include <array>

#include <Eigen/Core>

#include "terrain_speed_arbiter/core/dynamics/vehicle_params.h"

namespace tsa {

constexpr int kNumDof = 18;
using Vector18d = Eigen::Matrix<double, kNumDof, 1>;
using Matrix18d = Eigen::Matrix<double, kNumDof, kNumDof>;
using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Matrix62d = Eigen::Matrix<double, 6, 2>;
using Matrix26d = Eigen::Matrix<double, 2, 6>;

/// Index of arm i's coordinate in q and u.
constexpr int ArmDof(int wheel) { return 6 + wheel; }
/// Index of wheel i's spin coordinate in q and u.
constexpr int WheelDof(int wheel) { return 12 + wheel; }

/// An 18x18 matrix whose only non-zero blocks couple the chassis (rows/columns 0..5) with itself and
/// with each arm-wheel pair i (rows/columns ArmDof(i), WheelDof(i)), and each pair with itself.
struct ArrowheadMatrix {
  Matrix6d cc;                          ///< chassis x chassis
  std::array<Matrix62d, kNumWheels> cp;  ///< chassis rows x pair i columns (arm, wheel)
  std::array<Matrix26d, kNumWheels> pc;  ///< pair i rows x chassis columns
  std::array<Eigen::Matrix2d, kNumWheels> pp;  ///< pair i x pair i

  /// y = A x without forming the dense matrix.
  void Multiply(const Vector18d& x, Vector18d* y) const;
  /// The dense matrix (zeros outside the blocks).
  Matrix18d ToDense() const;
  /// The arrowhead blocks of a dense matrix (entries outside them are dropped).
  static ArrowheadMatrix FromDense(const Matrix18d& dense);
};

/// Solves A x = b for an arrowhead A by the Schur complement on the chassis block: each 2x2 pair block is
/// inverted, the 6x6 reduced chassis system is factorized once, and every solve is back substitution.
class ArrowheadSolver {
 public:
  /// Factorizes `a`; false when a pair block or the reduced chassis block is singular.
  bool Factorize(const ArrowheadMatrix& a);
  /// x = A^-1 b; `x` may alias `b`.
  void Solve(const Vector18d& b, Vector18d* x) const;

 private:
  std::array<Eigen::Matrix2d, kNumWheels> pair_inverse_;
  std::array<Matrix26d, kNumWheels> pair_inverse_times_pc_;
  std::array<Matrix62d, kNumWheels> cp_;
  Matrix6d schur_inverse_;
};

}  // namespace tsa
