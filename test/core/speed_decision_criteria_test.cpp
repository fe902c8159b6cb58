// The decision with modes as sets of ride limits, its binding criterion, and its confidence.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "terrain_speed_arbiter/core/common/units.h"
#include "terrain_speed_arbiter/core/decision/speed_decision.h"
#include "terrain_speed_arbiter/core/dynamics/vehicle_params.h"
#include "terrain_speed_arbiter/core/roughness/road_generator.h"

namespace tsa {
namespace {

const std::string kVehicle = std::string(TSA_SOURCE_DIR) + "/config/vehicle_666.yaml";
const std::string kDatabase = std::string(TSA_SOURCE_DIR) + "/config/accel_db_vehicle_666.yaml";

OperationMode Mode(const std::string& name, std::vector<CriterionLimit> limits) {
  OperationMode mode{name, "", 0.0, 9.0, limits};
  for (const CriterionLimit& limit : limits) {
    if (limit.criterion == RideCriterion::kPeak) mode.accel_limit_mps2 = limit.limit;
  }
  return mode;
}

class SpeedDecisionCriteriaTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    params_ = new VehicleParams(LoadVehicleParams(kVehicle).params);
    model_ = new VehicleModel(*params_);
    simulator_ = new Simulator(*model_, SimulatorOptions{});
    database_ = new AccelDatabaseLoadResult(LoadAccelDatabase(kDatabase));
  }
  static void TearDownTestSuite() {
    delete database_;
    delete simulator_;
    delete model_;
    delete params_;
  }
  static TrackProfiles Preview(double s0, std::uint64_t seed) {
    RoadGeneratorOptions options;
    options.length_m = 30.0;
    options.ds_m = 0.05;
    return GenerateRandomRoad(RoadPsdModel::Paper(s0), options, seed);
  }

  static VehicleParams* params_;
  static VehicleModel* model_;
  static Simulator* simulator_;
  static AccelDatabaseLoadResult* database_;
  DecisionWorkspace ws_{DecisionClock::Modelled()};
};
VehicleParams* SpeedDecisionCriteriaTest::params_ = nullptr;
VehicleModel* SpeedDecisionCriteriaTest::model_ = nullptr;
Simulator* SpeedDecisionCriteriaTest::simulator_ = nullptr;
AccelDatabaseLoadResult* SpeedDecisionCriteriaTest::database_ = nullptr;

// On random road (the database's answer) a mode of two limits goes as fast as the stricter one alone
// allows, and names it, whichever limit comes first.
TEST_F(SpeedDecisionCriteriaTest, AModeOfSeveralLimitsTakesTheStricterAndNamesIt) {
  ASSERT_TRUE(database_->status.ok) << database_->status.reason;
  const double peak = 0.8 * kStandardGravity_mps2;
  const std::vector<OperationMode> modes = {
      Mode("peak", {{RideCriterion::kPeak, peak}}),
      Mode("power2", {{RideCriterion::kAbsorbedPower, 2.0}}),
      Mode("power6", {{RideCriterion::kAbsorbedPower, 6.0}}),
      Mode("peak_power2", {{RideCriterion::kPeak, peak}, {RideCriterion::kAbsorbedPower, 2.0}}),
      Mode("power6_peak", {{RideCriterion::kAbsorbedPower, 6.0}, {RideCriterion::kPeak, peak}}),
  };
  const SpeedDecider decider(*simulator_, database_->database, modes, SpeedDecisionOptions{});
  std::set<std::string> binding;
  for (const double s0 : {256.0, 1024.0}) {
    const SpeedDecisions d = decider.Decide(Preview(s0, 7), &ws_);
    ASSERT_TRUE(d.road.status.ok) << d.road.status.reason;
    EXPECT_EQ(d.modes[0].binding_criterion, "a_max_mps2");
    EXPECT_EQ(d.modes[1].binding_criterion, "absorbed_power_w");
    for (const auto& [both, power] : {std::make_pair(3, 1), std::make_pair(4, 2)}) {
      const ModeDecision& combined = d.modes[both];
      const ModeDecision& alone_peak = d.modes[0];
      const ModeDecision& alone_power = d.modes[power];
      const double stricter = std::min(alone_peak.max_speed_mps, alone_power.max_speed_mps);
      EXPECT_NEAR(combined.max_speed_mps, stricter, 0.05) << combined.mode << " S0 " << s0 << ": " << combined.reason;
      EXPECT_LE(combined.max_speed_mps, stricter + 1e-9) << combined.mode;
      EXPECT_EQ(combined.limits.size(), 2u);
      if (std::abs(alone_power.max_speed_mps - alone_peak.max_speed_mps) > 0.1) {
        const std::string expected = alone_power.max_speed_mps < alone_peak.max_speed_mps ? "absorbed_power_w" : "a_max_mps2";
        EXPECT_EQ(combined.binding_criterion, expected) << combined.mode << " S0 " << s0;
        binding.insert(expected);
      }
      // Every limit holds at the decided speed on the prediction (within the database's speeds).
      if (combined.max_speed_mps >= database_->database.speeds_mps().front()) {
        EXPECT_LE(combined.predicted.Get(RideCriterion::kPeak), peak * (1.0 + 1e-6)) << combined.mode;
        EXPECT_LE(combined.predicted.Get(RideCriterion::kAbsorbedPower), ModeLimits(modes[power])[0].limit * (1.0 + 1e-6))
            << combined.mode;
      }
    }
  }
  // The roughnesses and limits were chosen so that each limit binds somewhere.
  EXPECT_EQ(binding.size(), 2u);
}

TEST_F(SpeedDecisionCriteriaTest, TheConfidenceCostsSpeedAndTheCostIsReported) {
  const std::vector<OperationMode> modes = {Mode("patrol", {{RideCriterion::kPeak, 0.8 * kStandardGravity_mps2}})};
  const TrackProfiles preview = Preview(1024.0, 3);
  double previous = 1e9, point = -1.0;
  for (const double confidence : {0.6, 0.8, 0.9, 0.99}) {
    SpeedDecisionOptions options;
    options.confidence = confidence;
    const SpeedDecider decider(*simulator_, database_->database, modes, options);
    DecisionWorkspace ws(DecisionClock::Modelled());
    const SpeedDecisions d = decider.Decide(preview, &ws);
    const ModeDecision& m = d.modes.front();
    EXPECT_EQ(m.confidence, confidence);
    EXPECT_GT(d.road.s0_bound_micro_m3, d.road.s0_micro_m3);
    EXPECT_LT(m.max_speed_mps, previous) << confidence;
    EXPECT_LT(m.max_speed_mps, m.speed_at_point_estimate_mps) << confidence;
    if (point >= 0.0) EXPECT_EQ(m.speed_at_point_estimate_mps, point);  // the point estimate's speed does not depend on it
    point = m.speed_at_point_estimate_mps;
    previous = m.max_speed_mps;
  }
}

// The model check's scale k: a vehicle whose accelerations are k times the model's keeps the mode's limits
// when the model keeps them divided by k (squared for the absorbed power). The decision at k is the one on
// those divided limits, reported with the mode's own limits and the prediction times k; it is slower.
TEST_F(SpeedDecisionCriteriaTest, ARideScaleDecidesOnTheLimitsDividedByItAndReportsTheScaledPrediction) {
  ASSERT_TRUE(database_->status.ok) << database_->status.reason;
  const double peak = 0.8 * kStandardGravity_mps2, power = 6.0, k = 1.3;
  const std::vector<OperationMode> modes = {Mode("peak_power", {{RideCriterion::kPeak, peak}, {RideCriterion::kAbsorbedPower, power}})};
  const std::vector<OperationMode> divided = {
      Mode("peak_power", {{RideCriterion::kPeak, peak / k}, {RideCriterion::kAbsorbedPower, power / (k * k)}})};
  const SpeedDecider decider(*simulator_, database_->database, modes, SpeedDecisionOptions{});
  const SpeedDecider by_hand(*simulator_, database_->database, divided, SpeedDecisionOptions{});
  EXPECT_EQ(ScaledForRide(modes[0], k).limits, divided[0].limits);
  EXPECT_EQ(ScaledForRide(modes[0], k).accel_limit_mps2, peak / k);
  for (const double s0 : {256.0, 1024.0}) {
    DecisionWorkspace ws_a(DecisionClock::Modelled()), ws_b(DecisionClock::Modelled()), ws_c(DecisionClock::Modelled());
    const TrackProfiles preview = Preview(s0, 11);
    const ModeDecision plain = decider.Decide(preview, &ws_a).modes.front();
    const ModeDecision scaled = decider.Decide(preview, &ws_b, k).modes.front();
    const ModeDecision reference = by_hand.Decide(preview, &ws_c).modes.front();
    EXPECT_EQ(plain.ride_scale, 1.0);
    EXPECT_EQ(scaled.ride_scale, k);
    EXPECT_EQ(scaled.max_speed_mps, reference.max_speed_mps) << s0;
    EXPECT_LT(scaled.max_speed_mps, plain.max_speed_mps) << s0;
    EXPECT_EQ(scaled.limits, ModeLimits(modes[0]));
    EXPECT_EQ(scaled.accel_limit_mps2, peak);
    EXPECT_DOUBLE_EQ(scaled.predicted_accel_mps2, k * reference.predicted_accel_mps2) << s0;
    EXPECT_DOUBLE_EQ(scaled.predicted.Get(RideCriterion::kAbsorbedPower),
                     k * k * reference.predicted.Get(RideCriterion::kAbsorbedPower)) << s0;
    EXPECT_LE(scaled.predicted_accel_mps2, peak * (1.0 + 1e-6)) << s0;
  }
  for (const double bad : {0.0, -1.0, std::nan(""), HUGE_VAL}) {
    DecisionWorkspace ws(DecisionClock::Modelled());
    EXPECT_THROW(decider.Decide(Preview(64.0, 11), &ws, bad), std::invalid_argument) << bad;
  }
}

TEST_F(SpeedDecisionCriteriaTest, BadConfidenceOrACriterionTheDatabaseLacksIsRefusedByName) {
  for (const double bad : {0.5, 0.999, 1.2, -1.0, std::nan("")}) {
    SpeedDecisionOptions options;
    options.confidence = bad;
    std::string why;
    EXPECT_FALSE(options.IsValid(&why)) << bad;
    EXPECT_NE(why.find("confidence must be in (0.5, 0.999)"), std::string::npos) << why;
  }
  // A format-1 database: the peak only.
  std::string text = AccelDatabaseToYaml(database_->database);
  text.replace(text.find("format_version: 2"), 17, "format_version: 1");
  const AccelDatabaseLoadResult peak_only = ParseAccelDatabase(text.substr(0, text.find("criteria:")) + "levels" +
                                                               text.substr(text.find("\nlevels:") + 7));
  ASSERT_TRUE(peak_only.status.ok) << peak_only.status.reason;
  ASSERT_FALSE(peak_only.database.HasCriterion(RideCriterion::kAbsorbedPower));
  const std::vector<OperationMode> nrmm = {Mode("nrmm", {{RideCriterion::kPeak, 24.5}, {RideCriterion::kAbsorbedPower, 6.0}})};
  try {
    const SpeedDecider decider(*simulator_, peak_only.database, nrmm, SpeedDecisionOptions{});
    ADD_FAILURE() << "a mode the database cannot answer was accepted";
  } catch (const std::invalid_argument& error) {
    const std::string what = error.what();
    EXPECT_NE(what.find("mode nrmm"), std::string::npos) << what;
    EXPECT_NE(what.find("absorbed_power_w"), std::string::npos) << what;
  }
  // The paper's modes need the peak alone: the same database serves them.
  EXPECT_NO_THROW(SpeedDecider(*simulator_, peak_only.database, {Mode("peak", {{RideCriterion::kPeak, 24.5}})}, SpeedDecisionOptions{}));
}

}  // namespace
}  // namespace tsa
