#include "terrain_speed_arbiter/core/decision/limit_governor.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tsa {
namespace {

LimitGovernorOptions Options(double hold_s, double rate) {
  LimitGovernorOptions options;
  options.hold_time_s = hold_s;
  options.rise_rate_mps2 = rate;
  return options;
}

TEST(LimitGovernor, StartsAtTheFallbackAndRisesOnlyAfterTheHold) {
  LimitGovernor governor(Options(1.0, 2.0));
  EXPECT_DOUBLE_EQ(governor.commanded_mps(), 0.0);
  EXPECT_DOUBLE_EQ(governor.Update(6.0, 10.0), 0.0);
  EXPECT_DOUBLE_EQ(governor.Update(6.0, 10.5), 0.0);  // held
  EXPECT_DOUBLE_EQ(governor.Update(6.0, 11.0), 0.0);  // the hold ends now; the ramp starts here
  EXPECT_DOUBLE_EQ(governor.Update(6.0, 11.5), 1.0);  // half a second at 2 m/s^2
  EXPECT_DOUBLE_EQ(governor.Update(6.0, 13.0), 4.0);
  EXPECT_DOUBLE_EQ(governor.Update(6.0, 14.0), 6.0);  // capped at the target
}

TEST(LimitGovernor, FallsAtOnceAndRestartsTheHold) {
  LimitGovernor governor(Options(1.0, 10.0));
  governor.Update(5.0, 0.0);
  governor.Update(5.0, 1.5);
  ASSERT_DOUBLE_EQ(governor.commanded_mps(), 5.0);
  EXPECT_DOUBLE_EQ(governor.Update(1.5, 1.6), 1.5);  // immediate fall
  EXPECT_DOUBLE_EQ(governor.Update(5.0, 2.1), 1.5);  // held after the fall
  EXPECT_DOUBLE_EQ(governor.Update(5.0, 2.7), 2.5);  // 0.1 s of ramp at 10 m/s^2 after the hold
  EXPECT_DOUBLE_EQ(governor.Update(5.0, 3.0), 5.0);
}

TEST(LimitGovernor, InvalidTargetsMeanStop) {
  LimitGovernor governor(Options(0.0, 100.0));
  governor.Update(4.0, 0.0);
  governor.Update(4.0, 1.0);
  EXPECT_DOUBLE_EQ(governor.Update(std::nan(""), 1.1), 0.0);
  EXPECT_DOUBLE_EQ(governor.Update(-3.0, 1.2), 0.0);
  EXPECT_DOUBLE_EQ(governor.Update(4.0, std::nan("")), 0.0);
}

TEST(LimitGovernor, TimeRunningBackwardNeverRaisesTheLimit) {
  LimitGovernor governor(Options(1.0, 100.0));
  governor.Update(3.0, 100.0);
  governor.Update(3.0, 102.0);
  ASSERT_DOUBLE_EQ(governor.commanded_mps(), 3.0);
  EXPECT_DOUBLE_EQ(governor.Update(8.0, 5.0), 3.0);  // bag loop: clock back to 5 s
  EXPECT_DOUBLE_EQ(governor.Update(8.0, 5.5), 3.0);  // the hold restarted at 5 s
  EXPECT_DOUBLE_EQ(governor.Update(8.0, 6.0), 3.0);
  EXPECT_DOUBLE_EQ(governor.Update(8.0, 6.1), 8.0);
}

TEST(LimitGovernor, RejectsInvalidOptions) {
  EXPECT_THROW(LimitGovernor(Options(-1.0, 1.0)), std::invalid_argument);
  EXPECT_THROW(LimitGovernor(Options(1.0, 0.0)), std::invalid_argument);
  LimitGovernorOptions options;
  options.initial_limit_mps = std::nan("");
  EXPECT_THROW(LimitGovernor{options}, std::invalid_argument);
}

}  // namespace
}  // namespace tsa
