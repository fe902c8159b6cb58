#include "terrain_speed_arbiter/core/dynamics/vehicle_params.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

namespace tsa {
namespace {

std::string ReferenceText() {
  std::ifstream in(std::string(TSA_SOURCE_DIR) + "/config/vehicle_666.yaml");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The reference text with the first occurrence of `from` replaced by `to`.
std::string Edited(const std::string& from, const std::string& to) {
  std::string text = ReferenceText();
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

std::string ErrorOf(const std::string& text) {
  try {
    ParseVehicleParams(text);
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "no error";
}

TEST(VehicleParams, LoadsTheReferenceVehicle) {
  const VehicleParams p = LoadVehicleParams(std::string(TSA_SOURCE_DIR) + "/config/vehicle_666.yaml");
  EXPECT_EQ(p.name, "vehicle_666");
  EXPECT_DOUBLE_EQ(p.chassis_mass_kg, 1200.0);
  EXPECT_DOUBLE_EQ(p.chassis_inertia_kgm2(1, 1), 1250.0);
  EXPECT_DOUBLE_EQ(p.arm_length_m, 0.45);
  EXPECT_NEAR(p.arm_nominal_angle_rad, 20.0 * 3.14159265358979323846 / 180.0, 1e-15);
  EXPECT_DOUBLE_EQ(p.pivot_m[5].x(), -1.10);
  EXPECT_DOUBLE_EQ(p.pivot_m[5].y(), -0.80);
  EXPECT_DOUBLE_EQ(p.wheel_radius_m, 0.40);
  EXPECT_DOUBLE_EQ(p.chassis_mount_from_pivot_m.z(), 0.30);
  EXPECT_DOUBLE_EQ(p.tyre_cornering_stiffness_nprad, 40000.0);
  EXPECT_DOUBLE_EQ(p.drive_torque_limit_nm, 1500.0);
  EXPECT_DOUBLE_EQ(p.speed_limit_mps, 9.0);
  std::string why;
  EXPECT_TRUE(p.IsValid(&why)) << why;
}

TEST(VehicleParams, ErrorsNameTheField) {
  struct Case {
    std::string text;
    const char* message_part;
  };
  const Case cases[] = {
      {Edited("  mass: 1200.0", "  mass: -5"), "chassis.mass: expected a finite value > 0, got -5"},
      {Edited("  mass: 35.0", "  mass: abc"), "arm.mass: expected a number, got 'abc'"},
      {Edited("radius: 0.40", "radius: 0"), "wheel.radius: expected a finite value > 0"},
      {Edited("ixx: 450.0", "ixx: -450.0"), "chassis.inertia: expected a positive-definite tensor"},
      {Edited("ixx: 0.4, iyy: 0.9, izz: 0.9", "ixx: 0.1, iyy: 0.9, izz: 5.0"), "arm.inertia: expected principal moments satisfying the triangle inequality"},
      {Edited("ixy: 0.0, ixz: 0.0, iyz: 0.0}           # [kg m^2]\n  radius", "ixy: 5.0, ixz: 0.0, iyz: 0.0}           # [kg m^2]\n  radius"), "wheel.inertia: expected a positive-definite"},
      {Edited("  friction: 0.8", "  friction_typo: 0.8"), "tyre.friction: missing field"},
      {Edited("    rear_right:   [-1.10, -0.80, -0.25]", "    rear_right:   [-1.10, -0.80]"), "arm.pivots.rear_right: expected a list of 3 numbers"},
      {Edited("speed_limit: 9.0", "speed_limit: .nan"), "speed_limit: expected a finite value > 0"},
      {Edited("  com_fraction: 0.5", "  com_fraction: 1.5"), "arm.com_fraction: expected a value in [0, 1], got 1.5"},
      {"chassis: [1, 2", "expected valid YAML"},
      {"- 1\n- 2\n", "expected a mapping at the top level"},
  };
  for (const Case& c : cases) {
    const std::string message = ErrorOf(c.text);
    EXPECT_NE(message.find(c.message_part), std::string::npos) << "expected '" << c.message_part << "' in: " << message;
  }
}

TEST(VehicleParams, UnreadableFileIsAnError) {
  try {
    LoadVehicleParams("/nonexistent/vehicle.yaml");
    FAIL() << "no error";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("/nonexistent/vehicle.yaml"), std::string::npos);
  }
}

}  // namespace
}  // namespace tsa
