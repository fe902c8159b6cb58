// `tsa rest`, `tsa simulate`, `tsa generate-road` and `tsa decide` end to end: the built tool on the reference
// vehicle and the committed database, their JSON and exit codes.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <fstream>
#include <string>

#include <yaml-cpp/yaml.h>

#include "command_test_support.h"
#include "terrain_speed_arbiter/core/common/units.h"
#include "terrain_speed_arbiter/core/terrain/track_profile.h"

namespace {

const std::string kRoot = TSA_SOURCE_DIR;
const std::string kVehicle = kRoot + "/config/vehicle_666.yaml";
const std::string kDatabase = kRoot + "/config/accel_db_vehicle_666.yaml";

class DynamicsCommand : public tsa_test::CommandTest {
 protected:
  std::string Out() const { return Read("out.txt"); }
  std::string Err() const { return Read("err.txt"); }
  YAML::Node Json() const { return YAML::Load(Out()); }  // JSON is read as YAML

  // The reference vehicle's text with `from` replaced by `to`, written to `name`.
  std::string EditedVehicle(const std::string& name, const std::string& from, const std::string& to) const {
    std::string text = CommandTest::ReadFile(kVehicle);
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    std::ofstream(Path(name)) << text;
    return Path(name);
  }
};

TEST_F(DynamicsCommand, RestGivesTheReferenceVehiclesStatedFigures) {
  ASSERT_EQ(Run("rest --vehicle " + kVehicle + " --json"), 0) << Err();
  const YAML::Node rest = Json();
  EXPECT_EQ(rest["status"].as<std::string>(), "ok");
  EXPECT_NEAR(rest["com_height_m"].as<double>(), 0.7931, 1e-3);
  EXPECT_LE(std::abs(rest["pitch_deg"].as<double>()), 0.1);
  EXPECT_LE(std::abs(rest["roll_deg"].as<double>()), 0.1);
  for (const char* key : {"arm_angles_deg", "spring_forces_n", "tyre_loads_n"}) ASSERT_EQ(rest[key].size(), 6u) << key;
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(rest["arm_angles_deg"][i].as<double>(), 0.0, 0.1) << i;
    EXPECT_NEAR(rest["tyre_loads_n"][i].as<double>(), 2696.8, 0.01 * 2696.8) << i;
    EXPECT_NEAR(rest["spring_forces_n"][i].as<double>(), 3205.0, 0.01 * 3205.0) << i;
  }
  EXPECT_LT(rest["residual_n"].as<double>(), 1e-3);
  // The table for a person says the same.
  ASSERT_EQ(Run("rest --vehicle " + kVehicle), 0) << Err();
  EXPECT_NE(Out().find("0.7931 m above the ground"), std::string::npos) << Out();
}

TEST_F(DynamicsCommand, RestOnABadVehicleExitsOneWithTheReasonAndNoFigures) {
  struct Case {
    std::string vehicle;
    const char* reason_part;
  };
  const Case cases[] = {
      {EditedVehicle("nan.yaml", "mass: 1200.0", "mass: .nan"), "chassis.mass"},
      {EditedVehicle("negative.yaml", "stiffness: 80000.0", "stiffness: -80000.0"), "stiffness"},
      {EditedVehicle("raised.yaml", "front_left:   [ 1.559862,  0.80, -0.25]", "front_left:   [ 1.559862,  0.80, 0.05]"),
       "front_left is off the ground"},
      {EditedVehicle("soft.yaml", "stiffness: 80000.0", "stiffness: 10.0"), "unstable"},
      {Path("missing.yaml"), "missing.yaml"},
  };
  for (const Case& c : cases) {
    EXPECT_EQ(Run("rest --vehicle " + c.vehicle + " --json"), 1) << c.vehicle << ": " << Out() << Err();
    EXPECT_NE(Err().find(c.reason_part), std::string::npos) << c.vehicle << ": " << Err();
    const YAML::Node rest = Json();
    EXPECT_EQ(rest["status"].as<std::string>(), "failed") << c.vehicle;
    EXPECT_FALSE(rest["com_height_m"]) << c.vehicle << ": a failed rest must carry no figures";
    EXPECT_FALSE(rest["tyre_loads_n"]) << c.vehicle;
  }
}

TEST_F(DynamicsCommand, SimulateDrivesAClassFRoadAtTheCommandedSpeed) {
  ASSERT_EQ(Run("generate-road --s0 4096 --length 100 --ds 0.05 --seed 1 --out " + Path("f.csv")), 0) << Err();
  for (const double speed_mps : {3.0, 9.0}) {
    ASSERT_EQ(Run("simulate --vehicle " + kVehicle + " --profile " + Path("f.csv") + " --speed " +
                  std::to_string(speed_mps) + " --json"),
              0)
        << Err();
    const YAML::Node run = Json();
    EXPECT_EQ(run["status"].as<std::string>(), "ok");
    EXPECT_NEAR(run["mean_speed_mps"].as<double>(), speed_mps, 0.015 * speed_mps);
    EXPECT_GT(run["contact_loss_fraction"].as<double>(), 0.1);  // the wheels do hop on this road
    EXPECT_LE(run["max_wheel_rate_radps"].as<double>(), 1.5 * speed_mps / 0.40);
  }
}

// Energy of the left track above `f_cpm` against all of it, by a direct DFT (no window: the tracks are
// generated periodic-free, so leakage puts a little energy everywhere; the bound below allows for it).
double FractionAbove(const tsa::TrackProfiles& p, double f_cpm) {
  const int n = static_cast<int>(p.size());
  double mean = 0.0;
  for (double z : p.z_left_m) mean += z / n;
  double above = 0.0, all = 0.0;
  for (int k = 1; k <= n / 2; ++k) {
    std::complex<double> sum = 0.0;
    for (int i = 0; i < n; ++i) sum += (p.z_left_m[i] - mean) * std::polar(1.0, -2.0 * tsa::kPi * k * i / n);
    const double energy = std::norm(sum);
    all += energy;
    if (k / (n * p.ds_m) > f_cpm) above += energy;
  }
  return above / all;
}

TEST_F(DynamicsCommand, GenerateRoadHonoursTheMaximumFrequency) {
  ASSERT_EQ(Run("generate-road --s0 256 --length 100 --ds 0.05 --seed 7 --out " + Path("full.csv")), 0) << Err();
  ASSERT_EQ(Run("generate-road --s0 256 --length 100 --ds 0.05 --seed 7 --max-frequency 1 --out " + Path("cut.csv")), 0)
      << Err();
  const auto full = tsa::ReadProfileCsv(Path("full.csv"));
  const auto cut = tsa::ReadProfileCsv(Path("cut.csv"));
  ASSERT_TRUE(full.status.ok && cut.status.ok);
  const double full_above = FractionAbove(full.profiles, 1.2), cut_above = FractionAbove(cut.profiles, 1.2);
  EXPECT_GT(full_above, 0.01);  // the paper's PSD above 1 cycle/m: a few per cent of the variance
  EXPECT_LT(cut_above, 0.1 * full_above) << full_above << " " << cut_above;
  // Invalid bands are refused with the option's meaning named.
  EXPECT_EQ(Run("generate-road --s0 256 --length 100 --ds 0.05 --seed 7 --max-frequency 0.005 --out " + Path("bad.csv")), 2);
  EXPECT_NE(Err().find("max_frequency_cpm"), std::string::npos) << Err();
}

TEST_F(DynamicsCommand, DecideAcceptsTheCommittedDatabaseOnlyWithTheReferenceVehicle) {
  ASSERT_EQ(Run("generate-road --s0 1024 --length 40 --ds 0.05 --seed 3 --out " + Path("e.csv")), 0) << Err();
  const std::string decide = " --db " + kDatabase + " --profile " + Path("e.csv") + " --mode driving --json";
  ASSERT_EQ(Run("decide --vehicle " + kVehicle + decide), 0) << Err();
  EXPECT_GT(Json()["max_speed_mps"].as<double>(), 0.0);
  // The same vehicle with its pivots at the symmetric layout x = 1.10, 0, -1.10 m (which does not rest
  // level): another vehicle for the database, refused.
  std::string old_text = CommandTest::ReadFile(kVehicle);
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"1.559862,", "1.10,"},
                                 {"0.459862,", "0.00,"}, {"-0.640138,", "-1.10,"}}) {
    for (auto at = old_text.find(from); at != std::string::npos; at = old_text.find(from)) old_text.replace(at, from.size(), to);
  }
  std::ofstream(Path("old_vehicle.yaml")) << old_text;
  EXPECT_EQ(Run("decide --vehicle " + Path("old_vehicle.yaml") + decide), 1) << Out();
  EXPECT_NE(Err().find("another vehicle or changed parameters"), std::string::npos) << Err();
}

}  // namespace
