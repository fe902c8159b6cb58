#include "terrain_speed_arbiter/core/dynamics/vehicle_model.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include "terrain_speed_arbiter/core/common/check.h"
#include "terrain_speed_arbiter/core/common/cpu_dispatch.h"
#include "terrain_speed_arbiter/core/dynamics/dads_tyre.h"

namespace tsa {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

TSA_ALWAYS_INLINE
Matrix3d Skew(const Vector3d& v) {
  Matrix3d s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

// y x w, y = +y of C: the velocity of a point at w from an axis along y per unit rate.
TSA_ALWAYS_INLINE
Vector3d YCross(const Vector3d& w) { return Vector3d(w.z(), 0.0, -w.x()); }

// sin and cos of an arm angle by their Taylor series to x^15 and x^16: exact to rounding for |x| below
// kSinCosSeriesRange (next terms below 1e-19), where arm angles from nominal stay, at a fraction of the cost
// of the library calls. Without a branch, so that a loop over the six arms vectorizes; the caller uses the
// library outside the range.
constexpr double kSinCosSeriesRange = 0.5;
TSA_ALWAYS_INLINE
void SinCosSeries(double x, double* s, double* c) {
  const double x2 = x * x;
  double ps = 1.0 - x2 * (1.0 / 210.0);
  ps = 1.0 - x2 * (1.0 / 156.0) * ps;
  ps = 1.0 - x2 * (1.0 / 110.0) * ps;
  ps = 1.0 - x2 * (1.0 / 72.0) * ps;
  ps = 1.0 - x2 * (1.0 / 42.0) * ps;
  ps = 1.0 - x2 * (1.0 / 20.0) * ps;
  ps = 1.0 - x2 * (1.0 / 6.0) * ps;
  double pc = 1.0 - x2 * (1.0 / 240.0);
  pc = 1.0 - x2 * (1.0 / 182.0) * pc;
  pc = 1.0 - x2 * (1.0 / 132.0) * pc;
  pc = 1.0 - x2 * (1.0 / 90.0) * pc;
  pc = 1.0 - x2 * (1.0 / 56.0) * pc;
  pc = 1.0 - x2 * (1.0 / 30.0) * pc;
  pc = 1.0 - x2 * (1.0 / 12.0) * pc;
  *s = x * ps;
  *c = 1.0 - x2 * 0.5 * pc;
}

Matrix3d RotationY(double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  Matrix3d r;
  r << c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c;
  return r;
}

// The fast path's contact search reaches this far beyond the wheel radius [m], so that it proves a clearance
// for a wheel out of reach (AppliedForceInputs::clearances): far more than a wheel centre moves within the
// Newton iterations of one step (micrometres), and at 1 mm rarely one more segment of a 5 cm profile.
constexpr double kSearchMargin_m = 1e-3;
// Taken off a proven clearance for the rounding of the distances it comes from [m].
constexpr double kClearanceRounding_m = 1e-9;

// A window bound in segment units, clamped to [-1, count] before it is converted to int: the conversion of
// NaN, or of a value beyond int, is undefined. Values in that range pass unchanged; a NaN (the centre of a
// state gone non-finite) gives -1, and so an empty window.
TSA_ALWAYS_INLINE
double ClampWindowBound(double bound, int count) { return std::max(-1.0, std::min(bound, static_cast<double>(count))); }

// Nearest point of a polyline z(x) (uniform samples) to (cx, cz), among segments within `reach` in x.
// Returns the squared distance and the point; infinity when no segment is in reach.
// `fixed` >= 0 restricts the search to that segment.
double NearestProfilePoint(const TrackGround& g, const double* z, double cx, double cz, double reach, int fixed,
                           double* px, double* pz, int* segment) {
  int k0, k1;
  if (fixed >= 0 && fixed < g.count - 1) {
    k0 = fixed;
    k1 = fixed + 1;
  } else {
    const double inv_dx = 1.0 / g.dx_m;
    k0 = std::max(static_cast<int>(std::floor(ClampWindowBound((cx - reach - g.x_start_m) * inv_dx, g.count))), 0);
    k1 = std::min(static_cast<int>(std::ceil(ClampWindowBound((cx + reach - g.x_start_m) * inv_dx, g.count))),
                  g.count - 1);
  }
  *segment = -1;
  double best = std::numeric_limits<double>::infinity();
  const double dx = g.dx_m;
  for (int k = k0; k < k1; ++k) {
    const double x0 = g.x_start_m + k * dx;
    const double z0 = z[k];
    const double dz = z[k + 1] - z0;
    const double rx = cx - x0, rz = cz - z0;
    double t = (rx * dx + rz * dz) / (dx * dx + dz * dz);
    t = std::min(1.0, std::max(0.0, t));
    const double ex = rx - t * dx, ez = rz - t * dz;
    const double d2 = ex * ex + ez * ez;
    if (d2 < best) {
      best = d2;
      *px = x0 + t * dx;
      *pz = z0 + t * dz;
      *segment = k;
    }
  }
  return best;
}

// Squared distance from (cx, cz) to segment k and its nearest point, by the formula of NearestProfilePoint.
TSA_ALWAYS_INLINE
double SegmentDistance2(const TrackGround& g, const double* z, int k, double cx, double cz, double* px,
                        double* pz) {
  const double dx = g.dx_m;
  const double x0 = g.x_start_m + k * dx;
  const double z0 = z[k];
  const double dz = z[k + 1] - z0;
  const double rx = cx - x0, rz = cz - z0;
  double t = (rx * dx + rz * dz) / (dx * dx + dz * dz);
  t = std::min(1.0, std::max(0.0, t));
  const double ex = rx - t * dx, ez = rz - t * dz;
  *px = x0 + t * dx;
  *pz = z0 + t * dz;
  return ex * ex + ez * ez;
}

// NearestProfilePoint's window scan (the same segments in the same order, the first least distance kept),
// for the fast path: every segment in reach is projected on in a branch-free loop that vectorizes, with
// the segments' inverse squared lengths when the ground carries them (a fixed segment is the caller's case).
TSA_ALWAYS_INLINE
double NearestProfilePointScan(const TrackGround& g, const double* z, const double* inverse_length2, double cx,
                               double cz, double reach, double* px, double* pz, int* segment) {
  const double inv_dx = 1.0 / g.dx_m;
  // Integer floor and ceiling by truncation (the same values as std::floor/ceil here: the clamps absorb the
  // negative side), without the library calls.
  const double lo = ClampWindowBound((cx - reach - g.x_start_m) * inv_dx, g.count);
  const double hi = ClampWindowBound((cx + reach - g.x_start_m) * inv_dx, g.count);
  const int k0 = std::max(static_cast<int>(lo), 0);
  const int hi_trunc = static_cast<int>(hi);
  const int k1 = std::min(hi_trunc + (hi_trunc < hi ? 1 : 0), g.count - 1);
  *segment = -1;
  double best = std::numeric_limits<double>::infinity();
  const double dx = g.dx_m, dx2 = dx * dx;
  constexpr int kChunk = 64;  // segments projected per pass (a reach of 64 segments is already a fine profile)
  alignas(16) double d2[kChunk], t_chunk[kChunk];
  for (int c0 = k0; c0 < k1; c0 += kChunk) {
    const int n = std::min(kChunk, k1 - c0);
    for (int j = 0; j < n; ++j) {
      const int k = c0 + j;
      const double x0 = g.x_start_m + k * dx;
      const double z0 = z[k];
      const double dz = z[k + 1] - z0;
      const double rx = cx - x0, rz = cz - z0;
      const double inverse = inverse_length2 != nullptr ? inverse_length2[k] : 1.0 / (dx2 + dz * dz);
      const double t = std::min(1.0, std::max(0.0, (rx * dx + rz * dz) * inverse));
      const double ex = rx - t * dx, ez = rz - t * dz;
      d2[j] = ex * ex + ez * ez;
      t_chunk[j] = t;
    }
    int first_least = -1;
    for (int j = 0; j < n; ++j) {
      const bool nearer = d2[j] < best;
      best = nearer ? d2[j] : best;
      first_least = nearer ? j : first_least;
    }
    if (first_least >= 0) {
      const int k = c0 + first_least;
      const double t = t_chunk[first_least];
      *segment = k;
      *px = g.x_start_m + k * dx + t * dx;
      *pz = z[k] + t * (z[k + 1] - z[k]);
    }
  }
  return best;
}

}  // namespace

void ComputeInverseSegmentLength2(const double* z, int count, double dx_m, std::vector<double>* inverse) {
  inverse->resize(count >= 2 ? count - 1 : 0);
  for (int k = 0; k + 1 < count; ++k) {
    const double dz = z[k + 1] - z[k];
    (*inverse)[k] = 1.0 / (dx_m * dx_m + dz * dz);
  }
}

Matrix3d VehicleKinematics::Inertia(int body) const {
  Matrix3d in;
  in << i_xx[body], i_xy[body], i_xz[body], i_xy[body], i_yy[body], i_yz[body], i_xz[body], i_yz[body], i_zz[body];
  return in;
}

Matrix3d ChassisRotation(double roll_rad, double pitch_rad, double yaw_rad) {
  const double cr = std::cos(roll_rad), sr = std::sin(roll_rad);
  const double cp = std::cos(pitch_rad), sp = std::sin(pitch_rad);
  const double cy = std::cos(yaw_rad), sy = std::sin(yaw_rad);
  Matrix3d r;
  r << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
      sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,   //
      -sp, cp * sr, cp * cr;
  return r;
}

Vector3d RollPitchYaw(const Matrix3d& r) {
  const double sp = std::min(1.0, std::max(-1.0, -r(2, 0)));
  return Vector3d(std::atan2(r(2, 1), r(2, 2)), std::asin(sp), std::atan2(r(1, 0), r(0, 0)));
}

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

bool VehicleModelOptions::IsValid(std::string* why) const {
  if (!(std::isfinite(slip_speed_floor_mps) && slip_speed_floor_mps > 0.0)) {
    return Invalid(why, "slip_speed_floor_mps: expected a finite value > 0, got " +
                            DescribeValue(slip_speed_floor_mps));
  }
  if (!(std::isfinite(tyre_damping_ramp_m) && tyre_damping_ramp_m >= 0.0)) {
    return Invalid(why, "tyre_damping_ramp_m: expected a finite value >= 0, got " + DescribeValue(tyre_damping_ramp_m));
  }
  return true;
}

VehicleModel::VehicleModel(const VehicleParams& params, const VehicleModelOptions& options)
    : params_(params), options_(options) {
  RequireValid(params, "VehicleParams");
  RequireValid(options, "VehicleModelOptions");
  total_mass_kg_ = params.chassis_mass_kg + kNumWheels * (params.arm_mass_kg + params.wheel_mass_kg);
  const double a = params.arm_nominal_angle_rad;
  for (int i = 0; i < kNumWheels; ++i) {
    axle_nominal_from_pivot_[i] = Vector3d(-params.arm_length_m * std::cos(a), 0.0, -params.arm_length_m * std::sin(a));
    axle_nominal_x_[i] = axle_nominal_from_pivot_[i].x();
    axle_nominal_z_[i] = axle_nominal_from_pivot_[i].z();
    pivot_x_[i] = params.pivot_m[i].x();
    pivot_y_[i] = params.pivot_m[i].y();
    pivot_z_[i] = params.pivot_m[i].z();
    body_mass_kg_[ArmBody(i)] = params.arm_mass_kg;
    body_mass_kg_[WheelBody(i)] = params.wheel_mass_kg;
  }
  const Matrix3d& iw = params.wheel_inertia_kgm2;
  wheel_inertia_axisymmetric_ = iw(0, 1) == 0.0 && iw(1, 2) == 0.0 && iw(0, 2) == 0.0 && iw(0, 0) == iw(2, 2);
}

void VehicleModel::ComputeKinematics(const Vector18d& q, VehicleKinematics* kin) const {
  ComputeKinematics(q, ChassisRotation(q[3], q[4], q[5]), kin);
}

TSA_HOT_PATH
void VehicleModel::ComputeKinematics(const Vector18d& q, const Matrix3d& rotation, VehicleKinematics* kin) const {
  kin->rotation = rotation;
  kin->position_W_m = q.head<3>();
  kin->gravity_C_mps2 = rotation.row(2).transpose() * (-params_.gravity_mps2);
  // sin and cos of the six arm angles side by side (the series), the library where the series does not apply.
  alignas(16) double c[kNumWheels], s[kNumWheels];
  for (int i = 0; i < kNumWheels; ++i) SinCosSeries(q[ArmDof(i)], &s[i], &c[i]);
  for (int i = 0; i < kNumWheels; ++i) {
    if (!(std::abs(q[ArmDof(i)]) < kSinCosSeriesRange)) {
      s[i] = std::sin(q[ArmDof(i)]);
      c[i] = std::cos(q[ArmDof(i)]);
    }
  }
  const Matrix3d& ia = params_.arm_inertia_kgm2;
  const double xx = ia(0, 0), yy = ia(1, 1), zz = ia(2, 2), xy = ia(0, 1), xz = ia(0, 2), yz = ia(1, 2);
  const double com_fraction = params_.arm_com_fraction, mount_fraction = params_.arm_mount_fraction;
  VehicleKinematics& k = *kin;
  for (int i = 0; i < kNumWheels; ++i) {
    const int arm = ArmBody(i), wheel = WheelBody(i);
    // Axle from the pivot: the design vector (x, 0, z) turned about y by the arm angle.
    const double nx = axle_nominal_x_[i], nz = axle_nominal_z_[i];
    const double axle_x = c[i] * nx + s[i] * nz, axle_z = -s[i] * nx + c[i] * nz;
    k.e_x[wheel] = axle_x;
    k.e_z[wheel] = axle_z;
    k.e_x[arm] = com_fraction * axle_x;
    k.e_z[arm] = com_fraction * axle_z;
    k.mount_x[i] = mount_fraction * axle_x;
    k.mount_z[i] = mount_fraction * axle_z;
    k.rho_x[wheel] = pivot_x_[i] + axle_x;
    k.rho_y[wheel] = pivot_y_[i];
    k.rho_z[wheel] = pivot_z_[i] + axle_z;
    k.rho_x[arm] = pivot_x_[i] + k.e_x[arm];
    k.rho_y[arm] = pivot_y_[i];
    k.rho_z[arm] = pivot_z_[i] + k.e_z[arm];
    // Arm inertia in C: Ry I Ry^T.
    const double a0 = c[i] * xx + s[i] * xz, a2 = c[i] * xz + s[i] * zz;    // row 0 of Ry I (x and z)
    const double b0 = -s[i] * xx + c[i] * xz, b2 = -s[i] * xz + c[i] * zz;  // row 2 of Ry I
    k.i_xx[arm] = c[i] * a0 + s[i] * a2;
    k.i_zz[arm] = -s[i] * b0 + c[i] * b2;
    k.i_xz[arm] = -s[i] * a0 + c[i] * a2;
    k.i_xy[arm] = c[i] * xy + s[i] * yz;
    k.i_yz[arm] = -s[i] * xy + c[i] * yz;
    k.i_yy[arm] = yy;
  }
  for (int i = 0; i < kNumWheels; ++i) {
    Matrix3d iw = params_.wheel_inertia_kgm2;
    if (!wheel_inertia_axisymmetric_) {  // turned with the wheel's absolute spin angle
      const Matrix3d rw = RotationY(q[ArmDof(i)] + q[WheelDof(i)]);
      iw = rw * params_.wheel_inertia_kgm2 * rw.transpose();
    }
    const int wheel = WheelBody(i);
    k.i_xx[wheel] = iw(0, 0);
    k.i_yy[wheel] = iw(1, 1);
    k.i_zz[wheel] = iw(2, 2);
    k.i_xy[wheel] = iw(0, 1);
    k.i_xz[wheel] = iw(0, 2);
    k.i_yz[wheel] = iw(1, 2);
  }
}

void VehicleModel::MassAndBias(const VehicleKinematics& kin, const Vector18d& u, ArrowheadMatrix* mass,
                               Vector18d* bias) const {
  const Vector3d v = u.segment<3>(0);
  const Vector3d w = u.segment<3>(3);
  const Vector3d& g = kin.gravity_C_mps2;
  const Vector3d w_cross_y(-w.z(), 0.0, w.x());  // w x (0, 1, 0)
  const double ma = params_.arm_mass_kg, mw = params_.wheel_mass_kg;

  Vector3d first_moment = Vector3d::Zero();
  Matrix3d rotational = params_.chassis_inertia_kgm2;
  const Vector3d ic_w = params_.chassis_inertia_kgm2 * w;
  Vector3d force_sum = params_.chassis_mass_kg * (w.cross(v) - g);
  Vector3d moment_sum = w.cross(ic_w);

  for (int i = 0; i < kNumWheels; ++i) {
    const double th_rate = u[ArmDof(i)];
    const double spin_rate = th_rate + u[WheelDof(i)];
    Matrix62d& cp = mass->cp[i];
    Eigen::Matrix2d& pp = mass->pp[i];
    double h_arm = 0.0, h_wheel = 0.0;

    // The arm and the wheel are handled alike: a body at rho from the chassis centre of mass, at e from the
    // pivot, rotating about y at `omega_rel` relative to the chassis.
    struct Body {
      double m;
      const Vector3d* rho;
      const Vector3d* e;
      const Matrix3d* inertia;
      double omega_rel;
    };
    const Vector3d rho_arm = kin.Rho(ArmBody(i)), rho_wheel = kin.Rho(WheelBody(i));
    const Vector3d e_arm = kin.FromPivot(ArmBody(i)), e_wheel = kin.FromPivot(WheelBody(i));
    const Matrix3d inertia_arm = kin.Inertia(ArmBody(i)), inertia_wheel = kin.Inertia(WheelBody(i));
    const Body bodies[2] = {{ma, &rho_arm, &e_arm, &inertia_arm, th_rate}, {mw, &rho_wheel, &e_wheel, &inertia_wheel, spin_rate}};
    cp.setZero();
    pp.setZero();
    for (int b = 0; b < 2; ++b) {
      const Body& body = bodies[b];
      const Vector3d& rho = *body.rho;
      const Matrix3d& inertia = *body.inertia;
      const Vector3d gv = YCross(*body.e);
      const Vector3d iy = inertia.col(1);
      // Mass matrix: chassis block (accumulated), coupling column of the arm (and of the wheel spin).
      first_moment += body.m * rho;
      rotational += inertia;
      rotational.noalias() += body.m * (rho.squaredNorm() * Matrix3d::Identity() - rho * rho.transpose());
      cp.block<3, 1>(0, 0) += body.m * gv;
      cp.block<3, 1>(3, 0) += body.m * rho.cross(gv) + iy;
      pp(0, 0) += body.m * gv.squaredNorm() + inertia(1, 1);
      if (b == 1) {
        cp.block<3, 1>(3, 1) = iy;
        pp(0, 1) = pp(1, 0) = pp(1, 1) = inertia(1, 1);
      }
      // Velocity terms and gravity.
      const Vector3d vb = v + w.cross(rho) + th_rate * gv;
      const Vector3d accel = w.cross(th_rate * gv) + th_rate * th_rate * YCross(gv) + w.cross(vb);
      const Vector3d f = body.m * (accel - g);
      const Vector3d wb(w.x(), w.y() + body.omega_rel, w.z());
      const Vector3d tau = inertia * (body.omega_rel * w_cross_y) + wb.cross(inertia * wb);
      force_sum += f;
      moment_sum += rho.cross(f) + tau;
      h_arm += gv.dot(f) + tau.y();
      if (b == 1) h_wheel = tau.y();
    }
    mass->pc[i] = cp.transpose();
    (*bias)[ArmDof(i)] = h_arm;
    (*bias)[WheelDof(i)] = h_wheel;
  }
  Matrix6d& cc = mass->cc;
  cc.topLeftCorner<3, 3>() = total_mass_kg_ * Matrix3d::Identity();
  cc.topRightCorner<3, 3>() = -Skew(first_moment);
  cc.bottomLeftCorner<3, 3>() = Skew(first_moment);
  cc.bottomRightCorner<3, 3>() = rotational;
  bias->segment<3>(0) = force_sum;
  bias->segment<3>(3) = moment_sum;
}

TSA_HOT_PATH
void VehicleModel::InverseDynamics(const VehicleKinematics& kin, const Vector18d& u, const Vector18d& du,
                                   Vector18d* tau) const {
  // Written out in scalars: the zeros of the joint axis (+y of C) and of the arm-plane vectors are not
  // multiplied through, and the chassis's rigid-body acceleration field a(rho) = base + A rho is formed once.
  const double vx = u[0], vy = u[1], vz = u[2];
  const double wx = u[3], wy = u[4], wz = u[5];
  const double dwx = du[3], dwy = du[4], dwz = du[5];
  const Vector3d& g = kin.gravity_C_mps2;
  // Acceleration of the chassis centre of mass minus gravity (dv + w x v - g), shared by every body.
  const double bx = du[0] + (wy * vz - wz * vy) - g.x();
  const double by = du[1] + (wz * vx - wx * vz) - g.y();
  const double bz = du[2] + (wx * vy - wy * vx) - g.z();
  // A = [dw]x + [w]x [w]x.
  const double wxx = wx * wx, wyy = wy * wy, wzz = wz * wz, wxy = wx * wy, wxz = wx * wz, wyz = wy * wz;
  const double a00 = -(wyy + wzz), a01 = wxy - dwz, a02 = wxz + dwy;
  const double a10 = wxy + dwz, a11 = -(wxx + wzz), a12 = wyz - dwx;
  const double a20 = wxz - dwy, a21 = wyz + dwx, a22 = -(wxx + wyy);

  const Matrix3d& ic = params_.chassis_inertia_kgm2;
  const double mc = params_.chassis_mass_kg;
  double fx = mc * bx, fy = mc * by, fz = mc * bz;
  double mx, my, mz;
  {
    const double iwx = ic(0, 0) * wx + ic(0, 1) * wy + ic(0, 2) * wz;
    const double iwy = ic(1, 0) * wx + ic(1, 1) * wy + ic(1, 2) * wz;
    const double iwz = ic(2, 0) * wx + ic(2, 1) * wy + ic(2, 2) * wz;
    mx = ic(0, 0) * dwx + ic(0, 1) * dwy + ic(0, 2) * dwz + (wy * iwz - wz * iwy);
    my = ic(1, 0) * dwx + ic(1, 1) * dwy + ic(1, 2) * dwz + (wz * iwx - wx * iwz);
    mz = ic(2, 0) * dwx + ic(2, 1) * dwy + ic(2, 2) * dwz + (wx * iwy - wy * iwx);
  }
  // The twelve arms and wheels side by side (the loop vectorizes); their sums below.
  alignas(16) double th_rate[kNumBodies], th_acc[kNumBodies], omega_rel[kNumBodies], rel_acc[kNumBodies];
  for (int i = 0; i < kNumWheels; ++i) {
    const int arm = ArmBody(i), wheel = WheelBody(i);
    th_rate[arm] = th_rate[wheel] = omega_rel[arm] = u[ArmDof(i)];
    th_acc[arm] = th_acc[wheel] = rel_acc[arm] = du[ArmDof(i)];
    omega_rel[wheel] = u[ArmDof(i)] + u[WheelDof(i)];
    rel_acc[wheel] = du[ArmDof(i)] + du[WheelDof(i)];
  }
  alignas(16) double body_fx[kNumBodies], body_fy[kNumBodies], body_fz[kNumBodies], body_mx[kNumBodies],
      body_my[kNumBodies], body_mz[kNumBodies], body_arm[kNumBodies], body_spin[kNumBodies];
  for (int k = 0; k < kNumBodies; ++k) {
    const double rx = kin.rho_x[k], ry = kin.rho_y[k], rz = kin.rho_z[k];
    // gv = y x e = (p, 0, q): the body's velocity per unit arm rate (e has no y part: it lies in the arm plane).
    const double p = kin.e_z[k], q = -kin.e_x[k];
    const double rate = th_rate[k], two_rate = 2.0 * rate, rate2 = rate * rate, acc = th_acc[k];
    // base + A rho + th_acc gv + 2 th_rate w x gv + th_rate^2 y x gv.
    const double ax = bx + a00 * rx + a01 * ry + a02 * rz + acc * p + two_rate * (wy * q) + rate2 * q;
    const double ay = by + a10 * rx + a11 * ry + a12 * rz + two_rate * (wz * p - wx * q);
    const double az = bz + a20 * rx + a21 * ry + a22 * rz + acc * q - two_rate * (wy * p) - rate2 * p;
    const double m = body_mass_kg_[k];
    const double f0 = m * ax, f1 = m * ay, f2 = m * az;
    // Angular acceleration (dw + rel_acc y + omega_rel w x y) and velocity (w + omega_rel y) of the body.
    const double om = omega_rel[k];
    const double alx = dwx - om * wz, aly = dwy + rel_acc[k], alz = dwz + om * wx;
    const double wby = wy + om;
    const double ixx = kin.i_xx[k], iyy = kin.i_yy[k], izz = kin.i_zz[k];
    const double ixy = kin.i_xy[k], ixz = kin.i_xz[k], iyz = kin.i_yz[k];
    const double iwx = ixx * wx + ixy * wby + ixz * wz;
    const double iwy = ixy * wx + iyy * wby + iyz * wz;
    const double iwz = ixz * wx + iyz * wby + izz * wz;
    const double t0 = ixx * alx + ixy * aly + ixz * alz + (wby * iwz - wz * iwy);
    const double t1 = ixy * alx + iyy * aly + iyz * alz + (wz * iwx - wx * iwz);
    const double t2 = ixz * alx + iyz * aly + izz * alz + (wx * iwy - wby * iwx);
    body_fx[k] = f0;
    body_fy[k] = f1;
    body_fz[k] = f2;
    body_mx[k] = (ry * f2 - rz * f1) + t0;
    body_my[k] = (rz * f0 - rx * f2) + t1;
    body_mz[k] = (rx * f1 - ry * f0) + t2;
    body_arm[k] = (p * f0 + q * f2) + t1;  // its share of the arm's generalized force
    body_spin[k] = t1;
  }
  for (int k = 0; k < kNumBodies; ++k) {
    fx += body_fx[k];
    fy += body_fy[k];
    fz += body_fz[k];
    mx += body_mx[k];
    my += body_my[k];
    mz += body_mz[k];
  }
  for (int i = 0; i < kNumWheels; ++i) {
    (*tau)[ArmDof(i)] = body_arm[ArmBody(i)] + body_arm[WheelBody(i)];
    (*tau)[WheelDof(i)] = body_spin[WheelBody(i)];
  }
  (*tau)[0] = fx;
  (*tau)[1] = fy;
  (*tau)[2] = fz;
  (*tau)[3] = mx;
  (*tau)[4] = my;
  (*tau)[5] = mz;
}

void VehicleModel::ReferenceMassAndBias(const Vector18d& q, const Vector18d& u, Matrix18d* mass_out,
                                        Vector18d* bias_out) const {
  constexpr int kBodies = 1 + 2 * kNumWheels;
  const Matrix3d r = ChassisRotation(q[3], q[4], q[5]);
  const Vector3d pos = q.head<3>();
  const Vector3d omega_w = r * u.segment<3>(3);
  const Matrix3d w_skew = Skew(u.segment<3>(3));
  const Vector3d axis_w = r.col(1);  // every joint axis: +y of C

  // Per body: mass, world inertia, world centre of mass, parent joint (pivot point in the world and the
  // columns of its arm and wheel coordinates).
  std::vector<double> mass(kBodies);
  std::vector<Matrix3d> inertia_w(kBodies);
  std::vector<Vector3d> com_w(kBodies), pivot_w(kBodies), axle_w(kBodies);
  std::vector<int> arm_col(kBodies, -1), wheel_col(kBodies, -1);
  mass[0] = params_.chassis_mass_kg;
  inertia_w[0] = r * params_.chassis_inertia_kgm2 * r.transpose();
  com_w[0] = pos;
  for (int i = 0; i < kNumWheels; ++i) {
    const double th = q[ArmDof(i)];
    const Vector3d axle_c = params_.pivot_m[i] + RotationY(th) * axle_nominal_from_pivot_[i];
    const Vector3d arm_com_c = params_.pivot_m[i] + params_.arm_com_fraction * RotationY(th) * axle_nominal_from_pivot_[i];
    const Matrix3d ra = r * RotationY(th);
    const Matrix3d rw = r * RotationY(th + q[WheelDof(i)]);
    const int a = 1 + i, w = 1 + kNumWheels + i;
    mass[a] = params_.arm_mass_kg;
    mass[w] = params_.wheel_mass_kg;
    inertia_w[a] = ra * params_.arm_inertia_kgm2 * ra.transpose();
    inertia_w[w] = rw * params_.wheel_inertia_kgm2 * rw.transpose();
    com_w[a] = pos + r * arm_com_c;
    com_w[w] = pos + r * axle_c;
    pivot_w[a] = pivot_w[w] = pos + r * params_.pivot_m[i];
    axle_w[w] = com_w[w];
    arm_col[a] = arm_col[w] = ArmDof(i);
    wheel_col[w] = WheelDof(i);
  }

  // B: rows 6b..6b+2 the world velocity of body b's centre of mass, rows 6b+3..6b+5 its world angular velocity.
  Eigen::MatrixXd b_mat = Eigen::MatrixXd::Zero(6 * kBodies, kNumDof);
  for (int b = 0; b < kBodies; ++b) {
    b_mat.block<3, 3>(6 * b, 0) = r;
    b_mat.block<3, 3>(6 * b, 3) = -Skew(com_w[b] - pos) * r;
    b_mat.block<3, 3>(6 * b + 3, 3) = r;
    if (arm_col[b] >= 0) {
      b_mat.block<3, 1>(6 * b, arm_col[b]) = axis_w.cross(com_w[b] - pivot_w[b]);
      b_mat.block<3, 1>(6 * b + 3, arm_col[b]) = axis_w;
    }
    if (wheel_col[b] >= 0) b_mat.block<3, 1>(6 * b + 3, wheel_col[b]) = axis_w;
  }
  const Eigen::VectorXd y_dot = b_mat * u;
  const Vector3d v_chassis = y_dot.segment<3>(0);

  // Bdot, column by column, from the time derivatives of R, of the relative positions and of the axis.
  Eigen::MatrixXd b_dot = Eigen::MatrixXd::Zero(6 * kBodies, kNumDof);
  const Matrix3d r_dot = r * w_skew;
  const Vector3d axis_dot = omega_w.cross(axis_w);
  for (int b = 0; b < kBodies; ++b) {
    const Vector3d rel = com_w[b] - pos;
    const Vector3d rel_dot = y_dot.segment<3>(6 * b) - v_chassis;
    b_dot.block<3, 3>(6 * b, 0) = r_dot;
    b_dot.block<3, 3>(6 * b, 3) = -Skew(rel_dot) * r - Skew(rel) * r_dot;
    b_dot.block<3, 3>(6 * b + 3, 3) = r_dot;
    if (arm_col[b] >= 0) {
      const Vector3d pivot_dot = v_chassis + omega_w.cross(pivot_w[b] - pos);
      const Vector3d arm = com_w[b] - pivot_w[b];
      const Vector3d arm_dot = y_dot.segment<3>(6 * b) - pivot_dot;
      b_dot.block<3, 1>(6 * b, arm_col[b]) = axis_dot.cross(arm) + axis_w.cross(arm_dot);
      b_dot.block<3, 1>(6 * b + 3, arm_col[b]) = axis_dot;
    }
    if (wheel_col[b] >= 0) b_dot.block<3, 1>(6 * b + 3, wheel_col[b]) = axis_dot;
  }

  // Cartesian mass matrix, gyroscopic terms and gravity.
  Eigen::MatrixXd m_cart = Eigen::MatrixXd::Zero(6 * kBodies, 6 * kBodies);
  Eigen::VectorXd gyro_minus_gravity = Eigen::VectorXd::Zero(6 * kBodies);
  for (int b = 0; b < kBodies; ++b) {
    m_cart.block<3, 3>(6 * b, 6 * b) = mass[b] * Matrix3d::Identity();
    m_cart.block<3, 3>(6 * b + 3, 6 * b + 3) = inertia_w[b];
    const Vector3d omega_b = y_dot.segment<3>(6 * b + 3);
    gyro_minus_gravity.segment<3>(6 * b) = -mass[b] * Vector3d(0.0, 0.0, -params_.gravity_mps2);
    gyro_minus_gravity.segment<3>(6 * b + 3) = omega_b.cross(inertia_w[b] * omega_b);
  }
  *mass_out = b_mat.transpose() * m_cart * b_mat;
  *bias_out = b_mat.transpose() * (m_cart * (b_dot * u) + gyro_minus_gravity);
}

Vector3d VehicleModel::WheelCentreVelocityW(const VehicleKinematics& kin, const Vector18d& u, int i) const {
  const Vector3d v_c = u.segment<3>(0) + u.segment<3>(3).cross(kin.AxleC(i)) +
                       u[ArmDof(i)] * YCross(kin.AxleFromPivotC(i));
  return kin.rotation * v_c;
}

double VehicleModel::SpringLength(const VehicleKinematics& kin, int i) const {
  return (kin.MountFromPivotC(i) - params_.chassis_mount_from_pivot_m).norm();
}

double VehicleModel::SpringForce(const VehicleKinematics& kin, const Vector18d& u, int i, bool damping) const {
  const Vector3d spring = kin.MountFromPivotC(i) - params_.chassis_mount_from_pivot_m;
  const double length = spring.norm();
  double force = params_.spring_stiffness_npm * (length - params_.spring_free_length_m);
  if (damping) {
    const double rate = spring.dot(YCross(kin.MountFromPivotC(i))) / length * u[ArmDof(i)];
    force += params_.spring_damping_nspm * rate;
  }
  return force;
}

void VehicleModel::ReferenceAppliedForces(const VehicleKinematics& kin, const Vector18d& u,
                                          const AppliedForceInputs& inputs, Vector18d* q_out,
                                          std::array<WheelContact, kNumWheels>* contacts) const {
  Vector18d& gen = *q_out;
  gen.setZero();
  const double k_s = params_.spring_stiffness_npm;
  const double c_s = inputs.suspension_damping ? params_.spring_damping_nspm : 0.0;
  for (int i = 0; i < kNumWheels; ++i) {
    const Vector3d mount = kin.MountFromPivotC(i);
    const Vector3d spring = mount - params_.chassis_mount_from_pivot_m;
    const double length = spring.norm();
    const double lever = spring.dot(YCross(mount)) / length;  // d(length)/d(arm angle)
    const double force = k_s * (length - params_.spring_free_length_m) + c_s * lever * u[ArmDof(i)];
    gen[ArmDof(i)] = -force * lever;
    gen[WheelDof(i)] = inputs.drive_torque_nm[i];
  }
  if (contacts != nullptr) {
    for (WheelContact& c : *contacts) c = WheelContact{};
  }
  if (inputs.ground == nullptr) return;

  const TrackGround& ground = *inputs.ground;
  const Matrix3d& r = kin.rotation;
  const Vector3d v = u.segment<3>(0);
  const Vector3d w = u.segment<3>(3);
  const double radius = params_.wheel_radius_m;
  const double eps = options_.slip_speed_floor_mps;
  const Vector3d axis_w = r.col(1);
  Vector3d force_c = Vector3d::Zero(), moment_c = Vector3d::Zero();
  for (int i = 0; i < kNumWheels; ++i) {
    const Vector3d centre = kin.position_W_m + r * kin.AxleC(i);
    const double* z = IsLeftWheel(i) ? ground.z_left_m : ground.z_right_m;
    double px = 0.0, pz = 0.0;
    int segment = -1;
    const int fixed = inputs.fixed_segments != nullptr ? (*inputs.fixed_segments)[i] : -1;
    const double d2 = NearestProfilePoint(ground, z, centre.x(), centre.z(), radius, fixed, &px, &pz, &segment);
    WheelContact* contact = contacts != nullptr ? &(*contacts)[i] : nullptr;
    if (contact != nullptr) contact->segment = d2 < radius * radius ? segment : -1;
    if (contact != nullptr) contact->centre_W_m = centre;
    if (!(d2 < radius * radius)) continue;
    const double dist = std::sqrt(d2);
    Vector3d normal(0.0, 0.0, 1.0);
    if (dist > 1e-9) normal = Vector3d((centre.x() - px) / dist, 0.0, (centre.z() - pz) / dist);
    const Vector3d v_centre_c = v + w.cross(kin.AxleC(i)) + u[ArmDof(i)] * YCross(kin.AxleFromPivotC(i));
    const Vector3d v_centre = r * v_centre_c;
    const double deflection = radius - dist;
    const double deflection_rate = -normal.dot(v_centre);
    const double ramp = deflection < options_.tyre_damping_ramp_m ? deflection / options_.tyre_damping_ramp_m : 1.0;
    const double fn = params_.tyre_vertical_stiffness_npm * deflection +
                      ramp * params_.tyre_vertical_damping_nspm * deflection_rate;
    if (contact != nullptr) contact->deflection_m = deflection;
    if (fn <= 0.0) continue;

    Vector3d heading = axis_w.cross(normal);
    const double heading_norm = heading.norm();
    heading = heading_norm > 1e-9 ? Vector3d(heading / heading_norm) : Vector3d(1.0, 0.0, 0.0);
    const Vector3d lateral = normal.cross(heading);
    const double vx = heading.dot(v_centre);
    const double vy = lateral.dot(v_centre);
    const double spin = w.y() + u[ArmDof(i)] + u[WheelDof(i)];
    const double slip = SlipRatio(spin * radius, vx, eps);
    const double f_long = DadsLongitudinalFriction(slip, params_.tyre_friction) * fn;
    const double alpha = std::atan2(vy, std::max(std::abs(vx), eps));
    const double f_lat = -DadsLateralForce(alpha, fn, params_.tyre_cornering_stiffness_nprad, params_.tyre_friction);

    const Vector3d f_world = fn * normal + f_long * heading + f_lat * lateral;
    const Vector3d f_c = r.transpose() * f_world;
    const Vector3d from_centre_c = -dist * (r.transpose() * normal);  // contact point from the wheel centre
    const Vector3d point_c = kin.AxleC(i) + from_centre_c;
    force_c += f_c;
    moment_c += point_c.cross(f_c);
    const Vector3d from_pivot = point_c - params_.pivot_m[i];
    gen[ArmDof(i)] += from_pivot.z() * f_c.x() - from_pivot.x() * f_c.z();
    gen[WheelDof(i)] += from_centre_c.z() * f_c.x() - from_centre_c.x() * f_c.z();
    if (contact != nullptr) {
      contact->in_contact = true;
      contact->normal_force_n = fn;
      contact->longitudinal_force_n = f_long;
      contact->lateral_force_n = f_lat;
      contact->slip_ratio = slip;
      contact->slip_angle_rad = alpha;
      contact->point_W_m = Vector3d(px, centre.y(), pz);
    }
  }
  gen.segment<3>(0) = force_c;
  gen.segment<3>(3) = moment_c;
}

TSA_HOT_PATH
void VehicleModel::AppliedForces(const VehicleKinematics& kin, const Vector18d& u, const AppliedForceInputs& inputs,
                                 Vector18d* q_out, std::array<WheelContact, kNumWheels>* contacts) const {
  Vector18d& gen = *q_out;
  const double k_s = params_.spring_stiffness_npm;
  const double c_s = inputs.suspension_damping ? params_.spring_damping_nspm : 0.0;
  const Vector3d& chassis_mount = params_.chassis_mount_from_pivot_m;
  for (int i = 0; i < kNumWheels; ++i) {
    const double sx = kin.mount_x[i] - chassis_mount.x(), sy = -chassis_mount.y(), sz = kin.mount_z[i] - chassis_mount.z();
    const double length = std::sqrt(sx * sx + sy * sy + sz * sz);
    const double lever = (sx * kin.mount_z[i] - sz * kin.mount_x[i]) / length;  // d(length)/d(arm angle)
    const double force = k_s * (length - params_.spring_free_length_m) + c_s * lever * u[ArmDof(i)];
    gen[ArmDof(i)] = -force * lever;
    gen[WheelDof(i)] = inputs.drive_torque_nm[i];
  }
  gen.head<6>().setZero();
  if (inputs.ground == nullptr) {
    if (contacts != nullptr) {
      for (WheelContact& c : *contacts) c = WheelContact{};
    }
    return;
  }

  // Contact search, wheel by wheel. The tyre frame is then built in C: R^T of the world normal (0 in y, like
  // the profile plane), the heading y x n and the lateral n x heading, so no world velocity or force is formed.
  const TrackGround& ground = *inputs.ground;
  const Matrix3d& r = kin.rotation;
  const double radius = params_.wheel_radius_m, radius2 = radius * radius;
  alignas(16) double dist2[kNumWheels], point_x[kNumWheels], point_z[kNumWheels], centre_x[kNumWheels],
      centre_y[kNumWheels], centre_z[kNumWheels], clearance[kNumWheels];
  int segments[kNumWheels];
  for (int i = 0; i < kNumWheels; ++i) {
    const Vector3d centre = kin.position_W_m + r * kin.AxleC(i);  // as the reference forms it: same nearest segment
    const double cx = centre.x(), cz = centre.z();
    const double* z = IsLeftWheel(i) ? ground.z_left_m : ground.z_right_m;
    double px = 0.0, pz = 0.0, d2;
    int segment = -1;
    clearance[i] = 0.0;
    const int fixed = inputs.fixed_segments != nullptr ? (*inputs.fixed_segments)[i] : -1;
    const WheelClearance* known = inputs.fixed_segments != nullptr && inputs.clearances != nullptr && fixed < 0
                                      ? &(*inputs.clearances)[i]
                                      : nullptr;
    const double moved2 = known != nullptr ? (cx - known->centre_x_m) * (cx - known->centre_x_m) +
                                                 (cz - known->centre_z_m) * (cz - known->centre_z_m)
                                           : 0.0;
    if (fixed >= 0 && fixed < ground.count - 1) {
      d2 = SegmentDistance2(ground, z, fixed, cx, cz, &px, &pz);
      segment = fixed;
    } else if (known != nullptr && moved2 < known->clearance_m * known->clearance_m) {
      // Every segment is farther than radius + clearance from the known centre, and this one is nearer than
      // the clearance to it: out of reach, as a search would find.
      d2 = radius2;
      clearance[i] = known->clearance_m - std::sqrt(moved2);
    } else {
      // The window reaches kSearchMargin_m beyond the radius, so that a wheel out of reach learns its
      // clearance: the segments outside the window are at least that far from the centre in x alone (the
      // nearest point within the radius, and so the forces, are those of a window of the radius).
      const double* inverse = IsLeftWheel(i) ? ground.inverse_length2_left : ground.inverse_length2_right;
      d2 = NearestProfilePointScan(ground, z, inverse, cx, cz, radius + kSearchMargin_m, &px, &pz, &segment);
      const double nearest = std::min(std::sqrt(d2), radius + kSearchMargin_m);
      clearance[i] = std::max(0.0, nearest - radius - kClearanceRounding_m);
    }
    dist2[i] = d2 < radius2 ? d2 : radius2;  // out of reach: no deflection, no force
    segments[i] = d2 < radius2 ? segment : -1;
    point_x[i] = d2 < radius2 ? px : cx;
    point_z[i] = d2 < radius2 ? pz : cz - radius;
    centre_x[i] = cx;
    centre_y[i] = centre.y();
    centre_z[i] = cz;
  }

  // The tyres of the six wheels side by side, with selects instead of branches (the loops vectorize).
  const double vx_c = u[0], vy_c = u[1], vz_c = u[2], wx = u[3], wy = u[4], wz = u[5];
  const double eps = options_.slip_speed_floor_mps;
  const double ramp_m = options_.tyre_damping_ramp_m;
  const double inv_ramp = ramp_m > 0.0 ? 1.0 / ramp_m : 0.0;
  const double k_t = params_.tyre_vertical_stiffness_npm, c_t = params_.tyre_vertical_damping_nspm;
  // Wheel centres from the chassis centre of mass and from the pivots, arm and wheel rates.
  const double* ax = kin.rho_x.data() + WheelBody(0);
  const double* ay = kin.rho_y.data() + WheelBody(0);
  const double* az = kin.rho_z.data() + WheelBody(0);
  const double* ex = kin.e_x.data() + WheelBody(0);
  const double* ez = kin.e_z.data() + WheelBody(0);
  const double* arm_rate = u.data() + ArmDof(0);
  const double* wheel_rate = u.data() + WheelDof(0);
  alignas(16) double n_x[kNumWheels], n_y[kNumWheels], n_z[kNumWheels], h_x[kNumWheels], h_y[kNumWheels],
      h_z[kNumWheels], l_x[kNumWheels], l_y[kNumWheels], l_z[kNumWheels], dist[kNumWheels], fn[kNumWheels],
      f_long[kNumWheels], slip[kNumWheels], alpha[kNumWheels], ratio[kNumWheels], vy_t[kNumWheels],
      vx_abs[kNumWheels], deflection[kNumWheels];
  for (int i = 0; i < kNumWheels; ++i) {
    const double d = std::sqrt(dist2[i]);
    const bool apart = d > 1e-9;
    const double nwx = apart ? (centre_x[i] - point_x[i]) / d : 0.0;  // world normal
    const double nwz = apart ? (centre_z[i] - point_z[i]) / d : 1.0;
    const double nx = r(0, 0) * nwx + r(2, 0) * nwz, ny = r(0, 1) * nwx + r(2, 1) * nwz,
                 nz = r(0, 2) * nwx + r(2, 2) * nwz;
    // Wheel centre velocity in C: v + w x axle + arm rate (y x e).
    const double vcx = vx_c + (wy * az[i] - wz * ay[i]) + arm_rate[i] * ez[i];
    const double vcy = vy_c + (wz * ax[i] - wx * az[i]);
    const double vcz = vz_c + (wx * ay[i] - wy * ax[i]) - arm_rate[i] * ex[i];
    const double defl = radius - d;
    const double deflection_rate = -(nx * vcx + ny * vcy + nz * vcz);
    const double ramp = defl < ramp_m ? defl * inv_ramp : 1.0;
    const double force_n = k_t * defl + ramp * c_t * deflection_rate;
    // The normal force never pulls; out of reach (dist2 clamped to the radius) there is none.
    const double fn_pushing = dist2[i] < radius2 && force_n > 0.0 ? force_n : 0.0;
    // Heading y x n, normalized; world x in C where the normal is along y.
    const double heading_norm = std::sqrt(nz * nz + nx * nx);
    const bool upright = heading_norm > 1e-9;
    const double hx = upright ? nz / heading_norm : r(0, 0);
    const double hy = upright ? 0.0 : r(0, 1);
    const double hz = upright ? -nx / heading_norm : r(0, 2);
    const double lx = ny * hz - nz * hy, ly = nz * hx - nx * hz, lz = nx * hy - ny * hx;  // n x heading
    const double vx = hx * vcx + hy * vcy + hz * vcz;
    const double vy = lx * vcx + ly * vcy + lz * vcz;
    const double spin = wy + arm_rate[i] + wheel_rate[i];
    const double s = SlipRatio(spin * radius, vx, eps);
    // Slip angle atan2(vy, |vx|): below |vy/vx| = 0.1 the series of atan to t^17 is exact to rounding (next
    // term below 1e-19 of the result); the library call for the other wheels after this loop.
    const double vxa = std::max(std::abs(vx), eps);
    const double t = vy / vxa;
    const double t2 = t * t;
    double p = 1.0 / 17.0;
    p = 1.0 / 15.0 - t2 * p;
    p = 1.0 / 13.0 - t2 * p;
    p = 1.0 / 11.0 - t2 * p;
    p = 1.0 / 9.0 - t2 * p;
    p = 1.0 / 7.0 - t2 * p;
    p = 1.0 / 5.0 - t2 * p;
    p = 1.0 / 3.0 - t2 * p;
    n_x[i] = nx;
    n_y[i] = ny;
    n_z[i] = nz;
    h_x[i] = hx;
    h_y[i] = hy;
    h_z[i] = hz;
    l_x[i] = lx;
    l_y[i] = ly;
    l_z[i] = lz;
    dist[i] = d;
    deflection[i] = defl;
    fn[i] = fn_pushing;
    slip[i] = s;
    f_long[i] = DadsLongitudinalFriction(s, params_.tyre_friction) * fn_pushing;
    alpha[i] = t - t * t2 * p;
    ratio[i] = t;
    vy_t[i] = vy;
    vx_abs[i] = vxa;
  }
  for (int i = 0; i < kNumWheels; ++i) {
    if (!(std::abs(ratio[i]) < 0.1)) alpha[i] = std::atan2(vy_t[i], vx_abs[i]);
  }
  alignas(16) double f_x[kNumWheels], f_y[kNumWheels], f_z[kNumWheels], f_lat[kNumWheels], m_x[kNumWheels],
      m_y[kNumWheels], m_z[kNumWheels], q_arm[kNumWheels], q_wheel[kNumWheels];
  for (int i = 0; i < kNumWheels; ++i) {
    const double lateral = -DadsLateralForce(alpha[i], fn[i], params_.tyre_cornering_stiffness_nprad,
                                             params_.tyre_friction);
    const double nx = n_x[i], ny = n_y[i], nz = n_z[i], hx = h_x[i], hy = h_y[i], hz = h_z[i];
    const double lx = l_x[i], ly = l_y[i], lz = l_z[i];
    // Zero where the normal force is (the friction forces are proportional to it).
    const double fx = fn[i] * nx + f_long[i] * hx + lateral * lx;
    const double fy = fn[i] * ny + f_long[i] * hy + lateral * ly;
    const double fz = fn[i] * nz + f_long[i] * hz + lateral * lz;
    // Contact point from the wheel centre (-dist n) and from the chassis centre of mass.
    const double cpx = -dist[i] * nx, cpz = -dist[i] * nz;
    const double px = ax[i] + cpx, py = ay[i] - dist[i] * ny, pz = az[i] + cpz;
    f_x[i] = fx;
    f_y[i] = fy;
    f_z[i] = fz;
    f_lat[i] = lateral;
    m_x[i] = py * fz - pz * fy;
    m_y[i] = pz * fx - px * fz;
    m_z[i] = px * fy - py * fx;
    // Arm: lever of the contact point from the pivot (point - pivot = axle from pivot + cp) in the x-z plane.
    q_arm[i] = (ez[i] + cpz) * fx - (ex[i] + cpx) * fz;
    q_wheel[i] = cpz * fx - cpx * fz;
  }
  Vector3d force_c = Vector3d::Zero(), moment_c = Vector3d::Zero();
  for (int i = 0; i < kNumWheels; ++i) {
    force_c += Vector3d(f_x[i], f_y[i], f_z[i]);
    moment_c += Vector3d(m_x[i], m_y[i], m_z[i]);
    gen[ArmDof(i)] += q_arm[i];
    gen[WheelDof(i)] += q_wheel[i];
  }
  gen.segment<3>(0) = force_c;
  gen.segment<3>(3) = moment_c;
  if (contacts == nullptr) return;
  // Every field of every wheel written once, with selects: out of reach only the centre and the clearance,
  // in reach the deflection, in contact the forces, slips and the point.
  const double centre_y_w = kin.position_W_m.y();
  for (int i = 0; i < kNumWheels; ++i) {
    WheelContact& c = (*contacts)[i];
    const bool reach = segments[i] >= 0;
    const bool touching = reach && fn[i] > 0.0;
    c.segment = segments[i];
    c.centre_W_m = Vector3d(centre_x[i], centre_y[i], centre_z[i]);
    c.clearance_m = reach ? 0.0 : clearance[i];
    c.deflection_m = reach ? deflection[i] : 0.0;
    c.in_contact = touching;
    c.normal_force_n = touching ? fn[i] : 0.0;
    c.longitudinal_force_n = touching ? f_long[i] : 0.0;
    c.lateral_force_n = touching ? f_lat[i] : 0.0;
    c.slip_ratio = touching ? slip[i] : 0.0;
    c.slip_angle_rad = touching ? alpha[i] : 0.0;
    c.point_W_m = touching ? Vector3d(point_x[i], centre_y_w + r.row(1).dot(kin.AxleC(i)), point_z[i]) : Vector3d::Zero();
  }
}

double VehicleModel::KineticEnergy(const Vector18d& q, const Vector18d& u) const {
  VehicleKinematics kin;
  ComputeKinematics(q, &kin);
  ArrowheadMatrix m;
  Vector18d h, mu;
  MassAndBias(kin, u, &m, &h);
  m.Multiply(u, &mu);
  return 0.5 * u.dot(mu);
}

double VehicleModel::PotentialEnergy(const Vector18d& q) const {
  VehicleKinematics kin;
  ComputeKinematics(q, &kin);
  const Matrix3d& r = kin.rotation;
  const double g = params_.gravity_mps2;
  double energy = g * params_.chassis_mass_kg * q[2];
  for (int i = 0; i < kNumWheels; ++i) {
    energy += g * params_.arm_mass_kg * (q[2] + r.row(2).dot(kin.Rho(ArmBody(i))));
    energy += g * params_.wheel_mass_kg * (q[2] + r.row(2).dot(kin.AxleC(i)));
    const double stretch = SpringLength(kin, i) - params_.spring_free_length_m;
    energy += 0.5 * params_.spring_stiffness_npm * stretch * stretch;
  }
  return energy;
}

}  // namespace tsa
