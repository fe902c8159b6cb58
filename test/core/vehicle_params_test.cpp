#include "terrain_speed_arbiter/core/dynamics/vehicle_params.h"

#include "terrain_speed_arbiter/core/common/sha256.h"
#include "terrain_speed_arbiter/core/dynamics/vehicle_model.h"

#include <gtest/gtest.h>

#include <cmath>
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
  const VehicleParamsResult parsed = ParseVehicleParams(text);
  return parsed.status.ok ? "no error" : parsed.status.reason;
}

TEST(VehicleParams, LoadsTheReferenceVehicle) {
  const VehicleParams p = LoadVehicleParams(std::string(TSA_SOURCE_DIR) + "/config/vehicle_666.yaml").params;
  EXPECT_EQ(p.name, "vehicle_666");
  EXPECT_DOUBLE_EQ(p.chassis_mass_kg, 1200.0);
  EXPECT_DOUBLE_EQ(p.chassis_inertia_kgm2(1, 1), 1250.0);
  EXPECT_DOUBLE_EQ(p.arm_length_m, 0.45);
  EXPECT_NEAR(p.arm_nominal_angle_rad, 20.0 * 3.14159265358979323846 / 180.0, 1e-15);
  EXPECT_DOUBLE_EQ(p.pivot_m[0].x(), 1.559862);  // the pivots stand 0.459862 m ahead of x = 1.10, 0, -1.10
  EXPECT_DOUBLE_EQ(p.pivot_m[1].x(), 0.459862);
  EXPECT_DOUBLE_EQ(p.pivot_m[5].x(), -0.640138);
  EXPECT_DOUBLE_EQ(p.pivot_m[5].y(), -0.80);
  EXPECT_DOUBLE_EQ(p.wheel_radius_m, 0.40);
  EXPECT_DOUBLE_EQ(p.chassis_mount_from_pivot_m.z(), 0.30);
  EXPECT_DOUBLE_EQ(p.tyre_cornering_stiffness_nprad, 40000.0);
  EXPECT_DOUBLE_EQ(p.drive_torque_limit_nm, 1500.0);
  EXPECT_DOUBLE_EQ(p.speed_limit_mps, 9.0);
  std::string why;
  EXPECT_TRUE(p.IsValid(&why)) << why;
}

// config/vehicle_666.yaml is the project's reference vehicle, byte for byte: the SHA-256 of the file as
// released (the pivots that make it rest level). Every database, test and benchmark follows it; a changed
// copy must come with a rebuilt database.
TEST(VehicleParams, TheConfigCopyIsTheReferenceVehicleByteForByte) {
  EXPECT_EQ(Sha256Hex(ReferenceText()), "4757b4ee3dc6a1f6a06752f7edc034e3ff435e11702f363f0bcb49a717531e4d");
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
      {Edited("    rear_right:   [-0.640138, -0.80, -0.25]", "    rear_right:   [-0.640138, -0.80]"), "arm.pivots.rear_right: expected a list of 3 numbers"},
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

// Found by fuzz/vehicle_yaml_fuzz.cpp (corpus fuzz/corpus/vehicle_yaml/finding-huge-chassis-mass): a 1e300 kg chassis
// passed validation and gave a mass matrix the integrator could not factorize. Values of the right sign
// but outside the plausible range are refused, naming the field and the range.
// The optional longitudinal limits of the drive: absent, NaN (the course runner's defaults); stated, a
// finite plausible value, refused by name otherwise.
TEST(VehicleParams, TheDrivesAccelerationLimitsAreOptionalAndCheckedByName) {
  const VehicleParams reference = ParseVehicleParams(ReferenceText()).params;
  EXPECT_TRUE(std::isnan(reference.drive_max_accel_mps2));
  EXPECT_TRUE(std::isnan(reference.drive_max_decel_mps2));
  const auto with = [](const std::string& lines) {
    std::string text = ReferenceText();
    const std::string key = "torque_limit: 1500.0";
    const std::size_t at = text.find(key);
    EXPECT_NE(at, std::string::npos);
    return text.insert(at + key.size(), lines);
  };
  const VehicleParams stated = ParseVehicleParams(with("\n  max_accel: 0.8\n  max_decel: 3.5")).params;
  EXPECT_DOUBLE_EQ(stated.drive_max_accel_mps2, 0.8);
  EXPECT_DOUBLE_EQ(stated.drive_max_decel_mps2, 3.5);
  EXPECT_NE(ErrorOf(with("\n  max_accel: .nan")).find("drive.max_accel: expected a finite value"), std::string::npos);
  EXPECT_NE(ErrorOf(with("\n  max_decel: -2")).find("drive.max_decel"), std::string::npos);
  EXPECT_NE(ErrorOf(with("\n  max_decel: 50")).find("drive.max_decel: expected a plausible value"), std::string::npos);
}

// The optional passability section (core/decision/passability.h): absent fields stay NaN (derived later);
// a stated one must be a finite number in range, and an unknown key is refused, each by name.
TEST(VehicleParams, PassabilityFieldsAreOptionalAndCheckedByName) {
  const VehicleParams reference = ParseVehicleParams(ReferenceText()).params;
  EXPECT_TRUE(std::isnan(reference.passability.max_step_up_m));
  EXPECT_TRUE(std::isnan(reference.passability.ground_clearance_m));
  const VehicleParams stated = ParseVehicleParams(ReferenceText() + "passability:\n  max_grade_deg: 30\n").params;
  EXPECT_NEAR(stated.passability.max_grade_rad, 30.0 * 3.14159265358979323846 / 180.0, 1e-15);
  const std::string base = ReferenceText() + "passability:\n";
  EXPECT_NE(ErrorOf(base + "  max_step_up_m: .nan\n").find("passability.max_step_up_m: expected a finite value"),
            std::string::npos);
  EXPECT_NE(ErrorOf(base + "  max_step_down_m: -0.2\n").find("passability.max_step_down_m: expected a value > 0"),
            std::string::npos);
  EXPECT_NE(ErrorOf(base + "  max_grade_deg: 95\n").find("passability.max_grade_deg"), std::string::npos);
  EXPECT_NE(ErrorOf(base + "  ground_clearance_m: abc\n").find("passability.ground_clearance_m: expected a number"),
            std::string::npos);
  EXPECT_NE(ErrorOf(base + "  max_stepup_m: 0.3\n").find("passability.max_stepup_m: unknown field"), std::string::npos);
  EXPECT_NE(ErrorOf(base + "  - 1\n").find("passability: expected a mapping"), std::string::npos);
}

TEST(VehicleParams, ImplausibleMagnitudesAreRefused) {
  const std::pair<std::string, const char*> cases[] = {
      {Edited("  mass: 1200.0", "  mass: 1e300"), "chassis.mass: expected a plausible value in [0.001, 100000], got 1e+300"},
      {Edited("  mass: 40.0", "  mass: 1e-9"), "wheel.mass: expected a plausible value in"},
      {Edited("ixx: 450.0, iyy: 1250.0, izz: 1500.0", "ixx: 4.5e8, iyy: 1.25e9, izz: 1.5e9"), "chassis.inertia: expected principal moments in"},
      {Edited("ixx: 1.9, iyy: 3.2, izz: 1.9", "ixx: 1.9e-9, iyy: 3.2e-9, izz: 1.9e-9"), "wheel.inertia: expected principal moments in"},
      {Edited("length: 0.45", "length: 1e200"), "arm.length: expected a plausible value in"},
      {Edited("front_left:   [ 1.559862,  0.80, -0.25]", "front_left:   [ 1.10e200,  0.80, -0.25]"), "arm.pivots.front_left: expected coordinates within +-50 m"},
      {Edited("chassis_mount_from_pivot: [-0.28, 0.0, 0.30]", "chassis_mount_from_pivot: [-0.28, 0.0, 3e100]"), "suspension.chassis_mount_from_pivot: expected coordinates within"},
      {Edited("gravity: 9.80665", "gravity: 1e300"), "gravity: expected a value in [0, 100]"},
      {Edited("speed_limit: 9.0", "speed_limit: 1e6"), "speed_limit: expected a plausible value in"},
  };
  for (const auto& c : cases) {
    const std::string message = ErrorOf(c.first);
    EXPECT_NE(message.find(c.second), std::string::npos) << "expected '" << c.second << "' in: " << message;
  }
}

// The plausible range is one the model handles: at its corners (every mass, moment and length at its
// lower or upper bound, in the combinations that condition the mass matrix worst) the design-state mass
// matrix is finite and the integrator's solver factorizes it.
TEST(VehicleParams, CornersOfThePlausibleRangeGiveAFactorizableMassMatrix) {
  const VehicleParams reference = ParseVehicleParams(ReferenceText()).params;
  for (int corner = 0; corner < 64; ++corner) {
    VehicleParams p = reference;
    const auto pick = [corner](int bit, double low, double high) { return (corner >> bit & 1) ? high : low; };
    p.chassis_mass_kg = pick(0, kMinBodyMass_kg, kMaxBodyMass_kg);
    p.arm_mass_kg = pick(1, kMinBodyMass_kg, kMaxBodyMass_kg);
    p.wheel_mass_kg = pick(2, kMinBodyMass_kg, kMaxBodyMass_kg);
    const double chassis_moment = pick(3, kMinPrincipalMoment_kgm2, kMaxPrincipalMoment_kgm2);
    const double pair_moment = pick(4, kMinPrincipalMoment_kgm2, kMaxPrincipalMoment_kgm2);
    p.chassis_inertia_kgm2 = Eigen::Matrix3d::Identity() * chassis_moment;
    p.arm_inertia_kgm2 = Eigen::Matrix3d::Identity() * pair_moment;
    p.wheel_inertia_kgm2 = Eigen::Matrix3d::Identity() * pair_moment;
    p.arm_length_m = pick(5, 1e-3, kMaxBodyLength_m);
    p.wheel_radius_m = p.arm_length_m;
    for (auto& pivot : p.pivot_m) pivot = pivot.normalized() * kMaxCoordinate_m * 0.5;
    std::string why;
    ASSERT_TRUE(p.IsValid(&why)) << "corner " << corner << ": " << why;
    const VehicleModel model(p);
    Vector18d q = Vector18d::Zero();
    VehicleKinematics kin;
    model.ComputeKinematics(q, &kin);
    ArrowheadMatrix mass;
    Vector18d bias;
    model.MassAndBias(kin, Vector18d::Zero(), &mass, &bias);
    EXPECT_TRUE(mass.ToDense().allFinite()) << "corner " << corner;
    EXPECT_TRUE(bias.allFinite()) << "corner " << corner;
    ArrowheadSolver solver;
    EXPECT_TRUE(solver.Factorize(mass)) << "corner " << corner;
  }
}

TEST(VehicleParams, UnreadableFileIsAnError) {
  const VehicleParamsResult loaded = LoadVehicleParams("/nonexistent/vehicle.yaml");
  EXPECT_FALSE(loaded.status.ok);
  EXPECT_NE(loaded.status.reason.find("/nonexistent/vehicle.yaml"), std::string::npos);
}

}  // namespace
}  // namespace tsa
