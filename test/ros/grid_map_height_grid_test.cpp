// GridMap -> HeightGrid: grid_map's geometry and circular buffer, and every malformed map rejected with a reason.
#include "terrain_speed_arbiter/adapters/grid_map_height_grid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <limits>
#include <string>
#include <vector>

#include <std_msgs/MultiArrayDimension.h>

#include "../support/map_messages.h"
#include "terrain_speed_arbiter/core/terrain/track_extraction.h"

namespace tsa {
namespace {

using Surface = std::function<double(double, double)>;

// A GridMap message written the way grid_map_ros' GridMapRosConverter::toMessage does
// (tsa_test::AddGridMapLayer): layer variance (99 everywhere), then elevation (the surface at each
// cell's centre), and a pose whose z and orientation grid_map ignores.
grid_map_msgs::GridMap MakeGridMap(int rows, int cols, double resolution, double px, double py, int outer_start,
                                   int inner_start, const Surface& surface) {
  tsa_test::GridMapGeometry geometry;
  geometry.rows = rows;
  geometry.cols = cols;
  geometry.resolution_m = resolution;
  geometry.center_x_m = px;
  geometry.center_y_m = py;
  geometry.outer_start_index = outer_start;
  geometry.inner_start_index = inner_start;
  geometry.frame_id = "/map";
  grid_map_msgs::GridMap map = tsa_test::GridMapWithoutLayers(geometry);
  map.info.pose.position.z = 12.0;      // ignored, as grid_map does
  map.info.pose.orientation.z = 0.38;   // ignored too
  map.info.pose.orientation.w = 0.92;
  map.basic_layers = {"elevation"};
  tsa_test::AddGridMapLayer(&map, geometry, "variance", [](int, int) { return 99.0f; });
  tsa_test::AddGridMapLayer(&map, geometry, "elevation", [&](int r, int c) {
    const double x = px + 0.5 * rows * resolution - (0.5 + r) * resolution;
    const double y = py + 0.5 * cols * resolution - (0.5 + c) * resolution;
    return static_cast<float>(surface(x, y));
  });
  return map;
}

const Surface kSlope = [](double x, double y) { return 0.1 * x - 0.3 * y + 0.02 * x * y; };

TEST(GridMapToHeightGrid, PlacesEveryCellWhereGridMapPutsIt) {
  for (const auto& start : std::vector<std::pair<int, int>>{{0, 0}, {3, 0}, {0, 5}, {7, 11}, {19, 12}}) {
    const auto map = MakeGridMap(20, 13, 0.1, 4.0, -2.0, start.first, start.second, kSlope);
    const HeightGridResult result = GridMapToHeightGrid(map, GridMapOptions{});
    ASSERT_TRUE(result.status.ok) << result.status.reason;
    const HeightGrid& grid = result.grid;
    EXPECT_EQ(grid.frame_id(), "map");
    ASSERT_EQ(grid.size_x(), 20);
    ASSERT_EQ(grid.size_y(), 13);
    EXPECT_NEAR(grid.origin_x_m(), 3.0, 1e-12);
    EXPECT_NEAR(grid.origin_y_m(), -2.65, 1e-12);
    EXPECT_EQ(result.used, 260u);
    for (int iy = 0; iy < grid.size_y(); ++iy) {
      for (int ix = 0; ix < grid.size_x(); ++ix) {
        EXPECT_NEAR(grid.height(ix, iy), kSlope(grid.CellCenterX(ix), grid.CellCenterY(iy)), 1e-6)
            << "start " << start.first << "," << start.second << " cell " << ix << "," << iy;
      }
    }
  }
}

TEST(GridMapToHeightGrid, UnwrappedOriginCellIsAtThePlusXPlusYCorner) {
  // One marked cell at unwrapped (0, 0), stored at the buffer's start indices.
  auto map = MakeGridMap(6, 4, 0.5, 0.0, 0.0, 2, 3, [](double, double) { return 0.0; });
  map.data[1].data[3 * 6 + 2] = 7.0f;
  map.data[1].data[0] = std::numeric_limits<float>::quiet_NaN();
  GridMapOptions options;
  options.fill_holes_max_cells = 0;  // the unknown cell stays unknown
  const HeightGridResult result = GridMapToHeightGrid(map, options);
  ASSERT_TRUE(result.status.ok) << result.status.reason;
  int ix = 0;
  int iy = 0;
  ASSERT_TRUE(result.grid.CellAt(1.4, 0.9, &ix, &iy));  // the cell at the +x, +y corner
  EXPECT_FLOAT_EQ(result.grid.height(ix, iy), 7.0f);
  EXPECT_EQ(result.used, 23u);
  EXPECT_EQ(result.skipped, 1u);
  EXPECT_NEAR(result.grid.KnownFraction(), 23.0 / 24.0, 1e-12);
}

TEST(GridMapToHeightGrid, ReadsTheNamedLayer) {
  const auto map = MakeGridMap(5, 5, 0.2, 0.0, 0.0, 0, 0, kSlope);
  GridMapOptions options;
  options.layer = "variance";
  options.variance_layer = "";  // the variances read as heights, with no variance of their own
  const auto result = GridMapToHeightGrid(map, options);
  ASSERT_TRUE(result.status.ok);
  EXPECT_FLOAT_EQ(result.grid.height(2, 2), 99.0f);
  EXPECT_FALSE(result.grid.has_variance());
  EXPECT_FALSE(result.variance_layer_absent);
  options.variance_layer = "variance";  // one layer cannot be both
  EXPECT_THROW(GridMapToHeightGrid(map, options), std::invalid_argument);
  options.layer = "";
  EXPECT_THROW(GridMapToHeightGrid(map, options), std::invalid_argument);
}

TEST(GridMapToHeightGrid, RejectsMalformedMapsWithAReason) {
  const auto good = MakeGridMap(8, 6, 0.1, 1.0, 1.0, 2, 1, kSlope);
  struct Case {
    const char* name;
    grid_map_msgs::GridMap map;
    const char* reason_part;
  };
  std::vector<Case> cases;
  const auto with = [&](const char* name, const char* reason, auto&& edit) {
    grid_map_msgs::GridMap map = good;
    edit(map);
    cases.push_back({name, map, reason});
  };
  const auto dims = [](grid_map_msgs::GridMap& m) -> std::vector<std_msgs::MultiArrayDimension>& { return m.data[1].layout.dim; };
  with("NaN resolution", "resolution must be finite", [](auto& m) { m.info.resolution = std::nan(""); });
  with("zero resolution", "resolution must be finite and > 0", [](auto& m) { m.info.resolution = 0.0; });
  with("negative length", "length_x and length_y", [](auto& m) { m.info.length_y = -0.6; });
  with("NaN position", "position is not finite", [](auto& m) { m.info.pose.position.x = std::nan(""); });
  with("row-major", "row-major", [&](auto& m) {
    std::swap(dims(m)[0], dims(m)[1]);
  });
  with("wrong labels", "expected 'column_index', 'row_index'", [&](auto& m) { dims(m)[1].label = "rows"; });
  with("three dimensions", "3 dimensions", [&](auto& m) { dims(m).push_back(dims(m)[1]); });
  with("no layout", "0 dimensions", [&](auto& m) { dims(m).clear(); });
  with("layout size differs from info", "the geometry gives 8 x 6", [&](auto& m) { dims(m)[0].size = 5; });
  with("info size differs from data", "the geometry gives 9 x 6", [](auto& m) { m.info.length_x = 0.9; });
  with("wrong strides", "has strides", [&](auto& m) { dims(m)[0].stride = 6; });
  with("data offset", "data_offset 3", [](auto& m) { m.data[1].layout.data_offset = 3; });
  with("too few values", "has 47 values, expected 48", [](auto& m) { m.data[1].data.pop_back(); });
  with("layer/data count mismatch", "2 layers but 1 data arrays", [](auto& m) { m.data.pop_back(); });
  with("missing layer", "no layer 'elevation' (layers: variance, height)", [](auto& m) { m.layers[1] = "height"; });
  with("duplicate layer", "appears more than once", [](auto& m) { m.layers[0] = "elevation"; });
  with("outer start out of range", "start indices (8, 1) out of range", [](auto& m) { m.outer_start_index = 8; });
  with("inner start out of range", "out of range for 8 x 6", [](auto& m) { m.inner_start_index = 60000; });
  with("all NaN", "has no finite cell", [](auto& m) {
    for (float& v : m.data[1].data) v = std::numeric_limits<float>::quiet_NaN();
  });
  with("huge", "more than max_cells", [](auto& m) {
    m.info.resolution = 1e-6;
  });
  for (const Case& c : cases) {
    const HeightGridResult result = GridMapToHeightGrid(c.map, GridMapOptions{});
    EXPECT_FALSE(result.status.ok) << c.name;
    EXPECT_NE(result.status.reason.find(c.reason_part), std::string::npos)
        << c.name << ": expected '" << c.reason_part << "' in: " << result.status.reason;
  }
}

// A rough surface with known and unknown patches, so that a cell in the wrong place shows.
const Surface kRough = [](double x, double y) {
  if (x > 3.0 && x < 3.4 && y > -1.0) return std::numeric_limits<double>::quiet_NaN();
  return 0.05 * std::sin(7.0 * x) * std::cos(5.0 * y) + 0.01 * x;
};

TEST(GridMapToHeightGrid, RegionHoldsTheSameCellsAsTheWholeMap) {
  for (const auto& start : std::vector<std::pair<int, int>>{{0, 0}, {17, 0}, {0, 29}, {41, 33}}) {
    const auto map = MakeGridMap(60, 45, 0.1, 4.0, -2.0, start.first, start.second, kRough);
    const HeightGridResult whole = GridMapToHeightGrid(map, GridMapOptions{});
    ASSERT_TRUE(whole.status.ok) << whole.status.reason;
    GridMapOptions options;
    options.region_min_x_m = 2.73;
    options.region_max_x_m = 4.41;
    options.region_min_y_m = -4.65;  // 0.4 m beyond the map's -y edge (-4.25 m): clipped to it
    options.region_max_y_m = -1.07;
    options.region_border_cells = 2;
    const HeightGridResult part = GridMapToHeightGrid(map, options);
    ASSERT_TRUE(part.status.ok) << part.status.reason;
    const HeightGrid& g = part.grid;
    // x: cells from floor((2.73 - 1.0) / 0.1) - 2 = 15 to floor((4.41 - 1.0) / 0.1) + 2 = 36; y from 0
    // to floor((-1.07 + 4.25) / 0.1) + 2 = 33.
    EXPECT_NEAR(g.origin_x_m(), whole.grid.origin_x_m() + 15 * 0.1, 1e-9);
    EXPECT_NEAR(g.origin_y_m(), whole.grid.origin_y_m(), 1e-9);
    EXPECT_EQ(g.size_x(), 36 - 15 + 1);
    EXPECT_EQ(g.size_y(), 34);
    EXPECT_EQ(g.frame_id(), "map");
    EXPECT_EQ(part.used + part.skipped, g.cell_count());
    EXPECT_GT(part.skipped, 0u);
    for (int iy = 0; iy < g.size_y(); ++iy) {
      for (int ix = 0; ix < g.size_x(); ++ix) {
        const float expected = whole.grid.height(ix + 15, iy);
        if (std::isnan(expected)) {
          EXPECT_TRUE(std::isnan(g.height(ix, iy))) << ix << ", " << iy;
        } else {
          EXPECT_EQ(g.height(ix, iy), expected) << ix << ", " << iy;
        }
      }
    }
  }
}

TEST(GridMapToHeightGrid, RegionOutsideTheMapAndInvalidRegions) {
  const auto map = MakeGridMap(20, 13, 0.1, 4.0, -2.0, 3, 5, kSlope);
  GridMapOptions options;
  options.region_min_x_m = 10.0;  // the map spans x 3 .. 5
  options.region_max_x_m = 12.0;
  const HeightGridResult outside = GridMapToHeightGrid(map, options);
  EXPECT_FALSE(outside.status.ok);
  EXPECT_TRUE(outside.outside_region);
  EXPECT_NE(outside.status.reason.find("lies outside the map"), std::string::npos) << outside.status.reason;
  // A malformed map is reported as malformed, not as outside the region.
  auto bad = map;
  bad.data[1].data.resize(7);
  const HeightGridResult malformed = GridMapToHeightGrid(bad, options);
  EXPECT_FALSE(malformed.status.ok);
  EXPECT_FALSE(malformed.outside_region);
  // A region over unknown cells only is a grid of unknown cells (the rest of the map may be known).
  const auto holes = MakeGridMap(60, 45, 0.1, 4.0, -2.0, 0, 0, kRough);
  GridMapOptions unknown;
  unknown.region_min_x_m = unknown.region_max_x_m = 3.2;
  unknown.region_min_y_m = unknown.region_max_y_m = 0.0;
  unknown.region_border_cells = 0;
  const HeightGridResult empty = GridMapToHeightGrid(holes, unknown);
  ASSERT_TRUE(empty.status.ok) << empty.status.reason;
  EXPECT_EQ(empty.grid.cell_count(), 1u);
  EXPECT_EQ(empty.used, 0u);
  GridMapOptions reversed;
  reversed.region_min_x_m = 1.0;
  reversed.region_max_x_m = 0.0;
  EXPECT_THROW(GridMapToHeightGrid(map, reversed), std::invalid_argument);
  GridMapOptions nan;
  nan.region_min_y_m = std::nan("");
  EXPECT_THROW(GridMapToHeightGrid(map, nan), std::invalid_argument);
  GridMapOptions border;
  border.region_border_cells = -1;
  EXPECT_THROW(GridMapToHeightGrid(map, border), std::invalid_argument);
}

// The node converts only the preview corridor (TrackCorridorBounds): the tracks must be exactly those
// of the whole map (to rounding), for curved paths, vehicles anywhere along them and both sampling modes.
TEST(GridMapToHeightGrid, CorridorGivesTheTracksOfTheWholeMap) {
  const auto map = MakeGridMap(600, 500, 0.1, 0.0, 0.0, 123, 77, [](double x, double y) {
    if (std::hypot(x - 2.0, y - 1.0) < 0.3) return std::numeric_limits<double>::quiet_NaN();
    return 0.04 * std::sin(3.1 * x + 1.7 * y) + 0.02 * std::cos(11.0 * x) + 0.001 * x * y;
  });
  const HeightGridResult whole = GridMapToHeightGrid(map, GridMapOptions{});
  ASSERT_TRUE(whole.status.ok) << whole.status.reason;
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 12; ++trial) {
    // An arc of random radius and direction from near the centre of the 60 m x 50 m map, poses every
    // 0.4 m, some of them repeated; the vehicle within 16 m of its start, so inside the map.
    std::vector<Eigen::Vector2d> path;
    const double radius = 8.0 + 30.0 * unit(rng);
    const double heading0 = 6.283 * unit(rng);
    Eigen::Vector2d p(-3.0 + 6.0 * unit(rng), -3.0 + 6.0 * unit(rng));
    for (int i = 0; i < 60; ++i) {
      const double heading = heading0 + 0.4 * i / radius;
      p += 0.4 * Eigen::Vector2d(std::cos(heading), std::sin(heading));
      path.push_back(p);
      if (i % 9 == 4) path.push_back(p);
    }
    TrackExtractionOptions options;
    options.preview_length_m = 5.0 + 20.0 * unit(rng);
    options.track_width_m = 1.0 + unit(rng);
    options.sampling = trial % 2 == 0 ? TrackSampling::kBilinear : TrackSampling::kFootprintMax;
    const Eigen::Vector2d vehicle = path[static_cast<std::size_t>(unit(rng) * 40.0)] + Eigen::Vector2d(0.3, -0.2);
    const TrackCorridorResult corridor = TrackCorridorBounds(path, options, &vehicle);
    ASSERT_TRUE(corridor.status.ok) << corridor.status.reason;
    GridMapOptions region;
    region.region_min_x_m = corridor.bounds.min_x_m;
    region.region_max_x_m = corridor.bounds.max_x_m;
    region.region_min_y_m = corridor.bounds.min_y_m;
    region.region_max_y_m = corridor.bounds.max_y_m;
    const HeightGridResult part = GridMapToHeightGrid(map, region);
    ASSERT_TRUE(part.status.ok) << part.status.reason;
    EXPECT_LT(part.grid.cell_count(), whole.grid.cell_count() / 2) << "trial " << trial;
    const TrackExtractionResult a = ExtractTrackProfiles(whole.grid, path, options, &vehicle);
    const TrackExtractionResult b = ExtractTrackProfiles(part.grid, path, options, &vehicle);
    ASSERT_EQ(a.status.ok, b.status.ok) << a.status.reason << " / " << b.status.reason;
    ASSERT_EQ(a.profiles.size(), b.profiles.size());
    EXPECT_EQ(a.profiles.s_start_m, b.profiles.s_start_m);
    EXPECT_EQ(a.valid_fraction, b.valid_fraction);
    std::size_t known = 0;
    for (std::size_t i = 0; i < a.profiles.size(); ++i) {
      for (const auto* z : {&a.profiles.z_left_m, &a.profiles.z_right_m}) {
        const auto& other = z == &a.profiles.z_left_m ? b.profiles.z_left_m : b.profiles.z_right_m;
        if (std::isnan((*z)[i])) {
          EXPECT_TRUE(std::isnan(other[i])) << "trial " << trial << " sample " << i;
        } else {
          ++known;
          // Equal up to rounding: the bilinear weights are computed from a different grid origin.
          EXPECT_NEAR((*z)[i], other[i], 1e-9) << "trial " << trial << " sample " << i;
        }
      }
    }
    EXPECT_GT(known, a.profiles.size()) << "trial " << trial << ": the path should cross known terrain";
  }
}

// elevation_mapping's variance layer: each known cell's variance, through the track extraction's
// bilinear weights into the profiles' stated noise.
TEST(GridMapToHeightGrid, TheVarianceLayerReachesTheProfilesNoise) {
  tsa_test::GridMapGeometry geometry;
  geometry.rows = 80;
  geometry.cols = 40;
  geometry.resolution_m = 0.1;
  geometry.center_x_m = 2.0;  // x -2 .. 6, y -2 .. 2
  geometry.outer_start_index = 13;
  geometry.inner_start_index = 7;
  grid_map_msgs::GridMap map = tsa_test::GridMapWithoutLayers(geometry);
  // Unwrapped row r is centred at x = 6 - (r + 0.5) 0.1: grid column ix = 79 - r.
  tsa_test::AddGridMapLayer(&map, geometry, "elevation", [](int r, int) { return 0.01f * static_cast<float>(r); });
  tsa_test::AddGridMapLayer(&map, geometry, "variance", [](int r, int) { return 1e-4f * static_cast<float>(1 + (79 - r) % 5); });
  const HeightGridResult converted = GridMapToHeightGrid(map, GridMapOptions{});
  ASSERT_TRUE(converted.status.ok) << converted.status.reason;
  ASSERT_TRUE(converted.grid.has_variance());
  EXPECT_FALSE(converted.variance_layer_absent);
  EXPECT_FLOAT_EQ(converted.grid.variance_m2(12, 3), 1e-4f * 3);
  // A straight path along x at y = 0.03: the tracks at y = 0.83 and -0.77 lie 0.8 cell above a row
  // centre (rows weigh 0.2 and 0.8, of the same variance); along x the weights (1 - wx) and wx of
  // columns ix0, ix0 + 1.
  std::vector<Eigen::Vector2d> path = {{-1.0, 0.03}, {5.0, 0.03}};
  TrackExtractionOptions options;
  options.ds_m = 0.07;
  const TrackExtractionResult tracks = ExtractTrackProfiles(converted.grid, path, options);
  ASSERT_TRUE(tracks.status.ok) << tracks.status.reason;
  ASSERT_TRUE(tracks.profiles.has_stated_noise());
  EXPECT_DOUBLE_EQ(tracks.profiles.map_cell_m, 0.1);
  const auto column_variance = [](int ix) { return 1e-4 * (1 + ix % 5); };
  for (std::size_t k = 0; k < tracks.profiles.size(); ++k) {
    const double u = (tracks.left_xy_m[k].x() + 2.0) / 0.1 - 0.5;
    const int ix0 = static_cast<int>(std::floor(u));
    const double wx = u - ix0;
    const double along_x = (1 - wx) * (1 - wx) * column_variance(ix0) + wx * wx * column_variance(ix0 + 1);
    const double expected = along_x * (0.2 * 0.2 + 0.8 * 0.8);
    EXPECT_NEAR(tracks.profiles.noise_var_left_m2[k], expected, 1e-6 * expected) << k;
    EXPECT_NEAR(tracks.profiles.noise_var_right_m2[k], expected, 1e-6 * expected) << k;
  }
}

TEST(GridMapToHeightGrid, UnusableVariancesAreUnknownButTheirHeightsStay) {
  auto map = MakeGridMap(8, 6, 0.1, 1.0, 1.0, 2, 1, kSlope);
  auto& variances = map.data[0].data;  // layer "variance", 99 everywhere
  variances[3] = std::numeric_limits<float>::quiet_NaN();
  variances[10] = -0.01f;
  variances[20] = std::numeric_limits<float>::infinity();
  variances[30] = 0.0f;  // a variance of zero is a statement, not a fault
  const HeightGridResult result = GridMapToHeightGrid(map, GridMapOptions{});
  ASSERT_TRUE(result.status.ok) << result.status.reason;
  EXPECT_EQ(result.invalid_variances, 3u);
  EXPECT_EQ(result.used, 48u);
  EXPECT_DOUBLE_EQ(result.grid.KnownFraction(), 1.0);
  std::size_t unknown = 0;
  std::size_t zero = 0;
  for (const float v : result.grid.variances_m2()) {
    if (std::isnan(v)) ++unknown;
    if (v == 0.0f) ++zero;
  }
  EXPECT_EQ(unknown, 3u);
  EXPECT_EQ(zero, 1u);
}

TEST(GridMapToHeightGrid, AVarianceLayerOfAnotherSizeRefusesTheMap) {
  auto map = MakeGridMap(8, 6, 0.1, 1.0, 1.0, 0, 0, kSlope);
  auto& dims = map.data[0].layout.dim;  // the variance layer
  dims[0].size = 5;
  dims[0].stride = 8 * 5;
  map.data[0].data.resize(8 * 5);
  const HeightGridResult result = GridMapToHeightGrid(map, GridMapOptions{});
  ASSERT_FALSE(result.status.ok);
  EXPECT_NE(result.status.reason.find("variance layer 'variance' is 8 rows x 5 columns but layer 'elevation' is 8 rows x 6 columns"),
            std::string::npos)
      << result.status.reason;
  // Malformed otherwise (labels), it is refused too; with no variance layer configured it is not read.
  auto labels = MakeGridMap(8, 6, 0.1, 1.0, 1.0, 0, 0, kSlope);
  labels.data[0].layout.dim[1].label = "rows";
  const HeightGridResult mislabelled = GridMapToHeightGrid(labels, GridMapOptions{});
  ASSERT_FALSE(mislabelled.status.ok);
  EXPECT_NE(mislabelled.status.reason.find("layer 'variance' has layout labels"), std::string::npos) << mislabelled.status.reason;
  GridMapOptions without;
  without.variance_layer = "";
  EXPECT_TRUE(GridMapToHeightGrid(map, without).status.ok);
  // A variance layer named twice is as ambiguous as an elevation layer named twice.
  auto twice = MakeGridMap(8, 6, 0.1, 1.0, 1.0, 0, 0, kSlope);
  twice.layers.push_back("variance");
  twice.data.push_back(twice.data[0]);
  EXPECT_NE(GridMapToHeightGrid(twice, GridMapOptions{}).status.reason.find("'variance' appears more than once"),
            std::string::npos);
}

TEST(GridMapToHeightGrid, AMapWithoutTheConfiguredVarianceLayerIsUsedAndSaysSo) {
  auto map = MakeGridMap(8, 6, 0.1, 1.0, 1.0, 0, 0, kSlope);
  map.layers.erase(map.layers.begin());  // drop "variance"
  map.data.erase(map.data.begin());
  const HeightGridResult result = GridMapToHeightGrid(map, GridMapOptions{});
  ASSERT_TRUE(result.status.ok) << result.status.reason;
  EXPECT_TRUE(result.variance_layer_absent);
  EXPECT_FALSE(result.grid.has_variance());
  GridMapOptions none;
  none.variance_layer = "";
  EXPECT_FALSE(GridMapToHeightGrid(map, none).variance_layer_absent);
}

TEST(GridMapToHeightGrid, FillsSmallHolesAndARegionKeepsTheWholeMapsFill) {
  // Single unknown cells and pairs scattered over the map, a 3 x 3 hole that stays.
  const auto surface = [](double x, double y) {
    const int cx = static_cast<int>(std::floor(x * 10.0));
    const int cy = static_cast<int>(std::floor(y * 10.0));
    if ((cx * 7 + cy * 13) % 11 == 0) return std::numeric_limits<double>::quiet_NaN();
    if (cx >= 20 && cx < 23 && cy >= -5 && cy < -2) return std::numeric_limits<double>::quiet_NaN();
    return 0.03 * x + 0.02 * std::sin(4.0 * y);
  };
  const auto map = MakeGridMap(60, 45, 0.1, 4.0, -2.0, 17, 29, surface);
  const HeightGridResult whole = GridMapToHeightGrid(map, GridMapOptions{});
  ASSERT_TRUE(whole.status.ok) << whole.status.reason;
  EXPECT_GT(whole.filled_cells, 100u);
  EXPECT_EQ(whole.filled_cells, whole.grid.FilledCount());
  EXPECT_EQ(whole.used + whole.filled_cells + 9, whole.grid.cell_count());  // every cell but the 3 x 3
  GridMapOptions off;
  off.fill_holes_max_cells = 0;
  EXPECT_EQ(GridMapToHeightGrid(map, off).filled_cells, 0u);
  // Regions: the same heights and flags as the whole conversion, though their edges cut runs.
  for (const double x0 : {2.03, 2.58, 3.91}) {
    GridMapOptions options;
    options.region_min_x_m = x0;
    options.region_max_x_m = x0 + 1.17;
    options.region_min_y_m = -3.02;
    options.region_max_y_m = -1.55;
    options.region_border_cells = 1;
    const HeightGridResult part = GridMapToHeightGrid(map, options);
    ASSERT_TRUE(part.status.ok) << part.status.reason;
    const int dx = static_cast<int>(std::lround((part.grid.origin_x_m() - whole.grid.origin_x_m()) / 0.1));
    const int dy = static_cast<int>(std::lround((part.grid.origin_y_m() - whole.grid.origin_y_m()) / 0.1));
    std::size_t filled = 0;
    for (int iy = 0; iy < part.grid.size_y(); ++iy) {
      for (int ix = 0; ix < part.grid.size_x(); ++ix) {
        const float expected = whole.grid.height(ix + dx, iy + dy);
        if (std::isnan(expected)) {
          EXPECT_TRUE(std::isnan(part.grid.height(ix, iy))) << ix << ", " << iy;
        } else {
          EXPECT_EQ(part.grid.height(ix, iy), expected) << ix << ", " << iy;
        }
        EXPECT_EQ(part.grid.filled(ix, iy), whole.grid.filled(ix + dx, iy + dy)) << ix << ", " << iy;
        EXPECT_EQ(part.grid.variance_m2(ix, iy) == part.grid.variance_m2(ix, iy),
                  whole.grid.variance_m2(ix + dx, iy + dy) == whole.grid.variance_m2(ix + dx, iy + dy));
        if (part.grid.filled(ix, iy)) ++filled;
      }
    }
    EXPECT_EQ(part.filled_cells, filled);
    EXPECT_GT(filled, 0u) << x0;
    EXPECT_EQ(part.used + part.skipped, part.grid.cell_count());
  }
  GridMapOptions bad;
  bad.fill_holes_max_cells = kMaxFillHolesCells + 1;
  EXPECT_THROW(GridMapToHeightGrid(map, bad), std::invalid_argument);
}

}  // namespace
}  // namespace tsa
