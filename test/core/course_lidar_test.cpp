// The course lidar (doc/course.md, Lidar sensor): its rays against an independent march, its map against
// the course's field, shadows behind a bump and in a pothole, determinism, options, the map's history.
#include "terrain_speed_arbiter/core/course/course_lidar.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iostream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "terrain_speed_arbiter/core/common/units.h"

namespace tsa {
namespace {

CourseLayout Laid(const std::string& stretches) {
  const CourseLoadResult loaded = ParseCourse(
      "format: terrain_speed_arbiter/course\nformat_version: 1\nname: lidar\ntrack_width_m: 1.6\nstretches:\n" + stretches);
  EXPECT_TRUE(loaded.status.ok) << loaded.status.reason;
  CourseLayoutResult laid = CourseLayout::Build(loaded.course);
  EXPECT_TRUE(laid.status.ok) << laid.status.reason;
  return laid.layout;
}

/// Height of the vehicle frame's origin above the ground: the reference vehicle's chassis centre of mass
/// (config/vehicle_666.yaml: pivots 0.25 m below it, arms 0.45 m at 20 deg, wheels of 0.40 m) [m]. With the
/// default mount the sensor is 2.0 m above the ground.
constexpr double kFrameHeight_m = 0.8;

/// The vehicle level on the centreline at s, kFrameHeight_m above the ground there, heading along the path.
LidarPose PoseOn(const CourseLayout& layout, double s_m) { return LevelPoseOnCourse(layout, s_m, kFrameHeight_m); }

/// Scans every step_m of travel from s_from_m up to s_to_m (10 Hz: 3 m/s is a step of 0.3 m).
void Drive(CourseLidar* lidar, const CourseLayout& layout, double s_from_m, double s_to_m, double step_m) {
  for (double s = s_from_m; s <= s_to_m + 1e-9; s += step_m) {
    lidar->Scan(static_cast<double>(lidar->counters().scans) * lidar->options().period_s(), PoseOn(layout, s));
  }
}

/// The known cells of the map and the truth (LocalGrid) at their centres: RMS difference, largest, count.
struct MapError {
  double rms_m = 0.0, max_m = 0.0;
  std::size_t known = 0, band = 0;  // known map cells in the band; cells of the band (known in the truth)
};
MapError Compare(const HeightGrid& map, const HeightGrid& truth) {
  MapError e;
  double sum2 = 0.0;
  for (std::size_t i = 0; i < truth.cell_count(); ++i) {
    const float z = map.heights_m()[i], t = truth.heights_m()[i];
    if (std::isnan(t)) continue;
    ++e.band;
    if (std::isnan(z)) continue;
    ++e.known;
    sum2 += (z - t) * (z - t);
    e.max_m = std::max(e.max_m, static_cast<double>(std::fabs(z - t)));
  }
  e.rms_m = e.known > 0 ? std::sqrt(sum2 / static_cast<double>(e.known)) : 0.0;
  return e;
}

/// Fraction of the cells of `map` known along the track at lateral d_m (left positive) between s_from_m and
/// s_to_m (the cells under points every 5 cm).
double KnownAlong(const HeightGrid& map, const CourseLayout& layout, double s_from_m, double s_to_m, double d_m) {
  int known = 0, total = 0;
  for (double s = s_from_m; s <= s_to_m; s += 0.05) {
    const CoursePose p = layout.PoseAt(s);
    int ix = 0, iy = 0;
    ++total;
    if (map.CellAt(p.x_m - d_m * std::sin(p.heading_rad), p.y_m + d_m * std::cos(p.heading_rad), &ix, &iy) &&
        std::isfinite(map.height(ix, iy))) {
      ++known;
    }
  }
  return static_cast<double>(known) / total;
}

TEST(CourseLidar, RaysMeetTheGroundWhereAnIndependentMarchDoes) {
  // Arcs of 150 m and more, a half-round bump, a pothole, steps up and down, a grade, rough roads.
  const CourseLayout layout = Laid(
      "  - {type: road, length_m: 80, turn_deg: 30, class: D, seed: 1}\n"
      "  - {type: bump, length_m: 20, turn_deg: 5, height_m: 0.3, bump_length_m: 0.6, shape: halfround}\n"
      "  - {type: pothole, length_m: 20, turn_deg: -5, depth_m: 0.3, pothole_length_m: 1.0, side: right}\n"
      "  - {type: step, length_m: 20, height_m: 0.25, side: left}\n"
      "  - {type: step, length_m: 20, height_m: -0.25, side: right}\n"
      "  - {type: grade, length_m: 40, turn_deg: 10, percent: 15}\n"
      "  - {type: road, length_m: 80, turn_deg: -20, class: E, seed: 2}\n");
  const CourseLidar lidar(layout);
  // The march: steps no longer than the height above the ground over (the field's steepest slope + 1),
  // so it cannot pass through it; then bisection to 1 um.
  const TrackProfiles& p = layout.Profiles();
  double slope = 0.0;
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    slope = std::max({slope, std::fabs(p.z_left_m[i + 1] - p.z_left_m[i]) / p.ds_m,
                      std::fabs(p.z_right_m[i + 1] - p.z_right_m[i]) / p.ds_m,
                      std::fabs(p.z_left_m[i] - p.z_right_m[i]) / 1.6});
  }
  std::mt19937_64 random(11);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  int agree = 0, miss_both = 0, differ = 0;
  double worst_m = 0.0;
  constexpr int kRays = 400;
  for (int r = 0; r < kRays; ++r) {
    const double s_m = 5.0 + 230.0 * uniform(random);
    const LidarPose pose = PoseOn(layout, s_m);
    const Eigen::Vector3d origin_m = lidar.SensorOrigin(pose);
    // Azimuths within 40 deg, ground ranges that keep the hit within 9 m of the centreline (the 10 m of
    // modelled ground), the 3 m an arc of 150 m bends away over 30 m included.
    const double azimuth = DegToRad(80.0 * uniform(random) - 40.0);
    const double reach_m = std::min(30.0, 6.0 / std::max(std::fabs(std::sin(azimuth)), 0.05));
    const double sensor_height_m = kFrameHeight_m + lidar.options().mount_height_m;
    const double elevation = -std::atan(sensor_height_m / (2.0 + (reach_m - 2.0) * uniform(random)));
    const Eigen::Vector3d direction(std::cos(elevation) * std::cos(pose.yaw_rad + azimuth),
                                    std::cos(elevation) * std::sin(pose.yaw_rad + azimuth), std::sin(elevation));
    const double cast_m = lidar.RayRange(origin_m, direction, s_m);
    double march_m = std::numeric_limits<double>::quiet_NaN(), t = 0.0, s_guess = s_m, previous = 0.0;
    const auto above = [&](double t_m) {
      const Eigen::Vector3d q = origin_m + t_m * direction;
      return q.z() - layout.HeightAtXy(q.x(), q.y(), s_guess);
    };
    while (t < 60.0) {
      const double h = above(t);
      if (h <= 0.0) {
        double lo = previous, hi = t;
        while (hi - lo > 1e-6) (above(0.5 * (lo + hi)) > 0.0 ? lo : hi) = 0.5 * (lo + hi);
        march_m = hi;
        break;
      }
      previous = t;
      t += std::max(5e-4, h / (slope + 1.0));
      s_guess = s_m + t * std::cos(elevation) * std::cos(azimuth);
    }
    if (std::isnan(cast_m) && std::isnan(march_m)) {
      ++miss_both;
    } else if (std::fabs(cast_m - march_m) <= 2e-4) {
      ++agree;
      worst_m = std::max(worst_m, std::fabs(cast_m - march_m));
    } else {
      ++differ;
      ADD_FAILURE() << "ray " << r << " from s " << s_m << ": cast " << cast_m << " m, march " << march_m << " m";
    }
  }
  std::cout << "[ course lidar ] " << agree << " of " << kRays << " rays agree with the march to " << worst_m * 1e6
            << " um, " << miss_both << " miss in both (steepest slope " << slope << ")\n";
  EXPECT_EQ(differ, 0);
  EXPECT_GE(agree, kRays * 9 / 10);
  // A ray that starts below the ground, and one into the sky.
  const Eigen::Vector3d below = lidar.SensorOrigin(PoseOn(layout, 50.0)) - Eigen::Vector3d(0.0, 0.0, 3.0);
  EXPECT_TRUE(std::isnan(lidar.RayRange(below, Eigen::Vector3d(1.0, 0.0, 0.0), 50.0)));
  EXPECT_TRUE(std::isnan(lidar.RayRange(below + Eigen::Vector3d(0, 0, 3), Eigen::Vector3d(0.6, 0.0, 0.8), 50.0)));
  // HeightAtXy holds the track heights beyond the tracks however far.
  const CoursePose at = layout.PoseAt(20.0);
  EXPECT_NEAR(layout.HeightAtXy(at.x_m - 30.0 * std::sin(at.heading_rad), at.y_m + 30.0 * std::cos(at.heading_rad), 19.0),
              layout.HeightsAt(20.0).left_m, 1e-9);
}

TEST(CourseLidar, MapAgreesWithTheFieldOnAClassCRoad) {
  const CourseLayout layout = Laid("  - {type: road, length_m: 200, turn_deg: 25, class: C, seed: 3}\n");
  CourseLidar lidar(layout);
  Drive(&lidar, layout, 20.0, 60.0, 0.3);  // 3 m/s over the last 40 m
  const HeightGrid map = lidar.Map(60.0, 95.0);
  const HeightGrid truth = layout.LocalGrid(60.0, 95.0, 0.1, 1.0);
  ASSERT_EQ(map.size_x(), truth.size_x());
  ASSERT_EQ(map.size_y(), truth.size_y());
  EXPECT_EQ(map.origin_x_m(), truth.origin_x_m());
  EXPECT_EQ(map.origin_y_m(), truth.origin_y_m());
  EXPECT_EQ(map.frame_id(), "world");
  EXPECT_TRUE(map.has_variance());  // the spread of each cell's points, as the node's cloud intake states it
  const MapError e = Compare(map, truth);
  const double sigma_m = lidar.options().range_noise_sigma_m;
  std::cout << "[ course lidar ] class C, 35 m ahead: " << e.known << " of " << e.band << " band cells known ("
            << 100.0 * e.known / e.band << " %, " << map.FilledCount() << " filled), RMS " << e.rms_m * 1e3
            << " mm, worst " << e.max_m * 1e3 << " mm (range noise " << sigma_m * 1e3 << " mm)\n";
  EXPECT_LT(e.rms_m, 0.25 * sigma_m);
  EXPECT_LT(e.max_m, sigma_m);
  EXPECT_GT(static_cast<double>(e.known) / e.band, 0.85);
  for (const double d_m : {-0.8, 0.8}) EXPECT_GT(KnownAlong(map, layout, 60.0, 80.0, d_m), 0.98) << d_m;
  // Beyond about 20 m the rings thin out (doc/course.md, Lidar sensor): known fraction by distance ahead.
  std::cout << "[ course lidar ] known cells of the band, 5 m at a time from the vehicle:";
  for (double s0 = 60.0; s0 < 95.0; s0 += 5.0) {
    double sum = 0.0;
    for (int k = 0; k < 36; ++k) sum += KnownAlong(map, layout, s0, s0 + 5.0, -1.75 + 0.1 * k) / 36.0;
    std::cout << " " << std::lround(100.0 * sum) << " %";
  }
  std::cout << "\n";
  // Cells known beyond the band (those its edge crosses) hold the field there.
  for (std::size_t i = 0; i < map.cell_count(); ++i) {
    if (std::isfinite(map.heights_m()[i]) && std::isnan(truth.heights_m()[i])) {
      const int ix = static_cast<int>(i % map.size_x()), iy = static_cast<int>(i / map.size_x());
      ASSERT_NEAR(layout.HeightAtXy(map.CellCenterX(ix), map.CellCenterY(iy), 77.0), map.heights_m()[i], 0.05);
    }
  }
  const CourseLidarCounters& c = lidar.counters();
  EXPECT_EQ(c.rays_cast, c.scans * 401 * 32);  // +-40 deg at 0.2 deg, 32 beams
  EXPECT_GT(c.returns, c.band_returns);
  EXPECT_GT(c.band_returns, c.rays_cast / 4);
  EXPECT_EQ(c.kept_scans, c.scans);
}

TEST(CourseLidar, ShadowsBehindABumpAndInAPotholeFillAsTheVehicleNears) {
  // Flat; a 0.2 m bump on both tracks over [60, 61], a 0.3 m pothole on the left track over [90, 91].
  const CourseLayout layout = Laid(
      "  - {type: road, length_m: 50, class: A, seed: 4}\n"
      "  - {type: bump, length_m: 20, height_m: 0.2, bump_length_m: 1.0, at_m: 10}\n"
      "  - {type: pothole, length_m: 60, depth_m: 0.3, pothole_length_m: 1.0, at_m: 20, side: left}\n");
  CourseLidarOptions options;
  options.seed = 5;
  CourseLidar lidar(layout, options);
  // The sensor 2 m up sees the ground x behind the bump's top only from within 9 x of it, the floor of the
  // pothole x past its near edge only from within about 7 x: from 20-45 m away neither.
  Drive(&lidar, layout, 15.0, 40.0, 0.3);
  const auto behind_bump = [&](const HeightGrid& map) {
    return std::min(KnownAlong(map, layout, 61.0, 62.5, 0.8), KnownAlong(map, layout, 61.0, 62.5, -0.8));
  };
  const HeightGrid far = lidar.Map(55.0, 95.0);
  const double before_bump_far = KnownAlong(far, layout, 56.0, 59.5, 0.8), behind_bump_far = behind_bump(far);
  const double pothole_far = KnownAlong(far, layout, 90.55, 90.95, 0.8);
  Drive(&lidar, layout, 40.3, 88.0, 0.3);
  const HeightGrid near = lidar.Map(55.0, 95.0);
  const double behind_bump_near = behind_bump(near), pothole_near = KnownAlong(near, layout, 90.55, 90.95, 0.8);
  // The steepest beam (-30.67 deg) meets a floor 2.3 m below the sensor 3.9 m ahead and clears the near edge
  // only from 3.4 m: the first half metre of the floor is never seen.
  const double pothole_blind = KnownAlong(near, layout, 90.05, 90.45, 0.8);
  std::cout << "[ course lidar ] known behind the 0.2 m bump (0.5-2 m behind its top) from 20-45 m: "
            << 100 * behind_bump_far << " %, after driving up to it " << 100 * behind_bump_near << " %; before it "
            << 100 * before_bump_far << " %; the far half of the pothole's floor " << 100 * pothole_far << " %, then "
            << 100 * pothole_near << " %, its near half " << 100 * pothole_blind << " %\n";
  EXPECT_GT(before_bump_far, 0.95);
  EXPECT_LT(behind_bump_far, 0.05);
  EXPECT_LT(pothole_far, 0.05);
  EXPECT_GT(behind_bump_near, 0.95);
  EXPECT_GT(pothole_near, 0.9);
  EXPECT_LT(pothole_blind, 0.05);
  // What it sees in the pothole is its floor.
  const CoursePose floor = layout.PoseAt(90.8);
  int ix = 0, iy = 0;
  ASSERT_TRUE(near.CellAt(floor.x_m - 0.85 * std::sin(floor.heading_rad), floor.y_m + 0.85 * std::cos(floor.heading_rad),
                          &ix, &iy));
  EXPECT_NEAR(near.height(ix, iy), layout.HeightsAt(90.8).left_m, 0.02);
}

TEST(CourseLidar, TheSameSeedGivesTheSameMapAnotherSeedAnother) {
  const CourseLayout layout = Laid("  - {type: road, length_m: 100, turn_deg: -15, class: D, seed: 6}\n");
  const auto map_of = [&](std::uint64_t seed) {
    CourseLidarOptions options;
    options.seed = seed;
    CourseLidar lidar(layout, options);
    Drive(&lidar, layout, 10.0, 15.7, 0.3);
    return lidar.Map(15.0, 45.0);
  };
  const HeightGrid a = map_of(7), b = map_of(7), c = map_of(8);
  ASSERT_EQ(a.cell_count(), b.cell_count());
  ASSERT_EQ(a.cell_count(), c.cell_count());
  EXPECT_EQ(std::memcmp(a.heights_m().data(), b.heights_m().data(), a.cell_count() * sizeof(float)), 0);
  EXPECT_EQ(std::memcmp(a.variances_m2().data(), b.variances_m2().data(), a.cell_count() * sizeof(float)), 0);
  std::size_t both = 0, differ = 0, known_a = 0, known_c = 0;
  for (std::size_t i = 0; i < a.cell_count(); ++i) {
    const float za = a.heights_m()[i], zc = c.heights_m()[i];
    known_a += std::isfinite(za);
    known_c += std::isfinite(zc);
    if (std::isfinite(za) && std::isfinite(zc)) {
      ++both;
      differ += za != zc;
    }
  }
  EXPECT_GT(both, 1000u);
  EXPECT_GT(differ, both * 9 / 10);  // the noise differs: nearly every cell's mean
  EXPECT_NEAR(static_cast<double>(known_c), static_cast<double>(known_a), 0.05 * known_a);  // the rays do not
  const HeightGrid truth = layout.LocalGrid(15.0, 45.0, 0.1, 1.0);
  EXPECT_NEAR(Compare(c, truth).rms_m, Compare(a, truth).rms_m, 0.002);
}

TEST(CourseLidar, InvalidOptionsAreRefusedNamingTheField) {
  const CourseLayout layout = Laid("  - {type: road, length_m: 50, class: B, seed: 9}\n");
  const auto refused = [&](const char* field, void (*edit)(CourseLidarOptions*)) {
    CourseLidarOptions options;
    edit(&options);
    std::string why;
    EXPECT_FALSE(options.IsValid(&why)) << field;
    EXPECT_NE(why.find(field), std::string::npos) << why;
    try {
      CourseLidar lidar(layout, options);
      ADD_FAILURE() << field << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("CourseLidarOptions: ") + field), std::string::npos) << e.what();
    }
  };
  refused("beam_elevations_deg", [](CourseLidarOptions* o) { o->beam_elevations_deg.clear(); });
  refused("beam_elevations_deg[1]", [](CourseLidarOptions* o) { o->beam_elevations_deg = {-10.0, 90.0}; });
  refused("azimuth_step_deg", [](CourseLidarOptions* o) { o->azimuth_step_deg = 0.0; });
  refused("sector_half_deg", [](CourseLidarOptions* o) { o->sector_half_deg = 200.0; });
  refused("rotation_hz", [](CourseLidarOptions* o) { o->rotation_hz = -10.0; });
  refused("mount_forward_m", [](CourseLidarOptions* o) { o->mount_forward_m = std::nan(""); });
  refused("mount_height_m", [](CourseLidarOptions* o) { o->mount_height_m = INFINITY; });
  refused("max_range_m", [](CourseLidarOptions* o) { o->max_range_m = 0.0; });
  refused("min_range_m", [](CourseLidarOptions* o) { o->min_range_m = o->max_range_m; });
  refused("range_noise_sigma_m", [](CourseLidarOptions* o) { o->range_noise_sigma_m = -0.01; });
  refused("map_history_m", [](CourseLidarOptions* o) { o->map_history_m = 0.0; });
  refused("grid_resolution_m", [](CourseLidarOptions* o) { o->grid_resolution_m = std::nan(""); });
  refused("map_margin_m", [](CourseLidarOptions* o) { o->map_margin_m = -1.0; });
  refused("fill_holes_max_cells", [](CourseLidarOptions* o) { o->fill_holes_max_cells = kMaxFillHolesCells + 1; });
  refused("ground_half_width_m", [](CourseLidarOptions* o) { o->ground_half_width_m = 0.0; });
  // Valid alone, but narrower than the map's band on this course (0.8 + 1.0 m).
  CourseLidarOptions narrow;
  narrow.ground_half_width_m = 1.5;
  EXPECT_TRUE(narrow.IsValid(nullptr));
  try {
    CourseLidar lidar(layout, narrow);
    ADD_FAILURE() << "a ground narrower than the band accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ground_half_width_m"), std::string::npos) << e.what();
  }
  CourseLidar lidar(layout);
  LidarPose bad = PoseOn(layout, 10.0);
  bad.yaw_rad = std::nan("");
  EXPECT_THROW(lidar.Scan(0.0, bad), std::invalid_argument);
  EXPECT_THROW(lidar.Map(20.0, 10.0), std::invalid_argument);
  EXPECT_THROW(lidar.Map(0.0, 51.0), std::invalid_argument);
  EXPECT_EQ(lidar.counters().scans, 0u);
}

TEST(CourseLidar, ScansMoreThanTheHistoryBehindTheNewestAreDropped) {
  const CourseLayout layout = Laid("  - {type: road, length_m: 100, class: B, seed: 10}\n");
  CourseLidarOptions options;
  options.map_history_m = 10.0;
  CourseLidar lidar(layout, options);
  const auto known = [](const HeightGrid& grid) {
    const std::vector<float>& z = grid.heights_m();
    return static_cast<std::size_t>(std::count_if(z.begin(), z.end(), [](float h) { return std::isfinite(h); }));
  };
  Drive(&lidar, layout, 0.0, 5.0, 1.0);
  EXPECT_EQ(lidar.counters().kept_scans, 6u);
  EXPECT_GT(known(lidar.Map(0.0, 15.0)), 2000u);
  Drive(&lidar, layout, 6.0, 30.0, 1.0);  // scans at 0, 1, ..., 30: those at 20 and after are kept
  EXPECT_EQ(lidar.counters().scans, 31u);
  EXPECT_EQ(lidar.counters().kept_scans, 11u);
  // The kept scans look forward from 21 m (the sensor is 1 m ahead of the vehicle): nothing before it.
  EXPECT_EQ(known(lidar.Map(0.0, 20.0)), 0u);
  EXPECT_GT(known(lidar.Map(25.0, 60.0)), 5000u);
  // Backing up to 15 m: the scans ahead of it stay; none is 10 m behind it.
  lidar.Scan(3.1, PoseOn(layout, 15.0));
  EXPECT_EQ(lidar.counters().kept_scans, 12u);
  EXPECT_GT(known(lidar.Map(0.0, 100.0)), 5000u);
  EXPECT_LT(lidar.counters().map_points, lidar.counters().band_returns);
}

}  // namespace
}  // namespace tsa
