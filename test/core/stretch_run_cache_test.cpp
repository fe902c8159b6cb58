// The plan of a stretch's run and the cache of runs (doc/method.md, "Simulated stretches"): which samples a
// stretch is simulated on at a speed, and when a run is found again.
#include "terrain_speed_arbiter/core/decision/stretch_simulation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "stretch_fixtures.h"
#include "terrain_speed_arbiter/core/roughness/road_generator.h"

namespace tsa {
namespace {

using stretch_fixtures::FeatureAt;
using stretch_fixtures::Samples;

constexpr double kPreviewLengthM = 30.0;

TrackProfiles RoughPreview(double s_start_m = 0.0, double ds_m = 0.05) {
  RoadGeneratorOptions road;
  road.length_m = kPreviewLengthM;
  road.ds_m = ds_m;
  road.s_start_m = s_start_m;
  TrackProfiles preview = GenerateRandomRoad(RoadPsdModel::Paper(64.0), road, 99);
  preview.s_start_m = s_start_m;
  return preview;
}

AccelSample Ok(double a_mps2) { return AccelSample{Status::Ok(), a_mps2}; }

TEST(RunCacheTest, ARunIsFoundAgainForTheSameHeights) {
  const TrackProfiles preview = RoughPreview();
  const StretchRun run = PlanStretchRun(preview, FeatureAt(14.5, 15.5), 4.0, StretchOptions{});
  ASSERT_TRUE(run.possible);
  RunCache cache;
  EXPECT_EQ(cache.Find(preview, run, 4.0), nullptr);
  cache.Insert(preview, run, 4.0, Ok(3.25), 1.5);
  EXPECT_EQ(cache.size(), 1u);
  const TrackProfiles same = preview;  // another preview with the same heights
  const CachedRun* found = cache.Find(same, run, 4.0);
  ASSERT_NE(found, nullptr);
  EXPECT_EQ(found->sample.a_max_mps2, 3.25);
  EXPECT_TRUE(found->sample.status.ok);
  EXPECT_EQ(found->sim_time_s, 1.5);
}

TEST(RunCacheTest, ARequestForASuffixOfARunIsServed) {
  // The preview has moved on 1.2 m over the run-in: the request starts later (clipped by the preview's
  // start), ends on the same sample and is measured from the same place.
  const StretchOptions options;
  const TrackProfiles preview = RoughPreview(100.0);
  const Stretch stretch = FeatureAt(104.0, 105.0);
  const StretchRun run = PlanStretchRun(preview, stretch, 6.0, options);  // run-in 3 m, from 101.0
  ASSERT_TRUE(run.possible);
  ASSERT_FALSE(run.clipped_start);
  RunCache cache;
  cache.Insert(preview, run, 6.0, Ok(5.0), 2.0);

  const std::size_t moved = 44;  // 2.2 m: the preview now starts at 102.2, inside the run-in
  const TrackProfiles later = Samples(preview, moved, preview.size() - 1);
  const StretchRun suffix = PlanStretchRun(later, stretch, 6.0, options);
  ASSERT_TRUE(suffix.possible);
  EXPECT_TRUE(suffix.clipped_start);
  EXPECT_EQ(suffix.first, 0u);
  EXPECT_DOUBLE_EQ(later.s_m(suffix.last), preview.s_m(run.last));
  EXPECT_EQ(suffix.measure_from_s_m, run.measure_from_s_m);
  const CachedRun* found = cache.Find(later, suffix, 6.0);
  ASSERT_NE(found, nullptr);
  EXPECT_EQ(found->sample.a_max_mps2, 5.0);

  // The preview has moved on past the stretch's begin: the request is measured from its first sample, inside
  // what the cached run measured (whose a_max covers more of the road): served.
  const TrackProfiles past = Samples(preview, 90, preview.size() - 1);  // starts at 104.5
  const StretchRun inside = PlanStretchRun(past, stretch, 6.0, options);
  ASSERT_TRUE(inside.possible);
  EXPECT_TRUE(inside.clipped_start);
  EXPECT_DOUBLE_EQ(inside.measure_from_s_m, 104.5);
  ASSERT_NE(cache.Find(past, inside, 6.0), nullptr);
  // A request measured from before what the cached run measured (a stretch grown backwards) is a miss.
  const TrackProfiles early = Samples(preview, 40, preview.size() - 1);  // starts at 102.0
  StretchRun grown = PlanStretchRun(early, FeatureAt(102.0, 105.0), 6.0, options);
  ASSERT_TRUE(grown.possible);
  EXPECT_TRUE(grown.clipped_start);
  EXPECT_EQ(grown.last, early.size() - 1 - (preview.size() - 1 - run.last));  // same last sample
  EXPECT_EQ(cache.Find(early, grown, 6.0), nullptr);

  // The other way round (the cached run is the suffix: it lacks the request's run-in) is a miss.
  RunCache shorter;
  shorter.Insert(later, suffix, 6.0, Ok(5.0), 2.0);
  EXPECT_EQ(shorter.Find(preview, run, 6.0), nullptr);
  // A suffix request ending elsewhere is a miss.
  StretchRun other_end = suffix;
  other_end.last -= 1;
  EXPECT_EQ(cache.Find(later, other_end, 6.0), nullptr);
}

// The map changing under the window: one cell's height changed by 1 mm anywhere in the run's samples, on
// either track, is a different run.
TEST(RunCacheTest, AnyHeightChangeUnderTheRunIsAMissAndBelowTheToleranceAHit) {
  const TrackProfiles preview = RoughPreview();
  const StretchRun run = PlanStretchRun(preview, FeatureAt(10.0, 11.0), 3.0, StretchOptions{});
  ASSERT_TRUE(run.possible);
  RunCache cache;
  cache.Insert(preview, run, 3.0, Ok(2.0), 1.0);
  TrackProfiles changed = preview;
  int misses = 0, samples = 0;
  for (int track = 0; track < 2; ++track) {
    std::vector<double>& z = track == 0 ? changed.z_left_m : changed.z_right_m;
    for (std::size_t i = run.first; i <= run.last; ++i) {
      const double original = z[i];
      for (const double delta : {1e-3, -1e-3}) {
        z[i] = original + delta;
        ++samples;
        if (cache.Find(changed, run, 3.0) == nullptr) ++misses;
        else ADD_FAILURE() << "a change of " << delta << " m at sample " << i << " of track " << track << " was a hit";
      }
      z[i] = original + 0.5 * RunCache::kHeightToleranceM;
      EXPECT_NE(cache.Find(changed, run, 3.0), nullptr) << "sample " << i << " of track " << track;
      z[i] = std::numeric_limits<double>::quiet_NaN();
      EXPECT_EQ(cache.Find(changed, run, 3.0), nullptr) << "unknown sample " << i << " of track " << track;
      z[i] = original;
    }
  }
  EXPECT_EQ(misses, samples);
  // Changes outside the run's samples do not matter.
  changed.z_left_m[run.first - 1] += 0.1;
  changed.z_right_m[run.last + 1] += 0.1;
  EXPECT_NE(cache.Find(changed, run, 3.0), nullptr);
}

TEST(RunCacheTest, ADifferentSpeedSpacingPlaceOrMeasurementStartIsAMiss) {
  const TrackProfiles preview = RoughPreview();
  const StretchRun run = PlanStretchRun(preview, FeatureAt(10.0, 11.0), 3.0, StretchOptions{});
  ASSERT_TRUE(run.possible);
  RunCache cache;
  cache.Insert(preview, run, 3.0, Ok(2.0), 1.0);
  ASSERT_NE(cache.Find(preview, run, 3.0), nullptr);
  EXPECT_EQ(cache.Find(preview, run, 3.0 + 1e-9), nullptr);
  EXPECT_EQ(cache.Find(preview, run, 4.0), nullptr);
  // The same heights with another spacing.
  TrackProfiles spaced = preview;
  spaced.ds_m = 0.1;
  spaced.s_start_m = preview.s_m(run.first) - 0.1 * static_cast<double>(run.first);  // first sample at the same s
  EXPECT_EQ(cache.Find(spaced, run, 3.0), nullptr);
  // The same heights elsewhere along the path.
  TrackProfiles shifted = preview;
  shifted.s_start_m += 0.5;
  StretchRun shifted_run = run;
  shifted_run.measure_from_s_m += 0.5;
  EXPECT_EQ(cache.Find(shifted, shifted_run, 3.0), nullptr);
  // Measured from elsewhere.
  StretchRun measured_later = run;
  measured_later.measure_from_s_m += 0.5;
  EXPECT_EQ(cache.Find(preview, measured_later, 3.0), nullptr);
}

TEST(RunCacheTest, AFailedRunIsNeverStored) {
  const TrackProfiles preview = RoughPreview();
  const StretchRun run = PlanStretchRun(preview, FeatureAt(10.0, 11.0), 3.0, StretchOptions{});
  ASSERT_TRUE(run.possible);
  RunCache cache;
  cache.Insert(preview, run, 3.0, AccelSample{Status::Failure("vehicle overturned"), 2.0}, 1.0);
  cache.Insert(preview, run, 3.0, AccelSample{Status::Ok(), std::numeric_limits<double>::quiet_NaN()}, 1.0);
  cache.Insert(preview, run, 3.0, AccelSample{Status::Ok(), std::numeric_limits<double>::infinity()}, 1.0);
  EXPECT_EQ(cache.size(), 0u);
  EXPECT_EQ(cache.Find(preview, run, 3.0), nullptr);
  RunCache none(0);
  none.Insert(preview, run, 3.0, Ok(2.0), 1.0);
  EXPECT_EQ(none.size(), 0u);
}

TEST(RunCacheTest, EvictionAtCapacityKeepsTheMostRecentlyUsed) {
  const TrackProfiles preview = RoughPreview();
  const StretchRun run = PlanStretchRun(preview, FeatureAt(10.0, 11.0), 3.0, StretchOptions{});
  ASSERT_TRUE(run.possible);
  RunCache cache(3);
  cache.Insert(preview, run, 1.0, Ok(1.0), 1.0);
  cache.Insert(preview, run, 2.0, Ok(2.0), 1.0);
  cache.Insert(preview, run, 3.0, Ok(3.0), 1.0);
  ASSERT_NE(cache.Find(preview, run, 1.0), nullptr);  // 1 used last, then 3, then 2
  cache.Insert(preview, run, 4.0, Ok(4.0), 1.0);       // evicts 2
  EXPECT_EQ(cache.size(), 3u);
  EXPECT_EQ(cache.Find(preview, run, 2.0), nullptr);
  ASSERT_NE(cache.Find(preview, run, 3.0), nullptr);  // order now 1, 4, 3
  cache.Insert(preview, run, 5.0, Ok(5.0), 1.0);       // evicts 1
  EXPECT_EQ(cache.size(), 3u);
  EXPECT_EQ(cache.Find(preview, run, 1.0), nullptr);
  for (const double speed : {3.0, 4.0, 5.0}) {
    const CachedRun* found = cache.Find(preview, run, speed);
    ASSERT_NE(found, nullptr) << speed;
    EXPECT_EQ(found->sample.a_max_mps2, speed);
  }
}

// ---- SimulationPool ----

TEST(PlanStretchRunTest, RunInAndSettlingGrowWithSpeedAndEndOnTheQuantum) {
  const StretchOptions options;
  const TrackProfiles preview = RoughPreview(200.0);  // s = 200 .. 230
  const Stretch stretch = FeatureAt(212.5, 214.0);
  const double q = options.quantum_m;
  double previous_run_in = 0.0, previous_settle = 0.0;
  for (int v = 1; v <= 9; ++v) {
    const double speed = v;
    const StretchRun run = PlanStretchRun(preview, stretch, speed, options);
    ASSERT_TRUE(run.possible) << speed;
    EXPECT_FALSE(run.clipped_start);
    EXPECT_EQ(run.measure_from_s_m, stretch.begin_m);
    const double begin = preview.s_m(run.first), end = preview.s_m(run.last);
    const double run_in = std::max(options.min_run_in_m, options.run_in_s * speed);
    const double settle = std::max(options.min_settle_m, options.settle_s * speed);
    // On the quantum, outward: at least the run-in before and the settling after, less than a quantum more.
    EXPECT_NEAR(std::remainder(begin, q), 0.0, 1e-9) << speed;
    EXPECT_NEAR(std::remainder(end, q), 0.0, 1e-9) << speed;
    EXPECT_LE(begin, stretch.begin_m - run_in + 1e-9) << speed;
    EXPECT_GT(begin, stretch.begin_m - run_in - q) << speed;
    EXPECT_GE(end, stretch.end_m + settle - 1e-9) << speed;
    EXPECT_LT(end, stretch.end_m + settle + q) << speed;
    EXPECT_GE(stretch.begin_m - begin, previous_run_in) << speed;
    EXPECT_GE(end - stretch.end_m, previous_settle) << speed;
    previous_run_in = stretch.begin_m - begin;
    previous_settle = end - stretch.end_m;
  }
  EXPECT_GE(previous_run_in, options.run_in_s * 9.0);
  EXPECT_GE(previous_settle, options.settle_s * 9.0);
  // At low speed the minimum lengths hold.
  const StretchRun slow = PlanStretchRun(preview, stretch, 0.5, options);
  EXPECT_NEAR(stretch.begin_m - preview.s_m(slow.first), options.min_run_in_m, 1e-9);
  EXPECT_NEAR(preview.s_m(slow.last) - stretch.end_m, options.min_settle_m, 1e-9);
}

TEST(PlanStretchRunTest, RunsAreClippedAtThePreviewEnds) {
  const StretchOptions options;
  const TrackProfiles preview = RoughPreview(200.0);  // s = 200 .. 230
  // The run-in cut by the preview's start.
  const StretchRun start = PlanStretchRun(preview, FeatureAt(201.5, 202.5), 8.0, options);  // run-in 4 m
  ASSERT_TRUE(start.possible);
  EXPECT_TRUE(start.clipped_start);
  EXPECT_EQ(start.first, 0u);
  EXPECT_EQ(start.measure_from_s_m, 201.5);
  // A stretch that began before the preview: measured from the preview's start.
  const StretchRun passed = PlanStretchRun(preview, FeatureAt(199.5, 201.0), 2.0, options);
  ASSERT_TRUE(passed.possible);
  EXPECT_TRUE(passed.clipped_start);
  EXPECT_EQ(passed.first, 0u);
  EXPECT_EQ(passed.measure_from_s_m, 200.0);
  // The settling cut by the preview's end (on the quantum).
  const StretchRun end = PlanStretchRun(preview, FeatureAt(227.0, 228.0), 8.0, options);  // settling 4 m
  ASSERT_TRUE(end.possible);
  EXPECT_FALSE(end.clipped_start);
  EXPECT_EQ(end.last, preview.size() - 1);
  EXPECT_DOUBLE_EQ(preview.s_m(end.last), 230.0);
  // A preview whose end is off the quantum: the settling ends on the last quantum within it.
  TrackProfiles shorter = preview;
  shorter.z_left_m.resize(shorter.size() - 3);  // ends at 229.85
  shorter.z_right_m.resize(shorter.size());
  const StretchRun off = PlanStretchRun(shorter, FeatureAt(227.0, 228.0), 8.0, options);
  ASSERT_TRUE(off.possible);
  EXPECT_NEAR(shorter.s_m(off.last), 229.5, 1e-9);
}

// A preview whose end lies on the quantum only to rounding (0.7 + 460 x 0.03 = 14.499999999999998) keeps its
// last quantum: the settling runs to its last sample, and a stretch ending there (the decider clamps a cause
// range to the preview's end) is simulated.
TEST(PlanStretchRunTest, APreviewEndingOnTheQuantumToRoundingKeepsItsLastQuantum) {
  const StretchOptions options;
  TrackProfiles preview;
  preview.s_start_m = 0.7;
  preview.ds_m = 0.03;
  preview.z_left_m.assign(461, 0.0);
  preview.z_right_m.assign(461, 0.0);
  const double s_last = preview.s_m(preview.size() - 1);
  ASSERT_LT(s_last, 14.5);  // the rounding this is about
  ASSERT_NEAR(s_last, 14.5, 1e-12);
  const StretchRun settled = PlanStretchRun(preview, FeatureAt(13.0, 14.0), 2.0, options);  // settling to 15 cut
  ASSERT_TRUE(settled.possible);
  EXPECT_EQ(settled.last, preview.size() - 1);
  const StretchRun at_end = PlanStretchRun(preview, FeatureAt(13.5, s_last), 2.0, options);
  ASSERT_TRUE(at_end.possible);
  EXPECT_EQ(at_end.last, preview.size() - 1);
}

TEST(PlanStretchRunTest, AStretchBeyondThePreviewIsNotPossible) {
  const StretchOptions options;
  const TrackProfiles preview = RoughPreview(200.0);  // s = 200 .. 230
  EXPECT_FALSE(PlanStretchRun(preview, FeatureAt(231.0, 232.0), 2.0, options).possible);
  EXPECT_FALSE(PlanStretchRun(preview, FeatureAt(229.5, 230.5), 2.0, options).possible);  // ends beyond it
  EXPECT_FALSE(PlanStretchRun(preview, FeatureAt(150.0, 160.0), 2.0, options).possible);  // behind it
  TrackProfiles one;
  one.ds_m = 0.05;
  one.z_left_m = {0.0};
  one.z_right_m = {0.0};
  EXPECT_FALSE(PlanStretchRun(one, FeatureAt(0.0, 0.0), 2.0, options).possible);
}

}  // namespace
}  // namespace tsa
