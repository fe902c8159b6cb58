#include "terrain_speed_arbiter/core/dynamics/vehicle_model.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "model_math.h"
#include "terrain_speed_arbiter/core/common/check.h"
#include "terrain_speed_arbiter/core/common/cpu_dispatch.h"

namespace tsa {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using model_math::RotationY;
using model_math::Skew;
using model_math::YCross;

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

}  // namespace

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

Vector3d VehicleModel::WheelCentreVelocityW(const VehicleKinematics& kin, const Vector18d& u, int i) const {
  const Vector3d v_c = u.segment<3>(0) + u.segment<3>(3).cross(kin.AxleC(i)) +
                       u[ArmDof(i)] * YCross(kin.AxleFromPivotC(i));
  return kin.rotation * v_c;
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
