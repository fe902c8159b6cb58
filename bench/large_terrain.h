// The end-to-end figure's map (doc/performance.md, End to end): a 200 m x 200 m grid_map at 0.1 m (2000 x 2000
// cells) with a path across it, shared by bench/node_pipeline_bench.cpp (the node's pipeline without
// transport) and bench/node_latency_probe.cpp (the running node, through ROS).
//
// Terrain: z(x, y) = f(x) + g(y), f and g random roads of the paper's PSD (seeded): class B
// (S(Omega0) = 16e-6 m^3) everywhere, plus a class E stretch (1024e-6 m^3) for x in [20, 45] m with
// 2 m ramps, and a 0.6 m high swell over 60 m on f. The path is a gentle S-curve
// y = 15 sin(pi x / 95) from x = -95 m to 95 m, a pose every 0.5 m, in the map frame.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <grid_map_msgs/GridMap.h>

#include "../test/support/map_messages.h"
#include "terrain_speed_arbiter/core/roughness/road_generator.h"

namespace tsa_bench {

constexpr int kCells = 2000;           // cells per side
constexpr double kResolution_m = 0.1;  // cell size [m]
constexpr double kHalfSize_m = 0.5 * kCells * kResolution_m;
constexpr double kRoughBegin_m = 20.0;  // x where the class E stretch begins [m]
constexpr double kRoughEnd_m = 45.0;

/// y of the path at x [m].
inline double PathY(double x_m) { return 15.0 * std::sin(3.14159265358979 * x_m / 95.0); }

/// The S-curve path across the map, a pose every 0.5 m of x [m].
inline std::vector<Eigen::Vector2d> MakePathXy() {
  std::vector<Eigen::Vector2d> path;
  for (double x = -95.0; x <= 95.0 + 1e-9; x += 0.5) path.emplace_back(x, PathY(x));
  return path;
}

/// The grid_map message (layer "elevation", frame "map", no circular-buffer offset), as grid_map_ros
/// writes one: column-major, unwrapped cell (r, c) centred at (half - (r + 0.5) res, half - (c + 0.5) res).
/// With `bump_height_m` > 0, cosine bumps of that height and 1 m long across the map every 10 m of x
/// (centred at x = 5 mod 10 m): every 30 m preview holds discrete features.
inline grid_map_msgs::GridMap MakeLargeGridMap(double bump_height_m = 0.0) {
  tsa::RoadGeneratorOptions options;
  options.length_m = 2.0 * kHalfSize_m;
  options.ds_m = kResolution_m;
  options.s_start_m = -kHalfSize_m;
  const tsa::TrackProfiles smooth_x = tsa::GenerateRandomRoad(tsa::RoadPsdModel::Paper(16.0), options, 11);
  const tsa::TrackProfiles rough_x = tsa::GenerateRandomRoad(tsa::RoadPsdModel::Paper(1024.0), options, 12);
  const tsa::TrackProfiles smooth_y = tsa::GenerateRandomRoad(tsa::RoadPsdModel::Paper(16.0), options, 13);
  const auto at = [](const std::vector<double>& z, int i) {
    return z[std::min(static_cast<std::size_t>(i), z.size() - 1)];
  };
  std::vector<float> f(kCells), g(kCells);
  for (int i = 0; i < kCells; ++i) {
    const double x = -kHalfSize_m + (i + 0.5) * kResolution_m;  // also y for g
    const double ramp = std::clamp(std::min(x - kRoughBegin_m, kRoughEnd_m - x) / 2.0 + 0.5, 0.0, 1.0);
    const double swell = (x > -30.0 && x < 30.0) ? 0.3 * (1.0 - std::cos(2.0 * 3.14159265358979 * (x + 30.0) / 60.0)) : 0.0;
    const double from_bump = x - (10.0 * std::floor(x / 10.0) + 5.0);  // x from the nearest bump centre
    const double bump = std::abs(from_bump) < 0.5 ? 0.5 * bump_height_m * (1.0 + std::cos(2.0 * 3.14159265358979 * from_bump)) : 0.0;
    f[i] = static_cast<float>(at(smooth_x.z_left_m, i) + ramp * at(rough_x.z_left_m, i) + swell + bump);
    g[i] = static_cast<float>(at(smooth_y.z_left_m, i));
  }
  tsa_test::GridMapGeometry geometry;
  geometry.rows = kCells;
  geometry.cols = kCells;
  geometry.resolution_m = kResolution_m;
  grid_map_msgs::GridMap map = tsa_test::GridMapWithoutLayers(geometry);
  map.basic_layers = {"elevation"};
  // Column c is centred at y = half - (c + 0.5) res, row r at x = half - (r + 0.5) res.
  tsa_test::AddGridMapLayer(&map, geometry, "elevation", [&f, &g](int r, int c) { return f[kCells - 1 - r] + g[kCells - 1 - c]; });
  return map;
}

}  // namespace tsa_bench
