#include "terrain_speed_arbiter/core/decision/input_monitor.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tsa {
namespace {

InputMonitor MapMonitor() {
  InputMonitorOptions options;
  options.name = "map";
  options.timeout_s = 1.0;
  options.future_tolerance_s = 0.1;
  return InputMonitor(options);
}

bool Says(const Status& status, const std::string& part) { return status.reason.find(part) != std::string::npos; }

TEST(InputMonitor, AbsentDataIsNotValid) {
  const InputMonitor monitor = MapMonitor();
  EXPECT_FALSE(monitor.Check(5.0).ok);
  EXPECT_TRUE(Says(monitor.Check(5.0), "map: no valid data"));
  EXPECT_TRUE(std::isinf(monitor.AgeS(5.0)));
}

TEST(InputMonitor, FreshDataIsValidUntilTheTimeout) {
  InputMonitor monitor = MapMonitor();
  ASSERT_TRUE(monitor.Record(9.95, 10.0).ok);
  EXPECT_TRUE(monitor.Check(10.5).ok);
  EXPECT_TRUE(monitor.Check(10.9).ok);
  EXPECT_FALSE(monitor.Check(11.01).ok);
  EXPECT_TRUE(Says(monitor.Check(11.01), "ago"));
}

TEST(InputMonitor, OldStampIsStaleEvenWhenJustReceived) {
  InputMonitor monitor = MapMonitor();
  ASSERT_TRUE(monitor.Record(7.0, 10.0).ok);  // a delayed message: 3 s old on arrival
  EXPECT_FALSE(monitor.Check(10.0).ok);
  EXPECT_TRUE(Says(monitor.Check(10.0), "stamped"));
}

TEST(InputMonitor, ZeroFutureAndBackwardStampsAreRejected) {
  InputMonitor monitor = MapMonitor();
  EXPECT_TRUE(Says(monitor.Record(0.0, 10.0), "zero"));
  EXPECT_TRUE(Says(monitor.Record(std::nan(""), 10.0), "zero or invalid"));
  EXPECT_TRUE(Says(monitor.Record(10.5, 10.0), "future"));
  EXPECT_FALSE(monitor.Check(10.0).ok);  // nothing accepted
  ASSERT_TRUE(monitor.Record(10.0, 10.0).ok);
  EXPECT_TRUE(Says(monitor.Record(9.5, 10.2), "backward"));
  EXPECT_TRUE(monitor.Check(10.2).ok);  // the earlier valid arrival still stands
  EXPECT_TRUE(monitor.Record(10.15, 10.1).ok);  // ahead of the clock by less than the tolerance
}

TEST(InputMonitor, StaleReasonSaysWhyTheLaterArrivalsWereRejected) {
  InputMonitor monitor = MapMonitor();
  ASSERT_TRUE(monitor.Record(10.0, 10.0).ok);
  EXPECT_TRUE(monitor.last_rejection().empty());
  // Maps stamped 10 s ahead keep arriving: the good one stands until its timeout, then the reason is
  // the future stamp, not only the age.
  EXPECT_FALSE(monitor.Record(20.5, 10.5).ok);
  EXPECT_TRUE(monitor.Check(10.6).ok);
  EXPECT_FALSE(monitor.Record(21.2, 11.2).ok);
  const Status stale = monitor.Check(11.3);
  EXPECT_FALSE(stale.ok);
  EXPECT_TRUE(Says(stale, "map: last received")) << stale.reason;
  EXPECT_TRUE(Says(stale, "the last one was rejected: header stamp 21.2 s is in the future (now 11.2 s")) << stale.reason;
  EXPECT_TRUE(Says(Status::Failure(monitor.last_rejection()), "in the future"));
  // Before any valid arrival too.
  InputMonitor fresh = MapMonitor();
  EXPECT_FALSE(fresh.Record(0.0, 5.0).ok);
  EXPECT_TRUE(Says(fresh.Check(5.1), "map: no valid data received; the last one was rejected: header stamp is zero")) << fresh.Check(5.1).reason;
  // An accepted arrival clears it; so does a Reset.
  ASSERT_TRUE(monitor.Record(11.3, 11.3).ok);
  EXPECT_TRUE(monitor.last_rejection().empty());
  EXPECT_FALSE(Says(monitor.Check(13.0), "rejected")) << monitor.Check(13.0).reason;
  EXPECT_FALSE(monitor.Record(9.0, 13.0).ok);  // backward
  EXPECT_TRUE(Says(monitor.Check(13.0), "jumped backward")) << monitor.Check(13.0).reason;
  monitor.Reset();
  EXPECT_EQ(monitor.Check(13.0).reason, "map: no valid data received");
}

TEST(InputMonitor, ClockRunningBackwardClearsTheHistory) {
  InputMonitor monitor = MapMonitor();
  ASSERT_TRUE(monitor.Record(100.0, 100.0).ok);
  EXPECT_FALSE(monitor.Check(50.0).ok);  // a bag loop: what was received "later" cannot be fresh
  EXPECT_TRUE(monitor.Record(50.0, 50.0).ok);  // new data after the reset is accepted
  EXPECT_TRUE(monitor.Check(50.5).ok);
}

TEST(InputMonitor, RejectsInvalidOptions) {
  InputMonitorOptions options;
  options.timeout_s = 0.0;
  EXPECT_THROW(InputMonitor{options}, std::invalid_argument);
  options.timeout_s = 1.0;
  options.future_tolerance_s = -1.0;
  EXPECT_THROW(InputMonitor{options}, std::invalid_argument);
}

}  // namespace
}  // namespace tsa
