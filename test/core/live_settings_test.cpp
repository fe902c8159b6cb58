// Live settings (dynamic_reconfigure's): every change validated as the start-up parameters are, an invalid
// one refused whole with the reason and nothing changed.
#include "terrain_speed_arbiter/core/live_settings.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "terrain_speed_arbiter/core/common/units.h"

namespace tsa {
namespace {

LiveConfiguration Reference() {
  LiveConfiguration current;
  const OperationModesResult modes = LoadOperationModes(std::string(TSA_SOURCE_DIR) + "/config/modes_nrmm_example.yaml");
  EXPECT_TRUE(modes.status.ok) << modes.status.reason;
  current.modes = modes.modes;
  current.active_mode = "driving";
  return current;
}

TEST(LiveSettings, TheCurrentSettingsReadBackChangeNothing) {
  const LiveConfiguration current = Reference();
  const LiveSettings settings = CurrentSettings(current);
  EXPECT_EQ(settings.active_mode, "driving");
  EXPECT_NE(settings.mode_limits.find("driving: {limits: {a_max_mps2: 13.72931}, speed_cap_mps: 6}"), std::string::npos)
      << settings.mode_limits;
  const LiveChange change = ApplyLiveSettings(current, settings);
  ASSERT_TRUE(change.status.ok) << change.status.reason;
  EXPECT_FALSE(change.arbiter_changed);
  for (std::size_t m = 0; m < current.modes.size(); ++m) {
    EXPECT_EQ(ModeLimits(change.next.modes[m]), ModeLimits(current.modes[m])) << current.modes[m].name;
    EXPECT_EQ(change.next.modes[m].accel_limit_mps2, current.modes[m].accel_limit_mps2);
  }
}

TEST(LiveSettings, EachSettingChangesWhatItNames) {
  const LiveConfiguration current = Reference();
  LiveSettings settings = CurrentSettings(current);
  settings.active_mode = "patrol";
  settings.mode_limits = "{driving: {accel_limit_g: 1.2}, nrmm_ride: {limits: {absorbed_power_w: 5}, speed_cap_mps: 7}}";
  settings.preview_length_m = 40.0;
  settings.verification = true;
  settings.time_budget_s = 0.1;
  settings.fallback_speed_mps = 0.5;
  settings.unknown_terrain_speed_mps = 0.8;
  settings.hold_time_s = 2.0;
  settings.rise_rate_mps2 = 0.5;
  const LiveChange change = ApplyLiveSettings(current, settings);
  ASSERT_TRUE(change.status.ok) << change.status.reason;
  EXPECT_TRUE(change.arbiter_changed);
  const LiveConfiguration& next = change.next;
  EXPECT_EQ(next.active_mode, "patrol");
  const OperationMode& driving = *FindMode(next.modes, "driving");
  EXPECT_DOUBLE_EQ(driving.accel_limit_mps2, 1.2 * kStandardGravity_mps2);
  EXPECT_DOUBLE_EQ(ModeLimits(driving).front().limit, 1.2 * kStandardGravity_mps2);
  const OperationMode& nrmm = *FindMode(next.modes, "nrmm_ride");
  EXPECT_EQ(ModeLimits(nrmm)[1].criterion, RideCriterion::kAbsorbedPower);
  EXPECT_EQ(ModeLimits(nrmm)[1].limit, 5.0);
  EXPECT_EQ(ModeLimits(nrmm)[0].limit, 24.5);  // untouched
  EXPECT_EQ(nrmm.speed_cap_mps, 7.0);
  EXPECT_EQ(next.options.tracks.preview_length_m, 40.0);
  EXPECT_TRUE(next.options.decision.verify);
  EXPECT_EQ(next.options.decision.decision_budget_s, 0.1);
  EXPECT_EQ(next.options.fail_safe.fallback_speed_mps, 0.5);
  EXPECT_EQ(next.options.decision.unknown_terrain_speed_mps, 0.8);
  EXPECT_EQ(next.options.fail_safe.governor.hold_time_s, 2.0);
  EXPECT_EQ(next.options.fail_safe.governor.rise_rate_mps2, 0.5);
  // The fail-safe settings alone leave the arbiter as it is.
  LiveSettings timing = CurrentSettings(current);
  timing.hold_time_s = 0.0;
  timing.fallback_speed_mps = 1.0;
  const LiveChange light = ApplyLiveSettings(current, timing);
  ASSERT_TRUE(light.status.ok);
  EXPECT_FALSE(light.arbiter_changed);
}

TEST(LiveSettings, InvalidChangesAreRefusedWholeWithTheReason) {
  const LiveConfiguration current = Reference();
  struct Case {
    const char* what;
    void (*apply)(LiveSettings*);
    const char* reason;
  };
  const Case cases[] = {
      {"unknown mode", [](LiveSettings* s) { s->active_mode = "cruise"; }, "active_mode: 'cruise' is not one of"},
      {"limit 0", [](LiveSettings* s) { s->mode_limits = "{driving: {accel_limit_g: 0}}"; }, "mode_limits.driving.accel_limit_g: expected a finite value > 0"},
      {"limit NaN", [](LiveSettings* s) { s->mode_limits = "{driving: {accel_limit_g: .nan}}"; }, "expected a finite value > 0"},
      {"no such mode", [](LiveSettings* s) { s->mode_limits = "{cruise: {accel_limit_g: 1}}"; }, "mode_limits.cruise: no such mode"},
      {"a limit added", [](LiveSettings* s) { s->mode_limits = "{patrol: {limits: {absorbed_power_w: 6}}}"; }, "cannot be added"},
      {"unknown field", [](LiveSettings* s) { s->mode_limits = "{patrol: {top_speed: 3}}"; }, "unknown field"},
      {"malformed", [](LiveSettings* s) { s->mode_limits = "{patrol: {"; }, "mode_limits: malformed YAML"},
      {"preview 0", [](LiveSettings* s) { s->preview_length_m = 0.0; }, "preview_length: expected a finite value > 0"},
      {"budget NaN", [](LiveSettings* s) { s->time_budget_s = std::nan(""); }, "time_budget: expected a finite value > 0"},
      {"fallback -1", [](LiveSettings* s) { s->fallback_speed_mps = -1.0; }, "fallback_speed: expected a finite value >= 0"},
      {"unknown speed inf", [](LiveSettings* s) { s->unknown_terrain_speed_mps = HUGE_VAL; }, "unknown_terrain_speed"},
      {"hold NaN", [](LiveSettings* s) { s->hold_time_s = std::nan(""); }, "hold_time"},
      {"rise 0", [](LiveSettings* s) { s->rise_rate_mps2 = 0.0; }, "rise_rate"},
  };
  for (const Case& c : cases) {
    LiveSettings settings = CurrentSettings(current);
    settings.hold_time_s = 3.0;  // a valid change beside the invalid one: refused with it
    c.apply(&settings);
    const LiveChange change = ApplyLiveSettings(current, settings);
    EXPECT_FALSE(change.status.ok) << c.what;
    EXPECT_NE(change.status.reason.find(c.reason), std::string::npos) << c.what << ": " << change.status.reason;
  }
}

}  // namespace
}  // namespace tsa
