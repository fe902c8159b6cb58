#include "terrain_speed_arbiter/core/dynamics/vehicle_params.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <Eigen/Eigenvalues>
#include <yaml-cpp/yaml.h>

#include "terrain_speed_arbiter/core/common/check.h"
#include "terrain_speed_arbiter/core/common/units.h"
#include "terrain_speed_arbiter/core/common/yaml_fields.h"

namespace tsa {

const std::array<const char*, kNumWheels> kWheelNames = {"front_left",  "middle_left",  "rear_left",
                                                         "front_right", "middle_right", "rear_right"};

namespace {

YAML::Node Child(const YAML::Node& parent, const std::string& key, const std::string& path) {
  return YamlField(parent, key, path);
}

std::string Join(const std::string& path, const std::string& key) { return YamlPath(path, key); }

// Any double: the ranges are checked by VehicleParams::IsValid, which names them.
double Number(const YAML::Node& parent, const std::string& key, const std::string& path) {
  return YamlNumber(Child(parent, key, path), Join(path, key), NonFinite::kAllow);
}

Eigen::Vector3d Vector3(const YAML::Node& parent, const std::string& key, const std::string& path) {
  const YAML::Node node = Child(parent, key, path);
  if (!node.IsSequence() || node.size() != 3) {
    throw std::invalid_argument(Join(path, key) + ": expected a list of 3 numbers");
  }
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    try {
      v[i] = node[i].as<double>();
    } catch (const YAML::Exception&) {
      throw std::invalid_argument(Join(path, key) + "[" + std::to_string(i) + "]: expected a number");
    }
  }
  return v;
}

Eigen::Matrix3d Inertia(const YAML::Node& parent, const std::string& path) {
  const YAML::Node node = Child(parent, "inertia", path);
  const std::string p = Join(path, "inertia");
  const double ixx = Number(node, "ixx", p), iyy = Number(node, "iyy", p), izz = Number(node, "izz", p);
  const double ixy = Number(node, "ixy", p), ixz = Number(node, "ixz", p), iyz = Number(node, "iyz", p);
  Eigen::Matrix3d inertia;
  inertia << ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz;
  return inertia;
}

// A rigid body's inertia about its centre of mass: symmetric, positive definite, and its principal
// moments satisfy the triangle inequality (otherwise no mass distribution has it).
bool InertiaInvalid(const Eigen::Matrix3d& inertia, const std::string& field, std::string* why) {
  if (!inertia.allFinite()) return !Invalid(why, field + ": expected finite entries, got a non-finite one");
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(inertia);
  const Eigen::Vector3d moments = eigen.eigenvalues();
  if (moments.minCoeff() <= 0.0) {
    return !Invalid(why, field + ": expected a positive-definite tensor, got smallest principal moment " +
                             DescribeValue(moments.minCoeff()));
  }
  if (moments.minCoeff() < kMinPrincipalMoment_kgm2 || moments.maxCoeff() > kMaxPrincipalMoment_kgm2) {
    return !Invalid(why, field + ": expected principal moments in [" + DescribeValue(kMinPrincipalMoment_kgm2) + ", " +
                             DescribeValue(kMaxPrincipalMoment_kgm2) + "] kg m^2, got " + DescribeValue(moments.transpose()));
  }
  const double tolerance = 1e-12 * moments.maxCoeff();
  if (moments[0] + moments[1] < moments[2] - tolerance) {
    return !Invalid(why, field + ": expected principal moments satisfying the triangle inequality, got " +
                             DescribeValue(moments.transpose()));
  }
  return false;
}

bool CheckPositive(double value, const std::string& field, std::string* why) {
  if (std::isfinite(value) && value > 0.0) return true;
  return Invalid(why, field + ": expected a finite value > 0, got " + DescribeValue(value));
}

// > 0 as CheckPositive, then within the plausible range [low, high] (a separate message: the value is
// a number of the right sign, only implausibly small or large).
bool CheckPlausible(double value, double low, double high, const std::string& field, std::string* why) {
  if (!CheckPositive(value, field, why)) return false;
  if (value >= low && value <= high) return true;
  return Invalid(why, field + ": expected a plausible value in [" + DescribeValue(low) + ", " + DescribeValue(high) +
                          "], got " + DescribeValue(value));
}

bool CheckCoordinates(const Eigen::Vector3d& v, const std::string& field, std::string* why) {
  if (!v.allFinite()) return Invalid(why, field + ": expected finite coordinates");
  if (v.cwiseAbs().maxCoeff() <= kMaxCoordinate_m) return true;
  return Invalid(why, field + ": expected coordinates within +-" + DescribeValue(kMaxCoordinate_m) + " m, got " +
                          DescribeValue(v.transpose()));
}

bool CheckNonNegative(double value, const std::string& field, std::string* why) {
  if (std::isfinite(value) && value >= 0.0) return true;
  return Invalid(why, field + ": expected a finite value >= 0, got " + DescribeValue(value));
}

bool CheckRange(double value, double low, double high, const std::string& field, std::string* why) {
  if (std::isfinite(value) && value >= low && value <= high) return true;
  return Invalid(why, field + ": expected a value in [" + DescribeValue(low) + ", " + DescribeValue(high) +
                          "], got " + DescribeValue(value));
}

}  // namespace

bool VehicleParams::IsValid(std::string* why) const {
  if (!CheckNonNegative(gravity_mps2, "gravity", why)) return false;
  if (!CheckRange(gravity_mps2, 0.0, kMaxGravity_mps2, "gravity", why)) return false;
  if (!CheckPlausible(chassis_mass_kg, kMinBodyMass_kg, kMaxBodyMass_kg, "chassis.mass", why)) return false;
  if (InertiaInvalid(chassis_inertia_kgm2, "chassis.inertia", why)) return false;
  if (!CheckPlausible(arm_mass_kg, kMinBodyMass_kg, kMaxBodyMass_kg, "arm.mass", why)) return false;
  if (InertiaInvalid(arm_inertia_kgm2, "arm.inertia", why)) return false;
  if (!CheckPlausible(arm_length_m, 0.0, kMaxBodyLength_m, "arm.length", why)) return false;
  if (!CheckRange(arm_com_fraction, 0.0, 1.0, "arm.com_fraction", why)) return false;
  if (!CheckRange(arm_nominal_angle_rad, -DegToRad(89.0), DegToRad(89.0), "arm.nominal_angle_deg (in rad)", why)) {
    return false;
  }
  for (int i = 0; i < kNumWheels; ++i) {
    if (!CheckCoordinates(pivot_m[i], std::string("arm.pivots.") + kWheelNames[i], why)) return false;
  }
  if (!CheckPlausible(wheel_mass_kg, kMinBodyMass_kg, kMaxBodyMass_kg, "wheel.mass", why)) return false;
  if (InertiaInvalid(wheel_inertia_kgm2, "wheel.inertia", why)) return false;
  if (!CheckPlausible(wheel_radius_m, 0.0, kMaxBodyLength_m, "wheel.radius", why)) return false;
  if (!CheckPlausible(wheel_width_m, 0.0, kMaxBodyLength_m, "wheel.width", why)) return false;
  if (!CheckPositive(spring_stiffness_npm, "suspension.stiffness", why)) return false;
  if (!CheckNonNegative(spring_damping_nspm, "suspension.damping", why)) return false;
  if (!CheckCoordinates(chassis_mount_from_pivot_m, "suspension.chassis_mount_from_pivot", why)) return false;
  if (!CheckRange(arm_mount_fraction, 1e-3, 1.0, "suspension.arm_mount_fraction", why)) return false;
  if (!CheckPlausible(spring_free_length_m, 0.0, kMaxBodyLength_m, "suspension.free_length", why)) return false;
  if (!CheckPositive(tyre_vertical_stiffness_npm, "tyre.vertical_stiffness", why)) return false;
  if (!CheckNonNegative(tyre_vertical_damping_nspm, "tyre.vertical_damping", why)) return false;
  if (!CheckPositive(tyre_friction, "tyre.friction", why)) return false;
  if (!CheckPositive(tyre_cornering_stiffness_nprad, "tyre.cornering_stiffness", why)) return false;
  if (!CheckNonNegative(drive_kp_nms, "drive.kp", why)) return false;
  if (!CheckNonNegative(drive_ki_nm, "drive.ki", why)) return false;
  if (!CheckPositive(drive_torque_limit_nm, "drive.torque_limit", why)) return false;
  if (!std::isnan(drive_max_accel_mps2) && !CheckPlausible(drive_max_accel_mps2, 0.0, kMaxDriveAccel_mps2, "drive.max_accel", why)) return false;
  if (!std::isnan(drive_max_decel_mps2) && !CheckPlausible(drive_max_decel_mps2, 0.0, kMaxDriveAccel_mps2, "drive.max_decel", why)) return false;
  if (!CheckPlausible(speed_limit_mps, 0.0, kMaxVehicleSpeed_mps, "speed_limit", why)) return false;
  if (!CheckCoordinates(ride_point_m, "ride_point_m", why)) return false;
  const struct {
    double value, maximum;
    const char* field;
  } stated[] = {{passability.max_step_up_m, kMaxBodyLength_m, "passability.max_step_up_m"},
                {passability.max_step_down_m, kMaxBodyLength_m, "passability.max_step_down_m"},
                {passability.max_grade_rad, 0.5 * kPi, "passability.max_grade_deg"},
                {passability.max_cross_slope_rad, 0.5 * kPi, "passability.max_cross_slope_deg"},
                {passability.ground_clearance_m, kMaxBodyLength_m, "passability.ground_clearance_m"}};
  for (const auto& field : stated) {
    if (std::isnan(field.value)) continue;  // not stated: derived
    if (!(field.value > 0.0 && field.value < field.maximum)) {
      return Invalid(why, std::string(field.field) + ": expected a value > 0 and below " +
                              DescribeValue(field.maximum) + ", got " + DescribeValue(field.value));
    }
  }
  // The spring must not start at zero length at the design configuration (its direction is undefined there).
  const Eigen::Vector3d axle(-arm_length_m * std::cos(arm_nominal_angle_rad), 0.0,
                             -arm_length_m * std::sin(arm_nominal_angle_rad));
  if ((arm_mount_fraction * axle - chassis_mount_from_pivot_m).norm() < 1e-6) {
    return Invalid(why, "suspension.chassis_mount_from_pivot: expected a mount apart from the arm mount, got "
                        "coincident mounts");
  }
  if (why != nullptr) why->clear();
  return true;
}

namespace {

// Throws std::invalid_argument naming the field.
VehicleParams ParseOrThrow(const std::string& yaml_text) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& error) {
    throw std::invalid_argument(std::string("vehicle YAML: expected valid YAML, got a parse error: ") + error.what());
  }
  if (!root.IsMap()) throw std::invalid_argument("vehicle YAML: expected a mapping at the top level");
  VehicleParams p;
  if (root["name"] && root["name"].IsScalar()) p.name = root["name"].Scalar();
  p.gravity_mps2 = Number(root, "gravity", "");

  const YAML::Node chassis = Child(root, "chassis", "");
  p.chassis_mass_kg = Number(chassis, "mass", "chassis");
  p.chassis_inertia_kgm2 = Inertia(chassis, "chassis");

  const YAML::Node arm = Child(root, "arm", "");
  p.arm_mass_kg = Number(arm, "mass", "arm");
  p.arm_inertia_kgm2 = Inertia(arm, "arm");
  p.arm_length_m = Number(arm, "length", "arm");
  p.arm_com_fraction = Number(arm, "com_fraction", "arm");
  p.arm_nominal_angle_rad = DegToRad(Number(arm, "nominal_angle_deg", "arm"));
  const YAML::Node pivots = Child(arm, "pivots", "arm");
  for (int i = 0; i < kNumWheels; ++i) p.pivot_m[i] = Vector3(pivots, kWheelNames[i], "arm.pivots");

  const YAML::Node wheel = Child(root, "wheel", "");
  p.wheel_mass_kg = Number(wheel, "mass", "wheel");
  p.wheel_inertia_kgm2 = Inertia(wheel, "wheel");
  p.wheel_radius_m = Number(wheel, "radius", "wheel");
  p.wheel_width_m = Number(wheel, "width", "wheel");

  const YAML::Node suspension = Child(root, "suspension", "");
  p.spring_stiffness_npm = Number(suspension, "stiffness", "suspension");
  p.spring_damping_nspm = Number(suspension, "damping", "suspension");
  p.chassis_mount_from_pivot_m = Vector3(suspension, "chassis_mount_from_pivot", "suspension");
  p.arm_mount_fraction = Number(suspension, "arm_mount_fraction", "suspension");
  p.spring_free_length_m = Number(suspension, "free_length", "suspension");

  const YAML::Node tyre = Child(root, "tyre", "");
  p.tyre_vertical_stiffness_npm = Number(tyre, "vertical_stiffness", "tyre");
  p.tyre_vertical_damping_nspm = Number(tyre, "vertical_damping", "tyre");
  p.tyre_friction = Number(tyre, "friction", "tyre");
  p.tyre_cornering_stiffness_nprad = Number(tyre, "cornering_stiffness", "tyre");

  const YAML::Node drive = Child(root, "drive", "");
  p.drive_kp_nms = Number(drive, "kp", "drive");
  p.drive_ki_nm = Number(drive, "ki", "drive");
  p.drive_torque_limit_nm = Number(drive, "torque_limit", "drive");
  // Optional; stated, a finite number (NaN means "not stated" inside the program).
  for (const auto& [key, out] : {std::pair<const char*, double*>{"max_accel", &p.drive_max_accel_mps2}, {"max_decel", &p.drive_max_decel_mps2}}) {
    if (!drive[key]) continue;
    *out = Number(drive, key, "drive");
    if (!std::isfinite(*out)) throw std::invalid_argument(std::string("drive.") + key + ": expected a finite value, got " + DescribeValue(*out));
  }

  p.speed_limit_mps = Number(root, "speed_limit", "");
  if (root["ride_point_m"]) p.ride_point_m = Vector3(root, "ride_point_m", "");
  if (const YAML::Node passability = root["passability"]) {
    if (!passability.IsMap()) throw std::invalid_argument("passability: expected a mapping");
    // A stated field must be a number (not NaN: NaN means "not stated" inside the program).
    const auto stated = [&](const char* key, double scale, double* out) {
      if (!passability[key]) return;
      const double value = Number(passability, key, "passability");
      if (!std::isfinite(value)) {
        throw std::invalid_argument(std::string("passability.") + key + ": expected a finite value, got " + DescribeValue(value));
      }
      *out = value * scale;
    };
    stated("max_step_up_m", 1.0, &p.passability.max_step_up_m);
    stated("max_step_down_m", 1.0, &p.passability.max_step_down_m);
    stated("max_grade_deg", kPi / 180.0, &p.passability.max_grade_rad);
    stated("max_cross_slope_deg", kPi / 180.0, &p.passability.max_cross_slope_rad);
    stated("ground_clearance_m", 1.0, &p.passability.ground_clearance_m);
    for (const auto& entry : passability) {
      const std::string key = entry.first.as<std::string>("");
      if (key != "max_step_up_m" && key != "max_step_down_m" && key != "max_grade_deg" && key != "max_cross_slope_deg" &&
          key != "ground_clearance_m") {
        throw std::invalid_argument("passability." + key + ": unknown field (expected max_step_up_m, max_step_down_m, "
                                    "max_grade_deg, max_cross_slope_deg, ground_clearance_m)");
      }
    }
  }
  RequireValid(p, "vehicle YAML");
  return p;
}

}  // namespace

double VehicleTrackWidthM(const VehicleParams& vehicle) { return std::abs(vehicle.pivot_m[0].y() - vehicle.pivot_m[3].y()); }

VehicleParamsResult ParseVehicleParams(const std::string& yaml_text) {
  VehicleParamsResult result;
  try {
    result.params = ParseOrThrow(yaml_text);
    result.status = Status::Ok();
  } catch (const std::invalid_argument& error) {
    result.params = VehicleParams{};
    result.status = Status::Failure(error.what());
  }
  return result;
}

VehicleParamsResult LoadVehicleParams(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    VehicleParamsResult result;
    result.status = Status::Failure("vehicle file '" + path + "': expected a readable file, got none");
    return result;
  }
  std::ostringstream text;
  text << in.rdbuf();
  VehicleParamsResult result = ParseVehicleParams(text.str());
  if (!result.status.ok) result.status.reason = "vehicle file '" + path + "': " + result.status.reason;
  return result;
}

}  // namespace tsa
