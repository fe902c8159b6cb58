#include "terrain_speed_arbiter/core/dynamics/vehicle_mjcf.h"

#include <cmath>
#include <sstream>

#include <Eigen/Core>

#include "terrain_speed_arbiter/core/common/check.h"

namespace tsa {
namespace {

std::string Num(double v) {
  std::ostringstream out;
  out.precision(17);
  out << v;
  return out.str();
}

std::string Vec(const Eigen::Vector3d& v) { return Num(v.x()) + " " + Num(v.y()) + " " + Num(v.z()); }

std::string FullInertia(const Eigen::Matrix3d& i) {
  return Num(i(0, 0)) + " " + Num(i(1, 1)) + " " + Num(i(2, 2)) + " " + Num(i(0, 1)) + " " + Num(i(0, 2)) + " " +
         Num(i(1, 2));
}

}  // namespace

std::string VehicleMjcf(const VehicleParams& p, const MjcfOptions& o) {
  RequireValid(p, "VehicleParams");
  RequirePositive(o.time_step_s, "MjcfOptions.time_step_s");
  std::ostringstream x;
  x << "<mujoco model=\"" << p.name << "\">\n"
    << "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
    << "  <option timestep=\"" << Num(o.time_step_s) << "\" gravity=\"0 0 " << Num(-p.gravity_mps2) << "\"/>\n";
  if (o.ground_columns > 0) {
    x << "  <asset>\n    <hfield name=\"road\" nrow=\"2\" ncol=\"" << o.ground_columns << "\" size=\""
      << Num(0.5 * o.ground_length_m) << " " << Num(o.track_half_width_m) << " " << Num(o.ground_max_height_m)
      << " 0.1\"/>\n  </asset>\n";
  }
  x << "  <worldbody>\n";
  if (o.ground_columns > 0) {
    x << "    <geom name=\"ground\" type=\"hfield\" hfield=\"road\" pos=\"" << Num(o.ground_centre_x_m)
      << " 0 0\" friction=\"" << Num(p.tyre_friction) << " 0.005 0.0001\"/>\n";
  }
  x << "    <body name=\"chassis\" pos=\"0 0 " << Num(o.chassis_start_z_m) << "\">\n"
    << "      <freejoint name=\"chassis\"/>\n"
    << "      <inertial pos=\"0 0 0\" mass=\"" << Num(p.chassis_mass_kg) << "\" fullinertia=\""
    << FullInertia(p.chassis_inertia_kgm2) << "\"/>\n";
  const double a = p.arm_nominal_angle_rad;
  const Eigen::Vector3d axle(-p.arm_length_m * std::cos(a), 0.0, -p.arm_length_m * std::sin(a));
  for (int i = 0; i < kNumWheels; ++i) {
    const std::string name = kWheelNames[i];
    if (o.suspension) {
      x << "      <site name=\"mount_" << name << "\" pos=\"" << Vec(p.pivot_m[i] + p.chassis_mount_from_pivot_m)
        << "\"/>\n";
    }
    x << "      <body name=\"arm_" << name << "\" pos=\"" << Vec(p.pivot_m[i]) << "\">\n"
      << "        <joint name=\"arm_" << name << "\" type=\"hinge\" axis=\"0 1 0\"/>\n"
      << "        <inertial pos=\"" << Vec(p.arm_com_fraction * axle) << "\" mass=\"" << Num(p.arm_mass_kg)
      << "\" fullinertia=\"" << FullInertia(p.arm_inertia_kgm2) << "\"/>\n";
    if (o.suspension) {
      x << "        <site name=\"arm_mount_" << name << "\" pos=\"" << Vec(p.arm_mount_fraction * axle) << "\"/>\n";
    }
    x << "        <body name=\"wheel_" << name << "\" pos=\"" << Vec(axle) << "\">\n"
      << "          <joint name=\"wheel_" << name << "\" type=\"hinge\" axis=\"0 1 0\"/>\n"
      << "          <inertial pos=\"0 0 0\" mass=\"" << Num(p.wheel_mass_kg) << "\" fullinertia=\""
      << FullInertia(p.wheel_inertia_kgm2) << "\"/>\n";
    if (o.wheel_geoms) {
      x << "          <geom name=\"tyre_" << name << "\" type=\"cylinder\" size=\"" << Num(p.wheel_radius_m) << " "
        << Num(0.5 * p.wheel_width_m) << "\" quat=\"0.70710678118654757 0.70710678118654757 0 0\" friction=\""
        << Num(p.tyre_friction) << " 0.005 0.0001\"/>\n";
    }
    x << "        </body>\n      </body>\n";
  }
  x << "    </body>\n  </worldbody>\n";
  if (o.wheel_geoms) {
    // Tyres touch the ground only, not each other or the chassis.
    x << "  <contact>\n";
    for (int i = 0; i < kNumWheels; ++i) {
      for (int j = i + 1; j < kNumWheels; ++j) {
        x << "    <exclude body1=\"wheel_" << kWheelNames[i] << "\" body2=\"wheel_" << kWheelNames[j] << "\"/>\n";
      }
    }
    x << "  </contact>\n";
  }
  if (o.suspension) {
    x << "  <tendon>\n";
    for (int i = 0; i < kNumWheels; ++i) {
      const std::string name = kWheelNames[i];
      x << "    <spatial name=\"spring_" << name << "\" stiffness=\"" << Num(p.spring_stiffness_npm) << "\" damping=\""
        << Num(p.spring_damping_nspm) << "\" springlength=\"" << Num(p.spring_free_length_m) << "\">\n"
        << "      <site site=\"mount_" << name << "\"/>\n      <site site=\"arm_mount_" << name << "\"/>\n"
        << "    </spatial>\n";
    }
    x << "  </tendon>\n";
  }
  if (o.drive) {
    x << "  <actuator>\n";
    for (int i = 0; i < kNumWheels; ++i) {
      x << "    <velocity name=\"drive_" << kWheelNames[i] << "\" joint=\"wheel_" << kWheelNames[i] << "\" kv=\""
        << Num(p.drive_kp_nms) << "\" forcelimited=\"true\" forcerange=\"" << Num(-p.drive_torque_limit_nm) << " "
        << Num(p.drive_torque_limit_nm) << "\"/>\n";
    }
    x << "  </actuator>\n";
  }
  x << "</mujoco>\n";
  return x.str();
}

}  // namespace tsa
