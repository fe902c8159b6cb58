#include "terrain_speed_arbiter/core/common/check.h"
#include "terrain_speed_arbiter/core/common/status.h"

#include <gtest/gtest.h>

#include <limits>

namespace tsa {
namespace {

TEST(Require, MessageSaysWhatWasExpectedAndWhatWasGot) {
  try {
    RequirePositive(-2.5, "chassis.mass");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& error) {
    EXPECT_STREQ(error.what(), "chassis.mass: expected a finite value > 0, got -2.5");
  }
}

TEST(Require, RejectsNonFiniteValues) {
  EXPECT_THROW(RequirePositive(std::numeric_limits<double>::quiet_NaN(), "x"), std::invalid_argument);
  EXPECT_THROW(RequireNonNegative(std::numeric_limits<double>::infinity(), "x"), std::invalid_argument);
  EXPECT_THROW(RequireInRange(std::numeric_limits<double>::quiet_NaN(), 0.0, 1.0, "x"), std::invalid_argument);
  EXPECT_NO_THROW(RequireInRange(1.0, 0.0, 1.0, "x"));
  EXPECT_NO_THROW(RequireNonNegative(0.0, "x"));
}

struct ExampleOptions {
  double dt_s = 0.001;  // [s], > 0
  bool IsValid(std::string* why) const {
    if (!(dt_s > 0.0)) return Invalid(why, "dt_s must be > 0");
    return true;
  }
};

TEST(RequireValid, ThrowsWithTheOptionsReason) {
  ExampleOptions options;
  EXPECT_NO_THROW(RequireValid(options, "simulator"));
  options.dt_s = 0.0;
  try {
    RequireValid(options, "simulator");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& error) {
    EXPECT_STREQ(error.what(), "simulator: dt_s must be > 0");
  }
}

TEST(Status, StartsAsFailure) {
  const Status status;
  EXPECT_FALSE(status.ok);
  EXPECT_EQ(status.reason, "not computed");
  EXPECT_TRUE(Status::Ok().ok);
  EXPECT_EQ(Status::Failure("why").reason, "why");
}

}  // namespace
}  // namespace tsa
