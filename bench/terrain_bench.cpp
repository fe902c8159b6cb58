// Terrain intake figures (doc/performance.md, Terrain intake):
//  - a 1,000,000-point PointCloud2 binned into a 0.1 m grid (target >= 50 M points/s on one core), next to
//    the memory-bandwidth bound measured on the same buffer in the same run (a streaming sum and a memcpy);
//  - a 30 m left/right profile pair at 0.05 m from a 0.1 m grid (target <= 0.2 ms).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <numeric>
#include <random>
#include <vector>

#include "terrain_speed_arbiter/adapters/grid_map_height_grid.h"
#include "terrain_speed_arbiter/adapters/pcl_height_grid.h"
#include "terrain_speed_arbiter/core/terrain/track_extraction.h"

namespace {

constexpr std::size_t kPoints = 1000000;
constexpr double kExtent_m = 50.0;  // the cloud covers 50 m x 50 m: 250,000 cells at 0.1 m, 4 points per cell

double Terrain(double x, double y) { return 0.3 * std::sin(0.4 * x) * std::cos(0.3 * y) + 0.02 * x; }

// x, y, z float32 and a 4-byte intensity: point_step 16, like PCL's PointXYZI. `scan_order` sorts the
// points into rows (as an organized or rasterized cloud arrives); otherwise they are in random order.
sensor_msgs::PointCloud2 MakeCloud(bool scan_order) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, kExtent_m);
  std::vector<std::array<float, 4>> points(kPoints);
  for (auto& p : points) {
    const double x = u(rng);
    const double y = u(rng);
    p = {static_cast<float>(x), static_cast<float>(y), static_cast<float>(Terrain(x, y)), 1.0f};
  }
  if (scan_order) {
    std::sort(points.begin(), points.end(), [](const auto& a, const auto& b) {
      const int row_a = static_cast<int>(a[1] * 10.0f);
      const int row_b = static_cast<int>(b[1] * 10.0f);
      return row_a != row_b ? row_a < row_b : a[0] < b[0];
    });
  }
  sensor_msgs::PointCloud2 cloud;
  cloud.header.frame_id = "map";
  const char* names[4] = {"x", "y", "z", "intensity"};
  for (int i = 0; i < 4; ++i) {
    sensor_msgs::PointField field;
    field.name = names[i];
    field.offset = 4 * i;
    field.datatype = sensor_msgs::PointField::FLOAT32;
    field.count = 1;
    cloud.fields.push_back(field);
  }
  cloud.point_step = 16;
  cloud.width = kPoints;
  cloud.height = 1;
  cloud.row_step = cloud.width * cloud.point_step;
  cloud.data.resize(cloud.row_step);
  std::memcpy(cloud.data.data(), points.data(), cloud.data.size());
  return cloud;
}

const sensor_msgs::PointCloud2& RandomCloud() {
  static const sensor_msgs::PointCloud2 cloud = MakeCloud(false);
  return cloud;
}

const sensor_msgs::PointCloud2& ScanCloud() {
  static const sensor_msgs::PointCloud2 cloud = MakeCloud(true);
  return cloud;
}

void CloudToGrid(benchmark::State& state, const sensor_msgs::PointCloud2& cloud) {
  tsa::CloudGridOptions options;
  options.resolution_m = 0.1;
  options.statistic = static_cast<tsa::CellStatistic>(state.range(0));
  for (auto _ : state) {
    tsa::HeightGridResult result = tsa::CloudToHeightGrid(cloud, options);
    if (!result.status.ok) state.SkipWithError(result.status.reason.c_str());
    benchmark::DoNotOptimize(result.grid.heights_m().data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kPoints));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * cloud.data.size()));
  state.SetLabel(tsa::CellStatisticName(options.statistic));
}

void BM_CloudToGrid_RandomOrder(benchmark::State& state) { CloudToGrid(state, RandomCloud()); }
void BM_CloudToGrid_ScanOrder(benchmark::State& state) { CloudToGrid(state, ScanCloud()); }
BENCHMARK(BM_CloudToGrid_RandomOrder)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CloudToGrid_ScanOrder)->Arg(0)->Unit(benchmark::kMillisecond);

// The binning alone: no cell variance, no hole filling (what the options default to costs above).
void BM_CloudToGrid_RandomOrder_BinningOnly(benchmark::State& state) {
  tsa::CloudGridOptions options;
  options.statistic = static_cast<tsa::CellStatistic>(state.range(0));
  options.cell_variance = false;
  options.fill_holes_max_cells = 0;
  for (auto _ : state) {
    tsa::HeightGridResult result = tsa::CloudToHeightGrid(RandomCloud(), options);
    if (!result.status.ok) state.SkipWithError(result.status.reason.c_str());
    benchmark::DoNotOptimize(result.grid.heights_m().data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kPoints));
  state.SetLabel(tsa::CellStatisticName(options.statistic));
}
BENCHMARK(BM_CloudToGrid_RandomOrder_BinningOnly)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The bandwidth bound: one streaming pass over the same 16 MB buffer (summing every x, y, z as floats,
// which the adapter must at least read) and a memcpy of it. items/s = points/s at that bandwidth; the
// adapter makes two passes (bounds, then binning) plus its random writes into the cells.
void BM_BandwidthBound_StreamingSum(benchmark::State& state) {
  const sensor_msgs::PointCloud2& cloud = RandomCloud();
  const float* data = reinterpret_cast<const float*>(cloud.data.data());
  for (auto _ : state) {
    float sum[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    for (std::size_t i = 0; i < kPoints; ++i) {
      sum[0] += data[4 * i];
      sum[1] += data[4 * i + 1];
      sum[2] += data[4 * i + 2];
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kPoints));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * cloud.data.size()));
}
BENCHMARK(BM_BandwidthBound_StreamingSum)->Unit(benchmark::kMillisecond);

void BM_BandwidthBound_Memcpy(benchmark::State& state) {
  const sensor_msgs::PointCloud2& cloud = RandomCloud();
  std::vector<std::uint8_t> copy(cloud.data.size());
  for (auto _ : state) {
    std::memcpy(copy.data(), cloud.data.data(), cloud.data.size());
    benchmark::DoNotOptimize(copy.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kPoints));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * cloud.data.size()));
}
BENCHMARK(BM_BandwidthBound_Memcpy)->Unit(benchmark::kMillisecond);

// A 30 m profile pair at 0.05 m (601 samples per track) along a curved path with poses every 0.1 m,
// from a 0.1 m grid of 60 m x 60 m.
void BM_TrackProfiles_30m(benchmark::State& state) {
  static const tsa::HeightGrid grid = [] {
    tsa::HeightGrid g("map", -30.0, -30.0, 0.1, 600, 600);
    for (int iy = 0; iy < g.size_y(); ++iy) {
      for (int ix = 0; ix < g.size_x(); ++ix) {
        g.set_height(ix, iy, static_cast<float>(Terrain(g.CellCenterX(ix), g.CellCenterY(iy))));
      }
    }
    return g;
  }();
  std::vector<Eigen::Vector2d> path;
  const double radius = 25.0;
  for (int k = 0; k <= 350; ++k) {
    const double s = 0.1 * k;
    path.emplace_back(-15.0 + radius * std::sin(s / radius), -10.0 + radius * (1.0 - std::cos(s / radius)));
  }
  tsa::TrackExtractionOptions options;
  options.ds_m = 0.05;
  options.preview_length_m = 30.0;
  const Eigen::Vector2d vehicle(-15.0, -10.2);
  for (auto _ : state) {
    tsa::TrackExtractionResult result = tsa::ExtractTrackProfiles(grid, path, options, &vehicle);
    if (!result.status.ok || result.profiles.size() != 601) state.SkipWithError("unexpected profile");
    benchmark::DoNotOptimize(result.profiles.z_left_m.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * 601 * 2));
}
BENCHMARK(BM_TrackProfiles_30m)->Unit(benchmark::kMicrosecond);

// A 40 m x 40 m elevation_mapping-style GridMap at 0.1 m (160,000 cells) with a wrapped buffer.
void BM_GridMapToGrid(benchmark::State& state) {
  const int rows = 400;
  const int cols = 400;
  grid_map_msgs::GridMap map;
  map.info.resolution = 0.1;
  map.info.length_x = rows * 0.1;
  map.info.length_y = cols * 0.1;
  map.layers = {"elevation"};
  map.data.resize(1);
  auto& layout = map.data[0].layout;
  layout.dim.resize(2);
  layout.dim[0].label = "column_index";
  layout.dim[0].size = cols;
  layout.dim[0].stride = rows * cols;
  layout.dim[1].label = "row_index";
  layout.dim[1].size = rows;
  layout.dim[1].stride = rows;
  map.data[0].data.assign(static_cast<std::size_t>(rows) * cols, 0.25f);
  map.outer_start_index = 123;
  map.inner_start_index = 45;
  for (auto _ : state) {
    tsa::HeightGridResult result = tsa::GridMapToHeightGrid(map, tsa::GridMapOptions{});
    if (!result.status.ok) state.SkipWithError(result.status.reason.c_str());
    benchmark::DoNotOptimize(result.grid.heights_m().data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * rows * cols));
}
BENCHMARK(BM_GridMapToGrid)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
