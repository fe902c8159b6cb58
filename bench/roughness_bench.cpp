// Roughness stage timings: estimate + features of a 30 m preview pair at 0.05 m (target <= 0.1 ms),
// and road generation for the acceleration database (100 m pairs at 0.05 m).
#include <benchmark/benchmark.h>

#include "terrain_speed_arbiter/core/roughness/features.h"
#include "terrain_speed_arbiter/core/roughness/road_generator.h"
#include "terrain_speed_arbiter/core/roughness/road_psd.h"

namespace tsa {
namespace {

// A class F preview (the paper's off-road grade): many bumps above the listing height, the slow case.
constexpr double kBenchS0 = 4096.0;

TrackProfiles Preview(double length_m) {
  RoadGeneratorOptions options;
  options.length_m = length_m;
  options.ds_m = 0.05;
  return GenerateRandomRoad(RoadPsdModel::Paper(kBenchS0), options, 17);
}

void BM_EstimateAndFeatures30m(benchmark::State& state) {
  const TrackProfiles preview = Preview(30.0);
  RoadPsdEstimator estimator(RoadPsdOptions{}, 0.05);
  RoadFeatureExtractor extractor(RoadFeatureOptions{});
  RoadPsdEstimate estimate;
  RoadFeatures features;
  for (auto _ : state) {
    estimator.Estimate(preview, &estimate);
    extractor.Extract(preview, &features);
    benchmark::DoNotOptimize(estimate.s0_micro_m3);
    benchmark::DoNotOptimize(features.max_step_m);
  }
}
BENCHMARK(BM_EstimateAndFeatures30m)->Unit(benchmark::kMicrosecond);

void BM_Estimate30m(benchmark::State& state) {
  const TrackProfiles preview = Preview(30.0);
  RoadPsdEstimator estimator(RoadPsdOptions{}, 0.05);
  RoadPsdEstimate estimate;
  for (auto _ : state) {
    estimator.Estimate(preview, &estimate);
    benchmark::DoNotOptimize(estimate.s0_micro_m3);
  }
}
BENCHMARK(BM_Estimate30m)->Unit(benchmark::kMicrosecond);

void BM_Features30m(benchmark::State& state) {
  const TrackProfiles preview = Preview(30.0);
  RoadFeatureExtractor extractor(RoadFeatureOptions{});
  RoadFeatures features;
  for (auto _ : state) {
    extractor.Extract(preview, &features);
    benchmark::DoNotOptimize(features.max_step_m);
  }
}
BENCHMARK(BM_Features30m)->Unit(benchmark::kMicrosecond);

// One-off cost of the estimator's tables (paid once per sample spacing).
void BM_EstimatorSetup(benchmark::State& state) {
  for (auto _ : state) {
    RoadPsdEstimator estimator(RoadPsdOptions{}, 0.05);
    benchmark::DoNotOptimize(estimator.segment_samples());
  }
}
BENCHMARK(BM_EstimatorSetup)->Unit(benchmark::kMillisecond);

void BM_GenerateRoadPair100m(benchmark::State& state) {
  RoadGeneratorOptions options;
  options.length_m = 100.0;
  options.ds_m = 0.05;
  RoadGenerator generator(RoadPsdModel::Paper(4096.0), options);
  TrackProfiles road;
  std::uint64_t seed = 0;
  for (auto _ : state) {
    generator.Generate(++seed, &road);
    benchmark::DoNotOptimize(road.z_left_m.data());
  }
}
BENCHMARK(BM_GenerateRoadPair100m)->Unit(benchmark::kMicrosecond);

void BM_GenerateRoadPair100mWithSetup(benchmark::State& state) {
  RoadGeneratorOptions options;
  options.length_m = 100.0;
  options.ds_m = 0.05;
  std::uint64_t seed = 0;
  for (auto _ : state) {
    TrackProfiles road = GenerateRandomRoad(RoadPsdModel::Paper(4096.0), options, ++seed);
    benchmark::DoNotOptimize(road.z_left_m.data());
  }
}
BENCHMARK(BM_GenerateRoadPair100mWithSetup)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace tsa

BENCHMARK_MAIN();
