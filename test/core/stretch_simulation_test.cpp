// Simulated stretches (doc/method.md, "Simulated stretches"): a_max of a stretch simulated from its run-in to
// its settling is the whole preview's, and the pool of threads runs them as serial runs would
// (the plan of a run and the cache: stretch_run_cache_test.cpp).
#include "terrain_speed_arbiter/core/decision/stretch_simulation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "terrain_speed_arbiter/core/dynamics/vehicle_params.h"
#include "terrain_speed_arbiter/core/roughness/features.h"
#include "stretch_fixtures.h"
#include "terrain_speed_arbiter/core/roughness/road_generator.h"

namespace tsa {
namespace {

using stretch_fixtures::FeatureAt;
using stretch_fixtures::Samples;

constexpr double kPreviewLengthM = 30.0;
constexpr double kFeatureS = 15.0;  // where the feature lies: mid-way in the preview

VehicleParams Reference() { return LoadVehicleParams(std::string(TSA_SOURCE_DIR) + "/config/vehicle_666.yaml").params; }

// Front- and rearmost wheel centres from the chassis centre of mass at the design position (as simulator.cpp).
void WheelExtent(const VehicleParams& p, double* front, double* rear) {
  *front = -1e9;
  *rear = 1e9;
  for (int i = 0; i < kNumWheels; ++i) {
    const double x = p.pivot_m[i].x() - p.arm_length_m * std::cos(p.arm_nominal_angle_rad);
    *front = std::max(*front, x);
    *rear = std::min(*rear, x);
  }
}

// The detected features of `preview` at least `min_height_m` high as the decider's stretches.
std::vector<Stretch> DetectedStretches(const TrackProfiles& preview, double min_height_m, const StretchOptions& o) {
  RoadFeatureOptions feature_options;
  feature_options.min_feature_height_m = 0.02;
  RoadFeatureExtractor extractor(feature_options);
  RoadFeatures features;
  extractor.Extract(preview, &features);
  return FeatureStretches(preview, features, min_height_m, o);
}

class StretchSimulationTest : public ::testing::Test {
 protected:
  StretchSimulationTest() : params_(Reference()), model_(params_), whole_(model_, SimulatorOptions{}), windowed_(model_, WindowedOptions(params_)) {
    WheelExtent(params_, &front_, &rear_);
  }

  // The decider's stretch simulator: the vehicle's with a short flat run-in.
  static SimulatorOptions WindowedOptions(const VehicleParams& p) {
    SimulatorOptions options;
    options.run_in_length_m = std::max(StretchOptions{}.flat_run_in_m, 1.5 * p.wheel_radius_m);
    return options;
  }

  struct Windowed {
    StretchRun run;
    SimulationResult result;
  };
  Windowed RunWindowed(const TrackProfiles& preview, const Stretch& stretch, double speed_mps,
                       const StretchOptions& options = {}) {
    Windowed out;
    out.run = PlanStretchRun(preview, stretch, speed_mps, options);
    if (!out.run.possible) return out;
    out.result = windowed_.Run(Samples(preview, out.run.first, out.run.last), speed_mps, &ws_, out.run.measure_from_s_m);
    return out;
  }

  // Chassis x where the windowed run's measurement starts and where the run ends (simulator.cpp).
  double MeasureStartX(const TrackProfiles& preview, const StretchRun& run) const {
    return std::max(preview.s_m(run.first), run.measure_from_s_m) - params_.wheel_radius_m - front_;
  }
  double EndX(const TrackProfiles& preview, const StretchRun& run) const {
    return preview.s_m(run.last) + params_.wheel_radius_m - rear_;
  }

  VehicleParams params_;
  VehicleModel model_;
  Simulator whole_;     // SimulatorOptions{}: 5 m of flat run-in before the whole preview
  Simulator windowed_;  // as the decider's stretch simulator
  SimulationWorkspace ws_;
  double front_ = 0.0, rear_ = 0.0;
};

struct FeatureCase {
  std::string name;
  TrackProfiles preview;
};

std::vector<FeatureCase> FlatGroundFeatures() {
  std::vector<FeatureCase> cases;
  for (const double length : {0.5, 1.0}) {
    for (const double height : {0.05, 0.10, 0.20, 0.30}) {
      BumpRoadOptions bump;
      bump.shape = BumpShape::kCosine;
      bump.height_m = height;
      bump.length_m = length;
      bump.run_in_m = kFeatureS - 0.5 * length;
      bump.run_out_m = kPreviewLengthM - bump.run_in_m - length;
      char name[64];
      std::snprintf(name, sizeof(name), "bump %.2f x %.1f m", height, length);
      cases.push_back({name, GenerateBumpRoad(bump)});
    }
  }
  // Steps within the passability limit (0.36 m), up and down.
  for (const double height : {0.05, 0.10, 0.20, 0.30}) {
    BumpRoadOptions step;
    step.shape = BumpShape::kStep;
    step.height_m = height;
    step.length_m = 1.0;
    step.run_in_m = kFeatureS;
    step.run_out_m = kPreviewLengthM - kFeatureS - 1.0;
    TrackProfiles up = GenerateBumpRoad(step);
    TrackProfiles down = up;
    for (double& z : down.z_left_m) z = -z;
    for (double& z : down.z_right_m) z = -z;
    char name[64];
    std::snprintf(name, sizeof(name), "step up %.2f m", height);
    cases.push_back({name, up});
    std::snprintf(name, sizeof(name), "step down %.2f m", height);
    cases.push_back({name, down});
  }
  return cases;
}

// Over a bump or step on flat ground the vehicle meets the feature in static equilibrium in both runs and
// its response has decayed within the settling: the windowed a_max is the whole preview's.
TEST_F(StretchSimulationTest, WindowedAMaxMatchesTheWholePreview) {
  const StretchOptions options;
  double worst = 0.0;
  std::string worst_case;
  std::printf("%-20s", "windowed / whole");
  for (int v = 1; v <= 9; ++v) std::printf("  %3d m/s", v);
  std::printf("\n");
  for (const FeatureCase& feature : FlatGroundFeatures()) {
    const std::vector<Stretch> stretches = DetectedStretches(feature.preview, 0.04, options);
    ASSERT_EQ(stretches.size(), 1u) << feature.name;
    const Stretch& stretch = stretches.front();
    EXPECT_LE(stretch.begin_m, kFeatureS - 0.5) << feature.name;
    EXPECT_GE(stretch.end_m, kFeatureS + 0.5) << feature.name;
    std::printf("%-20s", feature.name.c_str());
    for (int v = 1; v <= 9; ++v) {
      const double speed = v;
      const Windowed w = RunWindowed(feature.preview, stretch, speed);
      ASSERT_TRUE(w.run.possible) << feature.name;
      ASSERT_TRUE(w.result.status.ok) << feature.name << " at " << speed << ": " << w.result.status.reason;
      const SimulationResult whole = whole_.Run(feature.preview, speed, &ws_);
      ASSERT_TRUE(whole.status.ok) << feature.name << " at " << speed << ": " << whole.status.reason;
      const double ratio = w.result.a_max_mps2 / whole.a_max_mps2;
      std::printf("  %7.4f", ratio);
      EXPECT_NEAR(ratio, 1.0, 0.05) << feature.name << " at " << speed << " m/s: windowed " << w.result.a_max_mps2
                                    << ", whole " << whole.a_max_mps2;
      if (std::abs(ratio - 1.0) > worst) {
        worst = std::abs(ratio - 1.0);
        worst_case = feature.name + " at " + std::to_string(v) + " m/s";
      }
    }
    std::printf("\n");
  }
  std::printf("worst |windowed / whole - 1| = %.4f (%s)\n", worst, worst_case.c_str());
  // The requirement is 5 %; on flat ground what is left is the time steps' phase (the two runs sample the same
  // motion at instants a fraction of a step apart where their starts are not a whole number of steps apart):
  // 0.46 % at 7 m/s, and a whole run whose start is shifted by a fraction of a step moves as much (0.9 %).
  EXPECT_LE(worst, 0.01) << worst_case;
}

// On a rough road (classes B and C, three seeds each) with a 0.2 m bump: the windowed run meets the bump after
// a run-in over the real road started from static equilibrium on flat ground, the whole run after the whole
// road before it. Compared with the whole preview's a_max over the same measured interval (from the front
// wheels reaching the measurement start to the end of the windowed run).
TEST_F(StretchSimulationTest, WindowedAMaxOnARoughRoadMatchesTheWholePreviewOverTheSameInterval) {
  const StretchOptions options;
  double worst = 0.0;
  std::string worst_case;
  for (const double s0 : {16.0, 64.0}) {
    for (const std::uint64_t seed : {1u, 2u, 3u}) {
      RoadGeneratorOptions road;
      road.length_m = kPreviewLengthM;
      road.ds_m = 0.05;
      TrackProfiles preview = GenerateRandomRoad(RoadPsdModel::Paper(s0), road, seed);
      BumpRoadOptions bump;
      bump.height_m = 0.2;
      bump.length_m = 0.5;
      bump.run_in_m = kFeatureS - 0.25;
      bump.run_out_m = kPreviewLengthM - bump.run_in_m - bump.length_m;
      const TrackProfiles bump_road = GenerateBumpRoad(bump);
      ASSERT_EQ(bump_road.size(), preview.size());
      for (std::size_t i = 0; i < preview.size(); ++i) {
        preview.z_left_m[i] += bump_road.z_left_m[i];
        preview.z_right_m[i] += bump_road.z_right_m[i];
      }
      const std::vector<Stretch> stretches = DetectedStretches(preview, 0.1, options);
      ASSERT_EQ(stretches.size(), 1u) << "S0 " << s0 << " seed " << seed;
      const Stretch& stretch = stretches.front();
      ASSERT_LE(stretch.begin_m, kFeatureS - 0.25);
      ASSERT_GE(stretch.end_m, kFeatureS + 0.25);
      std::printf("S0 %2.0f seed %d, windowed / whole over the interval:", s0, static_cast<int>(seed));
      for (int v = 1; v <= 9; ++v) {
        const double speed = v;
        const Windowed w = RunWindowed(preview, stretch, speed);
        ASSERT_TRUE(w.run.possible);
        ASSERT_TRUE(w.result.status.ok) << w.result.status.reason;
        SimulatorOptions traced;
        traced.record_trace = true;
        const SimulationResult whole = Simulator(model_, traced).Run(preview, speed, &ws_);
        ASSERT_TRUE(whole.status.ok) << whole.status.reason;
        const double x_from = MeasureStartX(preview, w.run), x_to = EndX(preview, w.run);
        double a_max = 0.0;
        for (const TraceSample& sample : whole.trace) {
          if (sample.x_m >= x_from) a_max = std::max(a_max, std::abs(sample.vertical_accel_mps2));
          if (sample.x_m >= x_to) break;
        }
        const double ratio = w.result.a_max_mps2 / a_max;
        std::printf(" %.4f", ratio);
        EXPECT_NEAR(ratio, 1.0, 0.05) << "S0 " << s0 << " seed " << seed << " at " << speed << " m/s: windowed "
                                      << w.result.a_max_mps2 << ", whole over the interval " << a_max;
        if (std::abs(ratio - 1.0) > worst) {
          worst = std::abs(ratio - 1.0);
          worst_case = "S0 " + std::to_string(static_cast<int>(s0)) + " seed " + std::to_string(seed) + " at " +
                       std::to_string(v) + " m/s";
        }
      }
      std::printf("\n");
    }
  }
  std::printf("worst |windowed / whole - 1| = %.4f (%s)\n", worst, worst_case.c_str());
}

// ---- RunCache ----

TEST(SimulationPoolTest, RunAllRunsEveryIndexExactlyOnceWithAWorkspace) {
  for (const int threads : {0, 1, 2, 3}) {
    SimulationPool pool(threads);
    EXPECT_EQ(pool.workers(), threads + 1);
    SimulationWorkspace caller;
    for (const std::size_t count : {std::size_t{0}, std::size_t{1}, std::size_t{2}, std::size_t{7}, std::size_t{1000}}) {
      for (int repeat = 0; repeat < 3; ++repeat) {  // batches one after another on the same pool
        std::vector<std::atomic<int>> runs(count);
        for (auto& r : runs) r = 0;
        std::atomic<int> without_workspace{0};
        pool.RunAll(
            count,
            [&](std::size_t i, SimulationWorkspace* ws) {
              runs.at(i).fetch_add(1);
              if (ws == nullptr) without_workspace.fetch_add(1);
            },
            &caller);
        for (std::size_t i = 0; i < count; ++i) {
          EXPECT_EQ(runs[i].load(), 1) << "index " << i << " of " << count << " with " << threads << " threads";
        }
        EXPECT_EQ(without_workspace.load(), 0);
      }
    }
  }
}

TEST_F(StretchSimulationTest, PooledSimulationsEqualSerialOnes) {
  BumpRoadOptions bump;
  bump.height_m = 0.2;
  bump.length_m = 0.5;
  bump.run_in_m = 5.0;
  bump.run_out_m = 5.0;
  const TrackProfiles preview = GenerateBumpRoad(bump);
  const Stretch stretch = FeatureAt(4.5, 6.0);
  const std::vector<double> speeds = {1.5, 3.0, 4.5, 6.0, 7.5, 9.0};
  std::vector<double> serial;
  for (const double speed : speeds) {
    const Windowed w = RunWindowed(preview, stretch, speed);
    ASSERT_TRUE(w.result.status.ok) << w.result.status.reason;
    serial.push_back(w.result.a_max_mps2);
  }
  for (const int threads : {1, 2}) {
    SimulationPool pool(threads);
    SimulationWorkspace caller;
    std::vector<double> pooled(speeds.size(), -1.0);
    std::vector<std::thread::id> ran_on(speeds.size());
    pool.RunAll(
        speeds.size(),
        [&](std::size_t i, SimulationWorkspace* ws) {
          const StretchRun run = PlanStretchRun(preview, stretch, speeds[i], StretchOptions{});
          const SimulationResult result =
              windowed_.Run(Samples(preview, run.first, run.last), speeds[i], ws, run.measure_from_s_m);
          pooled[i] = result.status.ok ? result.a_max_mps2 : -2.0;
        },
        &caller);
    for (std::size_t i = 0; i < speeds.size(); ++i) {
      EXPECT_EQ(pooled[i], serial[i]) << speeds[i] << " m/s with " << threads << " threads";  // bitwise
    }
  }
}

// A second thread's RunAll while the first one's batch runs is done on the second thread alone, and both
// complete.
TEST(SimulationPoolTest, TwoThreadsCallingRunAllAtOnceBothComplete) {
  SimulationPool pool(1);
  std::mutex mutex;
  std::condition_variable changed;
  bool first_running = false, second_done = false;
  const auto wait_for = [&](const bool& flag) {  // a guard against a hang, not a timing
    std::unique_lock<std::mutex> lock(mutex);
    return changed.wait_for(lock, std::chrono::seconds(30), [&] { return flag; });
  };
  std::atomic<int> first_runs{0}, second_runs{0};
  std::atomic<bool> second_on_other_thread{false};
  std::atomic<bool> first_saw_second_done{false};

  std::thread first([&] {
    SimulationWorkspace ws;
    pool.RunAll(
        4,
        [&](std::size_t i, SimulationWorkspace*) {
          if (i == 0) {
            {
              std::lock_guard<std::mutex> lock(mutex);
              first_running = true;
            }
            changed.notify_all();
            first_saw_second_done = wait_for(second_done);  // held until the second batch is done
          }
          first_runs.fetch_add(1);
        },
        &ws);
  });
  ASSERT_TRUE(wait_for(first_running));
  std::thread second([&] {
    SimulationWorkspace ws;
    const std::thread::id self = std::this_thread::get_id();
    bool own = true;
    pool.RunAll(
        5,
        [&](std::size_t, SimulationWorkspace* workspace) {
          own = own && std::this_thread::get_id() == self && workspace == &ws;
          second_runs.fetch_add(1);
        },
        &ws);
    second_on_other_thread = own;
    {
      std::lock_guard<std::mutex> lock(mutex);
      second_done = true;
    }
    changed.notify_all();
  });
  second.join();
  first.join();
  EXPECT_TRUE(first_saw_second_done.load());
  EXPECT_EQ(first_runs.load(), 4);
  EXPECT_EQ(second_runs.load(), 5);
  EXPECT_TRUE(second_on_other_thread.load());
  // The pool still works afterwards.
  std::atomic<int> after{0};
  SimulationWorkspace ws;
  pool.RunAll(10, [&](std::size_t, SimulationWorkspace*) { after.fetch_add(1); }, &ws);
  EXPECT_EQ(after.load(), 10);
}

// ---- PlanStretchRun ----

}  // namespace
}  // namespace tsa
