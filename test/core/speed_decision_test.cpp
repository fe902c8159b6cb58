#include "terrain_speed_arbiter/core/decision/speed_decision.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <utility>

#include "speed_decision_fixtures.h"

namespace tsa {
namespace {

using namespace speed_decision_fixtures;

TEST_F(SpeedDeciderTest, RandomRoadIsDecidedByTheDatabaseWithOrderedModes) {
  SpeedDecider decider = MakeDecider();
  const TrackProfiles preview = RandomRoad(256.0, 30.0, 11);
  const SpeedDecisions decisions = decider.Decide(preview, &ws_);
  ASSERT_TRUE(decisions.road.status.ok) << decisions.road.status.reason;
  EXPECT_GT(decisions.road.s0_micro_m3, 100.0);
  EXPECT_LT(decisions.road.s0_micro_m3, 600.0);
  ASSERT_EQ(decisions.modes.size(), 4u);
  double previous = 0.0;
  for (const ModeDecision& mode : decisions.modes) {
    EXPECT_TRUE(mode.status.ok) << mode.mode;
    EXPECT_EQ(mode.source, LimitSource::kDatabase) << mode.mode << ": " << mode.reason;
    EXPECT_FALSE(mode.verified);
    EXPECT_LE(mode.max_speed_mps, mode.speed_cap_mps + 1e-12);
    EXPECT_LE(mode.predicted_accel_mps2, mode.accel_limit_mps2 + 1e-9) << mode.mode;
    EXPECT_GE(mode.max_speed_mps, previous - 1e-9) << mode.mode;  // patrol <= driving <= attack <= retreat
    previous = mode.max_speed_mps;
  }
}

TEST_F(SpeedDeciderTest, ABumpIsDecidedBySimulationOfTheActualPreview) {
  SpeedDecisionOptions options;
  options.decision_budget_s = 1000.0;  // the logic, not the speed (bench/decision_bench.cpp)
  SpeedDecider decider = MakeDecider(options);
  const TrackProfiles preview = BumpOnFlat();
  const SpeedDecisions decisions = decider.Decide(preview, &ws_);
  ASSERT_TRUE(decisions.road.status.ok) << decisions.road.status.reason;
  EXPECT_NEAR(decisions.road.max_step_height_m, 0.2, 0.03);
  const ModeDecision& attack = decisions.modes[2];
  EXPECT_TRUE(attack.verified) << attack.reason;
  EXPECT_TRUE(attack.search.status.ok) << attack.search.status.reason;
  EXPECT_LE(attack.search.a_max_mps2, attack.accel_limit_mps2);
  EXPECT_GT(attack.search.evaluations, 0);
  // The bump window is simulated; the windows before it may be faster, but the vehicle brakes in time.
  EXPECT_GE(attack.max_speed_mps, attack.search.v_det_mps - 1e-9);
}

// One bump on flat ground: the road around it reads flat (class A or B) and the bump is one stretch,
// simulated once for every mode; the next decision on the same profile reuses every run and decides the
// same, and a change of one sample's height under the stretch is simulated anew.
TEST_F(SpeedDeciderTest, OneBumpIsOneStretchSharedByTheModesAndReusedWhileUnchanged) {
  SpeedDecisionOptions options;
  options.decision_budget_s = 1000.0;  // the logic, not the speed
  SpeedDecider decider = MakeDecider(options);
  TrackProfiles preview = BumpOnFlat();
  const SpeedDecisions first = decider.Decide(preview, &ws_);
  ASSERT_TRUE(first.road.status.ok) << first.road.status.reason;
  EXPECT_TRUE(first.road.road_class == 'A' || first.road.road_class == 'B') << first.road.road_class;
  ASSERT_EQ(first.road.discrete_stretches.size(), 1u);
  const Stretch& stretch = first.road.discrete_stretches.front();
  EXPECT_LE(stretch.begin_m, 12.0);
  EXPECT_GE(stretch.end_m, 13.0);
  EXPECT_EQ(first.simulations.stretches, 1);
  EXPECT_GT(first.simulations.runs, 0);
  EXPECT_EQ(first.simulations.reused, 0);
  // Shared: at most the grid (1..9 m/s and 0.5 m/s) and three refinement rounds of each mode.
  EXPECT_LE(first.simulations.runs, 10 + 3 * static_cast<int>(first.modes.size()));
  for (const ModeDecision& mode : first.modes) {
    EXPECT_TRUE(mode.verified) << mode.mode << ": " << mode.reason;
    EXPECT_FALSE(mode.degraded) << mode.mode << ": " << mode.reason;
  }
  const SpeedDecisions again = decider.Decide(preview, &ws_);
  EXPECT_EQ(again.simulations.runs, 0);
  EXPECT_EQ(again.simulations.reused, first.simulations.runs);
  for (std::size_t m = 0; m < first.modes.size(); ++m) {
    EXPECT_EQ(again.modes[m].max_speed_mps, first.modes[m].max_speed_mps) << first.modes[m].mode;
    EXPECT_EQ(again.modes[m].profile.speed_mps, first.modes[m].profile.speed_mps) << first.modes[m].mode;
  }
  // One sample under the stretch 2 mm higher: a different profile, simulated anew.
  const std::size_t k = static_cast<std::size_t>(std::lround((12.5 - preview.s_start_m) / preview.ds_m));
  preview.z_left_m[k] += 0.002;
  const SpeedDecisions changed = decider.Decide(preview, &ws_);
  EXPECT_GT(changed.simulations.runs, 0);
}

// A decision whose budget leaves a stretch's runs out keeps the stretch's last complete answer while the
// heights under it are those it was simulated on (within 5 mm: a map refreshed by new scans of the same
// ground), and says so; beyond that it is the database with margin, at most the unknown-terrain speed.
TEST_F(SpeedDeciderTest, ABudgetThatLeavesAStretchOutKeepsItsLastAnswerOnTheSameGround) {
  SpeedDecisionOptions options;
  options.decision_budget_s = 1000.0;
  SpeedDecider decider = MakeDecider(options);
  const TrackProfiles preview = BumpOnFlat();
  const SpeedDecisions first = decider.Decide(preview, &ws_);
  ASSERT_EQ(first.road.discrete_stretches.size(), 1u);
  const auto raised = [&preview](double dz_m) {
    TrackProfiles out = preview;
    for (std::size_t k = 0; k < out.size(); ++k) {
      if (out.s_m(k) >= 11.0 && out.s_m(k) <= 14.0) out.z_left_m[k] += dz_m;
    }
    return out;
  };
  const TrackProfiles refreshed = raised(0.001);
  ws_.simulation_cost_s_per_s = 1e6;  // no run fits the budget now
  const SpeedDecisions held = decider.Decide(refreshed, &ws_);
  EXPECT_EQ(held.simulations.runs, 0);
  EXPECT_GT(held.simulations.skipped, 0);
  for (std::size_t m = 0; m < held.modes.size(); ++m) {
    const ModeDecision& mode = held.modes[m];
    EXPECT_TRUE(mode.verified) << mode.mode << ": " << mode.reason;
    EXPECT_FALSE(mode.degraded) << mode.mode << ": " << mode.reason;
    EXPECT_NE(mode.reason.find("held"), std::string::npos) << mode.reason;
    EXPECT_EQ(SpeedAt(mode.profile, 12.5), SpeedAt(first.modes[m].profile, 12.5)) << mode.mode;
  }
  ws_.simulation_cost_s_per_s = 1e6;
  const SpeedDecisions changed = decider.Decide(raised(0.02), &ws_);  // other ground: not held
  EXPECT_EQ(changed.simulations.runs, 0);
  for (const ModeDecision& mode : changed.modes) {
    EXPECT_FALSE(mode.verified) << mode.mode;
    EXPECT_TRUE(mode.degraded) << mode.mode;
    EXPECT_EQ(mode.reason.find("held"), std::string::npos) << mode.reason;
    EXPECT_LE(SpeedAt(mode.profile, 12.5), options.unknown_terrain_speed_mps + 1e-9) << mode.mode;
  }
}

// Random roads are the database's business: on seeded 30 m previews of every class from B to G at most
// 2 % read a discrete feature (the threshold is calibrated at 1 %), while a real obstacle is still caught:
// a 0.25 m bump on a class F road and a 0.12 m step on a class C road.
TEST_F(SpeedDeciderTest, DiscreteFeaturesStandOutOfTheRoadsOwnRoughness) {
  SpeedDecider decider = MakeDecider();
  for (const double s0 : {16.0, 64.0, 256.0, 1024.0, 4096.0, 16384.0}) {
    int flagged = 0;
    const int previews = 200;
    for (int k = 0; k < previews; ++k) {
      const RoadAssessment road = decider.Assess(RandomRoad(s0, 30.0, 7000 + k), &ws_);
      ASSERT_TRUE(road.status.ok) << road.status.reason;
      if (road.max_step_height_m >= decider.DiscreteFeatureHeightM(road)) ++flagged;
    }
    EXPECT_LE(flagged, previews / 50) << "S0 " << s0;
  }
  auto with_obstacle = [](TrackProfiles road, double s_m, double height_m, bool step) {
    for (std::size_t k = 0; k < road.size(); ++k) {
      const double s = road.s_m(k);
      const bool inside = step ? s >= s_m : std::abs(s - s_m) <= 0.25;
      if (inside) {
        road.z_left_m[k] += height_m;
        road.z_right_m[k] += height_m;
      }
    }
    return road;
  };
  const RoadAssessment bump_on_f = decider.Assess(with_obstacle(RandomRoad(4096.0, 30.0, 11), 15.0, 0.25, false), &ws_);
  ASSERT_TRUE(bump_on_f.status.ok);
  EXPECT_GE(bump_on_f.max_step_height_m, decider.DiscreteFeatureHeightM(bump_on_f));
  const RoadAssessment step_on_c = decider.Assess(with_obstacle(RandomRoad(64.0, 30.0, 12), 15.0, 0.12, true), &ws_);
  ASSERT_TRUE(step_on_c.status.ok);
  EXPECT_GE(step_on_c.max_step_height_m, decider.DiscreteFeatureHeightM(step_on_c));
}

// A bump on a road the database already finds too rough for a mode: when its simulation cannot finish,
// the fallback is the database's answer if that is below the unknown-terrain speed, never above it.
TEST_F(SpeedDeciderTest, FailedBumpSimulationNeverGivesMoreThanTheDatabase) {
  SpeedDecisionOptions options;
  options.decision_budget_s = 1e-9;  // no simulation fits
  options.feature_sigma_factor = 0.0;  // any bump of 0.1 m counts (this test is not about the threshold)
  SpeedDecider decider = MakeDecider(options);
  // Rough enough that patrol's database answer is below the unknown-terrain speed, passable (no step or
  // bump above the vehicle's 0.36 m).
  const TrackProfiles rough = RandomRoad(26000.0, 30.0, 21);
  TrackProfiles bumped = rough;
  for (std::size_t k = 0; k < bumped.size(); ++k) {
    if (std::abs(bumped.s_m(k) - 15.0) <= 0.25) {
      bumped.z_left_m[k] += 0.2;
      bumped.z_right_m[k] += 0.2;
    }
  }
  SpeedDecider database_decider = MakeDecider();  // the road alone (the database, simulations below its lowest speed)
  const SpeedDecisions plain = database_decider.Decide(rough, &ws_);
  const SpeedDecisions with_bump = decider.Decide(bumped, &ws_);
  ASSERT_TRUE(with_bump.road.status.ok) << with_bump.road.status.reason;
  ASSERT_TRUE(with_bump.road.impassable.empty()) << with_bump.road.impassable.front().Describe();
  ASSERT_GE(with_bump.road.max_step_height_m, decider.DiscreteFeatureHeightM(with_bump.road));
  const ModeDecision& patrol_plain = plain.modes[0];
  const ModeDecision& patrol = with_bump.modes[0];
  ASSERT_NE(patrol_plain.source, LimitSource::kFallback) << patrol_plain.reason;
  ASSERT_LT(patrol_plain.max_speed_mps, options.unknown_terrain_speed_mps);  // the case this test is about
  EXPECT_FALSE(patrol.verified);
  EXPECT_TRUE(patrol.degraded) << patrol.reason;
  EXPECT_NE(patrol.reason.find("unverified"), std::string::npos) << patrol.reason;
  EXPECT_LE(SpeedAt(patrol.profile, 15.0), SpeedAt(patrol_plain.profile, 15.0) + 1e-9) << patrol.reason;
  EXPECT_LE(patrol.max_speed_mps, patrol_plain.max_speed_mps + 1e-9) << patrol.reason;
  for (std::size_t j = 0; j < plain.modes.size(); ++j) {
    EXPECT_LE(with_bump.modes[j].max_speed_mps, std::max(plain.modes[j].max_speed_mps, 0.0) + 1e-9) << plain.modes[j].mode;
  }
}

// The preview cut before an impassable stretch keeps what the map states: its cell size and noise.
TEST_F(SpeedDeciderTest, ThePassablePartKeepsTheMapsStatedNoise) {
  SpeedDecider decider = MakeDecider();
  TrackProfiles road = RandomRoad(256.0, 30.0, 41);
  for (std::size_t k = 0; k < road.size(); ++k) {
    if (road.s_m(k) >= 20.0) {
      road.z_left_m[k] += 0.8;  // a wall no wheel climbs
      road.z_right_m[k] += 0.8;
    }
  }
  road.map_cell_m = 0.1;
  road.noise_var_left_m2.assign(road.size(), 0.005 * 0.005);
  road.noise_var_right_m2.assign(road.size(), 0.005 * 0.005);
  const RoadAssessment assessed = decider.Assess(road, &ws_);
  ASSERT_FALSE(assessed.impassable.empty());
  ASSERT_TRUE(assessed.psd.status.ok) << assessed.psd.status.reason;
  EXPECT_LT(assessed.psd.length_m, 20.0);  // the passable part
  EXPECT_EQ(assessed.psd.noise_source, NoiseSource::kStated);
  EXPECT_NEAR(assessed.psd.stated_noise_sigma_m, 0.005, 1e-9);
}

// The cost estimate that keeps the time budget cannot lock verification out for good: each decision it
// blocks lowers it by a fifth towards the start-up calibration (CPU time), so a later one simulates again.
TEST_F(SpeedDeciderTest, ABlockedCostEstimateRecoversTowardsItsCalibration) {
  SpeedDecisionOptions options;
  options.verify = true;
  options.decision_budget_s = 5.0;                 // the logic, not the speed (also under the sanitizers)
  options.initial_simulation_cost_s_per_s = 100.0;  // as if the start had been absurdly slow
  SpeedDecider decider = MakeDecider(options);
  const TrackProfiles rough = RandomRoad(1024.0, 30.0, 31);
  SimulationCounts counts;
  const ModeDecision first = decider.DecideMode(decider.modes()[1], rough, decider.Assess(rough, &ws_), &ws_, &counts);
  const double floor = ws_.simulation_cost_floor_s_per_s;  // calibrated by the first budgeted search
  ASSERT_GT(floor, 0.0);
  // At the calibrated cost a run of a tile (at most about 30 s simulated at the slowest speeds searched
  // here) fits the budget, at the initial one it does not.
  ASSERT_LT(30.0 * floor, options.decision_budget_s);
  EXPECT_EQ(counts.runs, 0);
  EXPECT_GT(counts.skipped, 0);
  EXPECT_FALSE(first.verified);
  EXPECT_DOUBLE_EQ(ws_.simulation_cost_s_per_s, 80.0);
  int blocked = 1;
  ModeDecision later;
  for (int k = 0; k < 40; ++k) {
    counts = SimulationCounts{};
    later = decider.DecideMode(decider.modes()[1], rough, decider.Assess(rough, &ws_), &ws_, &counts);
    if (counts.runs > 0) break;
    ++blocked;
    EXPECT_GE(ws_.simulation_cost_s_per_s, floor);
  }
  EXPECT_GT(counts.runs, 0) << "verification never resumed";
  // The budget may leave some tiles to the next decisions (their runs are kept), so verification completes.
  for (int k = 0; k < 10 && !later.verified; ++k) {
    later = decider.DecideMode(decider.modes()[1], rough, decider.Assess(rough, &ws_), &ws_);
  }
  EXPECT_TRUE(later.verified) << later.reason;
  EXPECT_GT(blocked, 1);
  EXPECT_LT(blocked, 40);
}

// Unknown stretches get the unknown-terrain speed, checked per mode: the database's roughest level has
// a_max 16 m/s^2 at it (the 1 m/s cell of S(Omega0) 65536), above patrol's and driving's limits, which
// therefore get the database's highest speed within their limit there: 0. The windows over the unknown
// stretch get it, and the braking envelope brings the vehicle to it before them: a gap ahead does not stop
// the vehicle now.
TEST_F(SpeedDeciderTest, UnknownStretchesGetTheUnknownTerrainSpeedCheckedPerMode) {
  SpeedDecisionOptions options;
  options.unknown_terrain_speed_mps = 0.7;
  SpeedDecider decider = MakeDecider(options);
  TrackProfiles preview = RandomRoad(16.0, 30.0, 3);
  for (std::size_t i = 200; i < 260; ++i) preview.z_left_m[i] = std::nan("");  // 3 m unknown, s = 10-13 m
  const SpeedDecisions decisions = decider.Decide(preview, &ws_);
  const double expected[] = {0.0, 0.0, 0.7, 0.7};  // patrol, driving, attack, retreat
  for (std::size_t m = 0; m < decisions.modes.size(); ++m) {
    const ModeDecision& mode = decisions.modes[m];
    double first_unknown_m = 1e300;
    for (std::size_t j = 0; j < mode.windows.speed_mps.size(); ++j) {
      if (mode.windows.s_end_m[j] <= 10.0 || mode.windows.s_start_m[j] >= 13.0) continue;
      EXPECT_LE(mode.windows.speed_mps[j], expected[m]) << mode.mode << " window at " << mode.windows.s_start_m[j];
      first_unknown_m = std::min(first_unknown_m, mode.windows.s_start_m[j]);
    }
    ASSERT_LT(first_unknown_m, 10.0) << mode.mode;
    EXPECT_LE(mode.max_speed_mps, std::sqrt(expected[m] * expected[m] + 2.0 * options.a_brake_mps2 * first_unknown_m) + 1e-9)
        << mode.mode;
    EXPECT_NEAR(SpeedAt(mode.profile, 10.0), expected[m], 1e-9) << mode.mode;  // at the unknown stretch
    EXPECT_NE(mode.reason.find("unknown"), std::string::npos) << mode.reason;
    std::string note;
    EXPECT_DOUBLE_EQ(decider.UnknownTerrainSpeedMps(decider.modes()[m], &note), expected[m]) << mode.mode;
    EXPECT_EQ(note.empty(), expected[m] > 0.0) << note;
  }
}

TEST_F(SpeedDeciderTest, TooShortAPreviewFallsBack) {
  SpeedDecider decider = MakeDecider();
  const SpeedDecisions decisions = decider.Decide(RandomRoad(16.0, 5.0, 3), &ws_);
  EXPECT_FALSE(decisions.road.status.ok);
  for (const ModeDecision& mode : decisions.modes) {
    EXPECT_EQ(mode.source, LimitSource::kFallback);
    EXPECT_LE(mode.max_speed_mps, 1.0);
  }
}

TEST_F(SpeedDeciderTest, VerificationOverBudgetGivesTheDatabaseAnswerWithMargin) {
  SpeedDecisionOptions options;
  options.verify = true;
  options.decision_budget_s = 1e-9;  // no simulation can finish
  SpeedDecider decider = MakeDecider(options);
  SpeedDecider plain = MakeDecider();
  const TrackProfiles preview = RandomRoad(1024.0, 30.0, 5);
  const SpeedDecisions verified = decider.Decide(preview, &ws_);
  const SpeedDecisions database_only = plain.Decide(preview, &ws_);
  for (std::size_t m = 0; m < verified.modes.size(); ++m) {
    const ModeDecision& mode = verified.modes[m];
    EXPECT_FALSE(mode.verified) << mode.mode;
    EXPECT_TRUE(mode.degraded) << mode.mode;
    EXPECT_NE(mode.reason.find("unverified"), std::string::npos) << mode.reason;
    EXPECT_LE(mode.max_speed_mps, database_only.modes[m].max_speed_mps + 1e-9) << mode.mode;
  }
}

// A simulation that fails at run time (diverging: the integrator's divergence bound set below the driving
// speed; Newton iterations not converging: one iteration allowed at a tolerance no step meets) is injected
// through the real Simulator's options, no test seam needed. On a random road with verification on, every
// mode gets the database answer for the reduced limit, marked unverified and never faster than the
// database alone; with a bump within the passability limits (simulation required) every mode gets the
// database's answer with margin for the road around it, never more than the database.
TEST_F(SpeedDeciderTest, FailingSimulationGivesTheMarginOrTheUnknownTerrainSpeedNeverMore) {
  SimulatorOptions diverging;
  diverging.newmark.max_speed = 0.5;
  SimulatorOptions not_converging;
  not_converging.newmark.max_iterations = 1;
  not_converging.newmark.tolerance = 1e-300;
  const TrackProfiles bump_road = BumpOnFlat();
  const TrackProfiles random_road = RandomRoad(1024.0, 30.0, 5);
  SpeedDecider plain = MakeDecider();
  const SpeedDecisions database_only = plain.Decide(random_road, &ws_);
  const std::pair<SimulatorOptions, const char*> failures[] = {{diverging, "diverged"}, {not_converging, "did not converge"}};
  for (const auto& [failing, failure] : failures) {
    const Simulator simulator(model_, failing);
    SpeedDecisionOptions options;
    options.verify = true;
    options.decision_budget_s = 1000.0;
    SpeedDecider decider(simulator, database_, PaperModes(), options);
    const SpeedDecisions random = decider.Decide(random_road, &ws_);
    for (std::size_t m = 0; m < random.modes.size(); ++m) {
      const ModeDecision& mode = random.modes[m];
      EXPECT_FALSE(mode.verified) << mode.mode;
      EXPECT_TRUE(mode.degraded) << mode.mode;
      EXPECT_NE(mode.reason.find("unverified"), std::string::npos) << mode.reason;
      EXPECT_NE(mode.reason.find(failure), std::string::npos) << mode.reason;
      EXPECT_LT(mode.max_speed_mps, database_only.modes[m].max_speed_mps + 1e-9) << mode.mode;
    }
    SpeedDecider bump_decider(simulator, database_, PaperModes(), options);
    const SpeedDecisions bumpy = bump_decider.Decide(bump_road, &ws_);
    for (std::size_t m = 0; m < bumpy.modes.size(); ++m) {
      const ModeDecision& mode = bumpy.modes[m];
      const OperationMode& limits = bump_decider.modes()[m];
      const SpeedForLimitResult margin = database_.MaxSpeedWithin(0.8 * limits.accel_limit_mps2, bumpy.road.s0_micro_m3);
      ASSERT_TRUE(margin.status.ok) << margin.status.reason;
      EXPECT_NE(mode.source, LimitSource::kSimulation) << mode.mode;
      EXPECT_FALSE(mode.verified) << mode.mode;
      EXPECT_TRUE(mode.degraded) << mode.mode;
      EXPECT_NE(mode.reason.find("simulation failed"), std::string::npos) << mode.reason;
      EXPECT_NE(mode.reason.find(failure), std::string::npos) << mode.reason;
      EXPECT_NE(mode.reason.find("the database's answer with margin"), std::string::npos) << mode.reason;
      EXPECT_LE(mode.max_speed_mps, std::min(margin.speed_mps, limits.speed_cap_mps) + 1e-9) << mode.mode;
      EXPECT_GT(mode.max_speed_mps, 0.0) << mode.mode << ": the road around the bump has an answer";
      for (const double v : mode.profile.speed_mps) EXPECT_LE(v, margin.speed_mps + 1e-9);
    }
  }
}

TEST_F(SpeedDeciderTest, VerifiedDecisionIsWithinTheLimitBySimulation) {
  SpeedDecisionOptions options;
  options.verify = true;
  options.decision_budget_s = 1000.0;  // the logic, not the speed (and the sanitizer build is slow)
  SpeedDecider decider = MakeDecider(options);
  const TrackProfiles preview = RandomRoad(4096.0, 30.0, 8);
  const SpeedDecisions decisions = decider.Decide(preview, &ws_);
  ASSERT_TRUE(decisions.road.status.ok);
  for (const ModeDecision& mode : decisions.modes) {
    ASSERT_TRUE(mode.search.status.ok) << mode.mode << ": " << mode.search.status.reason;
    EXPECT_TRUE(mode.verified) << mode.mode << ": " << mode.reason;
    if (mode.source != LimitSource::kSimulation) continue;
    EXPECT_LE(mode.max_speed_mps, mode.search.v_det_mps + 1e-9) << mode.mode;  // the tile caps the first window
    const double v = mode.search.v_det_mps;
    if (v <= 0.0) continue;
    // Independent re-run at the tile's answer over the stretch the vehicle drives first (the first tile and
    // its settling, from the preview's start), with the simulator's own flat run-in: within the limit.
    const StretchOptions stretch;
    const double end_m = std::ceil((stretch.tile_length_m + std::max(stretch.min_settle_m, stretch.settle_s * v)) / stretch.quantum_m) *
                         stretch.quantum_m;
    TrackProfiles first = preview;
    const std::size_t n = static_cast<std::size_t>(std::lround(end_m / preview.ds_m)) + 1;
    first.z_left_m.resize(n);
    first.z_right_m.resize(n);
    SimulationWorkspace workspace;
    const SimulationResult check = simulator_.Run(first, v, &workspace);
    ASSERT_TRUE(check.status.ok) << check.status.reason;
    EXPECT_LE(check.a_max_mps2, mode.accel_limit_mps2 * 1.001) << mode.mode;
  }
}

TEST_F(SpeedDeciderTest, BrakesBeforeARoughStretchAhead) {
  SpeedDecisionOptions options;
  options.feature_height_m = 10.0;  // the rough stretch's own bumps are not discrete features here
  SpeedDecider decider = MakeDecider(options);
  TrackProfiles preview = RandomRoad(4.0, 40.0, 21);
  const TrackProfiles rough = RandomRoad(16384.0, 40.0, 22);
  for (std::size_t i = 500; i < preview.size(); ++i) {  // rough from s = 25 m
    preview.z_left_m[i] = rough.z_left_m[i] - rough.z_left_m[500] + preview.z_left_m[500];
    preview.z_right_m[i] = rough.z_right_m[i] - rough.z_right_m[500] + preview.z_right_m[500];
  }
  const SpeedDecisions decisions = decider.Decide(preview, &ws_);
  const ModeDecision& driving = decisions.modes[1];
  ASSERT_FALSE(driving.windows.speed_mps.empty()) << driving.reason;
  const double v_last = driving.windows.speed_mps.back();
  ASSERT_LT(v_last, driving.windows.speed_mps.front());
  // Slow enough now that braking at a_brake reaches the rough stretch at its speed.
  const double distance_m = driving.windows.s_start_m.back();
  EXPECT_LE(driving.max_speed_mps, std::sqrt(v_last * v_last + 2.0 * 2.0 * distance_m) + 1e-9);
  EXPECT_GE(driving.max_speed_mps, v_last);
}

TEST_F(SpeedDeciderTest, DecisionsNeverExceedTheModeCapOrTheVehicleLimit) {
  SpeedDecider decider = MakeDecider();
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const SpeedDecisions decisions = decider.Decide(RandomRoad(1.0, 30.0, seed), &ws_);  // glass-smooth
    for (const ModeDecision& mode : decisions.modes) {
      EXPECT_LE(mode.max_speed_mps, std::min(mode.speed_cap_mps, params_.speed_limit_mps) + 1e-12) << mode.mode;
      for (const double v : mode.profile.speed_mps) EXPECT_LE(v, mode.speed_cap_mps + 1e-12);
    }
  }
}

TEST_F(SpeedDeciderTest, RejectsInvalidOptions) {
  SpeedDecisionOptions options;
  options.unverified_margin = 1.0;
  EXPECT_THROW(MakeDecider(options), std::invalid_argument);
  EXPECT_THROW(SpeedDecider(simulator_, database_, {}, SpeedDecisionOptions{}), std::invalid_argument);
}

// As the vehicle moves along the same path over the same ground, a window keeps its place and its
// roughness (the estimate it had while whole in the preview), so the limits follow the ground, not the
// noise of re-estimating shifted windows: a limit falls no faster than braking at a_brake over the
// distance moved, and rises by more than 2 % only where the vehicle has left a window behind.
TEST_F(SpeedDeciderTest, OnTheSameGroundTheLimitsFollowTheGroundNotTheEstimates) {
  SpeedDecider decider = MakeDecider();
  const double step_m = 0.5, a_brake = decider.options().a_brake_mps2;
  const double window_step_m = decider.options().windows.window_step_m;
  for (const double s0 : {1024.0, 4096.0}) {
    const TrackProfiles road = RandomRoad(s0, 70.0, 77);
    DecisionWorkspace ws(DecisionClock::Modelled());
    std::vector<double> last;
    for (int t = 0; t < 60; ++t) {
      const std::size_t first = static_cast<std::size_t>(std::lround(t * step_m / road.ds_m));
      const std::size_t count = static_cast<std::size_t>(std::lround(30.0 / road.ds_m)) + 1;
      TrackProfiles preview = road;
      preview.s_start_m = road.s_m(first);
      preview.z_left_m.assign(road.z_left_m.begin() + first, road.z_left_m.begin() + first + count);
      preview.z_right_m.assign(road.z_right_m.begin() + first, road.z_right_m.begin() + first + count);
      const SpeedDecisions decisions = decider.Decide(preview, &ws);
      std::vector<double> now;
      for (const ModeDecision& mode : decisions.modes) now.push_back(mode.max_speed_mps);
      const double at_window_start = std::abs(preview.s_start_m / window_step_m - std::round(preview.s_start_m / window_step_m));
      for (std::size_t m = 0; m < last.size(); ++m) {
        EXPECT_GE(now[m] * now[m], last[m] * last[m] - 2.0 * a_brake * step_m - 1e-9)
            << "S(Omega0) " << s0 << ", s " << preview.s_start_m << ", " << decisions.modes[m].mode;
        if (at_window_start > 1e-6) {
          EXPECT_LE(now[m], 1.02 * last[m] + 1e-9) << "S(Omega0) " << s0 << ", s " << preview.s_start_m << ", "
                                                   << decisions.modes[m].mode;
        }
      }
      last = now;
    }
  }
}

}  // namespace
}  // namespace tsa
