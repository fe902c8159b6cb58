// The model check end to end (test/ros/model_check.test): a bag of the course runner's drive, with an IMU
// that reads the chassis 1.3 x as hard as the model ("rough", which stops at 52 s) and one that reads it
// as modelled but sends broken messages ("nominal"), replayed to two arbiters with adapt_to_imu.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <ros/ros.h>

#include "rostest_support.h"
#include "terrain_speed_arbiter/ModelCheck.h"
#include "terrain_speed_arbiter/SpeedLimits.h"

namespace {

constexpr double kBagStartS = 1700000000.0;  // scripts/make_demo_bag.py's BAG_START_S
constexpr double kRoughImuStopS = 52.0;      // bag time the rough IMU stops (test/ros/play_model_check_bag.sh)
constexpr double kStatedDistanceM = 150.0;   // the estimate reaches the vehicle's scale within this much checked ground

struct Recorded {
  std::vector<terrain_speed_arbiter::ModelCheck> checks;
  std::vector<terrain_speed_arbiter::SpeedLimits> limits;
  std::vector<diagnostic_msgs::DiagnosticStatus> diagnostics;
  std::vector<double> diagnostic_stamps_s;
};

std::mutex g_mutex;
std::map<std::string, Recorded> g_recorded;  // by namespace: "rough", "nominal"

const terrain_speed_arbiter::SpeedLimit* Driving(const terrain_speed_arbiter::SpeedLimits& limits) {
  for (const auto& limit : limits.limits) {
    if (limit.mode == "driving") return &limit;
  }
  return nullptr;
}

std::string Value(const diagnostic_msgs::DiagnosticStatus& status, const std::string& key) {
  for (const auto& kv : status.values) {
    if (kv.key == key) return kv.value;
  }
  return "";
}

// The rough vehicle's scale is found within the stated distance, holds when its IMU stops, and lowers
// its limits below the nominal arbiter's.
TEST(ModelCheck, ARougherVehicleIsFoundAndItsLimitsFall) {
  std::lock_guard<std::mutex> lock(g_mutex);
  const Recorded& rough = g_recorded["rough"];
  const Recorded& nominal = g_recorded["nominal"];
  ASSERT_FALSE(rough.checks.empty());
  double first_checked_m = NAN, found_at_m = NAN, last_scale = 1.0;
  int checked = 0;
  for (const auto& c : rough.checks) {
    if (!c.checked) {
      EXPECT_FALSE(c.reason.empty());
      continue;
    }
    ++checked;
    EXPECT_EQ(c.criterion, "a_max_mps2");
    EXPECT_NEAR(c.ratio, c.measured / c.predicted, 1e-9);
    EXPECT_LE(c.estimate_lower, c.estimate);
    EXPECT_GE(c.estimate_upper, c.estimate);
    EXPECT_TRUE(c.applied);
    if (std::isnan(first_checked_m)) first_checked_m = c.stretch_start;
    if (std::isnan(found_at_m) && std::abs(c.estimate - 1.3) <= 0.1) found_at_m = c.stretch_end;
    EXPECT_GE(c.scale, last_scale - 0.01 - 1e-12) << "the scale falls at most 0.01 per stretch";
    last_scale = c.scale;
  }
  ASSERT_GE(checked, 15);
  ASSERT_FALSE(std::isnan(found_at_m)) << "the estimate never came within 1.3 +- 0.1";
  std::cout << "rough: within 1.3 +- 0.1 after " << found_at_m - first_checked_m << " m of checked ground; final estimate "
            << rough.checks.back().estimate << ", scale " << last_scale << "\n";
  EXPECT_LE(found_at_m - first_checked_m, kStatedDistanceM);
  EXPECT_NEAR(rough.checks.back().estimate, 1.3, 0.1);
  EXPECT_GT(last_scale, 1.2);

  // The limits: every decision after the scale is in force carries it, and is never above the nominal
  // arbiter's on the same map; where the mode's speed cap does not bind, clearly below.
  std::map<double, double> nominal_by_stamp;
  for (const auto& l : nominal.limits) {
    if (const auto* d = Driving(l); d != nullptr && l.status != terrain_speed_arbiter::SpeedLimits::STATUS_FAILSAFE) {
      nominal_by_stamp[l.header.stamp.toSec()] = d->max_speed;
    }
  }
  int compared = 0, below = 0;
  for (const auto& l : rough.limits) {
    const auto* d = Driving(l);
    if (d == nullptr || l.status == terrain_speed_arbiter::SpeedLimits::STATUS_FAILSAFE) continue;
    EXPECT_GE(d->ride_scale, 1.0);
    if (d->source != terrain_speed_arbiter::SpeedLimit::SOURCE_FALLBACK && d->max_speed > 0.0) {
      EXPECT_LE(d->predicted_accel, d->accel_limit * (1.0 + 1e-6)) << "the scaled prediction keeps the limit";
    }
    const auto n = nominal_by_stamp.find(l.header.stamp.toSec());
    if (d->ride_scale < 1.2 || n == nominal_by_stamp.end()) continue;
    ++compared;
    EXPECT_LE(d->max_speed, n->second + 1e-6) << "at " << l.header.stamp.toSec() - kBagStartS << " s";
    if (n->second < 5.9 && d->max_speed < 0.85 * n->second) ++below;
  }
  std::cout << "rough: " << compared << " decisions compared with the nominal arbiter's, " << below
            << " below 0.85 x its limit\n";
  EXPECT_GE(compared, 100);
  EXPECT_GE(below, 50);

  // The IMU stops: the scale stands, in the limits and in the diagnostics, which say so.
  bool said_stale = false;
  for (std::size_t i = 0; i < rough.diagnostics.size(); ++i) {
    if (rough.diagnostic_stamps_s[i] - kBagStartS < kRoughImuStopS + 2.0) continue;
    const auto& status = rough.diagnostics[i];
    EXPECT_EQ(status.level, diagnostic_msgs::DiagnosticStatus::WARN) << status.message;
    if (status.message.find("IMU stale") != std::string::npos && status.message.find("stands (applied)") != std::string::npos) {
      said_stale = true;
    }
    EXPECT_NEAR(std::stod(Value(status, "model check scale")), last_scale, 1e-5);
  }
  EXPECT_TRUE(said_stale);
  int after_stop = 0;
  for (const auto& l : rough.limits) {
    const auto* d = Driving(l);
    if (d == nullptr || l.header.stamp.toSec() - kBagStartS < kRoughImuStopS + 2.0 ||
        l.status == terrain_speed_arbiter::SpeedLimits::STATUS_FAILSAFE) {
      continue;
    }
    ++after_stop;
    EXPECT_NEAR(d->ride_scale, last_scale, 1e-9);
  }
  EXPECT_GE(after_stop, 20);
}

// The vehicle as modelled: the estimate stays within 1 +- 0.05 though a message in 50 is broken (the
// absorbed power's within 1 +- 0.1); every broken kind is counted and ignored.
TEST(ModelCheck, AVehicleAsModelledStaysAtOneAndBrokenMessagesAreIgnored) {
  std::lock_guard<std::mutex> lock(g_mutex);
  const Recorded& nominal = g_recorded["nominal"];
  int checked = 0, power = 0;
  double last_peak = NAN, last_power = NAN;
  for (const auto& c : nominal.checks) {
    if (!c.checked) continue;
    EXPECT_LE(c.scale, 1.05);
    EXPECT_GE(c.scale, 1.0);
    if (c.criterion == "a_max_mps2") {
      ++checked;
      EXPECT_NEAR(c.estimate, 1.0, 0.05) << "stretch " << c.stretch_start;
      last_peak = c.estimate;
    } else {
      // A mode limits the absorbed power: it is compared on the same stretches, with its own estimate.
      ++power;
      EXPECT_EQ(c.criterion, "absorbed_power_w");
      EXPECT_NEAR(c.estimate, 1.0, 0.1) << "stretch " << c.stretch_start;
      last_power = c.estimate;
    }
  }
  EXPECT_GE(checked, 15);
  EXPECT_EQ(power, checked);
  std::cout << "nominal: ratio, estimate per stretch (a_max_mps2):";
  for (const auto& c : nominal.checks) {
    if (c.checked && c.criterion == "a_max_mps2") std::cout << " " << c.stretch_start << ": " << c.ratio << ", " << c.estimate << ";";
  }
  std::cout << "\n";
  std::cout << "nominal: final estimates " << last_peak << " (a_max_mps2), " << last_power << " (absorbed_power_w)\n";
  ASSERT_FALSE(nominal.diagnostics.empty());
  const auto& last = nominal.diagnostics.back();
  const long refused = std::stol(Value(last, "model check IMU messages refused"));
  const long accepted = std::stol(Value(last, "model check IMU messages accepted"));
  const std::string kinds = Value(last, "model check IMU messages refused by kind");
  std::cout << "nominal: " << accepted << " IMU messages accepted, " << refused << " refused: " << kinds << "\n";
  EXPECT_NEAR(static_cast<double>(refused) / (refused + accepted), 1.0 / 50.0, 0.002);
  for (const char* kind : {"not finite", "spike", "no transform", "future stamp", "marked invalid"}) {
    EXPECT_NE(kinds.find(kind), std::string::npos) << kind << " in " << kinds;
  }
}

}  // namespace

int main(int argc, char** argv) {
  return tsa_test::RostestMain(argc, argv, "model_check_test", [](ros::NodeHandle& nh) {
    std::vector<ros::Subscriber> subscribers;
    for (const std::string ns : {"rough", "nominal"}) {
      subscribers.push_back(tsa_test::Subscribe<terrain_speed_arbiter::ModelCheck>(
          nh, "/" + ns + "/speed_arbiter/model_check", 100, [ns](const terrain_speed_arbiter::ModelCheck::ConstPtr& msg) {
            std::lock_guard<std::mutex> lock(g_mutex);
            g_recorded[ns].checks.push_back(*msg);
          }));
      subscribers.push_back(tsa_test::Subscribe<terrain_speed_arbiter::SpeedLimits>(
          nh, "/" + ns + "/speed_limits", 100, [ns](const terrain_speed_arbiter::SpeedLimits::ConstPtr& msg) {
            std::lock_guard<std::mutex> lock(g_mutex);
            g_recorded[ns].limits.push_back(*msg);
          }));
    }
    subscribers.push_back(tsa_test::Subscribe<diagnostic_msgs::DiagnosticArray>(
        nh, "/diagnostics", 100, [](const diagnostic_msgs::DiagnosticArray::ConstPtr& msg) {
          std::lock_guard<std::mutex> lock(g_mutex);
          for (const auto& status : msg->status) {
            for (const std::string ns : {"rough", "nominal"}) {
              if (status.name.find(ns + "/speed_arbiter") != std::string::npos) {
                g_recorded[ns].diagnostics.push_back(status);
                g_recorded[ns].diagnostic_stamps_s.push_back(msg->header.stamp.toSec());
              }
            }
          }
        }));
    // Until the bag has played (its last second), at most 200 s of wall time.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(200);
    while (ros::ok() && std::chrono::steady_clock::now() < deadline && ros::Time::now().toSec() < kBagStartS + 59.0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    std::this_thread::sleep_for(std::chrono::seconds(1));
    return RUN_ALL_TESTS();
  });
}
