#include "terrain_speed_arbiter/core/dynamics/dads_tyre.h"

#include <gtest/gtest.h>

namespace tsa {
namespace {

TEST(DadsLongitudinalFriction, MatchesTheCurveAtItsBreakpoints) {
  const double mu = 0.8;
  EXPECT_DOUBLE_EQ(DadsLongitudinalFriction(0.0, mu), 0.0);
  EXPECT_NEAR(DadsLongitudinalFriction(0.1, mu), 1.05 * mu * 0.5, 1e-15);
  EXPECT_NEAR(DadsLongitudinalFriction(0.2, mu), 1.05 * mu, 1e-15);       // peak reached
  EXPECT_NEAR(DadsLongitudinalFriction(0.2 - 1e-12, mu), 1.05 * mu, 1e-11);  // continuous at 0.2
  EXPECT_NEAR(DadsLongitudinalFriction(0.25, mu), 1.05 * mu, 1e-15);
  EXPECT_NEAR(DadsLongitudinalFriction(0.375, mu), 1.025 * mu, 1e-15);    // half way down
  EXPECT_NEAR(DadsLongitudinalFriction(0.5 - 1e-12, mu), mu, 1e-11);     // continuous at 0.5
  EXPECT_NEAR(DadsLongitudinalFriction(0.5, mu), mu, 1e-15);
  EXPECT_NEAR(DadsLongitudinalFriction(1.0, mu), mu, 1e-15);
  // Odd: braking slip gives the opposite force.
  EXPECT_NEAR(DadsLongitudinalFriction(-0.3, mu), -DadsLongitudinalFriction(0.3, mu), 1e-15);
}

TEST(DadsLateralForce, PolynomialStartsAtCorneringStiffnessAndSaturatesSmoothly) {
  const double c = 40000.0, mu = 0.8, fn = 2700.0;
  const double saturation = 3.0 * mu * fn / c;
  EXPECT_NEAR(DadsLateralForce(1e-6, fn, c, mu) / 1e-6, c, 1e-3 * c);
  EXPECT_NEAR(DadsLateralForce(saturation, fn, c, mu), mu * fn, 1e-9);
  EXPECT_NEAR(DadsLateralForce(2.0 * saturation, fn, c, mu), mu * fn, 1e-12);
  // Zero slope at saturation: the force just below it is flat to second order.
  const double h = 1e-4 * saturation;
  EXPECT_NEAR(DadsLateralForce(saturation - h, fn, c, mu), mu * fn, 1e-6 * mu * fn);
  const double a = 0.5 * saturation;
  const double expected = c * a - c * c * a * a / (3.0 * mu * fn) + c * c * c * a * a * a / (27.0 * mu * mu * fn * fn);
  EXPECT_NEAR(DadsLateralForce(a, fn, c, mu), expected, 1e-9);
  EXPECT_NEAR(DadsLateralForce(-a, fn, c, mu), -expected, 1e-9);
  EXPECT_DOUBLE_EQ(DadsLateralForce(0.1, 0.0, c, mu), 0.0);
}

TEST(SlipRatio, IsBoundedAndUsesTheSpeedFloor) {
  EXPECT_DOUBLE_EQ(SlipRatio(5.0, 5.0, 0.1), 0.0);
  EXPECT_DOUBLE_EQ(SlipRatio(5.0, 0.0, 0.1), 1.0);    // spinning in place
  EXPECT_DOUBLE_EQ(SlipRatio(0.0, 5.0, 0.1), -1.0);   // locked wheel
  EXPECT_NEAR(SlipRatio(0.01, 0.0, 0.1), 0.1, 1e-15);  // below the floor
  EXPECT_NEAR(SlipRatio(5.5, 5.0, 0.1), 0.5 / 5.5, 1e-15);
}

}  // namespace
}  // namespace tsa
