// VehicleModel's applied forces: the suspension springs and dampers, the drive torques and the tyres. The
// tyres of the six wheels are evaluated side by side, stage by stage (contact search, tyre frame and forces,
// loads on the chassis, arm and wheel), with selects instead of branches where the loops vectorize.
#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "contact_search_internal.h"
#include "model_math.h"
#include "terrain_speed_arbiter/core/common/cpu_dispatch.h"
#include "terrain_speed_arbiter/core/dynamics/dads_tyre.h"
#include "terrain_speed_arbiter/core/dynamics/vehicle_model.h"

namespace tsa {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using model_math::YCross;

// The tyres of the six wheels: per quantity one value per wheel (structure of arrays, as VehicleKinematics
// and WheelSearches), so that the loops over the wheels vectorize.
struct WheelTyres {
  // Frame in C: the contact normal (from the ground towards the wheel centre), the heading y x n normalized,
  // the lateral n x heading.
  alignas(16) WheelValues n_x, n_y, n_z;
  alignas(16) WheelValues h_x, h_y, h_z;
  alignas(16) WheelValues l_x, l_y, l_z;
  alignas(16) WheelValues dist_m;                ///< centre-to-ground distance [m]
  alignas(16) WheelValues deflection_m;          ///< radius - dist [m]
  alignas(16) WheelValues normal_force_n;        ///< >= 0 [N]
  alignas(16) WheelValues longitudinal_force_n;  ///< [N]
  alignas(16) WheelValues slip_ratio;
  alignas(16) WheelValues slip_angle_rad;
  alignas(16) WheelValues slip_tangent;  ///< lateral over longitudinal speed, the slip angle's tangent
  /// The slip angle's operands: lateral speed and |longitudinal speed| (at least eps) [m/s].
  alignas(16) WheelValues lateral_speed_mps, longitudinal_speed_abs_mps;
};

// What the six tyres apply: force and moment about the chassis centre of mass in C, and the generalized
// forces on each wheel's arm and wheel coordinates.
struct WheelLoads {
  alignas(16) WheelValues f_x_n, f_y_n, f_z_n;
  alignas(16) WheelValues lateral_force_n;
  alignas(16) WheelValues m_x_nm, m_y_nm, m_z_nm;
  alignas(16) WheelValues arm_nm, wheel_nm;
};

// The springs and dampers on the arm coordinates and the drive torques on the wheel coordinates; zero on
// the chassis coordinates.
TSA_ALWAYS_INLINE
void SuspensionAndDrive(const VehicleParams& p, const VehicleKinematics& kin, const Vector18d& u,
                        const AppliedForceInputs& inputs, Vector18d* generalized_force) {
  Vector18d& gen = *generalized_force;
  const double k_s = p.spring_stiffness_npm;
  const double c_s = inputs.suspension_damping ? p.spring_damping_nspm : 0.0;
  const Vector3d& chassis_mount = p.chassis_mount_from_pivot_m;
  for (int i = 0; i < kNumWheels; ++i) {
    const double sx = kin.mount_x[i] - chassis_mount.x(), sy = -chassis_mount.y(), sz = kin.mount_z[i] - chassis_mount.z();
    const double length = std::sqrt(sx * sx + sy * sy + sz * sz);
    const double lever = (sx * kin.mount_z[i] - sz * kin.mount_x[i]) / length;  // d(length)/d(arm angle)
    const double force = k_s * (length - p.spring_free_length_m) + c_s * lever * u[ArmDof(i)];
    gen[ArmDof(i)] = -force * lever;
    gen[WheelDof(i)] = inputs.drive_torque_nm[i];
  }
  gen.head<6>().setZero();
}

// atan(t) for |t| < 0.1 by its series to t^17: exact to rounding there (next term below 1e-19 of the result).
TSA_ALWAYS_INLINE
double AtanSeries(double t) {
  const double t2 = t * t;
  double p = 1.0 / 17.0;
  p = 1.0 / 15.0 - t2 * p;
  p = 1.0 / 13.0 - t2 * p;
  p = 1.0 / 11.0 - t2 * p;
  p = 1.0 / 9.0 - t2 * p;
  p = 1.0 / 7.0 - t2 * p;
  p = 1.0 / 5.0 - t2 * p;
  p = 1.0 / 3.0 - t2 * p;
  return t - t * t2 * p;
}

// The frame of wheel i's tyre in C from its world normal (nwx, 0, nwz) (0 in y, like the profile plane):
// R^T of the normal, the heading y x n and the lateral n x heading, so no world velocity or force is formed.
TSA_ALWAYS_INLINE
void FrameOf(const Matrix3d& r, double nwx, double nwz, int i, WheelTyres* tyres) {
  const double nx = r(0, 0) * nwx + r(2, 0) * nwz, ny = r(0, 1) * nwx + r(2, 1) * nwz,
               nz = r(0, 2) * nwx + r(2, 2) * nwz;
  // Heading y x n, normalized; world x in C where the normal is along y.
  const double heading_norm = std::sqrt(nz * nz + nx * nx);
  const bool upright = heading_norm > 1e-9;
  const double hx = upright ? nz / heading_norm : r(0, 0);
  const double hy = upright ? 0.0 : r(0, 1);
  const double hz = upright ? -nx / heading_norm : r(0, 2);
  tyres->n_x[i] = nx;
  tyres->n_y[i] = ny;
  tyres->n_z[i] = nz;
  tyres->h_x[i] = hx;
  tyres->h_y[i] = hy;
  tyres->h_z[i] = hz;
  tyres->l_x[i] = ny * hz - nz * hy;  // n x heading
  tyres->l_y[i] = nz * hx - nx * hz;
  tyres->l_z[i] = nx * hy - ny * hx;
}

// The tyre of wheel i from its contact search. The slip angle is the series of atan; the caller takes the
// library's atan2 where |tan| >= 0.1.
TSA_ALWAYS_INLINE
void TyreOf(const VehicleParams& p, const VehicleModelOptions& options, const VehicleKinematics& kin,
            const Vector18d& u, const WheelSearches& search, int i, WheelTyres* tyres) {
  const double radius = p.wheel_radius_m, radius2 = radius * radius;
  const double vx_c = u[0], vy_c = u[1], vz_c = u[2], wx = u[3], wy = u[4], wz = u[5];
  const double eps = options.slip_speed_floor_mps;
  const double ramp_m = options.tyre_damping_ramp_m;
  const double inv_ramp = ramp_m > 0.0 ? 1.0 / ramp_m : 0.0;
  const double k_t = p.tyre_vertical_stiffness_npm, c_t = p.tyre_vertical_damping_nspm;
  // Wheel centre from the chassis centre of mass and from the pivot, arm and wheel rates.
  const int body = WheelBody(i);
  const double ax = kin.rho_x[body], ay = kin.rho_y[body], az = kin.rho_z[body];
  const double ex = kin.e_x[body], ez = kin.e_z[body];
  const double arm_rate = u[ArmDof(i)], wheel_rate = u[WheelDof(i)];

  const double dist2 = search.dist2_m2[i];
  const double d = std::sqrt(dist2);
  const bool apart = d > 1e-9;
  const double nwx = apart ? (search.centre_x_m[i] - search.point_x_m[i]) / d : 0.0;  // world normal
  const double nwz = apart ? (search.centre_z_m[i] - search.point_z_m[i]) / d : 1.0;
  FrameOf(kin.rotation, nwx, nwz, i, tyres);
  const double nx = tyres->n_x[i], ny = tyres->n_y[i], nz = tyres->n_z[i];
  const double hx = tyres->h_x[i], hy = tyres->h_y[i], hz = tyres->h_z[i];
  const double lx = tyres->l_x[i], ly = tyres->l_y[i], lz = tyres->l_z[i];
  // Wheel centre velocity in C: v + w x axle + arm rate (y x e).
  const double vcx = vx_c + (wy * az - wz * ay) + arm_rate * ez;
  const double vcy = vy_c + (wz * ax - wx * az);
  const double vcz = vz_c + (wx * ay - wy * ax) - arm_rate * ex;
  const double defl = radius - d;
  const double deflection_rate = -(nx * vcx + ny * vcy + nz * vcz);
  const double ramp = defl < ramp_m ? defl * inv_ramp : 1.0;
  const double force_n = k_t * defl + ramp * c_t * deflection_rate;
  // The normal force never pulls; out of reach (dist2 clamped to the radius) there is none.
  const double fn_pushing = dist2 < radius2 && force_n > 0.0 ? force_n : 0.0;
  const double vx = hx * vcx + hy * vcy + hz * vcz;
  const double vy = lx * vcx + ly * vcy + lz * vcz;
  const double spin = wy + arm_rate + wheel_rate;
  const double s = SlipRatio(spin * radius, vx, eps);
  // Slip angle atan2(vy, |vx|).
  const double vxa = std::max(std::abs(vx), eps);
  const double t = vy / vxa;
  tyres->dist_m[i] = d;
  tyres->deflection_m[i] = defl;
  tyres->normal_force_n[i] = fn_pushing;
  tyres->slip_ratio[i] = s;
  tyres->longitudinal_force_n[i] = DadsLongitudinalFriction(s, p.tyre_friction) * fn_pushing;
  tyres->slip_angle_rad[i] = AtanSeries(t);
  tyres->slip_tangent[i] = t;
  tyres->lateral_speed_mps[i] = vy;
  tyres->longitudinal_speed_abs_mps[i] = vxa;
}

// The loads of wheel i's tyre. Zero where the normal force is (the friction forces are proportional to it).
TSA_ALWAYS_INLINE
void LoadOf(const VehicleParams& p, const VehicleKinematics& kin, const WheelTyres& tyres, int i, WheelLoads* loads) {
  const int body = WheelBody(i);
  const double ax = kin.rho_x[body], ay = kin.rho_y[body], az = kin.rho_z[body];
  const double ex = kin.e_x[body], ez = kin.e_z[body];
  const double fn = tyres.normal_force_n[i], f_long = tyres.longitudinal_force_n[i], dist = tyres.dist_m[i];
  const double lateral =
      -DadsLateralForce(tyres.slip_angle_rad[i], fn, p.tyre_cornering_stiffness_nprad, p.tyre_friction);
  const double nx = tyres.n_x[i], ny = tyres.n_y[i], nz = tyres.n_z[i];
  const double hx = tyres.h_x[i], hy = tyres.h_y[i], hz = tyres.h_z[i];
  const double lx = tyres.l_x[i], ly = tyres.l_y[i], lz = tyres.l_z[i];
  const double fx = fn * nx + f_long * hx + lateral * lx;
  const double fy = fn * ny + f_long * hy + lateral * ly;
  const double fz = fn * nz + f_long * hz + lateral * lz;
  // Contact point from the wheel centre (-dist n) and from the chassis centre of mass.
  const double cpx = -dist * nx, cpz = -dist * nz;
  const double px = ax + cpx, py = ay - dist * ny, pz = az + cpz;
  loads->f_x_n[i] = fx;
  loads->f_y_n[i] = fy;
  loads->f_z_n[i] = fz;
  loads->lateral_force_n[i] = lateral;
  loads->m_x_nm[i] = py * fz - pz * fy;
  loads->m_y_nm[i] = pz * fx - px * fz;
  loads->m_z_nm[i] = px * fy - py * fx;
  // Arm: lever of the contact point from the pivot (point - pivot = axle from pivot + cp) in the x-z plane.
  loads->arm_nm[i] = (ez + cpz) * fx - (ex + cpx) * fz;
  loads->wheel_nm[i] = cpz * fx - cpx * fz;
}

// Adds the tyres' loads to the generalized forces: their sums on the chassis coordinates, each on its arm
// and wheel.
TSA_ALWAYS_INLINE
void AddLoads(const WheelLoads& loads, Vector18d* generalized_force) {
  Vector18d& gen = *generalized_force;
  Vector3d force_c = Vector3d::Zero(), moment_c = Vector3d::Zero();
  for (int i = 0; i < kNumWheels; ++i) {
    force_c += Vector3d(loads.f_x_n[i], loads.f_y_n[i], loads.f_z_n[i]);
    moment_c += Vector3d(loads.m_x_nm[i], loads.m_y_nm[i], loads.m_z_nm[i]);
    gen[ArmDof(i)] += loads.arm_nm[i];
    gen[WheelDof(i)] += loads.wheel_nm[i];
  }
  gen.segment<3>(0) = force_c;
  gen.segment<3>(3) = moment_c;
}

// Every field of every wheel written once, with selects: out of reach only the centre and the clearance,
// in reach the deflection, in contact the forces, slips and the point.
TSA_ALWAYS_INLINE
void WriteContacts(const VehicleKinematics& kin, const WheelSearches& search, const WheelTyres& tyres,
                   const WheelLoads& loads, std::array<WheelContact, kNumWheels>* contacts) {
  const Matrix3d& r = kin.rotation;
  const double centre_y_w = kin.position_W_m.y();
  for (int i = 0; i < kNumWheels; ++i) {
    WheelContact& c = (*contacts)[i];
    const bool reach = search.segment[i] >= 0;
    const bool touching = reach && tyres.normal_force_n[i] > 0.0;
    c.segment = search.segment[i];
    c.centre_W_m = Vector3d(search.centre_x_m[i], search.centre_y_m[i], search.centre_z_m[i]);
    c.clearance_m = reach ? 0.0 : search.clearance_m[i];
    c.deflection_m = reach ? tyres.deflection_m[i] : 0.0;
    c.in_contact = touching;
    c.normal_force_n = touching ? tyres.normal_force_n[i] : 0.0;
    c.longitudinal_force_n = touching ? tyres.longitudinal_force_n[i] : 0.0;
    c.lateral_force_n = touching ? loads.lateral_force_n[i] : 0.0;
    c.slip_ratio = touching ? tyres.slip_ratio[i] : 0.0;
    c.slip_angle_rad = touching ? tyres.slip_angle_rad[i] : 0.0;
    c.point_W_m = touching ? Vector3d(search.point_x_m[i], centre_y_w + r.row(1).dot(kin.AxleC(i)), search.point_z_m[i])
                           : Vector3d::Zero();
  }
}

}  // namespace

TSA_HOT_PATH
void VehicleModel::AppliedForces(const VehicleKinematics& kin, const Vector18d& u, const AppliedForceInputs& inputs,
                                 Vector18d* q_out, std::array<WheelContact, kNumWheels>* contacts) const {
  SuspensionAndDrive(params_, kin, u, inputs, q_out);
  if (inputs.ground == nullptr) {
    if (contacts != nullptr) {
      for (WheelContact& c : *contacts) c = WheelContact{};
    }
    return;
  }
  WheelSearches search;
  SearchContacts(kin, *inputs.ground, params_.wheel_radius_m, inputs.search_cache, &search);
  WheelTyres tyres;
  for (int i = 0; i < kNumWheels; ++i) TyreOf(params_, options_, kin, u, search, i, &tyres);
  for (int i = 0; i < kNumWheels; ++i) {
    if (!(std::abs(tyres.slip_tangent[i]) < 0.1)) {
      tyres.slip_angle_rad[i] = std::atan2(tyres.lateral_speed_mps[i], tyres.longitudinal_speed_abs_mps[i]);
    }
  }
  WheelLoads loads;
  for (int i = 0; i < kNumWheels; ++i) LoadOf(params_, kin, tyres, i, &loads);
  AddLoads(loads, q_out);
  if (contacts != nullptr) WriteContacts(kin, search, tyres, loads, contacts);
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

}  // namespace tsa
