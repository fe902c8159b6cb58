#include "terrain_speed_arbiter/core/terrain/track_extraction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>

#include <unistd.h>

namespace tsa {
namespace {

constexpr double kPi = 3.14159265358979323846;

// z = a + b x + c y on a 0.1 m grid over [-10, 40] x [-20, 20].
HeightGrid PlaneGrid(double a, double b, double c, double resolution_m = 0.1) {
  const int nx = static_cast<int>(std::lround(50.0 / resolution_m));
  const int ny = static_cast<int>(std::lround(40.0 / resolution_m));
  HeightGrid grid("map", -10.0, -20.0, resolution_m, nx, ny);
  for (int iy = 0; iy < ny; ++iy) {
    for (int ix = 0; ix < nx; ++ix) {
      grid.set_height(ix, iy, static_cast<float>(a + b * grid.CellCenterX(ix) + c * grid.CellCenterY(iy)));
    }
  }
  return grid;
}

std::vector<Eigen::Vector2d> StraightPath(double length_m, double step_m, double y_m = 0.0) {
  std::vector<Eigen::Vector2d> path;
  for (double x = 0.0; x <= length_m + 1e-9; x += step_m) path.emplace_back(x, y_m);
  return path;
}

// Arc of radius r centred at (0, r): starts at the origin heading +x and turns left.
std::vector<Eigen::Vector2d> ArcPath(double radius_m, double length_m, double step_m) {
  std::vector<Eigen::Vector2d> path;
  for (double s = 0.0; s <= length_m + 1e-9; s += step_m) {
    path.emplace_back(radius_m * std::sin(s / radius_m), radius_m - radius_m * std::cos(s / radius_m));
  }
  return path;
}

TEST(ExtractTrackProfiles, LeftTrackIsOnTheLeftOfTheHeading) {
  // z = y: heading +x, the left track (y = +0.8) is higher.
  const HeightGrid grid = PlaneGrid(0.0, 0.0, 1.0);
  const auto result = ExtractTrackProfiles(grid, StraightPath(20.0, 1.0), TrackExtractionOptions{});
  ASSERT_TRUE(result.status.ok) << result.status.reason;
  ASSERT_GT(result.profiles.size(), 10u);
  EXPECT_NEAR(result.profiles.z_left_m[5], 0.8, 1e-5);
  EXPECT_NEAR(result.profiles.z_right_m[5], -0.8, 1e-5);
  EXPECT_DOUBLE_EQ(result.valid_fraction, 1.0);
  EXPECT_TRUE(result.unknown_stretches.empty());
  // The sample positions (for the node's markers) lie 0.8 m either side of the path.
  ASSERT_EQ(result.left_xy_m.size(), result.profiles.size());
  ASSERT_EQ(result.right_xy_m.size(), result.profiles.size());
  EXPECT_NEAR(result.left_xy_m[5].y(), 0.8, 1e-9);
  EXPECT_NEAR(result.right_xy_m[5].y(), -0.8, 1e-9);
  EXPECT_NEAR(result.left_xy_m[5].x(), result.profiles.s_m(5), 1e-9);
  // Reversed path: heading -x, the left track is now at y = -0.8.
  auto reversed = StraightPath(20.0, 1.0);
  std::reverse(reversed.begin(), reversed.end());
  const auto back = ExtractTrackProfiles(grid, reversed, TrackExtractionOptions{});
  ASSERT_TRUE(back.status.ok);
  EXPECT_NEAR(back.profiles.z_left_m[5], -0.8, 1e-5);
}

TEST(ExtractTrackProfiles, ResamplesByArcLengthOverThePreview) {
  const HeightGrid grid = PlaneGrid(0.2, 0.03, 0.0);
  TrackExtractionOptions options;
  // Poses at uneven spacing; ds is automatic: half of 0.1 m.
  std::vector<Eigen::Vector2d> path = {{0.0, 0.0}, {0.3, 0.0}, {7.0, 0.0}, {7.05, 0.0}, {39.0, 0.0}};
  const auto result = ExtractTrackProfiles(grid, path, options);
  ASSERT_TRUE(result.status.ok) << result.status.reason;
  EXPECT_DOUBLE_EQ(result.profiles.ds_m, 0.05);
  ASSERT_EQ(result.profiles.size(), 601u);  // 30 m / 0.05 m + 1
  EXPECT_NEAR(result.profiles.length_m(), 30.0, 1e-9);
  for (std::size_t k = 0; k < result.profiles.size(); k += 37) {
    EXPECT_NEAR(result.profiles.z_left_m[k], 0.2 + 0.03 * result.profiles.s_m(k), 1e-5) << k;
  }
  // The automatic spacing never falls below 0.02 m.
  const auto fine = ExtractTrackProfiles(PlaneGrid(0.0, 0.0, 0.0, 0.025), path, options);
  EXPECT_DOUBLE_EQ(fine.profiles.ds_m, 0.02);
  // A shorter path ends the profile early and says so.
  const auto short_path = ExtractTrackProfiles(grid, StraightPath(12.0, 0.5), options);
  ASSERT_TRUE(short_path.status.ok);
  EXPECT_EQ(short_path.profiles.size(), 241u);
  EXPECT_NE(short_path.status.reason.find("before the preview length"), std::string::npos) << short_path.status.reason;
}

TEST(ExtractTrackProfiles, StartsAtThePathPointNearestTheVehicle) {
  const HeightGrid grid = PlaneGrid(0.0, 0.01, 0.0);
  const Eigen::Vector2d vehicle(5.23, 0.4);  // beside the path
  TrackExtractionOptions options;
  options.preview_length_m = 10.0;
  const auto result = ExtractTrackProfiles(grid, StraightPath(30.0, 1.0), options, &vehicle);
  ASSERT_TRUE(result.status.ok) << result.status.reason;
  EXPECT_NEAR(result.s_vehicle_m, 5.23, 1e-12);
  // The first sample on the path's lattice of ds (0.05 m) at or after the vehicle.
  EXPECT_NEAR(result.profiles.s_start_m, 5.25, 1e-12);
  EXPECT_NEAR(result.profiles.z_left_m[0], 0.0525, 1e-6);
  EXPECT_EQ(result.profiles.size(), 201u);
  options.align_to_path = false;  // the first sample at the vehicle
  const auto at_vehicle = ExtractTrackProfiles(grid, StraightPath(30.0, 1.0), options, &vehicle);
  ASSERT_TRUE(at_vehicle.status.ok) << at_vehicle.status.reason;
  EXPECT_NEAR(at_vehicle.profiles.s_start_m, 5.23, 1e-12);
  EXPECT_NEAR(at_vehicle.profiles.z_left_m[0], 0.0523, 1e-6);
}

// A vehicle moving along the same path over the same map reads the same heights at the same places, so
// the simulations of a stretch are reused from tick to tick.
TEST(ExtractTrackProfiles, AMovingVehicleReadsTheSameSamplesOfTheSamePlaces) {
  HeightGrid grid = PlaneGrid(0.0, 0.01, 0.0);
  for (int iy = 0; iy < grid.size_y(); ++iy) {
    for (int ix = 0; ix < grid.size_x(); ++ix) {
      grid.set_height(ix, iy, static_cast<float>(0.03 * std::sin(0.7 * ix) * std::cos(0.3 * iy)));
    }
  }
  TrackExtractionOptions options;
  options.preview_length_m = 10.0;
  const Eigen::Vector2d at(5.23, 0.1), later(5.61, -0.05);
  const auto first = ExtractTrackProfiles(grid, StraightPath(30.0, 1.0), options, &at);
  const auto second = ExtractTrackProfiles(grid, StraightPath(30.0, 1.0), options, &later);
  ASSERT_TRUE(first.status.ok && second.status.ok);
  const long shift = std::lround((second.profiles.s_start_m - first.profiles.s_start_m) / first.profiles.ds_m);
  ASSERT_GT(shift, 0);
  for (std::size_t k = static_cast<std::size_t>(shift); k < first.profiles.size(); ++k) {
    ASSERT_EQ(first.profiles.z_left_m[k], second.profiles.z_left_m[k - shift]) << k;
    ASSERT_EQ(first.profiles.z_right_m[k], second.profiles.z_right_m[k - shift]) << k;
  }
}

TEST(ExtractTrackProfiles, FollowsACurvedPathOnASlope) {
  // On a plane the track heights are exact functions of the track positions, which on an arc of
  // radius R lie on arcs of radius R -+ w/2.
  const double b = 0.04;
  const double c = -0.07;
  const HeightGrid grid = PlaneGrid(0.1, b, c);
  const double radius = 12.0;
  const double length = 24.0;
  const auto result = ExtractTrackProfiles(grid, ArcPath(radius, length, 0.2), TrackExtractionOptions{});
  ASSERT_TRUE(result.status.ok) << result.status.reason;
  double max_error = 0.0;
  double max_error_interior = 0.0;
  for (std::size_t k = 0; k < result.profiles.size(); ++k) {
    const double s = result.profiles.s_m(k);
    const double angle = s / radius;
    for (int side : {+1, -1}) {
      const double r = radius - side * 0.8;
      const double x = r * std::sin(angle);
      const double y = radius - r * std::cos(angle);
      const double z = side > 0 ? result.profiles.z_left_m[k] : result.profiles.z_right_m[k];
      const double error = std::abs(z - (0.1 + b * x + c * y));
      max_error = std::max(max_error, error);
      if (s >= 0.5 && s <= length - 0.5) max_error_interior = std::max(max_error_interior, error);
    }
  }
  // Chords of 0.2 m on R = 12 m deviate from the arc by 0.4 mm and the centred heading chord is the
  // tangent; within h of the ends the heading falls back to the end segment (0.1 m / R off).
  EXPECT_LT(max_error_interior, 1e-4);
  EXPECT_LT(max_error, 5e-4);
}

TEST(ExtractTrackProfiles, FillsShortGapsAndReportsLongOnes) {
  HeightGrid grid = PlaneGrid(0.0, 0.1, 0.0);
  // Under the left track (y = 0.8, cell row iy = 208): a 0.3 m hole at x in [5, 5.3) and a 2 m hole at x in [10, 12).
  int ix = 0;
  int iy = 0;
  ASSERT_TRUE(grid.CellAt(5.0, 0.8, &ix, &iy));
  for (int dy = -1; dy <= 1; ++dy) {
    for (int k = 0; k < 3; ++k) grid.set_height(ix + k, iy + dy, std::numeric_limits<float>::quiet_NaN());
  }
  ASSERT_TRUE(grid.CellAt(10.0, 0.8, &ix, &iy));
  for (int dy = -1; dy <= 1; ++dy) {
    for (int k = 0; k < 20; ++k) grid.set_height(ix + k, iy + dy, std::numeric_limits<float>::quiet_NaN());
  }
  const auto result = ExtractTrackProfiles(grid, StraightPath(20.0, 1.0), TrackExtractionOptions{});
  ASSERT_TRUE(result.status.ok) << result.status.reason;
  const TrackProfiles& p = result.profiles;
  // The short gap (cell centres 5.05 .. 5.25 unknown): the renormalised stencil reads the known side
  // up to the hole's edges at s = 5.0 and 5.3, within the slope times half a cell of the plane; the five
  // samples between are filled linearly. Away from the hole the plane is exact.
  double previous = -1.0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const double s = p.s_m(k);
    if (s <= 4.8 || s >= 5.6) continue;
    const bool by_the_hole = s > 4.95 + 1e-9 && s < 5.35 - 1e-9;
    EXPECT_NEAR(p.z_left_m[k], 0.1 * s, by_the_hole ? 0.1 * 0.05 + 1e-6 : 1e-5) << s;
    EXPECT_GE(p.z_left_m[k], previous) << s;
    previous = p.z_left_m[k];
  }
  EXPECT_EQ(result.filled_samples, 5u);
  // The long one stays unknown and is reported on the left track with its extent.
  ASSERT_EQ(result.unknown_stretches.size(), 1u);
  const UnknownStretch& stretch = result.unknown_stretches.front();
  EXPECT_EQ(stretch.track, Track::kLeft);
  // Samples are known while the known cells hold at least half the stencil's weight: up to the cell
  // boundaries at s = 10 and 12; unknown from the first unknown cell centre to the last.
  EXPECT_NEAR(stretch.s_begin_m, 10.05, 1e-9);
  EXPECT_NEAR(stretch.s_end_m, 11.95, 1e-9);
  EXPECT_NEAR(result.valid_fraction, 1.0 - static_cast<double>(stretch.samples) / p.size(), 1e-12);
  EXPECT_LT(result.valid_fraction, 0.92);
  // With max_gap 0 nothing is filled.
  TrackExtractionOptions no_fill;
  no_fill.max_gap_m = 0.0;
  const auto unfilled = ExtractTrackProfiles(grid, StraightPath(20.0, 1.0), no_fill);
  EXPECT_EQ(unfilled.filled_samples, 0u);
  EXPECT_EQ(unfilled.unknown_stretches.size(), 2u);
}

TEST(ExtractTrackProfiles, KeepsUnknownEndsUnfilled) {
  // The path runs off the map (x > 40): the tail is unknown on both tracks, never extrapolated.
  const HeightGrid grid = PlaneGrid(0.0, 0.0, 0.0);
  std::vector<Eigen::Vector2d> path = {{25.0, 0.0}, {60.0, 0.0}};
  const auto result = ExtractTrackProfiles(grid, path, TrackExtractionOptions{});
  ASSERT_TRUE(result.status.ok) << result.status.reason;
  ASSERT_EQ(result.unknown_stretches.size(), 2u);
  EXPECT_NEAR(result.unknown_stretches[0].s_begin_m, 15.0, 0.06);
  EXPECT_NEAR(result.unknown_stretches[0].s_end_m, 30.0, 1e-9);
  EXPECT_EQ(result.unknown_stretches[1].track, Track::kRight);
  EXPECT_NEAR(result.valid_fraction, 0.5, 0.01);
  EXPECT_TRUE(std::isnan(result.profiles.z_left_m.back()));
}

TEST(ExtractTrackProfiles, FootprintSamplingSeesANarrowBump) {
  HeightGrid grid = PlaneGrid(0.0, 0.0, 0.0);
  int ix = 0;
  int iy = 0;
  ASSERT_TRUE(grid.CellAt(8.02, 0.93, &ix, &iy));  // 0.13 m to the left of the left track
  grid.set_height(ix, iy, 0.2f);
  TrackExtractionOptions options;
  options.ds_m = 0.1;
  options.footprint_half_width_m = 0.18;
  const auto bilinear = ExtractTrackProfiles(grid, StraightPath(20.0, 1.0), options);
  options.sampling = TrackSampling::kFootprintMax;
  const auto footprint = ExtractTrackProfiles(grid, StraightPath(20.0, 1.0), options);
  ASSERT_TRUE(bilinear.status.ok && footprint.status.ok);
  double bilinear_max = 0.0;
  double footprint_max = 0.0;
  for (std::size_t k = 0; k < bilinear.profiles.size(); ++k) {
    bilinear_max = std::max(bilinear_max, bilinear.profiles.z_left_m[k]);
    footprint_max = std::max(footprint_max, footprint.profiles.z_left_m[k]);
  }
  EXPECT_NEAR(bilinear_max, 0.0, 1e-9);
  EXPECT_NEAR(footprint_max, 0.2, 1e-6);
}

TEST(ExtractTrackProfiles, OneUnknownCellDoesNotMakeTheTrackUnknown) {
  HeightGrid grid = PlaneGrid(0.0, 0.05, 0.0);
  // Under the left track (y = 0.8, between the rows centred at 0.75 and 0.85): one unknown cell.
  int ix = 0;
  int iy = 0;
  ASSERT_TRUE(grid.CellAt(6.02, 0.82, &ix, &iy));
  grid.set_height(ix, iy, std::numeric_limits<float>::quiet_NaN());
  TrackExtractionOptions options;
  options.max_gap_m = 0.0;  // no gap filling: every sample must be known from the grid itself
  const auto result = ExtractTrackProfiles(grid, StraightPath(12.0, 1.0), options);
  ASSERT_TRUE(result.status.ok) << result.status.reason;
  EXPECT_DOUBLE_EQ(result.valid_fraction, 1.0);
  EXPECT_TRUE(result.unknown_stretches.empty());
  // The samples whose stencil holds the cell take the other corners' heights, renormalised: on a slope
  // along x they are off by at most the slope times half a cell.
  for (std::size_t k = 0; k < result.profiles.size(); ++k) {
    EXPECT_NEAR(result.profiles.z_left_m[k], 0.05 * result.left_xy_m[k].x(), 0.05 * 0.05 + 1e-6) << result.profiles.s_m(k);
  }
  // A track right over the cell's centre loses only the samples where the cell holds more than half the
  // weight (within half a cell of its centre along the track), and the gap filling bridges them.
  const double centre_y = grid.CellCenterY(iy);
  const auto over = ExtractTrackProfiles(grid, StraightPath(12.0, 1.0, centre_y - 0.8), options);
  ASSERT_TRUE(over.status.ok) << over.status.reason;
  ASSERT_EQ(over.unknown_stretches.size(), 1u);
  EXPECT_LE(over.unknown_stretches[0].samples, 2u);
  const auto bridged = ExtractTrackProfiles(grid, StraightPath(12.0, 1.0, centre_y - 0.8), TrackExtractionOptions{});
  EXPECT_DOUBLE_EQ(bridged.valid_fraction, 1.0);
}

TEST(ExtractTrackProfiles, StatesTheGridsCellAndNoiseVariancePerSample) {
  HeightGrid grid = PlaneGrid(0.1, 0.0, 0.0);
  // Without a variance layer the profile states no noise.
  const auto plain = ExtractTrackProfiles(grid, StraightPath(10.0, 1.0, 0.03), TrackExtractionOptions{});
  ASSERT_TRUE(plain.status.ok);
  EXPECT_DOUBLE_EQ(plain.profiles.map_cell_m, 0.1);
  EXPECT_FALSE(plain.profiles.has_stated_noise());
  // A variance growing with x: 1e-4 (1 + 0.1 ix) [m^2].
  grid.AddVarianceLayer();
  for (int cy = 0; cy < grid.size_y(); ++cy) {
    for (int cx = 0; cx < grid.size_x(); ++cx) grid.set_variance_m2(cx, cy, static_cast<float>(1e-4 * (1.0 + 0.1 * cx)));
  }
  // A 0.4 m hole under the right track near x = 5, larger than a cell: samples there are gap-filled.
  int hx = 0;
  int hy = 0;
  ASSERT_TRUE(grid.CellAt(5.0, -0.77, &hx, &hy));
  for (int dy = -1; dy <= 1; ++dy) {
    for (int k = 0; k < 4; ++k) grid.set_height(hx + k, hy + dy, std::numeric_limits<float>::quiet_NaN());
  }
  const auto result = ExtractTrackProfiles(grid, StraightPath(10.0, 1.0, 0.03), TrackExtractionOptions{});
  ASSERT_TRUE(result.status.ok) << result.status.reason;
  const TrackProfiles& p = result.profiles;
  EXPECT_EQ(p.Inconsistency(), "");
  ASSERT_TRUE(p.has_stated_noise());
  ASSERT_EQ(p.noise_var_left_m2.size(), p.size());
  ASSERT_EQ(p.noise_var_right_m2.size(), p.size());
  EXPECT_GT(result.filled_samples, 0u);
  std::size_t checked = 0;
  std::size_t gap_filled = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    // The left track at y = 0.83: row weights 0.2 (iy0, centre 0.75) and 0.8 (iy0 + 1); the variance
    // does not change across rows, so along x: (1 - wx)^2 v(ix0) + wx^2 v(ix0 + 1) times the rows'
    // 0.2^2 + 0.8^2.
    const double x = result.left_xy_m[k].x();
    const double u = (x - grid.origin_x_m()) / grid.resolution_m() - 0.5;
    const int ix0 = static_cast<int>(std::floor(u));
    const double wx = u - ix0;
    const double vx = (1.0 - wx) * (1.0 - wx) * grid.variance_m2(ix0, 0) + wx * wx * grid.variance_m2(ix0 + 1, 0);
    EXPECT_NEAR(p.noise_var_left_m2[k], vx * (0.2 * 0.2 + 0.8 * 0.8), 1e-9) << p.s_m(k);
    ++checked;
    if (std::isfinite(p.z_right_m[k]) && std::isnan(p.noise_var_right_m2[k])) ++gap_filled;
  }
  EXPECT_EQ(checked, p.size());
  // The right track's gap-filled samples (and those whose stencil used no known corner) state none.
  EXPECT_EQ(gap_filled, result.filled_samples);
}

TEST(ExtractTrackProfiles, CountsTheSamplesThatUsedHoleFilledCells) {
  HeightGrid grid = PlaneGrid(0.0, 0.02, 0.0);
  int ix = 0;
  int iy = 0;
  ASSERT_TRUE(grid.CellAt(4.02, 0.82, &ix, &iy));  // under the left track, cell centre (4.05, 0.85)
  grid.set_height(ix, iy, std::numeric_limits<float>::quiet_NaN());
  ASSERT_EQ(FillHoles(&grid, 2), 1u);
  TrackExtractionOptions options;
  options.ds_m = 0.05;
  const auto result = ExtractTrackProfiles(grid, StraightPath(10.0, 1.0), options);
  ASSERT_TRUE(result.status.ok) << result.status.reason;
  // The stencils holding the cell with a weight > 0: x within one cell of 4.05, i.e. the samples at
  // x = 4.0, 4.05 and 4.1; the right track never reaches it.
  EXPECT_EQ(result.hole_filled_samples, 3u);
  EXPECT_DOUBLE_EQ(result.valid_fraction, 1.0);
  EXPECT_EQ(result.filled_samples, 0u);  // no gap filling was needed
  // The footprint's highest cell is the filled one where the filled cell is the highest under it.
  grid.set_height(ix, iy, 1.0f);
  options.sampling = TrackSampling::kFootprintMax;
  const auto footprint = ExtractTrackProfiles(grid, StraightPath(10.0, 1.0), options);
  ASSERT_TRUE(footprint.status.ok);
  EXPECT_GT(footprint.hole_filled_samples, 0u);
  for (std::size_t k = 0; k < footprint.profiles.size(); ++k) {
    if (std::abs(footprint.left_xy_m[k].x() - 4.05) < 0.05) EXPECT_FLOAT_EQ(footprint.profiles.z_left_m[k], 1.0f);
  }
}

TEST(ExtractTrackProfiles, FootprintSamplingStatesTheHighestCellsVariance) {
  HeightGrid grid = PlaneGrid(0.0, 0.0, 0.0);
  grid.AddVarianceLayer();
  for (int iy = 0; iy < grid.size_y(); ++iy) {
    for (int ix = 0; ix < grid.size_x(); ++ix) grid.set_variance_m2(ix, iy, 1e-4f);
  }
  int ix = 0;
  int iy = 0;
  ASSERT_TRUE(grid.CellAt(3.02, 0.82, &ix, &iy));
  grid.set_height(ix, iy, 0.1f);  // a bump whose variance is larger
  grid.set_variance_m2(ix, iy, 9e-4f);
  TrackExtractionOptions options;
  options.sampling = TrackSampling::kFootprintMax;
  options.ds_m = 0.05;
  const auto result = ExtractTrackProfiles(grid, StraightPath(6.0, 1.0), options);
  ASSERT_TRUE(result.status.ok);
  ASSERT_TRUE(result.profiles.has_stated_noise());
  bool saw_bump = false;
  for (std::size_t k = 0; k < result.profiles.size(); ++k) {
    const bool bump = result.profiles.z_left_m[k] > 0.05;
    saw_bump = saw_bump || bump;
    EXPECT_FLOAT_EQ(static_cast<float>(result.profiles.noise_var_left_m2[k]), bump ? 9e-4f : 1e-4f) << k;
  }
  EXPECT_TRUE(saw_bump);
}

TEST(ExtractTrackProfiles, NoKnownHeightSaysWhetherThePathLeftTheMapOrCrossesUnknownCells) {
  // A map of unknown cells only, with the path in its middle (a cloud binned into holes).
  const HeightGrid unknown("map", -10.0, -20.0, 0.1, 500, 400);
  const auto inside = ExtractTrackProfiles(unknown, StraightPath(10.0, 1.0), TrackExtractionOptions{});
  ASSERT_FALSE(inside.status.ok);
  EXPECT_NE(inside.status.reason.find("lie inside the map"), std::string::npos) << inside.status.reason;
  EXPECT_NE(inside.status.reason.find("over unknown cells"), std::string::npos) << inside.status.reason;
  EXPECT_EQ(inside.status.reason.find("outside"), std::string::npos) << inside.status.reason;
  EXPECT_NE(inside.status.reason.find("all 402 track points"), std::string::npos) << inside.status.reason;
  // A known map the path misses.
  const HeightGrid known = PlaneGrid(0.0, 0.0, 0.0);
  const auto outside = ExtractTrackProfiles(known, {{100.0, 100.0}, {110.0, 100.0}}, TrackExtractionOptions{});
  ASSERT_FALSE(outside.status.ok);
  EXPECT_NE(outside.status.reason.find("all 402 track points lie outside the map (grid x -10 .. 40, y -20 .. 20 m)"),
            std::string::npos)
      << outside.status.reason;
  // Half in, half out: the counts of both.
  const auto both = ExtractTrackProfiles(unknown, {{35.0, 0.0}, {45.0, 0.0}}, TrackExtractionOptions{});
  ASSERT_FALSE(both.status.ok);
  EXPECT_NE(both.status.reason.find(" of the 402 track points lie outside the map"), std::string::npos)
      << both.status.reason;
  EXPECT_NE(both.status.reason.find("inside it over unknown cells"), std::string::npos) << both.status.reason;
}

TEST(ExtractTrackProfiles, RejectsBadPathsWithAReason) {
  const HeightGrid grid = PlaneGrid(0.0, 0.0, 0.0);
  const TrackExtractionOptions options;
  struct Case {
    std::vector<Eigen::Vector2d> path;
    const char* reason_part;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Case cases[] = {
      {{}, "path is empty"},
      {{{1.0, 2.0}}, "single pose"},
      {{{0.0, 0.0}, {nan, 1.0}, {2.0, 0.0}}, "path point 1 is not finite"},
      {{{0.0, 0.0}, {1.0, std::numeric_limits<double>::infinity()}}, "path point 1 is not finite"},
      {{{3.0, 3.0}, {3.0, 3.0}, {3.0, 3.0}}, "all at one point"},
      {{{100.0, 100.0}, {130.0, 100.0}}, "outside the map"},
      {{{0.0, 0.0}, {0.01, 0.0}}, "less than ds"},
  };
  for (const Case& c : cases) {
    const auto result = ExtractTrackProfiles(grid, c.path, options);
    EXPECT_FALSE(result.status.ok) << c.reason_part;
    EXPECT_NE(result.status.reason.find(c.reason_part), std::string::npos)
        << "expected '" << c.reason_part << "', got: " << result.status.reason;
  }
  EXPECT_FALSE(ExtractTrackProfiles(HeightGrid(), StraightPath(5.0, 1.0), options).status.ok);
  const Eigen::Vector2d bad_vehicle(nan, 0.0);
  EXPECT_NE(ExtractTrackProfiles(grid, StraightPath(5.0, 1.0), options, &bad_vehicle).status.reason.find("vehicle"),
            std::string::npos);
}

// Found by fuzz/path_csv: a path point at 2e307 m (finite, parsed fine) overflowed the segment norm,
// and the extraction came back ok with s_start_m = inf (from the vehicle's nearest point) or an
// infinite path length: profiles that look valid but are not.
TEST(ExtractTrackProfiles, PathsTooLongToMeasureFailWithAReason) {
  const HeightGrid grid = PlaneGrid(0.0, 0.0, 0.0);
  const std::vector<Eigen::Vector2d> excursion = {{0.0, 0.0}, {2e307, 0.00749844}, {0.599, 0.023}, {3.38785, 1.04799}};
  const std::vector<Eigen::Vector2d> two_points = {{0.0, 0.0}, {1e200, 0.0}};
  const Eigen::Vector2d vehicle(0.3, -0.2);
  for (const auto* path : {&excursion, &two_points}) {
    for (const Eigen::Vector2d* at : {static_cast<const Eigen::Vector2d*>(nullptr), &vehicle}) {
      const auto result = ExtractTrackProfiles(grid, *path, TrackExtractionOptions{}, at);
      EXPECT_FALSE(result.status.ok) << "s_start " << result.profiles.s_start_m;
      EXPECT_NE(result.status.reason.find("arc length is not finite"), std::string::npos) << result.status.reason;
    }
  }
  // Far but measurable: 1e150 m is still a number (the samples then lie outside the map).
  const auto far = ExtractTrackProfiles(grid, {{0.0, 0.0}, {1e150, 0.0}}, TrackExtractionOptions{});
  EXPECT_TRUE(std::isfinite(far.path_length_m));
}

TEST(ExtractTrackProfiles, MergesDuplicatePosesAndSaysSo) {
  const HeightGrid grid = PlaneGrid(0.0, 0.02, 0.05);
  const auto clean = StraightPath(10.0, 0.5);
  std::vector<Eigen::Vector2d> duplicated;
  for (const auto& p : clean) {
    duplicated.push_back(p);
    duplicated.push_back(p);
  }
  const auto a = ExtractTrackProfiles(grid, clean, TrackExtractionOptions{});
  const auto b = ExtractTrackProfiles(grid, duplicated, TrackExtractionOptions{});
  ASSERT_TRUE(a.status.ok && b.status.ok) << b.status.reason;
  EXPECT_EQ(b.merged_duplicates, clean.size());
  EXPECT_NE(b.status.reason.find("merged 21 duplicate"), std::string::npos) << b.status.reason;
  EXPECT_EQ(a.profiles.z_left_m, b.profiles.z_left_m);
  EXPECT_EQ(a.profiles.z_right_m, b.profiles.z_right_m);
}

TEST(TrackExtractionOptions, RejectsInvalidValues) {
  const HeightGrid grid = PlaneGrid(0.0, 0.0, 0.0);
  const auto path = StraightPath(5.0, 1.0);
  const auto expect_invalid = [&](TrackExtractionOptions options, const char* field) {
    std::string why;
    EXPECT_FALSE(options.IsValid(&why)) << field;
    EXPECT_NE(why.find(field), std::string::npos) << why;
    EXPECT_THROW(ExtractTrackProfiles(grid, path, options), std::invalid_argument);
  };
  TrackExtractionOptions o;
  o.track_width_m = 0.0;
  expect_invalid(o, "track_width_m");
  o = {};
  o.ds_m = -0.1;
  expect_invalid(o, "ds_m");
  o = {};
  o.preview_length_m = std::nan("");
  expect_invalid(o, "preview_length_m");
  o = {};
  o.max_gap_m = -1.0;
  expect_invalid(o, "max_gap_m");
  o = {};
  o.heading_half_window_m = 0.0;
  expect_invalid(o, "heading_half_window_m");
  o = {};
  o.footprint_half_width_m = 50.0;
  expect_invalid(o, "footprint");
  EXPECT_TRUE(TrackExtractionOptions{}.IsValid(nullptr));
}

TEST(ParsePathCsv, ReadsPointsAndRejectsMalformedLines) {
  const auto good = ParsePathCsv("# planner output\nx,y,yaw\n0,0,0\n\n1.5,-2,0.1\n");
  ASSERT_TRUE(good.status.ok) << good.status.reason;
  ASSERT_EQ(good.path_xy_m.size(), 2u);
  EXPECT_DOUBLE_EQ(good.path_xy_m[1].y(), -2.0);
  struct Case {
    const char* text;
    const char* reason_part;
  };
  const Case cases[] = {
      {"", "no header"},
      {"s,z\n0,1\n", "expected header 'x,y'"},
      {"x,y\n", "no points"},
      {"x,y\n0\n", "at least 2 columns"},
      {"x,y\n0,abc\n", "line 2: column 2 is not a number"},
      {"x,y\n0,1\nnan,1\n", "line 3: column 1 must be finite"},
  };
  for (const Case& c : cases) {
    const auto result = ParsePathCsv(c.text);
    EXPECT_FALSE(result.status.ok) << c.text;
    EXPECT_NE(result.status.reason.find(c.reason_part), std::string::npos) << result.status.reason;
  }
  const std::string file = (std::filesystem::temp_directory_path() / ("tsa_path_" + std::to_string(::getpid()) + ".csv")).string();
  std::ofstream(file) << "x,y\n1,2\n3,4\n";
  const auto read = ReadPathCsv(file);
  std::filesystem::remove(file);
  ASSERT_TRUE(read.status.ok);
  EXPECT_EQ(read.path_xy_m.size(), 2u);
  EXPECT_FALSE(ReadPathCsv("/nonexistent/path.csv").status.ok);
}

TEST(TrackCorridorBounds, StraightPathGivesThePreviewWidenedByHalfTheTrack) {
  const std::vector<Eigen::Vector2d> path = {{0.0, 2.0}, {40.0, 2.0}, {100.0, 2.0}};
  TrackExtractionOptions options;
  options.preview_length_m = 30.0;
  options.track_width_m = 1.6;
  const Eigen::Vector2d vehicle(20.0, 2.7);
  const TrackCorridorResult corridor = TrackCorridorBounds(path, options, &vehicle);
  ASSERT_TRUE(corridor.status.ok) << corridor.status.reason;
  EXPECT_DOUBLE_EQ(corridor.bounds.min_x_m, 19.2);
  EXPECT_DOUBLE_EQ(corridor.bounds.max_x_m, 50.8);
  EXPECT_DOUBLE_EQ(corridor.bounds.min_y_m, 1.2);
  EXPECT_DOUBLE_EQ(corridor.bounds.max_y_m, 2.8);
  // Near the path's end the preview is cut there; footprints widen the box by their half diagonal.
  options.sampling = TrackSampling::kFootprintMax;
  const Eigen::Vector2d late(90.0, 0.0);
  const TrackCorridorResult end = TrackCorridorBounds(path, options, &late);
  ASSERT_TRUE(end.status.ok) << end.status.reason;
  const double margin = 0.8 + std::hypot(options.footprint_half_length_m, options.footprint_half_width_m);
  EXPECT_DOUBLE_EQ(end.bounds.min_x_m, 90.0 - margin);
  EXPECT_DOUBLE_EQ(end.bounds.max_x_m, 100.0 + margin);
}

TEST(TrackCorridorBounds, HoldsEveryTrackPointOfACurvedPath) {
  std::vector<Eigen::Vector2d> path;
  for (int i = 0; i <= 80; ++i) {
    const double a = 0.05 * i;
    path.emplace_back(12.0 * std::sin(a), 12.0 * (1.0 - std::cos(a)));  // a circle of radius 12 m, 4 rad
  }
  const HeightGrid grid = PlaneGrid(0.0, 0.0, 0.0);
  TrackExtractionOptions options;
  options.preview_length_m = 20.0;
  for (const Eigen::Vector2d& vehicle : {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(9.0, 4.0), Eigen::Vector2d(-5.0, 20.0)}) {
    const TrackCorridorResult corridor = TrackCorridorBounds(path, options, &vehicle);
    ASSERT_TRUE(corridor.status.ok) << corridor.status.reason;
    const TrackExtractionResult tracks = ExtractTrackProfiles(grid, path, options, &vehicle);
    ASSERT_FALSE(tracks.left_xy_m.empty());
    for (const auto* points : {&tracks.left_xy_m, &tracks.right_xy_m}) {
      for (const Eigen::Vector2d& p : *points) {
        EXPECT_GE(p.x(), corridor.bounds.min_x_m - 1e-9);
        EXPECT_LE(p.x(), corridor.bounds.max_x_m + 1e-9);
        EXPECT_GE(p.y(), corridor.bounds.min_y_m - 1e-9);
        EXPECT_LE(p.y(), corridor.bounds.max_y_m + 1e-9);
      }
    }
    // A box much smaller than the whole circle: only the preview is in it.
    EXPECT_LT((corridor.bounds.max_x_m - corridor.bounds.min_x_m) * (corridor.bounds.max_y_m - corridor.bounds.min_y_m),
              0.75 * 26.0 * 26.0);
  }
}

TEST(TrackCorridorBounds, BadPathsFailWithTheExtractionsReason) {
  TrackExtractionOptions options;
  EXPECT_FALSE(TrackCorridorBounds({}, options).status.ok);
  const TrackCorridorResult single = TrackCorridorBounds({{1.0, 1.0}, {1.0, 1.0}}, options);
  EXPECT_FALSE(single.status.ok);
  EXPECT_NE(single.status.reason.find("all at one point"), std::string::npos) << single.status.reason;
  const TrackCorridorResult nan = TrackCorridorBounds({{0.0, 0.0}, {std::nan(""), 1.0}}, options);
  EXPECT_NE(nan.status.reason.find("path point 1 is not finite"), std::string::npos) << nan.status.reason;
  const Eigen::Vector2d lost(std::nan(""), 0.0);
  EXPECT_FALSE(TrackCorridorBounds({{0.0, 0.0}, {1.0, 0.0}}, options, &lost).status.ok);
  options.preview_length_m = -1.0;
  EXPECT_THROW(TrackCorridorBounds({{0.0, 0.0}, {1.0, 0.0}}, options), std::invalid_argument);
}

}  // namespace
}  // namespace tsa
