// The virtual lidar (test/support/virtual_lidar.h) itself: path coordinates, the terrain's exact heights,
// ray casting against an independent dense march, flat-ground returns (z = 0 within the noise, ring
// ranges h / tan(angle)), noise statistics, determinism, firing times and the map's history.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <random>
#include <vector>

#include "../support/virtual_lidar.h"
#include "terrain_speed_arbiter/core/common/units.h"

namespace tsa_test {
namespace {

constexpr double kDs = 0.05;  // road sample spacing [m]

// A class E road with a 0.15 m cosine bump on the left track and a 0.1 m step on both.
tsa::TrackProfiles RoughRoad(double s_start_m, double length_m, std::uint64_t seed) {
  tsa::RoadGeneratorOptions options;
  options.s_start_m = s_start_m;
  options.length_m = length_m;
  options.ds_m = kDs;
  tsa::TrackProfiles road = tsa::GenerateRandomRoad(tsa::RoadPsdModel::PaperClassAverage('E'), options, seed);
  RoadObstacle bump;
  bump.shape.shape = tsa::BumpShape::kCosine;
  bump.shape.tracks = tsa::BumpTracks::kLeft;
  bump.shape.height_m = 0.15;
  bump.shape.length_m = 0.6;
  bump.s_m = s_start_m + 0.3 * length_m;
  AddObstacle(&road, bump);
  RoadObstacle step;
  step.shape.shape = tsa::BumpShape::kStep;
  step.shape.height_m = 0.1;
  step.shape.length_m = 0.5;
  step.s_m = s_start_m + 0.5 * length_m;
  AddObstacle(&road, step);
  return road;
}

TEST(TerrainPath, CoordinatesRoundTrip) {
  const TerrainPath paths[] = {TerrainPath::Straight({3.0, -2.0}, 0.4), TerrainPath::Arc({3.0, -2.0}, 0.4, 1.0 / 60.0),
                               TerrainPath::Arc({3.0, -2.0}, 0.4, -1.0 / 60.0)};
  for (const TerrainPath& path : paths) {
    for (double s = -20.0; s <= 60.0; s += 7.3) {
      for (double d = -9.0; d <= 9.0; d += 2.25) {
        const Eigen::Vector2d sd = path.Coordinates(path.Point(s, d));
        EXPECT_NEAR(sd.x(), s, 1e-9) << "curvature " << path.curvature_1pm();
        EXPECT_NEAR(sd.y(), d, 1e-9) << "curvature " << path.curvature_1pm();
      }
      // The heading is the direction of the path; d is to its left.
      const Eigen::Vector2d tangent = (path.Point(s + 1e-4) - path.Point(s - 1e-4)) / 2e-4;
      EXPECT_NEAR(std::atan2(tangent.y(), tangent.x()), path.HeadingRad(s), 1e-6);
      const Eigen::Vector2d left = path.Point(s, 1.0) - path.Point(s);
      EXPECT_NEAR(left.x(), -std::sin(path.HeadingRad(s)), 1e-9);
      EXPECT_NEAR(left.y(), std::cos(path.HeadingRad(s)), 1e-9);
    }
  }
}

TEST(KnownTerrain, TracksAndLateralProfile) {
  const tsa::TrackProfiles road = RoughRoad(-5.0, 40.0, 4);
  const KnownTerrain terrain(TerrainPath::Arc({1.0, 2.0}, -0.3, 1.0 / 80.0), road, 1.6);
  const TerrainPath& path = terrain.path();
  for (std::size_t i = 0; i < road.size(); i += 7) {
    const double s = road.s_m(i);
    EXPECT_NEAR(terrain.HeightAtPathCoordinates(s, 0.8), road.z_left_m[i], 1e-12);
    EXPECT_NEAR(terrain.HeightAtPathCoordinates(s, -0.8), road.z_right_m[i], 1e-12);
    const Eigen::Vector2d left = path.Point(s, 0.8);
    EXPECT_NEAR(terrain.Height(left.x(), left.y()), road.z_left_m[i], 1e-9);
    // Beyond the tracks: the nearer track; half-way: the mean; in between within the two.
    EXPECT_NEAR(terrain.HeightAtPathCoordinates(s, 3.0), road.z_left_m[i], 1e-12);
    EXPECT_NEAR(terrain.HeightAtPathCoordinates(s, -7.0), road.z_right_m[i], 1e-12);
    EXPECT_NEAR(terrain.HeightAtPathCoordinates(s, 0.0), 0.5 * (road.z_left_m[i] + road.z_right_m[i]), 1e-12);
    const double z = terrain.HeightAtPathCoordinates(s, 0.3);
    EXPECT_LE(z, std::max(road.z_left_m[i], road.z_right_m[i]) + 1e-12);
    EXPECT_GE(z, std::min(road.z_left_m[i], road.z_right_m[i]) - 1e-12);
  }
  // Linear between samples; the truth at the samples is the road.
  const double s_mid = road.s_m(100) + 0.3 * kDs;
  EXPECT_NEAR(terrain.HeightAtPathCoordinates(s_mid, 0.8), 0.7 * road.z_left_m[100] + 0.3 * road.z_left_m[101], 1e-12);
  const tsa::TrackProfiles truth = terrain.TrackTruth(road.s_start_m, kDs, road.size(), 1.6);
  EXPECT_LT(RmsDifference(truth.z_left_m, road.z_left_m), 1e-12);
  EXPECT_LT(RmsDifference(truth.z_right_m, road.z_right_m), 1e-12);
  // The continuations beyond the ends.
  EXPECT_NEAR(terrain.HeightAtPathCoordinates(-50.0, 0.8), road.z_left_m.front(), 1e-12);
  EXPECT_NEAR(terrain.HeightAtPathCoordinates(500.0, -0.8), road.z_right_m.back(), 1e-12);
}

// Reference: march in steps of 0.5 mm and bisect the first sign change.
double DenseMarchRange(const KnownTerrain& terrain, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double max_range) {
  constexpr double kStep = 5e-4;
  const auto f = [&](double t) {
    const Eigen::Vector3d p = origin + t * direction;
    return p.z() - terrain.Height(p.x(), p.y());
  };
  double t0 = 0.0;
  for (double t = kStep; t <= max_range; t += kStep) {
    if (f(t) <= 0.0) {
      double a = t0, b = t;
      for (int k = 0; k < 40; ++k) (f(0.5 * (a + b)) > 0.0 ? a : b) = 0.5 * (a + b);
      return b;
    }
    t0 = t;
  }
  return std::nan("");
}

void ExpectRaysAgree(const KnownTerrain& terrain, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * tsa::UniformOpen01(rng); };
  int hits = 0, misses = 0;
  double worst = 0.0;
  for (int k = 0; k < 300; ++k) {
    const double s = uniform(0.0, 30.0);
    const Eigen::Vector2d xy = terrain.path().Point(s, uniform(-1.0, 1.0));
    const Eigen::Vector3d origin(xy.x(), xy.y(), terrain.Height(xy.x(), xy.y()) + uniform(0.3, 1.5));
    // Downward rays from steep to grazing (the grazing ones meet the ground 10-25 m away), any azimuth.
    const double elevation = -uniform(0.02, 0.8);
    const double azimuth = uniform(-tsa::kPi, tsa::kPi);
    const Eigen::Vector3d direction(std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
    const double range = terrain.RayRange(origin, direction, 25.0);
    const double reference = DenseMarchRange(terrain, origin, direction, 25.0);
    ASSERT_EQ(std::isfinite(range), std::isfinite(reference)) << "ray " << k << ": " << range << " vs " << reference;
    if (!std::isfinite(range)) {
      ++misses;
      continue;
    }
    ++hits;
    // The march may step over a touch thinner than its step; the exact caster may not miss anything the
    // march finds, and where both find the same crossing they agree to the bisection's tolerance.
    EXPECT_LE(range, reference + 1e-6) << "ray " << k << " went past terrain";
    EXPECT_NEAR(range, reference, 1e-5) << "ray " << k;
    worst = std::max(worst, std::abs(range - reference));
    const Eigen::Vector3d hit = origin + range * direction;
    EXPECT_NEAR(hit.z(), terrain.Height(hit.x(), hit.y()), 1e-5) << "ray " << k;
  }
  std::cout << "curvature " << terrain.path().curvature_1pm() << ": " << hits << " hits, " << misses
            << " misses, largest difference to the dense march " << worst << " m" << std::endl;
  EXPECT_GT(hits, 250);
}

TEST(KnownTerrain, RayRangeAgreesWithADenseMarch) {
  ExpectRaysAgree(KnownTerrain(TerrainPath::Straight(), RoughRoad(-30.0, 90.0, 11)), 1);
  ExpectRaysAgree(KnownTerrain(TerrainPath::Arc({0.0, 0.0}, 0.0, 1.0 / 60.0), RoughRoad(-30.0, 90.0, 12)), 2);
}

TEST(KnownTerrain, RayRangeEdgeCases) {
  const KnownTerrain flat(TerrainPath::Straight(), FlatRoad(-10.0, 20.0, kDs));
  // Straight down, level, up, from below the ground, and beyond the road's ends (the field continues).
  EXPECT_NEAR(flat.RayRange({0.0, 0.0, 1.5}, {0.0, 0.0, -1.0}, 10.0), 1.5, 1e-6);
  EXPECT_TRUE(std::isnan(flat.RayRange({0.0, 0.0, 1.5}, {1.0, 0.0, 0.0}, 100.0)));
  EXPECT_TRUE(std::isnan(flat.RayRange({0.0, 0.0, 1.5}, Eigen::Vector3d(1.0, 0.0, 1.0).normalized(), 100.0)));
  EXPECT_TRUE(std::isnan(flat.RayRange({0.0, 0.0, -0.1}, {0.0, 0.0, 1.0}, 100.0)));
  EXPECT_NEAR(flat.RayRange({0.0, 0.0, 1.0}, Eigen::Vector3d(-30.0, 0.0, -1.0).normalized(), 100.0), std::hypot(30.0, 1.0), 1e-5);
  EXPECT_NEAR(flat.RayRange({0.0, 0.0, 1.0}, Eigen::Vector3d(0.0, 30.0, -1.0).normalized(), 100.0), std::hypot(30.0, 1.0), 1e-5);
  EXPECT_TRUE(std::isnan(flat.RayRange({0.0, 0.0, 1.0}, Eigen::Vector3d(0.0, 30.0, -1.0).normalized(), 29.0)));
}

TEST(VirtualLidar, FlatGroundReturns) {
  const KnownTerrain flat(TerrainPath::Straight(), FlatRoad(-80.0, 160.0, kDs));
  LidarOptions options;  // 32 beams, 0.2 deg, 1.5 m, 2 cm of range noise
  const VirtualLidar lidar(&flat, options);
  const auto t0 = std::chrono::steady_clock::now();
  const LidarScan scan = lidar.Scan(0, 0.0, [](double) { return VehiclePose(); });
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double sigma = options.range_noise_sigma_m;
  const double h = options.mount_height_m;
  std::size_t expected_returns = 0;
  for (int b = 0; b < scan.beams; ++b) {
    const double elevation = tsa::DegToRad(options.beam_elevations_deg[static_cast<std::size_t>(b)]);
    const bool meets_ground = elevation < 0.0 && h / std::sin(-elevation) <= options.max_range_m;
    double sum = 0.0, sum2 = 0.0;
    int n = 0;
    for (int c = 0; c < scan.columns; ++c) {
      const Eigen::Vector3f& p = scan.points_m[static_cast<std::size_t>(c) * scan.beams + b];
      ASSERT_EQ(std::isfinite(p.x()), meets_ground) << "beam " << b << " column " << c;
      if (!meets_ground) continue;
      // z = (range + noise) sin(elevation) + h: zero within the noise along the beam.
      EXPECT_LE(std::abs(p.z()), 6.0 * sigma * std::sin(-elevation) + 1e-5) << "beam " << b;
      const double horizontal = std::hypot(p.x(), p.y());
      sum += horizontal;
      sum2 += horizontal * horizontal;
      ++n;
    }
    if (!meets_ground) continue;
    expected_returns += static_cast<std::size_t>(scan.columns);
    // The ring's horizontal range is h / tan(-elevation); its noise is sigma cos(elevation).
    const double expected = h / std::tan(-elevation);
    const double mean = sum / n;
    const double spread = std::sqrt(std::max(0.0, sum2 / n - mean * mean));
    EXPECT_NEAR(mean, expected, 5.0 * sigma * std::cos(elevation) / std::sqrt(n)) << "beam " << b;
    EXPECT_NEAR(spread, sigma * std::cos(elevation), 0.1 * sigma) << "beam " << b;
  }
  EXPECT_EQ(scan.returns, expected_returns);
  EXPECT_EQ(expected_returns, 23u * 1800u);  // the 23 downward beams (the lowest ground ring at 64 m)
  std::cout << "flat ground: " << scan.returns << " returns of " << scan.points_m.size() << " rays in " << seconds << " s" << std::endl;
}

TEST(VirtualLidar, MountPitchAndPoseNoise) {
  const KnownTerrain flat(TerrainPath::Straight(), FlatRoad(-80.0, 160.0, kDs));
  LidarOptions options;
  options.beam_elevations_deg = {-10.0};
  options.azimuth_step_deg = 1.0;
  options.range_noise_sigma_m = 0.0;
  options.mount_pitch_rad = tsa::DegToRad(5.0);  // nose down: the ring reaches 15 deg ahead, 5 deg behind
  const LidarScan pitched = VirtualLidar(&flat, options).Scan(0, 0.0, [](double) { return VehiclePose(); });
  const auto horizontal_at = [](const LidarScan& scan, int column) {
    const Eigen::Vector3f& p = scan.points_m[static_cast<std::size_t>(column)];
    return std::hypot(p.x(), p.y());
  };
  EXPECT_NEAR(horizontal_at(pitched, 180), 1.5 / std::tan(tsa::DegToRad(15.0)), 1e-4);  // azimuth 0: ahead
  EXPECT_NEAR(horizontal_at(pitched, 0), 1.5 / std::tan(tsa::DegToRad(5.0)), 1e-4);     // azimuth -180: behind

  // Position noise moves a whole scan by one vector: on flat ground every point of a scan has the same
  // z, and over scans that z has the standard deviation sigma.
  options.mount_pitch_rad = 0.0;
  options.position_noise_sigma_m = 0.05;
  const VirtualLidar noisy(&flat, options);
  double sum2 = 0.0;
  constexpr int kScans = 200;
  for (int k = 0; k < kScans; ++k) {
    const LidarScan scan = noisy.Scan(static_cast<std::uint64_t>(k), 0.0, [](double) { return VehiclePose(); });
    const float z0 = scan.points_m[0].z();
    for (const Eigen::Vector3f& p : scan.points_m) ASSERT_NEAR(p.z(), z0, 1e-5);
    sum2 += static_cast<double>(z0) * z0;
  }
  EXPECT_NEAR(std::sqrt(sum2 / kScans), 0.05, 0.05 * 3.0 / std::sqrt(2.0 * kScans));
}

TEST(VirtualLidar, DeterministicForASeed) {
  const KnownTerrain terrain(TerrainPath::Straight(), RoughRoad(-80.0, 200.0, 5));
  LidarOptions options;
  options.azimuth_step_deg = 2.0;
  options.position_noise_sigma_m = 0.01;
  options.attitude_noise_sigma_rad = 0.001;
  const auto vehicle = [](double) { return VehiclePose(); };
  const LidarScan a = VirtualLidar(&terrain, options).Scan(3, 0.0, vehicle);
  const LidarScan b = VirtualLidar(&terrain, options).Scan(3, 0.0, vehicle);
  const LidarScan next = VirtualLidar(&terrain, options).Scan(4, 0.0, vehicle);
  options.seed = 2;
  const LidarScan other = VirtualLidar(&terrain, options).Scan(3, 0.0, vehicle);
  ASSERT_GT(a.returns, 0u);
  ASSERT_EQ(a.points_m.size(), b.points_m.size());
  int same_as_next = 0, same_as_other = 0;
  for (std::size_t i = 0; i < a.points_m.size(); ++i) {
    if (std::isnan(a.points_m[i].x())) {
      EXPECT_TRUE(std::isnan(b.points_m[i].x()));
      continue;
    }
    EXPECT_EQ(a.points_m[i], b.points_m[i]) << "point " << i;
    same_as_next += a.points_m[i] == next.points_m[i];
    same_as_other += a.points_m[i] == other.points_m[i];
  }
  EXPECT_EQ(same_as_next, 0);
  EXPECT_EQ(same_as_other, 0);
  // The first draws of the noise are fixed on every machine (std::mt19937_64 and the polar method).
  std::cout << "scan 3, seed 1, first return: " << a.points_m[0].transpose() << std::endl;
}

TEST(VirtualLidar, AzimuthWindowGivesTheRotationsOwnPoints) {
  const KnownTerrain terrain(TerrainPath::Straight(), RoughRoad(-80.0, 200.0, 7));
  LidarOptions options;
  options.azimuth_step_deg = 1.0;
  const auto vehicle = [](double t) {
    VehiclePose pose;
    pose.position_m.x() = 3.0 * t;
    return pose;
  };
  const LidarScan whole = VirtualLidar(&terrain, options).Scan(9, 0.0, vehicle);
  options.azimuth_min_deg = -30.0;
  options.azimuth_max_deg = 30.0;
  const LidarScan window = VirtualLidar(&terrain, options).Scan(9, 0.0, vehicle);
  std::size_t inside = 0;
  for (int c = 0; c < whole.columns; ++c) {
    const double azimuth = -180.0 + c;
    for (int b = 0; b < whole.beams; ++b) {
      const std::size_t i = static_cast<std::size_t>(c) * whole.beams + b;
      if (std::abs(azimuth) <= 30.0) {
        ASSERT_EQ(std::isnan(window.points_m[i].x()), std::isnan(whole.points_m[i].x()));
        if (!std::isnan(whole.points_m[i].x())) EXPECT_EQ(window.points_m[i], whole.points_m[i]);
        inside += !std::isnan(whole.points_m[i].x());
      } else {
        EXPECT_TRUE(std::isnan(window.points_m[i].x()));
      }
    }
  }
  EXPECT_EQ(window.returns, inside);
  EXPECT_GT(inside, 61u * 20u);
}

TEST(TerrainGridMap, CellMeansNoiseAndVariance) {
  const KnownTerrain terrain(TerrainPath::Straight(), RoughRoad(-10.0, 60.0, 8));
  GridMapGeometry geometry;
  geometry.rows = 400;
  geometry.cols = 40;
  geometry.center_x_m = 20.0;
  geometry.outer_start_index = 7;
  const grid_map_msgs::GridMap exact = TerrainGridMap(terrain, geometry);
  const grid_map_msgs::GridMap centres = TerrainGridMap(terrain, geometry, 0.0, 1, "", 1);
  const grid_map_msgs::GridMap fine = TerrainGridMap(terrain, geometry, 0.0, 1, "", 32);
  const grid_map_msgs::GridMap noisy = TerrainGridMap(terrain, geometry, 0.01, 3, "variance");
  ASSERT_EQ(noisy.layers, (std::vector<std::string>{"elevation", "variance"}));
  // Unwrapped cell (r, c) sits at buffer index ((r + outer) mod rows) + c * rows (inner start 0).
  const auto at = [&](const grid_map_msgs::GridMap& m, std::size_t layer, int r, int c) {
    return m.data[layer].data[static_cast<std::size_t>(c) * geometry.rows + (r + geometry.outer_start_index) % geometry.rows];
  };
  double sum2 = 0.0;
  int n = 0;
  for (int r = 0; r < geometry.rows; r += 3) {
    for (int c = 0; c < geometry.cols; c += 3) {
      const double x = 40.0 - (r + 0.5) * 0.1, y = 2.0 - (c + 0.5) * 0.1;
      EXPECT_NEAR(at(centres, 0, r, c), terrain.Height(x, y), 1e-6);
      // The 8 x 8 lattice's mean is the cell's mean: a 32 x 32 lattice agrees.
      EXPECT_NEAR(at(exact, 0, r, c), at(fine, 0, r, c), 1e-3);
      sum2 += std::pow(at(noisy, 0, r, c) - at(exact, 0, r, c), 2);
      ++n;
      EXPECT_FLOAT_EQ(at(noisy, 1, r, c), 1e-4f);
    }
  }
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.01, 0.01 * 4.0 / std::sqrt(2.0 * n));
  // On a plane the mean of a cell is its centre's height.
  tsa::TrackProfiles ramp = FlatRoad(-10.0, 60.0, kDs);
  for (std::size_t i = 0; i < ramp.size(); ++i) ramp.z_left_m[i] = ramp.z_right_m[i] = 0.03 * ramp.s_m(i);
  const KnownTerrain plane(TerrainPath::Straight(), ramp);
  const grid_map_msgs::GridMap plane_map = TerrainGridMap(plane, geometry);
  EXPECT_NEAR(at(plane_map, 0, 11, 5), 0.03 * (40.0 - 11.5 * 0.1), 1e-6);
}

TEST(LidarDrive, ExactReturnsLieOnTheTerrainAndTheMapKeepsItsHistory) {
  const KnownTerrain terrain(TerrainPath::Arc({0.0, 0.0}, 0.0, 1.0 / 150.0), RoughRoad(-80.0, 200.0, 6));
  LidarOptions lidar;
  lidar.range_noise_sigma_m = 0.0;
  lidar.azimuth_step_deg = 1.0;
  DriveOptions drive;
  drive.speed_mps = 3.0;
  drive.map_history_m = 5.0;
  LidarDrive car(&terrain, lidar, drive);
  car.DriveTo(9.0);
  const std::deque<LidarScan>& scans = car.scans();
  ASSERT_FALSE(scans.empty());
  // 0.3 m per scan: the map holds the scans that started within the last 5 m of travel.
  EXPECT_EQ(scans.size(), 16u);
  EXPECT_GE(car.VehicleSAt(scans.front().start_time_s), car.vehicle_s_m() - 5.0 - 1e-9);
  EXPECT_LT(car.VehicleSAt(scans.front().start_time_s) - 0.3, car.vehicle_s_m() - 5.0);
  double worst = 0.0;
  for (const LidarScan& scan : scans) {
    // Each column fires from where the vehicle is then: the sensor moves 0.3 m during a rotation.
    const Eigen::Vector3d moved = scan.sensor_origin_m.back() - scan.sensor_origin_m.front();
    EXPECT_NEAR(moved.head<2>().norm(), 0.3 * (scan.columns - 1) / scan.columns, 1e-4);
    const Eigen::Vector3d& origin = scan.sensor_origin_m.front();
    EXPECT_NEAR(origin.z() - terrain.Height(origin.x(), origin.y()), 1.5, 1e-9);
    for (const Eigen::Vector3f& p : scan.points_m) {
      if (std::isnan(p.x())) continue;
      worst = std::max(worst, std::abs(p.z() - terrain.Height(p.x(), p.y())));
    }
  }
  // Float coordinates 60 m out are good to 4 um, times a slope of up to 2 (the step).
  EXPECT_LT(worst, 5e-5);
  const sensor_msgs::PointCloud2 map = car.Map();
  EXPECT_EQ(map.width * map.height, car.map_points());
  EXPECT_TRUE(map.is_dense);
  const sensor_msgs::PointCloud2 organized = OrganizedScanCloud(scans.back());
  EXPECT_EQ(organized.height, 32u);
  EXPECT_EQ(organized.width, 360u);
  EXPECT_FALSE(organized.is_dense);
}

}  // namespace
}  // namespace tsa_test
