#include "terrain_speed_arbiter/core/decision/model_check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace tsa {
namespace {

// A stretch every 10 m at 3 m/s whose measured criterion is `ratio` x a prediction of 5 m/s^2.
ModelCheckSample Stretch(int k, double ratio) {
  ModelCheckSample sample;
  sample.s_start_m = 10.0 * k;
  sample.s_end_m = 10.0 * (k + 1);
  sample.speed_mps = 3.0;
  sample.predicted = 5.0;
  sample.measured = 5.0 * ratio;
  return sample;
}

// Ratios scattered log-normally about `scale` (the road-to-road spread of a peak on random roads).
double NoisyRatio(double scale, double log_spread, std::mt19937_64* rng) {
  std::normal_distribution<double> normal(0.0, log_spread);
  return scale * std::exp(normal(*rng));
}

TEST(ModelCheckEstimator, StartsAtTheModelAndScaleOne) {
  const ModelCheckEstimator check;
  EXPECT_EQ(check.estimate().stretches, 0);
  EXPECT_EQ(check.estimate().ratio, 1.0);
  EXPECT_EQ(check.estimate().scale, 1.0);
  EXPECT_FALSE(check.estimate().warn);
}

// A vehicle 30 % rougher than its model: the estimate reaches 1.3 +- 0.1 and the scale follows it up.
TEST(ModelCheckEstimator, ARougherVehicleIsFoundAndTheScaleRisesToIt) {
  std::mt19937_64 rng(20261224);
  ModelCheckEstimator check;
  int reached_at = -1;
  for (int k = 0; k < 60; ++k) {
    ASSERT_TRUE(check.Add(Stretch(k, NoisyRatio(1.3, 0.15, &rng))).ok);
    if (reached_at < 0 && std::abs(check.estimate().ratio - 1.3) <= 0.1) reached_at = k + 1;
    if (k >= 20) {
      EXPECT_NEAR(check.estimate().ratio, 1.3, 0.1) << "after " << k + 1 << " stretches";
      EXPECT_GE(check.estimate().scale, check.estimate().ratio - 1e-12);  // up at once, down slowly
      EXPECT_NEAR(check.estimate().scale, 1.3, 0.1) << "after " << k + 1 << " stretches";
    }
  }
  ASSERT_GT(reached_at, 0);
  EXPECT_LE(reached_at, 15);
  EXPECT_LE(check.estimate().lower, 1.3);
  EXPECT_GE(check.estimate().upper, 1.3);
}

// A vehicle that is its model: over 200 stretches with a spread of 0.1 in ln(ratio) the estimate stays within
// 1 +- 0.1 once the window is full (its standard error there is 0.022), and the scale within [1, 1.05].
TEST(ModelCheckEstimator, AVehicleAsModelledKeepsScaleOne) {
  std::mt19937_64 rng(7);
  ModelCheckEstimator check;
  for (int k = 0; k < 200; ++k) {
    ASSERT_TRUE(check.Add(Stretch(k, NoisyRatio(1.0, 0.1, &rng))).ok);
    if (k >= 20) {
      EXPECT_NEAR(check.estimate().ratio, 1.0, 0.1) << "after " << k + 1 << " stretches";
    }
    EXPECT_GE(check.estimate().scale, 1.0);
    EXPECT_LE(check.estimate().scale, 1.05) << "after " << k + 1 << " stretches";
  }
}

// The interval holds the truth as often as it says (500 seeds, 20 stretches each, spread 0.2).
TEST(ModelCheckEstimator, TheIntervalCoversTheTruthAtItsConfidence) {
  ModelCheckOptions options;
  options.prior_weight = 0.0;  // the interval of the data alone
  int covered = 0;
  const int seeds = 500;
  for (int seed = 0; seed < seeds; ++seed) {
    std::mt19937_64 rng(1000 + seed);
    ModelCheckEstimator check(options);
    for (int k = 0; k < 20; ++k) check.Add(Stretch(k, NoisyRatio(1.2, 0.2, &rng)));
    if (check.estimate().lower <= 1.2 && 1.2 <= check.estimate().upper) ++covered;
  }
  const double share = static_cast<double>(covered) / seeds;
  EXPECT_GE(share, 0.85);
  EXPECT_LE(share, 0.97);
}

// Once the vehicle is as modelled again the scale comes down by at most max_fall_per_stretch a stretch.
TEST(ModelCheckEstimator, TheScaleFallsSlowly) {
  ModelCheckEstimator check;
  for (int k = 0; k < 20; ++k) check.Add(Stretch(k, 1.5));
  ASSERT_NEAR(check.estimate().scale, check.estimate().ratio, 1e-12);
  ASSERT_GT(check.estimate().scale, 1.35);
  double before = check.estimate().scale;
  for (int k = 20; k < 60; ++k) {
    check.Add(Stretch(k, 1.0));
    EXPECT_GE(check.estimate().scale, before - check.options().max_fall_per_stretch - 1e-12);
    EXPECT_LE(check.estimate().scale, before + 1e-12);
    before = check.estimate().scale;
  }
  EXPECT_LT(check.estimate().ratio, 1.05);
  EXPECT_GT(check.estimate().scale, 1.0);  // still falling

  ModelCheckOptions may_lower;
  may_lower.min_scale = 0.8;
  may_lower.max_fall_per_stretch = 1.0;
  ModelCheckEstimator smoother(may_lower);
  for (int k = 0; k < 20; ++k) smoother.Add(Stretch(k, 0.85));
  EXPECT_NEAR(smoother.estimate().scale, smoother.estimate().ratio, 1e-12);
  EXPECT_LT(smoother.estimate().scale, 0.9);
  ModelCheckEstimator floor_one;
  for (int k = 0; k < 20; ++k) floor_one.Add(Stretch(k, 0.5));
  EXPECT_EQ(floor_one.estimate().scale, 1.0);
}

// One stretch far off (a pothole the map missed) moves the robust estimate little.
TEST(ModelCheckEstimator, OneOutlyingStretchMovesTheEstimateLittle) {
  ModelCheckEstimator check;
  for (int k = 0; k < 15; ++k) check.Add(Stretch(k, k % 2 == 0 ? 1.05 : 0.95));
  check.Add(Stretch(15, 5.0));
  EXPECT_LT(check.estimate().ratio, 1.1);
  EXPECT_NEAR(check.estimate().latest_ratio, 5.0, 1e-12);
}

// Stretches that disagree with each other and with the prior (two tight clusters, the estimate between
// them): the interval is wide, finite, and holds the estimate.
TEST(ModelCheckEstimator, StretchesThatDisagreeGiveAWideFiniteInterval) {
  ModelCheckEstimator check;
  const double ratios[] = {0.7, 1.5, 1.25, 1.29, 1.28, 1.31};
  for (int k = 0; k < 6; ++k) ASSERT_TRUE(check.Add(Stretch(k, ratios[k])).ok);
  const ModelCheckEstimate& e = check.estimate();
  EXPECT_TRUE(std::isfinite(e.lower) && std::isfinite(e.upper)) << e.lower << " .. " << e.upper;
  EXPECT_GT(e.lower, 0.0);
  EXPECT_LT(e.lower, e.ratio);
  EXPECT_GT(e.upper, e.ratio);
}

TEST(ModelCheckEstimator, WarnsAfterSeveralStretchesInARowAboveTheMargin) {
  ModelCheckEstimator check;
  check.Add(Stretch(0, 1.4));
  check.Add(Stretch(1, 1.4));
  EXPECT_FALSE(check.estimate().warn);
  check.Add(Stretch(2, 1.4));
  EXPECT_TRUE(check.estimate().warn);
  EXPECT_EQ(check.estimate().exceeding_in_a_row, 3);
  check.Add(Stretch(3, 1.2));  // within the 25 %
  EXPECT_FALSE(check.estimate().warn);
  EXPECT_EQ(check.estimate().exceeding_in_a_row, 0);
}

// Bad samples are refused with the reason, counted, and change nothing else.
TEST(ModelCheckEstimator, BadSamplesAreRefusedAndChangeNothing) {
  ModelCheckEstimator check;
  for (int k = 0; k < 10; ++k) check.Add(Stretch(k, 1.4));
  const ModelCheckEstimate before = check.estimate();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ModelCheckSample bad[6] = {Stretch(10, 1.0), Stretch(10, 1.0), Stretch(10, 1.0), Stretch(10, 1.0), Stretch(10, 1.0), Stretch(10, 1.0)};
  bad[0].measured = nan;
  bad[1].predicted = 0.0;
  bad[2].measured = -1.0;
  bad[3].speed_mps = 0.0;
  bad[4].s_end_m = bad[4].s_start_m;
  bad[5].predicted = std::numeric_limits<double>::infinity();
  for (const ModelCheckSample& sample : bad) {
    const Status status = check.Add(sample);
    EXPECT_FALSE(status.ok);
    EXPECT_FALSE(status.reason.empty());
  }
  EXPECT_EQ(check.estimate().refused, 6);
  EXPECT_EQ(check.estimate().last_refusal, "prediction not finite and > 0");
  EXPECT_EQ(check.estimate().accepted, before.accepted);
  EXPECT_EQ(check.estimate().ratio, before.ratio);
  EXPECT_EQ(check.estimate().scale, before.scale);
  EXPECT_EQ(check.estimate().exceeding_in_a_row, before.exceeding_in_a_row);
}

TEST(ModelCheckEstimator, RefusesInvalidOptions) {
  const auto refused = [](auto change) {
    ModelCheckOptions options;
    change(&options);
    std::string why;
    EXPECT_FALSE(options.IsValid(&why));
    EXPECT_THROW(ModelCheckEstimator{options}, std::invalid_argument);
    return why;
  };
  EXPECT_NE(refused([](ModelCheckOptions* o) { o->window_stretches = 1; }).find("window_stretches"), std::string::npos);
  EXPECT_NE(refused([](ModelCheckOptions* o) { o->confidence = 1.0; }).find("confidence"), std::string::npos);
  EXPECT_NE(refused([](ModelCheckOptions* o) { o->min_scale = 3.0; }).find("min_scale"), std::string::npos);
  EXPECT_NE(refused([](ModelCheckOptions* o) { o->max_scale = 0.9; }).find("max_scale"), std::string::npos);
  EXPECT_NE(refused([](ModelCheckOptions* o) { o->prior_weight = std::nan(""); }).find("prior_weight"), std::string::npos);
  std::string why;
  EXPECT_TRUE(ModelCheckOptions{}.IsValid(&why)) << why;
}

}  // namespace
}  // namespace tsa
