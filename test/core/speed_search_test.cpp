#include "terrain_speed_arbiter/core/decision/speed_search.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tsa {
namespace {

AccelAtSpeed Analytic(std::function<double(double)> a_of_v, int* calls = nullptr) {
  return [a_of_v, calls](double v) {
    if (calls != nullptr) ++*calls;
    return AccelSample{Status::Ok(), a_of_v(v)};
  };
}

constexpr double kG = 9.80665;

TEST(SearchSpeed, LinearResponseConvergesToTheLimitFromBelow) {
  const auto result = SearchSpeed(3.0, 2 * kG, 9.0, Analytic([](double v) { return 3.0 * v; }));
  ASSERT_TRUE(result.status.ok) << result.status.reason;
  EXPECT_TRUE(result.converged);
  EXPECT_LE(result.a_max_mps2, 2 * kG);
  EXPECT_GE(result.a_max_mps2, 2 * kG - 0.2);
  EXPECT_NEAR(result.v_det_mps, 2 * kG / 3.0, 0.2 / 3.0);
  EXPECT_LE(result.evaluations - result.check_evaluations, 3);
  EXPECT_TRUE(result.checked_below);
  EXPECT_EQ(result.check_evaluations, 5);  // 1, 2, 4, 5, 6 m/s (3 m/s was V1)
  EXPECT_DOUBLE_EQ(result.v1_mps, 3.0);
  EXPECT_DOUBLE_EQ(result.a1_mps2, 9.0);
  EXPECT_GT(result.v2_mps, result.v1_mps);  // a1 below the limit: V2 is faster
}

TEST(SearchSpeed, GoesSlowerWhenTheFirstGuessExceedsTheLimit) {
  const auto result = SearchSpeed(8.0, 1.4 * kG, 9.0, Analytic([](double v) { return 0.4 * v * v; }));
  ASSERT_TRUE(result.status.ok);
  EXPECT_LT(result.v2_mps, result.v1_mps);
  EXPECT_LE(result.a_max_mps2, 1.4 * kG);
  EXPECT_NEAR(result.v_det_mps, std::sqrt(1.4 * kG / 0.4), 0.05);
}

TEST(SearchSpeed, StopsAtTheCapWhenTheLimitIsNeverReached) {
  const auto result = SearchSpeed(5.0, 2 * kG, 9.0, Analytic([](double v) { return 13.57 + (v - 5.0) * 1.257; }));
  ASSERT_TRUE(result.status.ok);
  EXPECT_DOUBLE_EQ(result.v_det_mps, 9.0);  // like the paper's road 1
  EXPECT_NEAR(result.a_max_mps2, 13.57 + 4 * 1.257, 1e-12);
  EXPECT_LE(result.evaluations - result.check_evaluations, 3);
}

TEST(SearchSpeed, ZeroWhenEvenTheLowestSpeedExceedsTheLimit) {
  const auto result = SearchSpeed(4.0, 0.8 * kG, 3.0, Analytic([](double v) { return 10.0 + v; }));
  ASSERT_TRUE(result.status.ok);
  EXPECT_DOUBLE_EQ(result.v_det_mps, 0.0);  // the paper's patrol mode on the rougher road
  EXPECT_TRUE(std::isnan(result.a_max_mps2));
  EXPECT_DOUBLE_EQ(result.speeds_mps.back(), 0.5);
}

TEST(SearchSpeed, AStepInTheResponseIsBracketedAndBisected) {
  // a jumps over the limit at 4.2 m/s: the secant is useless, the bracket still closes in.
  SpeedSearchOptions options;
  options.max_evaluations = 20;
  const auto result = SearchSpeed(2.0, 10.0, 9.0, Analytic([](double v) { return v < 4.2 ? 2.0 : 30.0; }), options);
  ASSERT_TRUE(result.status.ok);
  EXPECT_TRUE(result.converged);
  EXPECT_LT(result.v_det_mps, 4.2);
  EXPECT_GT(result.v_det_mps, 4.2 - 0.02);
  EXPECT_LE(result.a_max_mps2, 10.0);
}

TEST(SearchSpeed, TheAnswerIsAlwaysAnEvaluatedSafeSpeed) {
  // Wavy, non-monotone responses: whatever the path, v_det was evaluated and is within the limit.
  for (int k = 1; k <= 30; ++k) {
    const double wobble = 0.3 * k;
    const auto a_of_v = [wobble](double v) { return 2.0 * v + 3.0 * std::sin(wobble * v); };
    const auto result = SearchSpeed(1.0 + 0.25 * k, 12.0, 9.0, Analytic(a_of_v));
    ASSERT_TRUE(result.status.ok) << k;
    if (result.v_det_mps > 0.0) {
      EXPECT_LE(a_of_v(result.v_det_mps), 12.0) << k;
      EXPECT_NE(std::find(result.speeds_mps.begin(), result.speeds_mps.end(), result.v_det_mps), result.speeds_mps.end());
    }
    // Within the limit at every check speed below the answer, too.
    EXPECT_TRUE(result.checked_below) << k;
    for (double v = 1.0; v < result.v_det_mps; v += 1.0) EXPECT_LE(a_of_v(v), 12.0) << k << " at " << v;
    EXPECT_LE(result.v_det_mps, 9.0);
  }
}

// a_max need not grow with speed: over a bump the vehicle's pitch and bounce resonate at some speeds. A hump
// above the limit at 3 m/s under an answer of 9 m/s is found by the check below the answer, and the answer
// moves below the hump; without the check the search would stop at the cap.
TEST(SearchSpeed, AResonanceBelowTheAnswerCapsIt) {
  const auto a_of_v = [](double v) { return 10.0 + v + 12.0 * std::exp(-std::pow((v - 3.0) / 0.3, 2)); };
  const double a_lim = 2 * kG;
  const auto result = SearchSpeed(2.0, a_lim, 9.0, Analytic(a_of_v));
  ASSERT_TRUE(result.status.ok) << result.status.reason;
  EXPECT_TRUE(result.checked_below);
  EXPECT_LT(result.v_det_mps, 3.0);
  EXPECT_GT(result.v_det_mps, 2.0);
  EXPECT_LE(a_of_v(result.v_det_mps), a_lim);
  for (double v = result.v_det_mps; v <= 3.0; v += 0.01) {
    if (a_of_v(v) > a_lim) break;
    EXPECT_LT(v - result.v_det_mps, 0.25) << "the answer stops well short of the hump's edge";
  }
  SpeedSearchOptions unchecked;
  unchecked.check_step_mps = 0.0;
  const auto blind = SearchSpeed(2.0, a_lim, 9.0, Analytic(a_of_v), unchecked);
  EXPECT_DOUBLE_EQ(blind.v_det_mps, 9.0);
  EXPECT_FALSE(blind.checked_below);
  EXPECT_EQ(blind.check_evaluations, 0);
}

// The check costs evaluations too: when the budget runs out during it, the answer stands with a flag.
TEST(SearchSpeed, ABudgetSpentDuringTheCheckIsFlagged) {
  double fake_now = 0.0;
  const AccelAtSpeed accel = [&fake_now](double v) {
    fake_now += 0.010;
    return AccelSample{Status::Ok(), v};
  };
  SpeedSearchOptions options;
  options.time_budget_s = 0.035;
  const auto result = SearchSpeed(9.0, 20.0, 9.0, accel, options, [&fake_now] { return fake_now; });
  ASSERT_TRUE(result.status.ok) << result.status.reason;
  EXPECT_DOUBLE_EQ(result.v_det_mps, 9.0);
  EXPECT_TRUE(result.deadline_hit);
  EXPECT_FALSE(result.checked_below);
  EXPECT_EQ(result.check_evaluations, 2);  // 8 and 7 m/s fit in the budget; 6 m/s would not
  EXPECT_NE(result.status.reason.find("before every speed below was checked"), std::string::npos) << result.status.reason;
}

TEST(SearchSpeed, NeverExceedsTheCapOrGoesBelowTheFloor) {
  int calls = 0;
  const auto result = SearchSpeed(50.0, 5.0, 6.0, Analytic([](double v) { return 0.1 * v; }, &calls));
  EXPECT_DOUBLE_EQ(result.v1_mps, 6.0);
  EXPECT_DOUBLE_EQ(result.v_det_mps, 6.0);
  EXPECT_EQ(calls, 1 + 5);  // the cap, then the check speeds 5, 4, 3, 2, 1 m/s
  EXPECT_EQ(result.check_evaluations, 5);
  const auto low = SearchSpeed(-3.0, 5.0, 6.0, Analytic([](double v) { return v; }));
  EXPECT_DOUBLE_EQ(low.v1_mps, 0.5);
  const auto nan_guess = SearchSpeed(std::nan(""), 5.0, 6.0, Analytic([](double v) { return v; }));
  EXPECT_DOUBLE_EQ(nan_guess.v1_mps, 0.5);
}

TEST(SearchSpeed, AFailedEvaluationFailsTheSearchWithItsReason) {
  const AccelAtSpeed flaky = [](double v) {
    if (v > 4.0) return AccelSample{Status::Failure("simulation diverged")};
    return AccelSample{Status::Ok(), v};
  };
  const auto result = SearchSpeed(3.0, 8.0, 9.0, flaky);
  EXPECT_FALSE(result.status.ok);
  EXPECT_NE(result.status.reason.find("simulation diverged"), std::string::npos);
  EXPECT_DOUBLE_EQ(result.v_det_mps, 0.0);
  const AccelAtSpeed nan_source = [](double) { return AccelSample{Status::Ok(), std::nan("")}; };
  EXPECT_FALSE(SearchSpeed(3.0, 8.0, 9.0, nan_source).status.ok);
}

TEST(SearchSpeed, TimeBudgetStopsBeforeAnEvaluationThatWouldOverrun) {
  double fake_now = 0.0;
  const AccelAtSpeed slow = [&fake_now](double v) {
    fake_now += 0.010;  // each evaluation takes 10 ms of the injected clock
    return AccelSample{Status::Ok(), 2.0 * v + 0.3 * v * v};
  };
  SpeedSearchOptions options;
  options.time_budget_s = 0.025;
  options.tolerance_mps2 = 1e-6;
  options.max_evaluations = 50;
  const auto result = SearchSpeed(1.0, 10.0, 9.0, slow, options, [&fake_now] { return fake_now; });
  ASSERT_TRUE(result.status.ok) << result.status.reason;
  EXPECT_TRUE(result.deadline_hit);
  EXPECT_EQ(result.evaluations, 2);
  EXPECT_LE(fake_now, 0.025 + 1e-12);
  EXPECT_DOUBLE_EQ(result.v_det_mps, 1.0);  // the only safe speed evaluated in time
  // No safe speed known when the budget runs out: an explicit failure, not a number.
  const AccelAtSpeed always_high = [&fake_now](double) {
    fake_now += 0.010;
    return AccelSample{Status::Ok(), 100.0};
  };
  fake_now = 0.0;
  options.time_budget_s = 0.015;
  const auto none = SearchSpeed(5.0, 10.0, 9.0, always_high, options, [&fake_now] { return fake_now; });
  EXPECT_FALSE(none.status.ok);
  EXPECT_TRUE(none.deadline_hit);
}

TEST(SearchSpeed, RejectsInvalidArguments) {
  const auto a = Analytic([](double v) { return v; });
  EXPECT_THROW(SearchSpeed(1.0, 0.0, 9.0, a), std::invalid_argument);
  EXPECT_THROW(SearchSpeed(1.0, 5.0, std::nan(""), a), std::invalid_argument);
  EXPECT_THROW(SearchSpeed(1.0, 5.0, 0.2, a), std::invalid_argument);
  EXPECT_THROW(SearchSpeed(1.0, 5.0, 9.0, AccelAtSpeed()), std::invalid_argument);
  SpeedSearchOptions options;
  options.max_evaluations = 1;
  EXPECT_THROW(SearchSpeed(1.0, 5.0, 9.0, a, options), std::invalid_argument);
}

}  // namespace
}  // namespace tsa

namespace tsa {
namespace {

TEST(SearchSpeed, PredictedCostKeepsEvenTheFirstEvaluationWithinTheBudget) {
  int calls = 0;
  SpeedSearchOptions options;
  options.time_budget_s = 0.030;
  options.predicted_evaluation_s = [](double speed_mps) { return 0.2 / speed_mps; };  // slower runs cost more
  double fake_now = 0.0;
  const AccelAtSpeed accel = [&](double v) {
    ++calls;
    fake_now += 0.2 / v;
    return AccelSample{Status::Ok(), v};
  };
  const auto refused = SearchSpeed(2.0, 5.0, 9.0, accel, options, [&] { return fake_now; });  // 0.1 s > 30 ms
  EXPECT_FALSE(refused.status.ok);
  EXPECT_TRUE(refused.deadline_hit);
  EXPECT_EQ(calls, 0);
  const auto fits = SearchSpeed(8.0, 5.0, 9.0, accel, options, [&] { return fake_now; });  // 25 ms fits, then no more
  EXPECT_EQ(calls, 1);
  EXPECT_TRUE(fits.deadline_hit);
  EXPECT_LE(fake_now, 0.025 + 1e-12);
}

}  // namespace
}  // namespace tsa
