#include "terrain_speed_arbiter/core/decision/operation_modes.h"

#include <gtest/gtest.h>

namespace tsa {
namespace {

TEST(OperationModes, ShippedFileHoldsThePapersTable3) {
  const auto result = LoadOperationModes(std::string(TSA_SOURCE_DIR) + "/config/modes.yaml");
  ASSERT_TRUE(result.status.ok) << result.status.reason;
  ASSERT_EQ(result.modes.size(), 4u);
  const struct {
    const char* name;
    double limit_g;
    double cap_mps;
  } expected[] = {{"patrol", 0.8, 3.0}, {"driving", 1.4, 6.0}, {"attack", 2.0, 9.0}, {"retreat", 2.5, 9.0}};
  for (const auto& e : expected) {
    const OperationMode* mode = FindMode(result.modes, e.name);
    ASSERT_NE(mode, nullptr) << e.name;
    EXPECT_NEAR(mode->accel_limit_mps2, e.limit_g * 9.80665, 1e-12);
    EXPECT_DOUBLE_EQ(mode->speed_cap_mps, e.cap_mps);
  }
  EXPECT_EQ(ModeNames(result.modes), "patrol, driving, attack, retreat");
}

TEST(OperationModes, AddingAModeNeedsOnlyData) {
  const auto result = ParseOperationModes(
      "modes:\n  - {name: convoy, accel_limit_g: 1.0, speed_cap_mps: 5}\n  - {name: patrol, accel_limit_g: 0.8, speed_cap_mps: 3}\n");
  ASSERT_TRUE(result.status.ok) << result.status.reason;
  ASSERT_NE(FindMode(result.modes, "convoy"), nullptr);
  EXPECT_EQ(FindMode(result.modes, "attack"), nullptr);
}

TEST(OperationModes, MalformedFilesFailWithTheField) {
  const std::pair<const char*, const char*> cases[] = {
      {"", "expected a map with a list 'modes'"},
      {"modes: []", "at least one mode"},
      {"modes: [{name: a, accel_limit_g: 1}]", "speed_cap_mps: missing"},
      {"modes: [{name: a, accel_limit_g: -1, speed_cap_mps: 3}]", "accel_limit_g: expected a finite value > 0"},
      {"modes: [{name: a, accel_limit_g: .nan, speed_cap_mps: 3}]", "accel_limit_g"},
      {"modes: [{name: a, accel_limit_g: 1, speed_cap_mps: 0}]", "speed_cap_mps: expected"},
      {"modes: [{name: a, accel_limit_g: one, speed_cap_mps: 3}]", "malformed"},
      {"modes: [{name: a, accel_limit_g: 1, speed_cap_mps: 3}, {name: a, accel_limit_g: 2, speed_cap_mps: 3}]", "defined twice"},
      {"modes: [{name: '', accel_limit_g: 1, speed_cap_mps: 3}]", "non-empty"},
      {"modes: [3]", "expected a map"},
      {"modes: [{name: a, accel_limit_g: [1], speed_cap_mps: 3}]", "accel_limit_g: missing"},
      // Found by fuzz/operation_modes_fuzz.cpp (corpus fuzz/corpus/operation_modes/finding-huge-accel-limit): finite
      // in g, infinite in m/s^2, it was accepted as a limit no acceleration exceeds.
      {"modes: [{name: a, accel_limit_g: 1e308, speed_cap_mps: 3}]", "accel_limit_g: expected a value whose m/s^2 is finite, got 1e+308"},
  };
  for (const auto& c : cases) {
    const auto result = ParseOperationModes(c.first);
    EXPECT_FALSE(result.status.ok) << c.first;
    EXPECT_TRUE(result.modes.empty());
    EXPECT_NE(result.status.reason.find(c.second), std::string::npos) << c.first << " -> " << result.status.reason;
  }
  EXPECT_FALSE(LoadOperationModes("/nonexistent/modes.yaml").status.ok);
}

}  // namespace
}  // namespace tsa
