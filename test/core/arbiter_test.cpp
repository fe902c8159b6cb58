// The core Arbiter: loading (every failure a status naming the file), the track width from the vehicle,
// one decision from a height grid, a path and the vehicle's position, and budgets on the modelled clock
// that decide the same however busy the machine is. The cmd_vel clamp's policy.
#include "terrain_speed_arbiter/core/arbiter.h"

#include <gtest/gtest.h>

#include <limits>

#include <atomic>
#include <cmath>
#include <thread>

#include "terrain_speed_arbiter/core/decision/twist_clamp.h"
#include "terrain_speed_arbiter/core/roughness/road_generator.h"

namespace tsa {
namespace {

const std::string kConfig = std::string(TSA_SOURCE_DIR) + "/config/";

ArbiterFiles ReferenceFiles() {
  ArbiterFiles files;
  files.vehicle_file = kConfig + "vehicle_666.yaml";
  files.database_file = kConfig + "accel_db_vehicle_666.yaml";
  files.modes_file = kConfig + "modes.yaml";
  return files;
}

// A class D random road laid along y = 0 from x = 0 to 60 m (both tracks at y = +-0.8 m), with a 0.2 m
// bump across the road at x = 25 m; 0.05 m cells.
HeightGrid RoadGrid() {
  RoadGeneratorOptions options;
  options.length_m = 62.0;
  options.ds_m = 0.05;
  const TrackProfiles road = GenerateRandomRoad(RoadPsdModel::Paper(256.0), options, 7);
  HeightGrid grid("map", -1.0, -3.0, 0.05, static_cast<int>(road.size()), 120);
  for (int iy = 0; iy < grid.size_y(); ++iy) {
    const double y = grid.CellCenterY(iy);
    const double w = std::clamp((y + 0.8) / 1.6, 0.0, 1.0);  // right track at -0.8 m, left at +0.8 m
    for (int ix = 0; ix < grid.size_x(); ++ix) {
      const double x = grid.CellCenterX(ix);
      const double bump = std::abs(x - 25.0) < 0.5 ? 0.1 * (1.0 + std::cos(3.14159265358979323846 * (x - 25.0) / 0.5)) : 0.0;
      const double z = w * road.z_left_m[static_cast<std::size_t>(ix)] + (1.0 - w) * road.z_right_m[static_cast<std::size_t>(ix)];
      grid.set_height(ix, iy, static_cast<float>(z + bump));
    }
  }
  return grid;
}

std::vector<Eigen::Vector2d> StraightPath() {
  std::vector<Eigen::Vector2d> path;
  for (double x = 0.0; x <= 55.0; x += 0.5) path.emplace_back(x, 0.0);
  return path;
}

TEST(Arbiter, LoadsTheReferenceFilesWithTheVehiclesTrackWidth) {
  const ArbiterLoadResult loaded = Arbiter::Load(ReferenceFiles(), ArbiterOptions{});
  ASSERT_TRUE(loaded.status.ok) << loaded.status.reason;
  ASSERT_TRUE(loaded.database.ok) << loaded.database.reason;
  ASSERT_TRUE(loaded.arbiter);
  EXPECT_NEAR(loaded.arbiter->track_width_m(), 1.6, 1e-12);  // the pivots at y = +-0.8 m
  EXPECT_EQ(loaded.arbiter->options().decision.features.track_width_m, loaded.arbiter->track_width_m());
  EXPECT_EQ(loaded.arbiter->modes().size(), 4u);
  for (const std::string& warning : loaded.warnings) EXPECT_EQ(warning.find("track width"), std::string::npos) << warning;
}

TEST(Arbiter, AnOverriddenTrackWidthIsUsedAndWarnedAbout) {
  ArbiterOptions options;
  options.track_width_m = 1.5;
  const ArbiterLoadResult loaded = Arbiter::Load(ReferenceFiles(), options);
  ASSERT_TRUE(loaded.status.ok && loaded.database.ok) << loaded.status.reason << loaded.database.reason;
  EXPECT_EQ(loaded.arbiter->track_width_m(), 1.5);
  EXPECT_EQ(loaded.arbiter->options().tracks.track_width_m, 1.5);
  bool warned = false;
  for (const std::string& warning : loaded.warnings) warned = warned || warning.find("track width 1.5 m overrides") != std::string::npos;
  EXPECT_TRUE(warned);
  options.track_width_m = 1.6004;  // within a millimetre: the vehicle's, no warning
  for (const std::string& warning : Arbiter::Load(ReferenceFiles(), options).warnings) {
    EXPECT_EQ(warning.find("track width"), std::string::npos) << warning;
  }
}

TEST(Arbiter, EveryLoadFailureIsAStatusNamingItsSource) {
  ArbiterOptions bad;
  bad.tracks.preview_length_m = 0.0;
  ArbiterLoadResult loaded = Arbiter::Load(ReferenceFiles(), bad);
  EXPECT_FALSE(loaded.status.ok);
  EXPECT_NE(loaded.status.reason.find("options: tracks: "), std::string::npos) << loaded.status.reason;
  bad = ArbiterOptions{};
  bad.track_width_m = std::nan("");
  EXPECT_FALSE(Arbiter::Load(ReferenceFiles(), bad).status.ok);

  ArbiterFiles files = ReferenceFiles();
  files.vehicle_file = "/nonexistent/vehicle.yaml";
  loaded = Arbiter::Load(files, ArbiterOptions{});
  EXPECT_FALSE(loaded.status.ok);
  EXPECT_EQ(loaded.status.reason.rfind("vehicle_file: ", 0), 0u) << loaded.status.reason;
  EXPECT_FALSE(loaded.arbiter);

  files = ReferenceFiles();
  files.modes_file = "/nonexistent/modes.yaml";
  loaded = Arbiter::Load(files, ArbiterOptions{});
  EXPECT_EQ(loaded.status.reason.rfind("modes_file: ", 0), 0u) << loaded.status.reason;

  // An unusable database is not fatal to the status (the node runs at its fallback), but gives no arbiter.
  files = ReferenceFiles();
  files.database_file = "/nonexistent/db.yaml";
  loaded = Arbiter::Load(files, ArbiterOptions{});
  EXPECT_TRUE(loaded.status.ok) << loaded.status.reason;
  EXPECT_FALSE(loaded.database.ok);
  EXPECT_FALSE(loaded.arbiter);
  EXPECT_EQ(loaded.modes.size(), 4u);
}

TEST(Arbiter, DecidesEveryModeFromAGridAPathAndTheVehiclePosition) {
  const ArbiterLoadResult loaded = Arbiter::Load(ReferenceFiles(), ArbiterOptions{});
  ASSERT_TRUE(loaded.arbiter) << loaded.status.reason << loaded.database.reason;
  const Arbiter& arbiter = *loaded.arbiter;
  const HeightGrid grid = RoadGrid();
  DecisionWorkspace workspace(DecisionClock::Modelled());
  const ArbiterDecision decision = arbiter.Decide(grid, StraightPath(), Eigen::Vector2d(5.0, 0.0), &workspace);
  ASSERT_TRUE(decision.status.ok) << decision.status.reason;
  // The default preview ahead, and the ground under the vehicle back to its rear wheels.
  EXPECT_NEAR(decision.tracks.profiles.behind_vehicle_m, arbiter.options().tracks.behind_vehicle_m, 0.05);
  EXPECT_NEAR(decision.tracks.profiles.length_m(), 30.0 + decision.tracks.profiles.behind_vehicle_m, 0.1);
  ASSERT_EQ(decision.decisions.modes.size(), arbiter.modes().size());
  EXPECT_TRUE(decision.decisions.road.status.ok) << decision.decisions.road.status.reason;
  for (std::size_t m = 0; m < decision.decisions.modes.size(); ++m) {
    const ModeDecision& mode = decision.decisions.modes[m];
    EXPECT_EQ(mode.mode, arbiter.modes()[m].name);
    EXPECT_TRUE(mode.status.ok);
    EXPECT_GE(mode.max_speed_mps, 0.0);
    EXPECT_LE(mode.max_speed_mps, mode.speed_cap_mps);
  }
  // The bump at x = 25 m is in the preview: simulated, not looked up.
  EXPECT_GE(decision.decisions.road.max_step_height_m, 0.15);
  // The same as deciding the extracted profiles.
  DecisionWorkspace other(DecisionClock::Modelled());
  const SpeedDecisions same = arbiter.DecideProfiles(decision.tracks.profiles, &other);
  for (std::size_t m = 0; m < same.modes.size(); ++m) {
    EXPECT_EQ(same.modes[m].max_speed_mps, decision.decisions.modes[m].max_speed_mps) << same.modes[m].mode;
  }
  // The corridor holds every track sample.
  const TrackCorridorResult corridor = arbiter.Corridor(StraightPath(), Eigen::Vector2d(5.0, 0.0));
  ASSERT_TRUE(corridor.status.ok);
  for (const Eigen::Vector2d& p : decision.tracks.left_xy_m) {
    EXPECT_TRUE(p.x() >= corridor.bounds.min_x_m && p.x() <= corridor.bounds.max_x_m && p.y() <= corridor.bounds.max_y_m);
  }
}

// As the vehicle moves along the path over the same map, the bump's runs are reused; a change of one map
// cell under the bump's stretch (on the left track) is simulated anew, never answered from the cache.
TEST(Arbiter, MovingOverTheSameMapReusesTheRunsAndOneChangedCellIsSimulatedAnew) {
  ArbiterOptions options;
  options.decision.decision_budget_s = 1000.0;  // every run in the first decision
  const ArbiterLoadResult loaded = Arbiter::Load(ReferenceFiles(), options);
  ASSERT_TRUE(loaded.arbiter) << loaded.status.reason << loaded.database.reason;
  const Arbiter& arbiter = *loaded.arbiter;
  HeightGrid grid = RoadGrid();
  DecisionWorkspace workspace(DecisionClock::Modelled());
  const ArbiterDecision first = arbiter.Decide(grid, StraightPath(), Eigen::Vector2d(5.0, 0.0), &workspace);
  ASSERT_TRUE(first.status.ok) << first.status.reason;
  ASSERT_FALSE(first.decisions.road.discrete_stretches.empty());
  EXPECT_GT(first.decisions.simulations.runs, 0);
  const ArbiterDecision moved = arbiter.Decide(grid, StraightPath(), Eigen::Vector2d(5.37, 0.02), &workspace);
  ASSERT_TRUE(moved.status.ok) << moved.status.reason;
  EXPECT_GT(moved.decisions.simulations.reused, 0);
  EXPECT_EQ(moved.decisions.simulations.runs, 0);
  int ix = 0, iy = 0;
  ASSERT_TRUE(grid.CellAt(25.0, 0.8, &ix, &iy));
  grid.set_height(ix, iy, grid.heights_m()[static_cast<std::size_t>(iy * grid.size_x() + ix)] + 0.01f);
  const ArbiterDecision changed = arbiter.Decide(grid, StraightPath(), Eigen::Vector2d(5.37, 0.02), &workspace);
  ASSERT_TRUE(changed.status.ok) << changed.status.reason;
  EXPECT_GT(changed.decisions.simulations.runs, 0);
}

// The road carries the tracks' count of samples that used hole-filled cells (RoadAssessment.msg).
TEST(Arbiter, TheRoadCountsTheSamplesThatUsedFilledCells) {
  const ArbiterLoadResult loaded = Arbiter::Load(ReferenceFiles(), ArbiterOptions{});
  ASSERT_TRUE(loaded.arbiter) << loaded.status.reason << loaded.database.reason;
  HeightGrid grid = RoadGrid();
  DecisionWorkspace workspace(DecisionClock::Modelled());
  const ArbiterDecision whole = loaded.arbiter->Decide(grid, StraightPath(), Eigen::Vector2d(5.0, 0.0), &workspace);
  ASSERT_TRUE(whole.status.ok) << whole.status.reason;
  EXPECT_EQ(whole.decisions.road.hole_filled_samples, 0u);
  // A crack one cell wide across the road at x = 12 m, filled.
  int ix = 0;
  int iy = 0;
  ASSERT_TRUE(grid.CellAt(12.0, 0.0, &ix, &iy));
  for (int row = 0; row < grid.size_y(); ++row) grid.set_height(ix, row, std::numeric_limits<float>::quiet_NaN());
  ASSERT_EQ(FillHoles(&grid, 2), static_cast<std::size_t>(grid.size_y()));
  const ArbiterDecision cracked = loaded.arbiter->Decide(grid, StraightPath(), Eigen::Vector2d(5.0, 0.0), &workspace);
  ASSERT_TRUE(cracked.status.ok) << cracked.status.reason;
  EXPECT_GT(cracked.tracks.hole_filled_samples, 0u);
  EXPECT_EQ(cracked.decisions.road.hole_filled_samples, cracked.tracks.hole_filled_samples);
}

TEST(Arbiter, APathOffTheMapIsAFailedDecisionNotASpeed) {
  const ArbiterLoadResult loaded = Arbiter::Load(ReferenceFiles(), ArbiterOptions{});
  ASSERT_TRUE(loaded.arbiter);
  DecisionWorkspace workspace(DecisionClock::Modelled());
  std::vector<Eigen::Vector2d> far;
  for (double x = 500.0; x <= 560.0; x += 1.0) far.emplace_back(x, 500.0);
  const ArbiterDecision decision = loaded.arbiter->Decide(RoadGrid(), far, Eigen::Vector2d(500.0, 500.0), &workspace);
  EXPECT_FALSE(decision.status.ok);
  EXPECT_EQ(decision.status.reason.rfind("tracks: ", 0), 0u) << decision.status.reason;
  EXPECT_TRUE(decision.decisions.modes.empty());
}

// With the time budget on the modelled clock, a budget that lets only part of the search run decides
// the same on an idle machine and on one whose cores are busy.
TEST(Arbiter, BudgetsOnTheModelledClockDecideTheSameUnderLoad) {
  ArbiterOptions options;
  options.decision.verify = true;
  options.decision.decision_budget_s = 0.05;
  const ArbiterLoadResult loaded = Arbiter::Load(ReferenceFiles(), options);
  ASSERT_TRUE(loaded.arbiter);
  const HeightGrid grid = RoadGrid();
  const auto decide = [&] {
    DecisionWorkspace workspace(DecisionClock::Modelled());
    return loaded.arbiter->Decide(grid, StraightPath(), Eigen::Vector2d(5.0, 0.0), &workspace).decisions;
  };
  const SpeedDecisions idle = decide();
  std::atomic<bool> stop{false};
  std::vector<std::thread> load;
  for (int k = 0; k < 3; ++k) {
    load.emplace_back([&stop] {
      volatile double x = 1.0;
      while (!stop.load()) x = x * 1.0000001 + 1e-9;
    });
  }
  const SpeedDecisions busy = decide();
  stop = true;
  for (std::thread& t : load) t.join();
  int evaluations = 0;
  for (std::size_t m = 0; m < idle.modes.size(); ++m) {
    EXPECT_EQ(idle.modes[m].max_speed_mps, busy.modes[m].max_speed_mps) << idle.modes[m].mode;
    EXPECT_EQ(idle.modes[m].search.evaluations, busy.modes[m].search.evaluations) << idle.modes[m].mode;
    EXPECT_EQ(idle.modes[m].reason, busy.modes[m].reason);
    evaluations += idle.modes[m].search.evaluations;
  }
  EXPECT_GT(evaluations, 0) << "the budget let nothing run: the test would not see the clock";
}

TEST(ClampTwist, CapsThePlanarSpeedKeepingTheCurvature) {
  const Twist6 in{3.0, 4.0, 0.5, 0.1, 0.2, 1.0};  // 5 m/s planar
  const Twist6 out = ClampTwist(in, 2.0);
  EXPECT_NEAR(std::hypot(out.linear_x, out.linear_y), 2.0, 1e-12);
  EXPECT_NEAR(out.angular_z / out.linear_x, in.angular_z / in.linear_x, 1e-12);  // same curvature
  EXPECT_NEAR(out.linear_z, 0.2, 1e-12);
  const Twist6 slow = ClampTwist(in, 9.0);  // below the limit: unchanged
  EXPECT_EQ(slow.linear_x, 3.0);
  EXPECT_EQ(slow.angular_z, 1.0);
}

TEST(ClampTwist, ZeroOnAStopANonFiniteLimitOrANonFiniteCommand) {
  const Twist6 spin{0.0, 0.0, 0.0, 0.0, 0.0, 1.5};  // turning on the spot
  EXPECT_EQ(ClampTwist(spin, 0.0).angular_z, 0.0);
  EXPECT_EQ(ClampTwist(spin, 1.0).angular_z, 1.5);
  EXPECT_EQ(ClampTwist(Twist6{1.0, 0.0, 0.0, 0.0, 0.0, 0.5}, std::nan("")).linear_x, 0.0);
  const Twist6 bad{1.0, 0.0, 0.0, 0.0, 0.0, std::nan("")};
  const Twist6 out = ClampTwist(bad, 5.0);
  EXPECT_EQ(out.linear_x, 0.0);
  EXPECT_EQ(out.angular_z, 0.0);  // zero, not NaN
  EXPECT_EQ(ClampTwist(Twist6{1.5e308, 1.5e308, 0.0, 0.0, 0.0, 0.0}, 5.0).linear_x, 0.0);  // hypot overflows
}

TEST(ClampLimit, OnlyACurrentLimitThatIsNotFailsafeIsApplied) {
  EXPECT_EQ(ClampLimitMps(3.0, ArbiterStatus::kOk, 0.1, 0.5), 3.0);
  EXPECT_EQ(ClampLimitMps(3.0, ArbiterStatus::kDegraded, 0.5, 0.5), 3.0);
  EXPECT_EQ(ClampLimitMps(3.0, ArbiterStatus::kFailsafe, 0.1, 0.5), 0.0);
  EXPECT_EQ(ClampLimitMps(3.0, ArbiterStatus::kOk, 0.6, 0.5), 0.0);          // stale
  EXPECT_EQ(ClampLimitMps(3.0, ArbiterStatus::kOk, std::nan(""), 0.5), 0.0);  // never published
  EXPECT_EQ(ClampLimitMps(3.0, ArbiterStatus::kOk, -0.1, 0.5), 0.0);         // from the future
  EXPECT_EQ(ClampLimitMps(std::nan(""), ArbiterStatus::kOk, 0.1, 0.5), 0.0);
}

}  // namespace
}  // namespace tsa
