#include "terrain_speed_arbiter/core/decision/fail_safe_supervisor.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tsa {
namespace {

FailSafeOptions Options() {
  FailSafeOptions options;
  options.map_timeout_s = 1.0;
  options.path_timeout_s = 2.0;
  options.decision_timeout_s = 2.0;
  options.fallback_speed_mps = 0.0;
  options.governor.hold_time_s = 0.0;
  options.governor.rise_rate_mps2 = 100.0;
  return options;
}

bool Says(const SupervisorOutput& out, const std::string& part) { return out.reason.find(part) != std::string::npos; }

// A supervisor with fresh inputs at t = 10 s and a decision of 6 m/s.
FailSafeSupervisor Running() {
  FailSafeSupervisor supervisor(Options());
  EXPECT_TRUE(supervisor.MapReceived(10.0, 10.0).ok);
  EXPECT_TRUE(supervisor.PathReceived(10.0, 10.0).ok);
  supervisor.DecisionMade(Status::Ok(), 6.0, false, "", 10.0);
  supervisor.Step(10.0, Status::Ok(), Status::Ok());
  return supervisor;
}

TEST(FailSafeSupervisor, BeforeAnyInputItCommandsTheFallback) {
  FailSafeSupervisor supervisor(Options());
  const auto out = supervisor.Step(1.0, Status::Ok(), Status::Ok());
  EXPECT_EQ(out.status, ArbiterStatus::kFailsafe);
  EXPECT_DOUBLE_EQ(out.commanded_speed_mps, 0.0);
  EXPECT_TRUE(Says(out, "map: no valid data"));
}

TEST(FailSafeSupervisor, FreshInputsCommandTheDecision) {
  FailSafeSupervisor supervisor = Running();
  const auto out = supervisor.Step(10.5, Status::Ok(), Status::Ok());
  EXPECT_EQ(out.status, ArbiterStatus::kOk);
  EXPECT_DOUBLE_EQ(out.commanded_speed_mps, 6.0);
  EXPECT_TRUE(out.reason.empty());
}

TEST(FailSafeSupervisor, EachFaultFallsBackAtOnceWithItsReason) {
  struct Fault {
    const char* name;
    double now_s;
    Status database;
    Status tf;
    const char* reason;
  };
  const Fault faults[] = {
      {"stale map", 11.5, Status::Ok(), Status::Ok(), "map: last received"},
      {"database", 10.5, Status::Failure("cannot open database file"), Status::Ok(), "database: cannot open"},
      {"tf", 10.5, Status::Ok(), Status::Failure("no transform map -> base_link"), "tf: no transform"},
  };
  for (const Fault& fault : faults) {
    FailSafeSupervisor supervisor = Running();
    const auto out = supervisor.Step(fault.now_s, fault.database, fault.tf);
    EXPECT_EQ(out.status, ArbiterStatus::kFailsafe) << fault.name;
    EXPECT_DOUBLE_EQ(out.commanded_speed_mps, 0.0) << fault.name;
    EXPECT_TRUE(Says(out, fault.reason)) << fault.name << ": " << out.reason;
  }
}

TEST(FailSafeSupervisor, StalePathAloneFallsBack) {
  FailSafeSupervisor supervisor = Running();
  ASSERT_TRUE(supervisor.MapReceived(12.4, 12.4).ok);
  const auto out = supervisor.Step(12.5, Status::Ok(), Status::Ok());
  EXPECT_EQ(out.status, ArbiterStatus::kFailsafe);
  EXPECT_TRUE(Says(out, "path: last received")) << out.reason;
}

TEST(FailSafeSupervisor, AFutureStampedMapIsNotFresh) {
  FailSafeSupervisor supervisor(Options());
  EXPECT_FALSE(supervisor.MapReceived(50.0, 10.0).ok);
  EXPECT_TRUE(supervisor.PathReceived(10.0, 10.0).ok);
  supervisor.DecisionMade(Status::Ok(), 6.0, false, "", 10.0);
  const SupervisorOutput out = supervisor.Step(10.1, Status::Ok(), Status::Ok());
  EXPECT_EQ(out.status, ArbiterStatus::kFailsafe);
  EXPECT_TRUE(Says(out, "map: no valid data received; the last one was rejected: header stamp 50 s is in the future"))
      << out.reason;
}

TEST(FailSafeSupervisor, FutureStampedMapsAfterGoodOnesAreNamedWhenTheGoodOneAgesOut) {
  FailSafeSupervisor supervisor = Running();
  EXPECT_FALSE(supervisor.MapReceived(20.5, 10.5).ok);
  EXPECT_EQ(supervisor.Step(10.5, Status::Ok(), Status::Ok()).status, ArbiterStatus::kOk);  // the good map stands
  EXPECT_TRUE(supervisor.PathReceived(11.0, 11.0).ok);
  const SupervisorOutput out = supervisor.Step(11.2, Status::Ok(), Status::Ok());
  EXPECT_EQ(out.status, ArbiterStatus::kFailsafe);
  EXPECT_EQ(out.commanded_speed_mps, 0.0);
  EXPECT_TRUE(Says(out, "map: last received")) << out.reason;
  EXPECT_TRUE(Says(out, "is in the future")) << out.reason;
}

TEST(FailSafeSupervisor, FailedOrLateDecisionsFallBack) {
  FailSafeSupervisor failed = Running();
  failed.DecisionMade(Status::Failure("simulation diverged"), 6.0, false, "", 10.2);
  const auto out = failed.Step(10.3, Status::Ok(), Status::Ok());
  EXPECT_EQ(out.status, ArbiterStatus::kFailsafe);
  EXPECT_TRUE(Says(out, "simulation diverged"));

  FailSafeSupervisor late = Running();
  for (double t = 10.5; t <= 12.6; t += 0.5) {  // inputs stay fresh, no new decision
    ASSERT_TRUE(late.MapReceived(t, t).ok);
    ASSERT_TRUE(late.PathReceived(t, t).ok);
  }
  const auto late_out = late.Step(12.6, Status::Ok(), Status::Ok());
  EXPECT_EQ(late_out.status, ArbiterStatus::kFailsafe);
  EXPECT_TRUE(Says(late_out, "last decision")) << late_out.reason;
}

TEST(FailSafeSupervisor, DegradedDecisionStandsWithItsNote) {
  FailSafeSupervisor supervisor = Running();
  supervisor.DecisionMade(Status::Ok(), 4.0, true, "verification over budget: database answer with margin", 10.2);
  const auto out = supervisor.Step(10.3, Status::Ok(), Status::Ok());
  EXPECT_EQ(out.status, ArbiterStatus::kDegraded);
  EXPECT_DOUBLE_EQ(out.commanded_speed_mps, 4.0);
  EXPECT_TRUE(Says(out, "verification over budget"));
}

TEST(FailSafeSupervisor, BadInputNeverRaisesTheSpeedEvenWithAHigherFallback) {
  FailSafeOptions options = Options();
  options.fallback_speed_mps = 2.0;
  FailSafeSupervisor supervisor(options);
  ASSERT_TRUE(supervisor.MapReceived(10.0, 10.0).ok);
  ASSERT_TRUE(supervisor.PathReceived(10.0, 10.0).ok);
  supervisor.DecisionMade(Status::Ok(), 0.5, false, "", 10.0);
  EXPECT_DOUBLE_EQ(supervisor.Step(10.1, Status::Ok(), Status::Ok()).commanded_speed_mps, 0.5);
  const auto stale = supervisor.Step(11.5, Status::Ok(), Status::Ok());
  EXPECT_EQ(stale.status, ArbiterStatus::kFailsafe);
  EXPECT_DOUBLE_EQ(stale.commanded_speed_mps, 0.5);  // not the 2 m/s fallback
  EXPECT_DOUBLE_EQ(supervisor.Step(20.0, Status::Ok(), Status::Ok()).commanded_speed_mps, 0.5);
}

TEST(FailSafeSupervisor, RecoveryRisesOnlyAfterTheHold) {
  FailSafeOptions options = Options();
  options.governor.hold_time_s = 1.0;
  options.governor.rise_rate_mps2 = 2.0;
  FailSafeSupervisor supervisor(options);
  double speed = 0.0;
  for (double t = 10.0; t <= 14.01; t += 0.1) {
    ASSERT_TRUE(supervisor.MapReceived(t, t).ok);
    ASSERT_TRUE(supervisor.PathReceived(t, t).ok);
    supervisor.DecisionMade(Status::Ok(), 6.0, false, "", t);
    const double commanded = supervisor.Step(t, Status::Ok(), Status::Ok()).commanded_speed_mps;
    EXPECT_GE(commanded, speed - 1e-12);            // monotone rise
    EXPECT_LE(commanded - speed, 2.0 * 0.1 + 1e-9);  // at most the rise rate
    if (t < 11.0 - 1e-9) EXPECT_DOUBLE_EQ(commanded, 0.0);  // held for a second
    speed = commanded;
  }
  EXPECT_NEAR(speed, 6.0, 1e-9);
}

// A bag played with --loop (or a simulator restarted) sets the clock back: the inputs and the decision
// "received later" than now cannot be fresh, so the supervisor falls back at once, names the input, and
// rises again only through the hold, once inputs of the new timeline arrive.
TEST(FailSafeSupervisor, SimTimeResetFallsBackUntilFreshInputsOfTheNewTimeline) {
  FailSafeOptions options = Options();
  options.governor.hold_time_s = 1.0;
  FailSafeSupervisor supervisor(options);
  for (double t = 60.0; t <= 70.01; t += 0.1) {
    ASSERT_TRUE(supervisor.MapReceived(t, t).ok);
    ASSERT_TRUE(supervisor.PathReceived(t, t).ok);
    supervisor.DecisionMade(Status::Ok(), 6.0, false, "", t);
    supervisor.Step(t, Status::Ok(), Status::Ok());
  }
  ASSERT_DOUBLE_EQ(supervisor.Step(70.0, Status::Ok(), Status::Ok()).commanded_speed_mps, 6.0);
  const auto after_reset = supervisor.Step(0.5, Status::Ok(), Status::Ok());  // the bag starts again
  EXPECT_EQ(after_reset.status, ArbiterStatus::kFailsafe);
  EXPECT_DOUBLE_EQ(after_reset.commanded_speed_mps, 0.0);
  EXPECT_TRUE(Says(after_reset, "map")) << after_reset.reason;
  // Inputs of the new timeline, but the decision is the old timeline's: still no speed.
  ASSERT_TRUE(supervisor.MapReceived(0.6, 0.6).ok);
  ASSERT_TRUE(supervisor.PathReceived(0.6, 0.6).ok);
  const auto old_decision = supervisor.Step(0.7, Status::Ok(), Status::Ok());
  EXPECT_EQ(old_decision.status, ArbiterStatus::kFailsafe) << old_decision.reason;
  EXPECT_DOUBLE_EQ(old_decision.commanded_speed_mps, 0.0);
  // A decision of the new timeline stands, and the limit rises only after the hold.
  supervisor.DecisionMade(Status::Ok(), 6.0, false, "", 0.8);
  EXPECT_DOUBLE_EQ(supervisor.Step(0.9, Status::Ok(), Status::Ok()).commanded_speed_mps, 0.0);
}

// Stamps jumping backward while the clock runs on (a bag replayed without --clock, a republished old
// message): the stale stamp is refused, and once the last good arrival ages out the limit falls.
TEST(FailSafeSupervisor, StampsJumpingBackwardAreRefusedAndAgeOut) {
  FailSafeSupervisor supervisor = Running();
  EXPECT_FALSE(supervisor.MapReceived(5.0, 10.4).ok);
  EXPECT_FALSE(supervisor.PathReceived(5.0, 10.4).ok);
  EXPECT_EQ(supervisor.Step(10.5, Status::Ok(), Status::Ok()).status, ArbiterStatus::kOk);  // the 10 s map stands
  EXPECT_FALSE(supervisor.MapReceived(5.1, 11.4).ok);
  const auto out = supervisor.Step(11.5, Status::Ok(), Status::Ok());
  EXPECT_EQ(out.status, ArbiterStatus::kFailsafe);
  EXPECT_DOUBLE_EQ(out.commanded_speed_mps, 0.0);
  EXPECT_TRUE(Says(out, "map")) << out.reason;
}

// CPU starved: decisions come late. The last limit stands while it and the inputs are fresh, and falls
// at once when either ages out, even if a late decision then arrives with inputs gone stale.
TEST(FailSafeSupervisor, LateDecisionsStandOnlyWhileTheInputsAreFresh) {
  FailSafeSupervisor supervisor = Running();
  ASSERT_TRUE(supervisor.MapReceived(10.8, 10.8).ok);
  ASSERT_TRUE(supervisor.PathReceived(10.8, 10.8).ok);
  EXPECT_DOUBLE_EQ(supervisor.Step(11.5, Status::Ok(), Status::Ok()).commanded_speed_mps, 6.0);  // 1.5 s old decision
  const auto stale_inputs = supervisor.Step(11.9, Status::Ok(), Status::Ok());  // map 1.1 s old
  EXPECT_EQ(stale_inputs.status, ArbiterStatus::kFailsafe);
  EXPECT_DOUBLE_EQ(stale_inputs.commanded_speed_mps, 0.0);
  supervisor.DecisionMade(Status::Ok(), 6.0, false, "", 11.95);  // the late decision on the old inputs
  const auto late = supervisor.Step(12.0, Status::Ok(), Status::Ok());
  EXPECT_EQ(late.status, ArbiterStatus::kFailsafe);
  EXPECT_DOUBLE_EQ(late.commanded_speed_mps, 0.0);
}

// Live tuning: a new fallback speed, hold time and rise rate take effect from the next cycle, the state
// kept; invalid tuning is refused and changes nothing.
TEST(FailSafeSupervisor, TuningTakesEffectNextCycleAndInvalidTuningIsRefused) {
  FailSafeSupervisor supervisor = Running();
  ASSERT_DOUBLE_EQ(supervisor.Step(10.08, Status::Ok(), Status::Ok()).commanded_speed_mps, 6.0);
  FailSafeOptions tuned = Options();
  tuned.governor.hold_time_s = 1.0;
  tuned.governor.rise_rate_mps2 = 1.0;
  tuned.fallback_speed_mps = 0.5;
  ASSERT_TRUE(supervisor.SetTuning(tuned).ok);
  EXPECT_DOUBLE_EQ(supervisor.Step(10.1, Status::Ok(), Status::Ok()).commanded_speed_mps, 6.0);  // the decision stands
  supervisor.DecisionMade(Status::Ok(), 2.0, false, "", 10.2);
  EXPECT_DOUBLE_EQ(supervisor.Step(10.2, Status::Ok(), Status::Ok()).commanded_speed_mps, 2.0);  // falls at once
  supervisor.DecisionMade(Status::Ok(), 6.0, false, "", 10.5);
  EXPECT_DOUBLE_EQ(supervisor.Step(10.5, Status::Ok(), Status::Ok()).commanded_speed_mps, 2.0);  // held (1 s)
  ASSERT_TRUE(supervisor.MapReceived(10.9, 10.9).ok);
  ASSERT_TRUE(supervisor.PathReceived(10.9, 10.9).ok);
  EXPECT_DOUBLE_EQ(supervisor.Step(11.1, Status::Ok(), Status::Ok()).commanded_speed_mps, 2.0);  // still held
  const double rising = supervisor.Step(11.7, Status::Ok(), Status::Ok()).commanded_speed_mps;
  EXPECT_GT(rising, 2.0);
  EXPECT_LE(rising, 2.0 + 1.0 * (11.7 - 11.1) + 1e-9);  // at 1 m/s^2, not 100
  // The fallback: 0.5 m/s once the inputs age out (never above what stands).
  const auto stale = supervisor.Step(13.0, Status::Ok(), Status::Ok());
  EXPECT_EQ(stale.status, ArbiterStatus::kFailsafe);
  EXPECT_DOUBLE_EQ(stale.commanded_speed_mps, 0.5);
  FailSafeOptions bad = tuned;
  bad.governor.rise_rate_mps2 = 0.0;
  EXPECT_FALSE(supervisor.SetTuning(bad).ok);
  bad = tuned;
  bad.fallback_speed_mps = std::nan("");
  const Status refused = supervisor.SetTuning(bad);
  EXPECT_FALSE(refused.ok);
  EXPECT_NE(refused.reason.find("fallback"), std::string::npos) << refused.reason;
  EXPECT_DOUBLE_EQ(supervisor.Step(13.1, Status::Ok(), Status::Ok()).commanded_speed_mps, 0.5);
}

// A change of settings holds the target at what is commanded until a decision made with the change: a
// mode switched to a faster one meanwhile (its speed decided with the old settings) waits, a slower one
// falls at once; after the release the limit rises as the governor lets it.
TEST(FailSafeSupervisor, ASettingsChangeHoldsTheLimitUntilItsDecision) {
  FailSafeSupervisor supervisor = Running();
  ASSERT_DOUBLE_EQ(supervisor.Step(10.08, Status::Ok(), Status::Ok()).commanded_speed_mps, 6.0);
  supervisor.HoldForSettingsChange();
  EXPECT_TRUE(supervisor.settings_hold());
  supervisor.DecisionMade(Status::Ok(), 9.0, false, "", 10.1);  // the faster mode's old decision
  const auto held = supervisor.Step(10.1, Status::Ok(), Status::Ok());
  EXPECT_DOUBLE_EQ(held.commanded_speed_mps, 6.0);
  EXPECT_TRUE(Says(held, "held at 6 m/s until a decision made with the new settings")) << held.reason;
  supervisor.DecisionMade(Status::Ok(), 4.0, false, "", 10.2);  // lower: at once
  EXPECT_DOUBLE_EQ(supervisor.Step(10.2, Status::Ok(), Status::Ok()).commanded_speed_mps, 4.0);
  supervisor.HoldForSettingsChange();  // a second change: the lower hold stands
  supervisor.DecisionMade(Status::Ok(), 9.0, false, "", 10.3);
  EXPECT_DOUBLE_EQ(supervisor.Step(10.3, Status::Ok(), Status::Ok()).commanded_speed_mps, 4.0);
  supervisor.ReleaseSettingsHold();
  supervisor.DecisionMade(Status::Ok(), 9.0, false, "", 10.4);
  EXPECT_DOUBLE_EQ(supervisor.Step(10.5, Status::Ok(), Status::Ok()).commanded_speed_mps, 9.0);
}

TEST(FailSafeSupervisor, RejectsInvalidOptions) {
  FailSafeOptions options = Options();
  options.map_timeout_s = 0.0;
  EXPECT_THROW(FailSafeSupervisor{options}, std::invalid_argument);
  options = Options();
  options.fallback_speed_mps = -1.0;
  EXPECT_THROW(FailSafeSupervisor{options}, std::invalid_argument);
}

}  // namespace
}  // namespace tsa
