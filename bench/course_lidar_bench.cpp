// The course lidar (core/course/course_lidar.h, doc/course.md, Lidar sensor) on the mixed course
// (config/courses/mixed.yaml: classes A to F), default options, the vehicle driving the centreline at
// 3 m/s with its frame 0.8 m above the ground (the sensor 2.0 m up):
//  - one scan (one rotation: +-40 deg at 0.2 deg, 32 beams, 12,832 rays), the vehicle 0.3 m further each time;
//  - the map of the kept scans (40 m of travel behind) over the 35 m ahead;
//  - a simulated second at 10 Hz: ten scans and ten maps, what the closed loop pays per second driven;
//    beside it (not timed) the valid fraction of the 30 m track pair read from each map.
// The argument is the arc length where the vehicle starts [m]: 200 (class A), 600 (B), 1000 (C), 1500 (D),
// 2000 (E), 2700 (F).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "terrain_speed_arbiter/core/course/course.h"
#include "terrain_speed_arbiter/core/course/course_lidar.h"
#include "terrain_speed_arbiter/core/terrain/track_extraction.h"

namespace {

constexpr double kFrameHeight_m = 0.8;   // the reference vehicle's chassis centre of mass above the ground
constexpr double kStep_m = 0.3;          // 3 m/s at 10 Hz
constexpr double kPreview_m = 35.0;

const tsa::CourseLayout& Mixed() {
  static const std::unique_ptr<tsa::CourseLayout> layout = [] {
    const tsa::CourseLoadResult loaded = tsa::LoadCourse(std::string(TSA_SOURCE_DIR) + "/config/courses/mixed.yaml");
    if (!loaded.status.ok) throw std::runtime_error(loaded.status.reason);
    tsa::CourseLayoutResult laid = tsa::CourseLayout::Build(loaded.course);
    if (!laid.status.ok) throw std::runtime_error(laid.status.reason);
    return std::make_unique<tsa::CourseLayout>(std::move(laid.layout));
  }();
  return *layout;
}

tsa::LidarPose PoseAt(double s_m) { return tsa::LevelPoseOnCourse(Mixed(), s_m, kFrameHeight_m); }

/// A copy of a lidar that has driven the 40 m of history up to s_m (driven once per s_m).
std::unique_ptr<tsa::CourseLidar> DrivenTo(double s_m) {
  static std::map<double, tsa::CourseLidar> driven;
  auto found = driven.find(s_m);
  if (found == driven.end()) {
    tsa::CourseLidar lidar(Mixed());
    for (double s = s_m - lidar.options().map_history_m; s <= s_m + 1e-9; s += kStep_m) {
      lidar.Scan(static_cast<double>(lidar.counters().scans) * 0.1, PoseAt(s));
    }
    found = driven.emplace(s_m, std::move(lidar)).first;
  }
  return std::make_unique<tsa::CourseLidar>(found->second);
}

/// The valid fraction of the 30 m track pair the arbiter's extraction (defaults: max_gap_m 0.5) reads
/// from the map along the centreline, from the vehicle at s_m.
double TrackValidFraction(const tsa::HeightGrid& grid, double s_m) {
  std::vector<Eigen::Vector2d> path_xy_m;
  for (double s = s_m - 2.0; s <= s_m + kPreview_m; s += 0.5) {
    const tsa::CoursePose at = Mixed().PoseAt(s);
    path_xy_m.emplace_back(at.x_m, at.y_m);
  }
  const tsa::CoursePose vehicle = Mixed().PoseAt(s_m);
  const Eigen::Vector2d vehicle_xy_m(vehicle.x_m, vehicle.y_m);
  tsa::TrackExtractionOptions options;
  options.preview_length_m = 30.0;
  return tsa::ExtractTrackProfiles(grid, path_xy_m, options, &vehicle_xy_m).valid_fraction;
}

void BM_CourseLidarScan(benchmark::State& state) {
  const double s0_m = static_cast<double>(state.range(0));
  const std::unique_ptr<tsa::CourseLidar> lidar = DrivenTo(s0_m);
  const std::uint64_t returns_before = lidar->counters().returns, scans_before = lidar->counters().scans;
  double s = s0_m;
  for (auto _ : state) {
    s += kStep_m;
    lidar->Scan(static_cast<double>(lidar->counters().scans) * 0.1, PoseAt(s));
  }
  const double scans = static_cast<double>(lidar->counters().scans - scans_before);
  state.counters["returns"] = static_cast<double>(lidar->counters().returns - returns_before) / scans;
  state.counters["rays"] = static_cast<double>(lidar->counters().rays_cast) / static_cast<double>(lidar->counters().scans);
}
// 40 scans: 12 m of the stretch from each start.
BENCHMARK(BM_CourseLidarScan)->Arg(200)->Arg(600)->Arg(1000)->Arg(1500)->Arg(2000)->Arg(2700)
    ->Iterations(40)->Unit(benchmark::kMillisecond);

void BM_CourseLidarMap(benchmark::State& state) {
  const double s0_m = static_cast<double>(state.range(0));
  const std::unique_ptr<tsa::CourseLidar> lidar = DrivenTo(s0_m);
  double known = lidar->Map(s0_m, s0_m + kPreview_m).KnownFraction();  // the allocator in its steady state
  for (auto _ : state) {
    const tsa::HeightGrid grid = lidar->Map(s0_m, s0_m + kPreview_m);
    known = grid.KnownFraction();
    benchmark::DoNotOptimize(grid.heights_m().data());
  }
  state.counters["map_points"] = static_cast<double>(lidar->counters().map_points);
  state.counters["known_of_box"] = known;
}
BENCHMARK(BM_CourseLidarMap)->Arg(200)->Arg(600)->Arg(1000)->Arg(1500)->Arg(2000)->Arg(2700)->Unit(benchmark::kMillisecond);

void BM_CourseLidarSimulatedSecond(benchmark::State& state) {
  const double s0_m = static_cast<double>(state.range(0));
  const std::unique_ptr<tsa::CourseLidar> lidar = DrivenTo(s0_m);
  double s = s0_m, valid_sum = 0.0, valid_min = 1.0;
  int maps = 0;
  for (auto _ : state) {
    for (int k = 0; k < 10; ++k) {
      s += kStep_m;
      lidar->Scan(static_cast<double>(lidar->counters().scans) * 0.1, PoseAt(s));
      const tsa::HeightGrid grid = lidar->Map(s, s + kPreview_m);
      benchmark::DoNotOptimize(grid.heights_m().data());
      state.PauseTiming();  // not timed: what the arbiter would read of the map
      const double valid = TrackValidFraction(grid, s);
      valid_sum += valid;
      valid_min = std::min(valid_min, valid);
      ++maps;
      state.ResumeTiming();
    }
  }
  state.counters["track_valid_mean"] = valid_sum / maps;
  state.counters["track_valid_min"] = valid_min;
}
// 5 simulated seconds: 15 m of the stretch from each start.
BENCHMARK(BM_CourseLidarSimulatedSecond)->Arg(200)->Arg(600)->Arg(1000)->Arg(1500)->Arg(2000)->Arg(2700)
    ->Iterations(5)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
