// The paper's qualitative results (Cho et al. 2009, section 4) on the reference vehicle: the rougher road
// or the higher bump is never faster, every decided speed keeps amax within the limit, and the modes
// order as retreat >= attack >= driving >= patrol on every road.
#include "terrain_speed_arbiter/core/decision/paper_reproduction.h"

#include <gtest/gtest.h>

#include "terrain_speed_arbiter/core/dynamics/vehicle_params.h"

namespace tsa {
namespace {

class PaperReproductionTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    params_ = new VehicleParams(LoadVehicleParams(std::string(TSA_SOURCE_DIR) + "/config/vehicle_666.yaml").params);
    model_ = new VehicleModel(*params_);
    simulator_ = new Simulator(*model_, SimulatorOptions{});
    const auto modes = LoadOperationModes(std::string(TSA_SOURCE_DIR) + "/config/modes.yaml");
    ASSERT_TRUE(modes.status.ok) << modes.status.reason;
    tables_ = new PaperTables(RunPaperTables(*simulator_, modes.modes));
  }
  static void TearDownTestSuite() {
    delete tables_;
    delete simulator_;
    delete model_;
    delete params_;
  }
  static VehicleParams* params_;
  static VehicleModel* model_;
  static Simulator* simulator_;
  static PaperTables* tables_;
};
VehicleParams* PaperReproductionTest::params_ = nullptr;
VehicleModel* PaperReproductionTest::model_ = nullptr;
Simulator* PaperReproductionTest::simulator_ = nullptr;
PaperTables* PaperReproductionTest::tables_ = nullptr;

TEST_F(PaperReproductionTest, EveryDecisionIsWithinItsLimitAndCap) {
  ASSERT_EQ(tables_->table2.size(), 4u);
  ASSERT_EQ(tables_->table4.size(), 8u);
  for (const auto* table : {&tables_->table2, &tables_->table4}) {
    for (const PaperDecision& d : *table) {
      ASSERT_TRUE(d.search.status.ok) << d.road << " " << d.mode << ": " << d.search.status.reason;
      if (d.search.v_det_mps > 0.0) EXPECT_LE(d.search.a_max_mps2, d.a_lim_mps2) << d.road << " " << d.mode;
      EXPECT_LE(d.search.v_det_mps, 9.0);
    }
  }
}

TEST_F(PaperReproductionTest, TheHigherBumpAndTheRougherRoadAreNotFaster) {
  EXPECT_LT(tables_->table2[1].search.v_det_mps, tables_->table2[0].search.v_det_mps);  // 0.25 m vs 0.20 m
  EXPECT_LE(tables_->table2[3].search.v_det_mps, tables_->table2[2].search.v_det_mps);  // 5096 vs 4096
}

TEST_F(PaperReproductionTest, ModesOrderRetreatAttackDrivingPatrolOnEveryRoad) {
  // table4: for each mode in file order (patrol, driving, attack, retreat), roads 3 and 4.
  for (int road = 0; road < 2; ++road) {
    double previous = -1.0;
    for (int mode = 0; mode < 4; ++mode) {
      const PaperDecision& d = tables_->table4[2 * mode + road];
      EXPECT_GE(d.search.v_det_mps, previous) << d.mode << " on " << d.road;
      previous = d.search.v_det_mps;
    }
  }
}

}  // namespace
}  // namespace tsa
