// Terrain agreement: one analytic surface given as a point cloud, a grid map and an octree; the
// wheel-track profiles extracted from each agree with the exact heights (RMS <= 1 cm at 0.1 m) along a
// straight and a curved path, and the three producers agree with each other.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <cstring>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <octomap/OcTree.h>

#include "../support/map_messages.h"
#include "terrain_speed_arbiter/adapters/grid_map_height_grid.h"
#include "terrain_speed_arbiter/adapters/octomap_height_grid.h"
#include "terrain_speed_arbiter/adapters/pcl_height_grid.h"
#include "terrain_speed_arbiter/core/terrain/track_extraction.h"

namespace tsa {
namespace {

constexpr double kResolution = 0.1;   // grid resolution of every producer [m]
constexpr double kVoxel = 0.02;       // octree voxel [m]: the column top is quantized to it
constexpr double kTrackWidth = 1.6;   // reference vehicle [m]
constexpr double kMinX = -1.0, kMaxX = 12.0, kMinY = -1.0, kMaxY = 11.0;  // terrain extent [m]

// Smooth terrain: 0.5 m of relief, wavelengths of 12-16 m, a 4 % and a 3 % grade.
double Surface(double x, double y) { return 0.3 + 0.25 * std::sin(0.5 * x) * std::cos(0.4 * y) + 0.04 * x - 0.03 * y; }

// A path as poses every 0.1 m and its exact geometry: point and unit heading at arc length s.
struct TestPath {
  std::string name;
  std::vector<Eigen::Vector2d> poses;
  std::function<Eigen::Vector2d(double)> point;
  std::function<Eigen::Vector2d(double)> heading;
};

TestPath Straight() {
  const Eigen::Vector2d start(1.0, 2.0);
  const Eigen::Vector2d direction(std::cos(0.35), std::sin(0.35));
  TestPath path{"straight", {}, [=](double s) -> Eigen::Vector2d { return start + s * direction; },
                [=](double) -> Eigen::Vector2d { return direction; }};
  for (int k = 0; k <= 100; ++k) path.poses.push_back(path.point(0.1 * k));
  return path;
}

TestPath Curved() {
  // Arc of radius 7 m turning left, 12 m long, starting at (2, 1) heading +x.
  const double radius = 7.0;
  const Eigen::Vector2d centre(2.0, 8.0);
  TestPath path{"curved", {},
                [=](double s) -> Eigen::Vector2d {
                  return centre + radius * Eigen::Vector2d(std::sin(s / radius), -std::cos(s / radius));
                },
                [=](double s) -> Eigen::Vector2d { return Eigen::Vector2d(std::cos(s / radius), std::sin(s / radius)); }};
  for (int k = 0; k <= 120; ++k) path.poses.push_back(path.point(0.1 * k));
  return path;
}

HeightGrid CloudGrid() {
  // 16 points per cell on average, 1 cm of Gaussian range noise, in random order.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> ux(kMinX, kMaxX);
  std::uniform_real_distribution<double> uy(kMinY, kMaxY);
  std::normal_distribution<double> noise(0.0, 0.01);
  const std::size_t n = static_cast<std::size_t>((kMaxX - kMinX) * (kMaxY - kMinY) / (kResolution * kResolution) * 16);
  sensor_msgs::PointCloud2 cloud = tsa_test::XyzCloud(n, 16);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = ux(rng);
    const double y = uy(rng);
    tsa_test::SetCloudPoint(&cloud, i, static_cast<float>(x), static_cast<float>(y), static_cast<float>(Surface(x, y) + noise(rng)));
  }
  CloudGridOptions options;
  options.resolution_m = kResolution;
  HeightGridResult result = CloudToHeightGrid(cloud, options);
  EXPECT_TRUE(result.status.ok) << result.status.reason;
  return result.grid;
}

HeightGrid GridMapGrid() {
  // The map as elevation_mapping would publish it: centred at (5.5, 5), circular buffer mid-way.
  const int rows = static_cast<int>(std::lround((kMaxX - kMinX) / kResolution));
  const int cols = static_cast<int>(std::lround((kMaxY - kMinY) / kResolution));
  const double px = 0.5 * (kMinX + kMaxX);
  const double py = 0.5 * (kMinY + kMaxY);
  tsa_test::GridMapGeometry geometry;
  geometry.rows = rows;
  geometry.cols = cols;
  geometry.resolution_m = kResolution;
  geometry.center_x_m = px;
  geometry.center_y_m = py;
  geometry.outer_start_index = 37;
  geometry.inner_start_index = 53;
  grid_map_msgs::GridMap map = tsa_test::GridMapWithoutLayers(geometry);
  tsa_test::AddGridMapLayer(&map, geometry, "elevation", [&](int r, int c) {
    const double x = px + 0.5 * rows * kResolution - (r + 0.5) * kResolution;
    const double y = py + 0.5 * cols * kResolution - (c + 0.5) * kResolution;
    return static_cast<float>(Surface(x, y));
  });
  HeightGridResult result = GridMapToHeightGrid(map, GridMapOptions{});
  EXPECT_TRUE(result.status.ok) << result.status.reason;
  return result.grid;
}

HeightGrid OctreeGrid() {
  // Solid ground: a voxel is occupied when its centre lies below the surface at its column's centre,
  // so the top of each column's highest occupied voxel is the surface rounded to a voxel boundary.
  // Only the top voxel and the one under it are stored (the rest of the ground is never read).
  octomap::OcTree tree(kVoxel);
  tsa_test::AddSolidGround(&tree, kMinX, kMaxX, kMinY, kMaxY, Surface);
  const octomap_msgs::Octomap message = tsa_test::OctomapMessage(tree);
  OctomapGridOptions options;
  options.resolution_m = kResolution;
  HeightGridResult result = OctomapToHeightGrid(message, options);
  EXPECT_TRUE(result.status.ok) << result.status.reason;
  return result.grid;
}

struct Producers : public ::testing::Test {
  static void SetUpTestSuite() {
    grids = new std::vector<std::pair<std::string, HeightGrid>>{
        {"cloud", CloudGrid()}, {"grid_map", GridMapGrid()}, {"octree", OctreeGrid()}};
  }
  static void TearDownTestSuite() {
    delete grids;
    grids = nullptr;
  }
  static std::vector<std::pair<std::string, HeightGrid>>* grids;
};
std::vector<std::pair<std::string, HeightGrid>>* Producers::grids = nullptr;

double Rms(const std::vector<double>& a, const std::vector<double>& b) {
  double sum = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) sum += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(sum / static_cast<double>(a.size()));
}

TEST_F(Producers, TracksMatchTheExactHeightsAndEachOther) {
  TrackExtractionOptions options;
  options.track_width_m = kTrackWidth;
  for (const TestPath& path : {Straight(), Curved()}) {
    std::vector<TrackProfiles> profiles;
    for (const auto& [name, grid] : *grids) {
      ASSERT_FALSE(grid.empty()) << name;
      const TrackExtractionResult result = ExtractTrackProfiles(grid, path.poses, options);
      ASSERT_TRUE(result.status.ok) << name << ": " << result.status.reason;
      ASSERT_DOUBLE_EQ(result.valid_fraction, 1.0) << name << " on " << path.name;
      EXPECT_DOUBLE_EQ(result.profiles.ds_m, 0.05);
      // Exact track heights from the analytic path and surface.
      std::vector<double> exact_left;
      std::vector<double> exact_right;
      for (std::size_t k = 0; k < result.profiles.size(); ++k) {
        const double s = result.profiles.s_m(k);
        const Eigen::Vector2d p = path.point(s);
        const Eigen::Vector2d t = path.heading(s);
        const Eigen::Vector2d left_normal(-t.y(), t.x());
        const Eigen::Vector2d left = p + 0.5 * kTrackWidth * left_normal;
        const Eigen::Vector2d right = p - 0.5 * kTrackWidth * left_normal;
        exact_left.push_back(Surface(left.x(), left.y()));
        exact_right.push_back(Surface(right.x(), right.y()));
      }
      const double rms_left = Rms(result.profiles.z_left_m, exact_left);
      const double rms_right = Rms(result.profiles.z_right_m, exact_right);
      std::cout << "[ agreement ] " << path.name << " " << name << ": RMS left " << rms_left * 1000 << " mm, right "
                << rms_right * 1000 << " mm over " << result.profiles.size() << " samples\n";
      EXPECT_LE(rms_left, 0.01) << name << " on " << path.name;
      EXPECT_LE(rms_right, 0.01) << name << " on " << path.name;
      profiles.push_back(result.profiles);
    }
    for (std::size_t a = 0; a < profiles.size(); ++a) {
      for (std::size_t b = a + 1; b < profiles.size(); ++b) {
        ASSERT_EQ(profiles[a].size(), profiles[b].size());
        const double rms = std::max(Rms(profiles[a].z_left_m, profiles[b].z_left_m),
                                    Rms(profiles[a].z_right_m, profiles[b].z_right_m));
        std::cout << "[ agreement ] " << path.name << " " << (*grids)[a].first << " vs " << (*grids)[b].first
                  << ": RMS " << rms * 1000 << " mm\n";
        EXPECT_LE(rms, 0.01) << (*grids)[a].first << " vs " << (*grids)[b].first << " on " << path.name;
      }
    }
  }
}

TEST_F(Producers, TheCheckSeesALeftRightSwap) {
  // The tolerance must be tight enough to catch a mirrored normal: on this terrain the two tracks
  // differ by far more than 1 cm RMS, so a swapped left/right (or a map flipped about the path) fails.
  for (const TestPath& path : {Straight(), Curved()}) {
    const auto result = ExtractTrackProfiles((*grids)[1].second, path.poses, TrackExtractionOptions{});
    ASSERT_TRUE(result.status.ok);
    EXPECT_GT(Rms(result.profiles.z_left_m, result.profiles.z_right_m), 0.03) << path.name;
  }
}

}  // namespace
}  // namespace tsa
