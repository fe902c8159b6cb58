// Live tuning (dynamic_reconfigure) of the running node (test/ros/live_tuning.test): each setting changed
// through ~set_parameters and its effect seen in speed_limits; nothing published between a change and the
// first decision made with it is above what stood (the node usually decides within the same period; the hold
// itself is FailSafeSupervisor's, tested in the core); invalid values are refused whole, the settings in
// force read back with the reason, in the response and in diagnostics.
#include "rostest_support.h"

#include <diagnostic_msgs/DiagnosticArray.h>
#include <dynamic_reconfigure/Reconfigure.h>

namespace {

using terrain_speed_arbiter::SpeedLimits;
using tsa_test::IsOk;
using tsa_test::ModeLimit;

tsa_test::Recorder* node = nullptr;
tsa_test::Feeder* feeder = nullptr;
std::mutex diagnostics_mutex;
std::string live_tuning_diagnostic;

constexpr double kG = 9.80665;

const terrain_speed_arbiter::SpeedLimit* Limit(const SpeedLimits& m, const std::string& mode) {
  for (const auto& limit : m.limits) {
    if (limit.mode == mode) return &limit;
  }
  return nullptr;
}

// One change through ~set_parameters; the config read back in `read_back`.
struct Change {
  std::vector<std::pair<std::string, double>> doubles;
  std::vector<std::pair<std::string, bool>> bools;
  std::vector<std::pair<std::string, std::string>> strings;
};
bool Reconfigure(const Change& change, dynamic_reconfigure::Config* read_back) {
  dynamic_reconfigure::Reconfigure srv;
  for (const auto& [name, value] : change.doubles) {
    dynamic_reconfigure::DoubleParameter p;
    p.name = name;
    p.value = value;
    srv.request.config.doubles.push_back(p);
  }
  for (const auto& [name, value] : change.bools) {
    dynamic_reconfigure::BoolParameter p;
    p.name = name;
    p.value = value;
    srv.request.config.bools.push_back(p);
  }
  for (const auto& [name, value] : change.strings) {
    dynamic_reconfigure::StrParameter p;
    p.name = name;
    p.value = value;
    srv.request.config.strs.push_back(p);
  }
  if (!ros::service::call("/speed_arbiter/set_parameters", srv)) return false;
  *read_back = srv.response.config;
  return true;
}
std::string String(const dynamic_reconfigure::Config& config, const std::string& name) {
  for (const auto& p : config.strs) {
    if (p.name == name) return p.value;
  }
  return "<absent>";
}
double Double(const dynamic_reconfigure::Config& config, const std::string& name) {
  for (const auto& p : config.doubles) {
    if (p.name == name) return p.value;
  }
  return NAN;
}

// A decided (not fail-safe) message in which `condition` holds, within 15 s.
bool Decided(const std::function<bool(const SpeedLimits&)>& condition, SpeedLimits* m) {
  return node->WaitFor([&](const SpeedLimits& x) { return IsOk(x) && condition(x); }, 15.0, m);
}

TEST(LiveTuning, AModesLimitChangesItsSpeedAndNothingRisesBeforeItsDecision) {
  ASSERT_TRUE(ros::service::waitForService("/speed_arbiter/set_parameters", ros::Duration(15.0)));
  const grid_map_msgs::GridMap rough = tsa_test::MakeGridMap(tsa_test::Terrain(1024.0, 83));  // class D/E
  feeder->SetGridMapOverride(&rough);
  SpeedLimits before;
  ASSERT_TRUE(Decided([](const SpeedLimits& x) { return x.active_mode == "driving" && x.road.roughness > 500.0; }, &before));
  const double driving = ModeLimit(before, "driving");
  dynamic_reconfigure::Config read_back;
  // Lower driving's limit to 0.3 g, raise its cap to 9 m/s: its decided speed falls.
  ASSERT_TRUE(Reconfigure({{}, {}, {{"mode_limits", "{driving: {accel_limit_g: 0.3, speed_cap_mps: 9}}"}}}, &read_back));
  EXPECT_EQ(String(read_back, "last_refusal"), "");
  EXPECT_NE(String(read_back, "mode_limits").find("driving: {limits: {a_max_mps2: 2.941995}, speed_cap_mps: 9}"), std::string::npos)
      << String(read_back, "mode_limits");
  SpeedLimits lowered;
  ASSERT_TRUE(Decided([](const SpeedLimits& x) { return std::abs(Limit(x, "driving")->accel_limit - 0.3 * kG) < 1e-6; }, &lowered));
  EXPECT_LT(ModeLimit(lowered, "driving"), driving - 0.2);
  // Raise it to 2.5 g: until a decision made with it, nothing commanded exceeds what stood.
  SpeedLimits settled;
  ASSERT_TRUE(Decided([&](const SpeedLimits& x) { return x.commanded_speed == ModeLimit(x, "driving"); }, &settled));
  const double standing = settled.commanded_speed;
  const double t0 = ros::WallTime::now().toSec();
  ASSERT_TRUE(Reconfigure({{}, {}, {{"mode_limits", "{driving: {accel_limit_g: 2.5}}"}}}, &read_back));
  SpeedLimits raised;
  ASSERT_TRUE(Decided([](const SpeedLimits& x) { return std::abs(Limit(x, "driving")->accel_limit - 2.5 * kG) < 1e-6; }, &raised));
  int before_decision = 0;
  for (const auto& r : node->Since(t0)) {
    if (std::abs(Limit(r.msg, "driving")->accel_limit - 2.5 * kG) < 1e-6) break;
    ++before_decision;
    EXPECT_LE(r.msg.commanded_speed, standing + 1e-9) << "raised before a decision made with the change";
  }
  std::cout << "driving 1.4 g (cap 6 m/s): " << driving << " m/s, 0.3 g (cap 9 m/s): " << ModeLimit(lowered, "driving") << " m/s, 2.5 g: "
            << ModeLimit(raised, "driving") << " m/s; " << before_decision << " messages before the decision\n";
  EXPECT_GT(ModeLimit(raised, "driving"), ModeLimit(lowered, "driving"));
  feeder->SetGridMapOverride(nullptr);
}

TEST(LiveTuning, TheActiveModePreviewAndVerificationChange) {
  dynamic_reconfigure::Config read_back;
  ASSERT_TRUE(Reconfigure({{{"preview_length", 20.0}}, {{"verification", true}}, {{"active_mode", "patrol"}}}, &read_back));
  EXPECT_EQ(String(read_back, "active_mode"), "patrol");
  SpeedLimits m;
  ASSERT_TRUE(Decided(
      [](const SpeedLimits& x) {
        return x.active_mode == "patrol" && x.road.preview_length < 25.0 && Limit(x, "patrol")->verified;
      },
      &m))
      << "no decision in patrol, with a 20 m preview, verified";
  EXPECT_NEAR(m.commanded_speed, ModeLimit(m, "patrol"), 1e-9);
  // A budget too small for any simulation: the decisions stand unverified, on the database with its margin.
  ASSERT_TRUE(Reconfigure({{{"time_budget", 1e-6}}, {}, {}}, &read_back));
  ASSERT_TRUE(Decided([](const SpeedLimits& x) { return !Limit(x, "patrol")->verified; }, &m)) << "verified within 1 us";
  ASSERT_TRUE(Reconfigure({{{"time_budget", 5.0}}, {}, {}}, &read_back));
  ASSERT_TRUE(Decided([](const SpeedLimits& x) { return Limit(x, "patrol")->verified; }, &m));
  ASSERT_TRUE(Reconfigure({{{"preview_length", 30.0}}, {{"verification", false}}, {{"active_mode", "driving"}}}, &read_back));
  ASSERT_TRUE(Decided([](const SpeedLimits& x) { return x.active_mode == "driving" && x.road.preview_length > 29.0; }, &m));
}

TEST(LiveTuning, TheUnknownTerrainSpeedChanges) {
  // A map with 2 m unknown across both tracks 15 m ahead: its windows get the unknown-terrain speed.
  grid_map_msgs::GridMap holed = tsa_test::MakeGridMap(tsa_test::Terrain(256.0, 82));
  const int rows = static_cast<int>(holed.data[0].layout.dim[1].size), cols = static_cast<int>(holed.data[0].layout.dim[0].size);
  for (int r = 0; r < rows; ++r) {
    const double x = tsa_test::kMaxX - (r + 0.5) * tsa_test::kResolution;
    if (x < 15.0 || x > 17.0) continue;
    for (int c = 0; c < cols; ++c) holed.data[0].data[c * rows + r] = std::nanf("");
  }
  feeder->SetGridMapOverride(&holed);
  for (const double speed : {0.7, 0.4}) {
    dynamic_reconfigure::Config read_back;
    ASSERT_TRUE(Reconfigure({{{"unknown_terrain_speed", speed}}, {}, {}}, &read_back));
    EXPECT_EQ(Double(read_back, "unknown_terrain_speed"), speed);
    SpeedLimits m;
    ASSERT_TRUE(Decided(
        [speed](const SpeedLimits& x) {
          for (std::size_t i = 0; i < x.profile_s.size(); ++i) {
            if (x.profile_s[i] > 15.0 && x.profile_s[i] < 16.0 && std::abs(x.profile_speed[i] - speed) < 1e-6) return true;
          }
          return false;
        },
        &m))
        << "the profile over the unknown ground is not at " << speed << " m/s";
  }
  feeder->SetGridMapOverride(nullptr);
}

TEST(LiveTuning, TheFallbackHoldAndRiseChange) {
  dynamic_reconfigure::Config read_back;
  ASSERT_TRUE(Reconfigure({{{"fallback_speed", 0.3}, {"hold_time", 0.0}, {"rise_rate", 0.5}}, {}, {}}, &read_back));
  // Fail-safe (the map stops): the new fallback speed.
  feeder->publish_map = false;
  SpeedLimits failsafe;
  ASSERT_TRUE(node->WaitFor([](const SpeedLimits& x) { return tsa_test::IsFailsafe(x); }, 10.0, &failsafe));
  EXPECT_DOUBLE_EQ(failsafe.commanded_speed, 0.3);
  // Back: the limit rises at 0.5 m/s per s.
  const double t0 = ros::WallTime::now().toSec();
  feeder->publish_map = true;
  SpeedLimits recovered;
  ASSERT_TRUE(Decided([](const SpeedLimits& x) { return x.commanded_speed > 1.0; }, &recovered));
  const double rise_s = ros::WallTime::now().toSec() - t0;
  std::cout << "from the 0.3 m/s fallback to 1 m/s in " << rise_s << " s at 0.5 m/s per s\n";
  EXPECT_GT(rise_s, (1.0 - 0.3) / 0.5 - 0.3);
  // A hold time of 1 s: after the next fall the limit stays down at least that long.
  ASSERT_TRUE(Reconfigure({{{"hold_time", 1.0}, {"rise_rate", 100.0}}, {}, {}}, &read_back));
  feeder->publish_map = false;
  ASSERT_TRUE(node->WaitFor([](const SpeedLimits& x) { return tsa_test::IsFailsafe(x); }, 10.0, &failsafe));
  const double fell = ros::WallTime::now().toSec();
  feeder->publish_map = true;
  ASSERT_TRUE(Decided([](const SpeedLimits& x) { return x.commanded_speed > 1.0; }, &recovered));
  const double held_s = ros::WallTime::now().toSec() - fell;
  std::cout << "held " << held_s << " s after the fall with hold_time 1 s\n";
  EXPECT_GT(held_s, 0.9);
  ASSERT_TRUE(Reconfigure({{{"fallback_speed", 0.5}, {"hold_time", 0.0}, {"rise_rate", 100.0}}, {}, {}}, &read_back));
}

TEST(LiveTuning, InvalidValuesAreRefusedWithTheReasonAndTheOldKept) {
  struct Bad {
    Change change;
    const char* reason;
  };
  const Bad cases[] = {
      {{{}, {}, {{"active_mode", "cruise"}}}, "active_mode: 'cruise' is not one of"},
      {{{}, {}, {{"mode_limits", "{driving: {accel_limit_g: 0}}"}}}, "mode_limits.driving.accel_limit_g: expected a finite value > 0"},
      {{{}, {}, {{"mode_limits", "{warp: {accel_limit_g: 1}}"}}}, "mode_limits.warp: no such mode"},
      {{{{"preview_length", -5.0}}, {}, {}}, "preview_length: expected a finite value > 0"},
      {{{{"time_budget", std::nan("")}}, {}, {}}, "time_budget"},
      {{{{"rise_rate", 0.0}, {"hold_time", 2.0}}, {}, {}}, "rise_rate"},
      {{{{"fallback_speed", -1.0}}, {}, {}}, "fallback_speed"},
  };
  dynamic_reconfigure::Config read_back;
  for (const Bad& bad : cases) {
    ASSERT_TRUE(Reconfigure(bad.change, &read_back));
    EXPECT_NE(String(read_back, "last_refusal").find(bad.reason), std::string::npos) << String(read_back, "last_refusal");
    EXPECT_EQ(String(read_back, "active_mode"), "driving");
    EXPECT_EQ(Double(read_back, "preview_length"), 30.0);
    EXPECT_EQ(Double(read_back, "hold_time"), 0.0);  // the valid part of a refused change is refused too
    EXPECT_EQ(Double(read_back, "rise_rate"), 100.0);
  }
  // The reason in diagnostics, and the limits as they stood.
  ros::WallDuration(1.5).sleep();
  {
    std::lock_guard<std::mutex> lock(diagnostics_mutex);
    EXPECT_NE(live_tuning_diagnostic.find("last change refused: fallback_speed"), std::string::npos) << live_tuning_diagnostic;
  }
  SpeedLimits m;
  ASSERT_TRUE(Decided([](const SpeedLimits& x) { return x.active_mode == "driving"; }, &m));
  EXPECT_NEAR(Limit(m, "driving")->accel_limit, 2.5 * kG, 1e-6);
}

}  // namespace

int main(int argc, char** argv) {
  return tsa_test::RostestMain(argc, argv, "live_tuning_rostest", [](ros::NodeHandle& nh) {
    tsa_test::Terrain terrain(256.0, 82);
    tsa_test::Feeder map_feeder(nh);
    map_feeder.AddGridMap("/elevation_map", tsa_test::MakeGridMap(terrain));
    tsa_test::Recorder recorder(nh, "");
    ros::Subscriber diagnostics = tsa_test::Subscribe<diagnostic_msgs::DiagnosticArray>(
        nh, "/diagnostics", 10, [](const diagnostic_msgs::DiagnosticArray::ConstPtr& msg) {
          for (const auto& status : msg->status) {
            for (const auto& kv : status.values) {
              if (kv.key == "live tuning") {
                std::lock_guard<std::mutex> lock(diagnostics_mutex);
                live_tuning_diagnostic = kv.value;
              }
            }
          }
        });
    node = &recorder;
    feeder = &map_feeder;
    map_feeder.Start();
    return RUN_ALL_TESTS();
  });
}
