#include "terrain_speed_arbiter/core/decision/passability.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "terrain_speed_arbiter/core/common/units.h"
#include "terrain_speed_arbiter/core/database/accel_database.h"
#include "terrain_speed_arbiter/core/decision/speed_decision.h"
#include "terrain_speed_arbiter/core/roughness/road_generator.h"

namespace tsa {
namespace {

const std::string kVehicle = std::string(TSA_SOURCE_DIR) + "/config/vehicle_666.yaml";
const std::string kDatabase = std::string(TSA_SOURCE_DIR) + "/config/accel_db_vehicle_666.yaml";

std::string ReferenceText() {
  std::ifstream in(kVehicle);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<OperationMode> PaperModes() {
  return {{"patrol", "slow", 0.8 * kStandardGravity_mps2, 3.0},
          {"driving", "middle", 1.4 * kStandardGravity_mps2, 6.0},
          {"attack", "high", 2.0 * kStandardGravity_mps2, 9.0},
          {"retreat", "very high", 2.5 * kStandardGravity_mps2, 9.0}};
}

// 30 m of level ground with a step of `height_m` (negative: down) at s = 15 m on both tracks.
TrackProfiles StepRoad(double height_m) {
  TrackProfiles p;
  p.ds_m = 0.05;
  for (int i = 0; i <= 600; ++i) {
    const double z = i * p.ds_m >= 15.0 ? height_m : 0.0;
    p.z_left_m.push_back(z);
    p.z_right_m.push_back(z);
  }
  return p;
}

// 30 m of ground climbing at `grade_rad` along s, with `cross_rad` between the tracks (1.6 m apart).
TrackProfiles SlopedRoad(double grade_rad, double cross_rad) {
  TrackProfiles p;
  p.ds_m = 0.05;
  for (int i = 0; i <= 600; ++i) {
    const double centre = std::tan(grade_rad) * i * p.ds_m;
    const double half = 0.8 * std::tan(cross_rad);
    p.z_left_m.push_back(centre + half);
    p.z_right_m.push_back(centre - half);
  }
  return p;
}

class PassabilityTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    params_ = new VehicleParams(LoadVehicleParams(kVehicle).params);
    model_ = new VehicleModel(*params_);
    simulator_ = new Simulator(*model_, SimulatorOptions{});
    AccelDatabaseLoadOptions load;
    database_ = new AccelDatabaseLoadResult(LoadAccelDatabase(kDatabase, load));
    ASSERT_TRUE(database_->status.ok) << database_->status.reason;
  }
  static void TearDownTestSuite() {
    delete database_;
    delete simulator_;
    delete model_;
    delete params_;
  }
  static SpeedDecider Decider() {
    SpeedDecisionOptions options;
    options.verify = true;
    options.decision_budget_s = 1000.0;  // the logic, not the speed
    return SpeedDecider(*simulator_, database_->database, PaperModes(), options);
  }

  static VehicleParams* params_;
  static VehicleModel* model_;
  static Simulator* simulator_;
  static AccelDatabaseLoadResult* database_;
  DecisionWorkspace ws_{DecisionClock::Modelled()};
};
VehicleParams* PassabilityTest::params_ = nullptr;
VehicleModel* PassabilityTest::model_ = nullptr;
Simulator* PassabilityTest::simulator_ = nullptr;
AccelDatabaseLoadResult* PassabilityTest::database_ = nullptr;

TEST_F(PassabilityTest, ReferenceVehicleLimitsAreDerivedFromItsGeometry) {
  const PassabilityLimitsResult derived = DerivePassabilityLimits(*model_);
  ASSERT_TRUE(derived.status.ok) << derived.status.reason;
  const PassabilityLimits& l = derived.limits;
  EXPECT_NEAR(l.max_step_up_m, 0.36, 1e-12);  // 0.9 wheel radius: six driven wheels push the front one up
  EXPECT_NEAR(l.max_step_down_m, 0.36, 1e-12);
  EXPECT_NEAR(l.max_grade_rad, std::atan(0.8), 1e-12);  // friction limits before tipping or the motors
  EXPECT_NEAR(l.max_cross_slope_rad, std::atan(0.8), 1e-12);
  EXPECT_NEAR(l.ground_clearance_m, 0.7931 - 0.25, 2e-3);  // the arm pivots at rest
  EXPECT_NEAR(l.axle_spacing_m, 1.1, 1e-3);
  EXPECT_NEAR(l.front_axle_ahead_m, 1.559862 - 0.45 * std::cos(DegToRad(20.0)), 1e-3);
  EXPECT_NE(l.description.find("derived"), std::string::npos) << l.description;
  std::cout << l.description;
}

TEST_F(PassabilityTest, LowFrictionLowersTheClimbableStepAndTheSlopes) {
  VehicleParams slippery = *params_;
  slippery.tyre_friction = 0.2;
  const PassabilityLimitsResult derived = DerivePassabilityLimits(VehicleModel(slippery));
  ASSERT_TRUE(derived.status.ok) << derived.status.reason;
  EXPECT_LT(derived.limits.max_step_up_m, 0.36);
  EXPECT_GT(derived.limits.max_step_up_m, 0.1);
  EXPECT_NEAR(derived.limits.max_grade_rad, std::atan(0.2), 1e-12);
}

TEST_F(PassabilityTest, StatedFieldsWinOverDerivedOnes) {
  const std::string stated = ReferenceText() +
                             "passability:\n  max_step_up_m: 0.5\n  max_grade_deg: 30\n  ground_clearance_m: 0.3\n";
  const VehicleParams p = ParseVehicleParams(stated).params;
  const PassabilityLimitsResult derived = DerivePassabilityLimits(VehicleModel(p));
  ASSERT_TRUE(derived.status.ok);
  EXPECT_DOUBLE_EQ(derived.limits.max_step_up_m, 0.5);
  EXPECT_NEAR(derived.limits.max_grade_rad, DegToRad(30.0), 1e-12);
  EXPECT_DOUBLE_EQ(derived.limits.ground_clearance_m, 0.3);
  EXPECT_NEAR(derived.limits.max_step_down_m, 0.36, 1e-12);  // not stated: derived
  EXPECT_NE(derived.limits.description.find("max_step_up 0.500 m (stated in the vehicle file)"), std::string::npos)
      << derived.limits.description;
}

// Steps of 0.2, 0.4, 0.6, 1.0 and 2.8 m up and down in every mode: below the climbable step (0.36 m) the
// decision comes from simulation; above it the step's stretch gets 0, the envelope stops the vehicle
// before it, and the reason names the step, where it is and the limit.
TEST_F(PassabilityTest, StepsBeyondTheLimitStopTheVehicleBeforeThem) {
  SpeedDecider decider = Decider();
  for (const double height : {0.2, 0.4, 0.6, 1.0, 2.8}) {
    for (const double sign : {1.0, -1.0}) {
      const TrackProfiles preview = StepRoad(sign * height);
      const SpeedDecisions decisions = decider.Decide(preview, &ws_);
      const std::string what = (sign > 0 ? "step up " : "step down ") + std::to_string(height);
      if (height < 0.36) {
        EXPECT_TRUE(decisions.road.impassable.empty()) << what << ": " << decisions.road.impassable.front().Describe();
        for (const ModeDecision& d : decisions.modes) {
          EXPECT_EQ(d.source, LimitSource::kSimulation) << what << " " << d.mode << ": " << d.reason;
          EXPECT_TRUE(d.verified) << what << " " << d.mode;
          EXPECT_GT(d.max_speed_mps, 0.0) << what << " " << d.mode << ": " << d.reason;
        }
        continue;
      }
      ASSERT_FALSE(decisions.road.impassable.empty()) << what;
      const double stop = decisions.road.stop_s_m;
      EXPECT_LT(stop, 15.0 - 0.4 - 1.0) << what;  // the front axle (1.14 m ahead) stays off the step's stretch
      EXPECT_GT(stop, 10.0) << what;
      for (const ModeDecision& d : decisions.modes) {
        ASSERT_TRUE(d.status.ok) << what << " " << d.mode;
        EXPECT_NE(d.reason.find("impassable: "), std::string::npos) << what << " " << d.mode << ": " << d.reason;
        EXPECT_NE(d.reason.find("limit"), std::string::npos) << d.reason;
        // At rest from the profile sample after the stop on (samples every 0.5 m), well before the step.
        EXPECT_DOUBLE_EQ(SpeedAt(d.profile, stop + 0.5), 0.0) << what << " " << d.mode;
        EXPECT_DOUBLE_EQ(SpeedAt(d.profile, 15.0), 0.0) << what << " " << d.mode;
        EXPECT_DOUBLE_EQ(SpeedAt(d.profile, 29.0), 0.0) << what << " " << d.mode;
        // Braking at a_brake from the start reaches 0 at the stop: never faster than that envelope.
        EXPECT_LE(d.max_speed_mps, std::sqrt(2.0 * 2.0 * stop) + 1e-9) << what << " " << d.mode;
      }
      const std::string reason = decisions.modes[0].reason;
      const bool named = reason.find(sign > 0 ? "step up of" : "step down of") != std::string::npos ||
                         reason.find("grade of") != std::string::npos;
      EXPECT_TRUE(named) << what << ": " << reason;
    }
  }
}

TEST_F(PassabilityTest, GradesAndCrossSlopesAtAndBeyondTheirLimits) {
  SpeedDecider decider = Decider();
  const double limit = std::atan(0.8);
  const struct {
    double grade, cross;
    const char* quantity;  // nullptr: passable
  } cases[] = {{limit - DegToRad(0.5), 0.0, nullptr}, {limit + DegToRad(0.5), 0.0, "grade"},
               {-(limit + DegToRad(2.0)), 0.0, "grade"},  // downhill too
               {0.0, limit - DegToRad(0.5), nullptr}, {0.0, limit + DegToRad(0.5), "cross slope"},
               {0.0, -(limit + DegToRad(2.0)), "cross slope"}};
  for (const auto& c : cases) {
    const RoadAssessment road = decider.Assess(SlopedRoad(c.grade, c.cross), &ws_);
    const std::string what = "grade " + std::to_string(RadToDeg(c.grade)) + " cross " + std::to_string(RadToDeg(c.cross));
    if (c.quantity == nullptr) {
      EXPECT_TRUE(road.impassable.empty()) << what << ": " << road.impassable.front().Describe();
      continue;
    }
    ASSERT_FALSE(road.impassable.empty()) << what;
    EXPECT_EQ(road.impassable.front().quantity, c.quantity) << what;
    EXPECT_NEAR(road.impassable.front().limit, limit, 1e-12);
    EXPECT_LE(road.stop_s_m, 0.0) << what;  // the slope starts under the vehicle
    const ModeDecision d = decider.DecideMode(decider.modes()[3], SlopedRoad(c.grade, c.cross), road, &ws_);
    EXPECT_DOUBLE_EQ(d.max_speed_mps, 0.0) << what << ": " << d.reason;
    EXPECT_NE(d.reason.find(c.quantity), std::string::npos) << d.reason;
  }
}

TEST_F(PassabilityTest, AMoundBetweenTheAxlesHighCentresTheVehicle) {
  // Steps are stated climbable up to 1 m, the belly 0.3 m high: a 0.4 m mound 0.6 m long at its foot (a
  // 0.2 m top, ramps of 0.2 m) fits between two axles 1.1 m apart and lifts the belly off the wheels. A
  // wider one would lift the axles with it.
  VehicleParams p = *params_;
  p.passability.max_step_up_m = 1.0;
  p.passability.max_step_down_m = 1.0;
  p.passability.ground_clearance_m = 0.3;
  const PassabilityLimitsResult derived = DerivePassabilityLimits(VehicleModel(p));
  ASSERT_TRUE(derived.status.ok);
  TrackProfiles mound = StepRoad(0.0);
  for (std::size_t i = 0; i < mound.size(); ++i) {
    const double s = mound.s_m(i), d = std::abs(s - 15.0);
    const double z = d <= 0.1 ? 0.4 : (d <= 0.3 ? 0.4 * (0.3 - d) / 0.2 : 0.0);
    mound.z_left_m[i] = z;
  }
  const RoadFeatures features = ExtractRoadFeatures(mound);
  ASSERT_TRUE(features.status.ok);
  const std::vector<ImpassableStretch> stretches = FindImpassableStretches(mound, features, derived.limits);
  ASSERT_FALSE(stretches.empty());
  bool clearance = false;
  for (const ImpassableStretch& s : stretches) {
    if (s.quantity == "ground clearance") {
      clearance = true;
      EXPECT_GT(s.value, 0.3);
      EXPECT_LT(s.s_start_m, 15.0);
      EXPECT_GT(s.s_end_m, 15.0);
    }
  }
  EXPECT_TRUE(clearance);
  // With the reference's derived clearance (0.54 m) the same mound passes.
  const PassabilityLimitsResult reference = DerivePassabilityLimits(*model_);
  PassabilityLimits tall_steps = reference.limits;
  tall_steps.max_step_up_m = tall_steps.max_step_down_m = 1.0;
  EXPECT_TRUE(FindImpassableStretches(mound, features, tall_steps).empty());
}

// a_max = 0.25 V sqrt(S0 / 16) on levels 1 .. 64 (classes A-C); the runs at 9 m/s on level 64 failed.
AccelDatabase SmoothRoadsDatabase() {
  const std::vector<double> levels = {1, 4, 16, 64}, speeds = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  std::vector<AccelCell> cells;
  for (const double s0 : levels) {
    for (const double v : speeds) {
      AccelCell cell;
      const double a = s0 == 64 && v == 9 ? std::nan("") : 0.25 * v * std::sqrt(s0 / 16.0);
      cell.a_max_per_road_mps2 = {a, a};  // two equal roads: no spread
      if (s0 == 64 && v == 9) cell.failure_reasons = {"vehicle overturned", "vehicle overturned"};
      cell.ComputeStatistics();
      cells.push_back(cell);
    }
  }
  AccelDatabaseProvenance provenance;
  provenance.roads_per_level = 2;
  return AccelDatabase(provenance, levels, speeds, cells);
}

// Terrain the database knows is beyond the vehicle is a stop with that reason, not the unknown-terrain
// speed; a cell whose runs failed is beyond the limit at its speed, and the answer stays below it.
TEST_F(PassabilityTest, ARoadRougherThanTheDatabaseKnowsIsAStopNotTheUnknownTerrainSpeed) {
  const AccelDatabase smooth = SmoothRoadsDatabase();
  SpeedDecider decider(*simulator_, smooth, PaperModes(), SpeedDecisionOptions{});
  RoadGeneratorOptions road;
  road.length_m = 30.0;
  road.ds_m = 0.05;
  const SpeedDecisions rough = decider.Decide(GenerateRandomRoad(RoadPsdModel::Paper(1024.0), road, 5), &ws_);  // class E
  ASSERT_TRUE(rough.road.status.ok) << rough.road.status.reason;
  ASSERT_TRUE(rough.road.impassable.empty());
  for (const ModeDecision& d : rough.modes) {
    EXPECT_DOUBLE_EQ(d.max_speed_mps, 0.0) << d.mode << ": " << d.reason;
    EXPECT_FALSE(d.degraded) << d.mode;
    EXPECT_NE(d.reason.find("cannot traverse: S(Omega0)"), std::string::npos) << d.mode << ": " << d.reason;
    EXPECT_NE(d.reason.find("above the database's roughest level"), std::string::npos) << d.reason;
  }
  // Between levels 16 and 64: every lookup at 9 m/s needs the failed cell.
  const SpeedDecisions class_c = decider.Decide(GenerateRandomRoad(RoadPsdModel::Paper(24.0), road, 5), &ws_);
  ASSERT_TRUE(class_c.road.status.ok) << class_c.road.status.reason;
  // Retreat (2.5 g) is within its limit at every speed but where a lookup needs the failed cell: above 8 m/s.
  const ModeDecision& retreat = class_c.modes[3];
  EXPECT_LE(retreat.max_speed_mps, 8.0) << retreat.reason;
  EXPECT_GT(retreat.max_speed_mps, 7.9) << retreat.reason;
}

TEST_F(PassabilityTest, TheUnknownTerrainSpeedIsCheckedAgainstTheRoughestLevelPerMode) {
  SpeedDecider decider = Decider();
  const std::vector<OperationMode>& modes = decider.modes();
  std::string note;
  // The roughest level with an answer at 1 m/s (S(Omega0) 46341) gives 16.4 m/s^2 there on the cell mean,
  // 20.6 m/s^2 at the confidence's quantile (sqrt(0.9) of a new road): above patrol's, driving's and
  // attack's limits, within retreat's.
  EXPECT_DOUBLE_EQ(decider.UnknownTerrainSpeedMps(modes[0], &note), 0.0);
  EXPECT_NE(note.find("patrol"), std::string::npos) << note;
  EXPECT_DOUBLE_EQ(decider.UnknownTerrainSpeedMps(modes[1]), 0.0);
  note.clear();
  EXPECT_DOUBLE_EQ(decider.UnknownTerrainSpeedMps(modes[2], &note), 0.0);
  EXPECT_NE(note.find("exceeds mode attack's limit of a_max_mps2"), std::string::npos) << note;
  note.clear();
  SpeedDecisionOptions lower_confidence;
  lower_confidence.confidence = 0.6;  // quantile sqrt(0.6) = 0.77: 18.0 m/s^2, within attack's 19.6
  const SpeedDecider less_sure(*simulator_, database_->database, PaperModes(), lower_confidence);
  EXPECT_DOUBLE_EQ(less_sure.UnknownTerrainSpeedMps(modes[2], &note), 1.0);
  EXPECT_TRUE(note.empty()) << note;
  EXPECT_DOUBLE_EQ(decider.UnknownTerrainSpeedMps(modes[3]), 1.0);
  // A preview with an unknown stretch gets it there: the windows over it, the braking envelope before them.
  TrackProfiles holes = StepRoad(0.0);
  for (int i = 300; i < 340; ++i) holes.z_left_m[i] = std::nan("");
  const double hole_begin_m = holes.s_m(300), hole_end_m = holes.s_m(339);
  const SpeedDecisions decisions = decider.Decide(holes, &ws_);
  for (const auto& [m, expected_mps] : {std::pair<std::size_t, double>{0, 0.0}, {3, 1.0}}) {
    const ModeDecision& mode = decisions.modes[m];
    double first_window_m = 1e300;
    for (std::size_t j = 0; j < mode.windows.speed_mps.size(); ++j) {
      if (mode.windows.s_end_m[j] <= hole_begin_m || mode.windows.s_start_m[j] >= hole_end_m) continue;
      EXPECT_LE(mode.windows.speed_mps[j], expected_mps + 1e-9) << mode.mode;
      first_window_m = std::min(first_window_m, mode.windows.s_start_m[j]);
    }
    EXPECT_NEAR(SpeedAt(mode.profile, hole_begin_m), expected_mps, 1e-9) << mode.mode;
    EXPECT_LE(mode.max_speed_mps, std::sqrt(expected_mps * expected_mps + 2.0 * SpeedDecisionOptions{}.a_brake_mps2 *
                                                                          (first_window_m - holes.s_start_m)) + 1e-9)
        << mode.reason;
    EXPECT_NE(mode.reason.find("unknown stretches in the window"), std::string::npos) << mode.reason;
  }
}

}  // namespace
}  // namespace tsa
