// The decider below the speeds the database holds: a high obstacle crept over at a feature's own lower
// speed, and windows whose database answer is 0 only because its lowest speed is over the limit.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "speed_decision_fixtures.h"

namespace tsa {
namespace {

using namespace speed_decision_fixtures;

// A high obstacle that patrol's limit allows only below the search's minimum speed: as a feature it is
// simulated once more at feature_min_speed_mps, and patrol creeps over it instead of stopping; a lower
// floor than that refuses it.
TEST_F(SpeedDeciderTest, AHighObstacleIsCreptOverBelowTheSearchsMinimumSpeed) {
  SpeedDecisionOptions options;
  options.decision_budget_s = 1000.0;
  BumpRoadOptions bump;
  bump.shape = BumpShape::kHalfRound;
  bump.height_m = 0.3;
  bump.length_m = 0.6;
  bump.run_in_m = 12.0;
  bump.run_out_m = 17.0;
  const TrackProfiles preview = GenerateBumpRoad(bump);
  const SpeedDecider decider = MakeDecider(options);
  const auto slowest_window_mps = [](const ModeDecision& mode) {
    double slowest = std::numeric_limits<double>::infinity();
    for (const double v : mode.windows.speed_mps) slowest = std::min(slowest, v);
    return slowest;
  };
  const ModeDecision patrol = decider.Decide(preview, &ws_).modes[0];
  const double over_bump_mps = slowest_window_mps(patrol) * (1.0 + options.speed_tracking_margin);  // as simulated
  EXPECT_GT(over_bump_mps, options.stretches.feature_min_speed_mps) << patrol.reason;
  EXPECT_LT(over_bump_mps, options.search.min_speed_mps) << patrol.reason;
  // Independent re-run of the whole road at that speed: within the limit.
  SimulationWorkspace workspace;
  const SimulationResult check = simulator_.Run(preview, over_bump_mps, &workspace);
  ASSERT_TRUE(check.status.ok) << check.status.reason;
  EXPECT_LE(check.a_max_mps2, 1.05 * patrol.accel_limit_mps2) << "at " << over_bump_mps << " m/s";

  options.stretches.feature_min_speed_mps = options.search.min_speed_mps;  // no lower floor: it stops
  const SpeedDecider no_floor = MakeDecider(options);
  DecisionWorkspace fresh(DecisionClock::Modelled());
  const ModeDecision stopped = no_floor.Decide(preview, &fresh).modes[0];
  EXPECT_EQ(slowest_window_mps(stopped), 0.0) << stopped.reason;

  options.stretches.feature_min_speed_mps = 0.6;  // above the search's minimum: refused
  std::string why;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_NE(why.find("feature_min_speed_mps"), std::string::npos) << why;
}

// Where the database's lowest speed is already over a mode's limit, the database cannot tell a lower
// speed. Without verification, the windows there are simulated on short tiles up to that speed, and the
// mode goes as fast as they allow; the modes the database answers are decided as without those tiles;
// with no simulation in the budget the mode keeps the database's 0.
TEST_F(SpeedDeciderTest, BelowTheDatabasesLowestSpeedTheSimulationDecides) {
  const AccelDatabase from_2 = SyntheticDatabase(2.0);  // no answer below 2 m/s; patrol's limit is over it at 2
  SpeedDecisionOptions options;
  options.decision_budget_s = 1000.0;
  const SpeedDecider decider(simulator_, from_2, PaperModes(), options);
  const TrackProfiles preview = RandomRoad(4096.0, 30.0, 8);
  const SpeedDecisions decisions = decider.Decide(preview, &ws_);
  ASSERT_TRUE(decisions.road.status.ok) << decisions.road.status.reason;
  const ModeDecision& patrol = decisions.modes[0];
  ASSERT_EQ(patrol.source, LimitSource::kSimulation) << patrol.reason;
  EXPECT_NE(patrol.reason.find("below the database's lowest speed"), std::string::npos) << patrol.reason;
  ASSERT_FALSE(patrol.windows.speed_mps.empty());
  const double first_window_mps = patrol.windows.speed_mps.front();
  EXPECT_GT(first_window_mps, 0.0) << patrol.reason;
  EXPECT_LE(first_window_mps, 2.0);
  EXPECT_LE(patrol.max_speed_mps, first_window_mps + 1e-9);
  // Independent re-run over the first window and its settling, from the preview's start, at the speed the
  // tiles allowed (before the tracking margin): within the limit (the tiles keep 1 - below_database_margin
  // of it, for the chassis state their runs do not start from).
  const double v = first_window_mps * (1.0 + options.speed_tracking_margin);
  TrackProfiles first = preview;
  const auto n = static_cast<std::size_t>(std::lround((patrol.windows.s_end_m.front() + 1.0) / preview.ds_m)) + 1;
  first.z_left_m.resize(n);
  first.z_right_m.resize(n);
  SimulationWorkspace workspace;
  const SimulationResult check = simulator_.Run(first, v, &workspace);
  ASSERT_TRUE(check.status.ok) << check.status.reason;
  EXPECT_LE(check.a_max_mps2, patrol.accel_limit_mps2) << "at " << v << " m/s";  // the tiles keep a margin

  std::vector<OperationMode> others = PaperModes();
  others.erase(others.begin());
  const SpeedDecider without_patrol(simulator_, from_2, others, options);
  DecisionWorkspace own(DecisionClock::Modelled());
  const SpeedDecisions alone = without_patrol.Decide(preview, &own);
  for (std::size_t m = 0; m < alone.modes.size(); ++m) {
    EXPECT_EQ(alone.modes[m].max_speed_mps, decisions.modes[m + 1].max_speed_mps) << alone.modes[m].mode;
    EXPECT_EQ(alone.modes[m].source, decisions.modes[m + 1].source) << alone.modes[m].mode;
  }

  // A high obstacle on that road: the tiles run on the road around it (bridged), the obstacle by its own
  // simulation, so its windows get a crawl, not the 0 a tile over it would give at the search's minimum.
  TrackProfiles bumped = preview;
  for (std::size_t k = 0; k < bumped.size(); ++k) {
    const double x = bumped.s_m(k) - 15.0;
    if (std::abs(x) < 0.3) {
      const double h = 0.3 * std::sqrt(1.0 - (x / 0.3) * (x / 0.3));
      bumped.z_left_m[k] += h;
      bumped.z_right_m[k] += h;
    }
  }
  DecisionWorkspace bumped_ws(DecisionClock::Modelled());
  const SpeedDecisions over_bump = decider.Decide(bumped, &bumped_ws);
  ASSERT_EQ(over_bump.road.discrete_stretches.size(), 1u);
  const ModeDecision& crawl = over_bump.modes[0];
  for (std::size_t j = 0; j < crawl.windows.speed_mps.size(); ++j) {
    if (crawl.windows.s_end_m[j] < 14.0 || crawl.windows.s_start_m[j] > 16.0) continue;
    EXPECT_GT(crawl.windows.speed_mps[j], 0.0) << "window at " << crawl.windows.s_start_m[j] << ": " << crawl.reason;
    EXPECT_LT(crawl.windows.speed_mps[j], options.search.min_speed_mps) << "window at " << crawl.windows.s_start_m[j];
  }

  options.decision_budget_s = 1e-9;
  const SpeedDecider no_budget(simulator_, from_2, PaperModes(), options);
  DecisionWorkspace fresh(DecisionClock::Modelled());
  const ModeDecision starved = no_budget.Decide(preview, &fresh).modes[0];
  EXPECT_EQ(starved.max_speed_mps, 0.0) << starved.reason;
  EXPECT_EQ(starved.source, LimitSource::kDatabase) << starved.reason;
}

}  // namespace
}  // namespace tsa
