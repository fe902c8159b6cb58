#include "vehicle_model_reference.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Dense>

#include "terrain_speed_arbiter/core/dynamics/dads_tyre.h"

namespace tsa {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

Matrix3d Skew(const Vector3d& v) {
  Matrix3d s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

// y x w, y = +y of C: the velocity of a point at w from an axis along y per unit rate.
Vector3d YCross(const Vector3d& w) { return Vector3d(w.z(), 0.0, -w.x()); }

Matrix3d RotationY(double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  Matrix3d r;
  r << c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c;
  return r;
}

// A window bound in segment units, clamped to [-1, count] before it is converted to int (the conversion of
// NaN, or of a value beyond int, is undefined).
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

}  // namespace

void ReferenceMassAndBias(const VehicleModel& model, const Vector18d& q, const Vector18d& u, Matrix18d* mass_out,
                          Vector18d* bias_out) {
  const VehicleParams& params = model.params();
  const double a_nominal = params.arm_nominal_angle_rad;
  const Vector3d axle_nominal_from_pivot(-params.arm_length_m * std::cos(a_nominal), 0.0,
                                         -params.arm_length_m * std::sin(a_nominal));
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
  mass[0] = params.chassis_mass_kg;
  inertia_w[0] = r * params.chassis_inertia_kgm2 * r.transpose();
  com_w[0] = pos;
  for (int i = 0; i < kNumWheels; ++i) {
    const double th = q[ArmDof(i)];
    const Vector3d axle_c = params.pivot_m[i] + RotationY(th) * axle_nominal_from_pivot;
    const Vector3d arm_com_c = params.pivot_m[i] + params.arm_com_fraction * RotationY(th) * axle_nominal_from_pivot;
    const Matrix3d ra = r * RotationY(th);
    const Matrix3d rw = r * RotationY(th + q[WheelDof(i)]);
    const int a = 1 + i, w = 1 + kNumWheels + i;
    mass[a] = params.arm_mass_kg;
    mass[w] = params.wheel_mass_kg;
    inertia_w[a] = ra * params.arm_inertia_kgm2 * ra.transpose();
    inertia_w[w] = rw * params.wheel_inertia_kgm2 * rw.transpose();
    com_w[a] = pos + r * arm_com_c;
    com_w[w] = pos + r * axle_c;
    pivot_w[a] = pivot_w[w] = pos + r * params.pivot_m[i];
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
    gyro_minus_gravity.segment<3>(6 * b) = -mass[b] * Vector3d(0.0, 0.0, -params.gravity_mps2);
    gyro_minus_gravity.segment<3>(6 * b + 3) = omega_b.cross(inertia_w[b] * omega_b);
  }
  *mass_out = b_mat.transpose() * m_cart * b_mat;
  *bias_out = b_mat.transpose() * (m_cart * (b_dot * u) + gyro_minus_gravity);
}

void ReferenceAppliedForces(const VehicleModel& model, const VehicleKinematics& kin, const Vector18d& u,
                            const AppliedForceInputs& inputs, Vector18d* q_out,
                            std::array<WheelContact, kNumWheels>* contacts) {
  const VehicleParams& params = model.params();
  const VehicleModelOptions& options = model.options();
  Vector18d& gen = *q_out;
  gen.setZero();
  const double k_s = params.spring_stiffness_npm;
  const double c_s = inputs.suspension_damping ? params.spring_damping_nspm : 0.0;
  for (int i = 0; i < kNumWheels; ++i) {
    const Vector3d mount = kin.MountFromPivotC(i);
    const Vector3d spring = mount - params.chassis_mount_from_pivot_m;
    const double length = spring.norm();
    const double lever = spring.dot(YCross(mount)) / length;  // d(length)/d(arm angle)
    const double force = k_s * (length - params.spring_free_length_m) + c_s * lever * u[ArmDof(i)];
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
  const double radius = params.wheel_radius_m;
  const double eps = options.slip_speed_floor_mps;
  const Vector3d axis_w = r.col(1);
  Vector3d force_c = Vector3d::Zero(), moment_c = Vector3d::Zero();
  for (int i = 0; i < kNumWheels; ++i) {
    const Vector3d centre = kin.position_W_m + r * kin.AxleC(i);
    const double* z = IsLeftWheel(i) ? ground.z_left_m : ground.z_right_m;
    double px = 0.0, pz = 0.0;
    int segment = -1;
    const int fixed = inputs.search_cache != nullptr ? inputs.search_cache->segments[i] : -1;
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
    const double ramp = deflection < options.tyre_damping_ramp_m ? deflection / options.tyre_damping_ramp_m : 1.0;
    const double fn = params.tyre_vertical_stiffness_npm * deflection +
                      ramp * params.tyre_vertical_damping_nspm * deflection_rate;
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
    const double f_long = DadsLongitudinalFriction(slip, params.tyre_friction) * fn;
    const double alpha = std::atan2(vy, std::max(std::abs(vx), eps));
    const double f_lat = -DadsLateralForce(alpha, fn, params.tyre_cornering_stiffness_nprad, params.tyre_friction);

    const Vector3d f_world = fn * normal + f_long * heading + f_lat * lateral;
    const Vector3d f_c = r.transpose() * f_world;
    const Vector3d from_centre_c = -dist * (r.transpose() * normal);  // contact point from the wheel centre
    const Vector3d point_c = kin.AxleC(i) + from_centre_c;
    force_c += f_c;
    moment_c += point_c.cross(f_c);
    const Vector3d from_pivot = point_c - params.pivot_m[i];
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

}  // namespace tsa
