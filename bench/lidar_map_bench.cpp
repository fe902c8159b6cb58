// The virtual lidar (test/support/virtual_lidar.h, doc/virtual_lidar.md) and the intake of its maps:
//  - one rotation of the 32-beam lidar (0.2 deg, 57,600 rays) over a class E road with a bump and a step,
//    the whole rotation and the +-25 deg window ahead the tests use;
//  - the map of the last 20 m of scans at 3 m/s (67 rotations, about 2.7 M points) binned at 0.1 m;
//  - the 30 m track pair from that grid.
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "../test/support/virtual_lidar.h"
#include "terrain_speed_arbiter/adapters/pcl_height_grid.h"
#include "terrain_speed_arbiter/core/terrain/track_extraction.h"

namespace {

const tsa_test::KnownTerrain& Terrain() {
  static const std::unique_ptr<tsa_test::KnownTerrain> terrain = [] {
    tsa::RoadGeneratorOptions options;
    options.s_start_m = -70.0;
    options.length_m = 200.0;
    options.ds_m = 0.05;
    tsa::TrackProfiles road = tsa::GenerateRandomRoad(tsa::RoadPsdModel::PaperClassAverage('E'), options, 5);
    tsa_test::RoadObstacle bump;
    bump.shape.height_m = 0.15;
    bump.shape.length_m = 0.8;
    bump.s_m = 28.0;
    tsa_test::AddObstacle(&road, bump);
    tsa_test::RoadObstacle step;
    step.shape.shape = tsa::BumpShape::kStep;
    step.shape.height_m = 0.1;
    step.s_m = 37.0;
    tsa_test::AddObstacle(&road, step);
    return std::make_unique<tsa_test::KnownTerrain>(tsa_test::TerrainPath::Straight(), road);
  }();
  return *terrain;
}

void BM_LidarRotation(benchmark::State& state) {
  tsa_test::LidarOptions options;
  if (state.range(0) == 1) {
    options.azimuth_min_deg = -25.0;
    options.azimuth_max_deg = 25.0;
  }
  const tsa_test::VirtualLidar lidar(&Terrain(), options);
  const auto vehicle = [](double t) {
    tsa_test::VehiclePose pose;
    pose.position_m = {20.0 + 3.0 * t, 0.0, Terrain().HeightAtPathCoordinates(20.0 + 3.0 * t, 0.0)};
    return pose;
  };
  std::uint64_t index = 0;
  std::size_t returns = 0;
  for (auto _ : state) {
    const tsa_test::LidarScan scan = lidar.Scan(index++, 0.0, vehicle);
    returns = scan.returns;
    benchmark::DoNotOptimize(scan.points_m.data());
  }
  state.counters["returns"] = static_cast<double>(returns);
  state.counters["rays_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()) * options.columns() *
                                                        options.beam_elevations_deg.size(),
                                                    benchmark::Counter::kIsRate);
}
BENCHMARK(BM_LidarRotation)->Arg(0)->Arg(1)->ArgName("forward_window")->Unit(benchmark::kMillisecond);

// The 20 m map, made once.
const sensor_msgs::PointCloud2& Map() {
  static const sensor_msgs::PointCloud2 map = [] {
    tsa_test::LidarDrive car(&Terrain(), tsa_test::LidarOptions(), tsa_test::DriveOptions());
    car.DriveTo(20.0);
    return car.Map();
  }();
  return map;
}

void BM_LidarMapToGrid(benchmark::State& state) {
  const sensor_msgs::PointCloud2& map = Map();
  tsa::CloudGridOptions options;
  for (auto _ : state) {
    const tsa::HeightGridResult grid = tsa::CloudToHeightGrid(map, options);
    benchmark::DoNotOptimize(grid.grid.heights_m().data());
  }
  state.counters["points"] = static_cast<double>(map.width);
  state.counters["points_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()) * map.width, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_LidarMapToGrid)->Unit(benchmark::kMillisecond);

void BM_LidarMapTracks(benchmark::State& state) {
  const tsa::HeightGridResult grid = tsa::CloudToHeightGrid(Map(), tsa::CloudGridOptions());
  const std::vector<Eigen::Vector2d> path = tsa_test::TerrainPath::Straight().Points(-5.0, 60.0, 0.5);
  const Eigen::Vector2d vehicle(20.1, 0.0);
  tsa::TrackExtractionOptions options;
  options.ds_m = 0.05;
  double valid = 0.0;
  for (auto _ : state) {
    const tsa::TrackExtractionResult tracks = tsa::ExtractTrackProfiles(grid.grid, path, options, &vehicle);
    valid = tracks.valid_fraction;
    benchmark::DoNotOptimize(tracks.profiles.z_left_m.data());
  }
  state.counters["valid_fraction"] = valid;
}
BENCHMARK(BM_LidarMapTracks)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
