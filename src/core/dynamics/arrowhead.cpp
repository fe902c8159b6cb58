#include "terrain_speed_arbiter/core/dynamics/arrowhead.h"

#include <cmath>

#include <Eigen/Dense>

#include "terrain_speed_arbiter/core/common/cpu_dispatch.h"

namespace tsa {

void ArrowheadMatrix::Multiply(const Vector18d& x, Vector18d* y) const {
  const Vector6d xc = x.head<6>();
  Vector6d yc = cc * xc;
  for (int i = 0; i < kNumWheels; ++i) {
    const Eigen::Vector2d xp(x[ArmDof(i)], x[WheelDof(i)]);
    yc.noalias() += cp[i] * xp;
    const Eigen::Vector2d yp = pc[i] * xc + pp[i] * xp;
    (*y)[ArmDof(i)] = yp[0];
    (*y)[WheelDof(i)] = yp[1];
  }
  y->head<6>() = yc;
}

Matrix18d ArrowheadMatrix::ToDense() const {
  Matrix18d d = Matrix18d::Zero();
  d.topLeftCorner<6, 6>() = cc;
  for (int i = 0; i < kNumWheels; ++i) {
    const int idx[2] = {ArmDof(i), WheelDof(i)};
    for (int a = 0; a < 2; ++a) {
      d.block<6, 1>(0, idx[a]) = cp[i].col(a);
      d.block<1, 6>(idx[a], 0) = pc[i].row(a);
      for (int b = 0; b < 2; ++b) d(idx[a], idx[b]) = pp[i](a, b);
    }
  }
  return d;
}

ArrowheadMatrix ArrowheadMatrix::FromDense(const Matrix18d& d) {
  ArrowheadMatrix m;
  m.cc = d.topLeftCorner<6, 6>();
  for (int i = 0; i < kNumWheels; ++i) {
    const int idx[2] = {ArmDof(i), WheelDof(i)};
    for (int a = 0; a < 2; ++a) {
      m.cp[i].col(a) = d.block<6, 1>(0, idx[a]);
      m.pc[i].row(a) = d.block<1, 6>(idx[a], 0);
      for (int b = 0; b < 2; ++b) m.pp[i](a, b) = d(idx[a], idx[b]);
    }
  }
  return m;
}

bool ArrowheadSolver::Factorize(const ArrowheadMatrix& a) {
  Matrix6d schur = a.cc;
  for (int i = 0; i < kNumWheels; ++i) {
    const Eigen::Matrix2d& p = a.pp[i];
    const double det = p(0, 0) * p(1, 1) - p(0, 1) * p(1, 0);
    const double scale = p.cwiseAbs().maxCoeff();
    if (!(std::abs(det) > 1e-14 * scale * scale)) return false;
    Eigen::Matrix2d inv;
    inv << p(1, 1), -p(0, 1), -p(1, 0), p(0, 0);
    pair_inverse_[i] = inv / det;
    pair_inverse_times_pc_[i].noalias() = pair_inverse_[i] * a.pc[i];
    cp_[i] = a.cp[i];
    schur.noalias() -= a.cp[i] * pair_inverse_times_pc_[i];
  }
  const Eigen::PartialPivLU<Matrix6d> lu(schur);
  if (!(lu.rcond() > 1e-14)) return false;
  schur_inverse_ = lu.inverse();
  return schur_inverse_.allFinite();
}

TSA_HOT_PATH
void ArrowheadSolver::Solve(const Vector18d& b, Vector18d* x) const {
  Vector6d rc = b.head<6>();
  std::array<Eigen::Vector2d, kNumWheels> y;
  for (int i = 0; i < kNumWheels; ++i) {
    y[i] = pair_inverse_[i] * Eigen::Vector2d(b[ArmDof(i)], b[WheelDof(i)]);
    rc.noalias() -= cp_[i] * y[i];
  }
  const Vector6d xc = schur_inverse_ * rc;
  for (int i = 0; i < kNumWheels; ++i) {
    const Eigen::Vector2d xp = y[i] - pair_inverse_times_pc_[i] * xc;
    (*x)[ArmDof(i)] = xp[0];
    (*x)[WheelDof(i)] = xp[1];
  }
  x->head<6>() = xc;
}

}  // namespace tsa
