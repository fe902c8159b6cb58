#include "terrain_speed_arbiter/core/terrain/height_grid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace tsa {
namespace {

constexpr float kUnknown = std::numeric_limits<float>::quiet_NaN();

// A grid holding the plane z = a + b x + c y at its cell centres.
HeightGrid PlaneGrid(double a, double b, double c) {
  HeightGrid grid("map", -1.0, 2.0, 0.1, 40, 30);
  for (int iy = 0; iy < grid.size_y(); ++iy) {
    for (int ix = 0; ix < grid.size_x(); ++ix) {
      grid.set_height(ix, iy, static_cast<float>(a + b * grid.CellCenterX(ix) + c * grid.CellCenterY(iy)));
    }
  }
  return grid;
}

TEST(HeightGrid, RejectsBadGeometry) {
  EXPECT_THROW(HeightGrid("map", 0.0, 0.0, std::nan(""), 10, 10), std::invalid_argument);
  EXPECT_THROW(HeightGrid("map", 0.0, 0.0, 0.0, 10, 10), std::invalid_argument);
  EXPECT_THROW(HeightGrid("map", 0.0, 0.0, -0.1, 10, 10), std::invalid_argument);
  EXPECT_THROW(HeightGrid("map", std::nan(""), 0.0, 0.1, 10, 10), std::invalid_argument);
  EXPECT_THROW(HeightGrid("map", 0.0, 0.0, 0.1, 0, 10), std::invalid_argument);
  EXPECT_THROW(HeightGrid("map", 0.0, 0.0, 0.1, 10, -1), std::invalid_argument);
  EXPECT_THROW(HeightGrid("map", 0.0, 0.0, 0.1, 1000, 1000, 999999), std::invalid_argument);
  try {
    HeightGrid("map", 0.0, 0.0, 0.1, 1000, 1000, 1000);
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("at most 1000 cells"), std::string::npos) << error.what();
  }
  const HeightGrid grid("map", 0.0, 0.0, 0.1, 3, 2);
  EXPECT_EQ(grid.cell_count(), 6u);
  EXPECT_TRUE(std::isnan(grid.height(2, 1)));
  EXPECT_EQ(grid.KnownFraction(), 0.0);
}

TEST(HeightGrid, CellAtMapsPointsToTheCellThatContainsThem) {
  const HeightGrid grid("map", -1.0, 2.0, 0.1, 40, 30);
  int ix = -1;
  int iy = -1;
  ASSERT_TRUE(grid.CellAt(-0.95, 2.05, &ix, &iy));
  EXPECT_EQ(ix, 0);
  EXPECT_EQ(iy, 0);
  ASSERT_TRUE(grid.CellAt(2.999, 4.999, &ix, &iy));
  EXPECT_EQ(ix, 39);
  EXPECT_EQ(iy, 29);
  EXPECT_FALSE(grid.CellAt(3.0001, 3.0, &ix, &iy));
  EXPECT_FALSE(grid.CellAt(0.0, 1.999, &ix, &iy));
  EXPECT_FALSE(grid.CellAt(std::nan(""), 3.0, &ix, &iy));
}

TEST(HeightGrid, BilinearSamplingReproducesAPlaneExactly) {
  const HeightGrid grid = PlaneGrid(0.3, 0.05, -0.12);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ux(-0.95, 2.95);
  std::uniform_real_distribution<double> uy(2.05, 4.95);
  for (int k = 0; k < 1000; ++k) {
    const double x = ux(rng);
    const double y = uy(rng);
    EXPECT_NEAR(grid.Sample(x, y), 0.3 + 0.05 * x - 0.12 * y, 2e-6) << x << ", " << y;
  }
}

TEST(HeightGrid, SamplingHoldsEdgeCellsAndIsUnknownOutside) {
  const HeightGrid grid = PlaneGrid(0.0, 1.0, 0.0);
  // Within the outer half cell along x the edge cell's value holds.
  EXPECT_NEAR(grid.Sample(-0.99, 3.0), grid.height(0, 10), 1e-6);
  EXPECT_NEAR(grid.Sample(2.99, 3.0), grid.height(39, 10), 1e-6);
  EXPECT_TRUE(std::isnan(grid.Sample(-1.01, 3.0)));
  EXPECT_TRUE(std::isnan(grid.Sample(1.0, 5.01)));
  EXPECT_TRUE(std::isnan(grid.Sample(std::nan(""), 3.0)));
}

TEST(HeightGrid, SamplingIsUnknownWhenANeededCellIsUnknown) {
  HeightGrid grid = PlaneGrid(0.0, 0.0, 0.0);
  grid.set_height(10, 10, kUnknown);
  // Every point whose bilinear stencil includes cell (10, 10) with a non-zero weight is unknown.
  const double cx = grid.CellCenterX(10);
  const double cy = grid.CellCenterY(10);
  EXPECT_TRUE(std::isnan(grid.Sample(cx, cy)));
  EXPECT_TRUE(std::isnan(grid.Sample(cx + 0.07, cy - 0.03)));
  EXPECT_TRUE(std::isnan(grid.Sample(cx - 0.09, cy + 0.09)));
  // At the centre of a neighbour the unknown cell has weight zero.
  EXPECT_NEAR(grid.Sample(grid.CellCenterX(11), cy), 0.0, 1e-9);
  // Beyond one cell spacing it is not in the stencil.
  EXPECT_NEAR(grid.Sample(cx + 0.101, cy), 0.0, 1e-9);
}

TEST(HeightGrid, FootprintFindsExtremesInARotatedRectangle) {
  HeightGrid grid = PlaneGrid(0.0, 0.0, 0.0);
  grid.set_height(20, 15, 0.25f);  // a bump
  grid.set_height(22, 15, -0.1f);  // a hole
  const double cx = grid.CellCenterX(20);
  const double cy = grid.CellCenterY(15);
  // 0.5 m x 0.1 m along x: covers both.
  FootprintHeights along_x = grid.Footprint(cx + 0.1, cy, 0.0, 0.25, 0.05);
  EXPECT_FLOAT_EQ(static_cast<float>(along_x.max_m), 0.25f);
  EXPECT_FLOAT_EQ(static_cast<float>(along_x.min_m), -0.1f);
  EXPECT_EQ(along_x.known_cells, 5u);
  EXPECT_EQ(along_x.unknown_cells, 0u);
  // The same rectangle turned 90 degrees lies along y and misses the hole.
  FootprintHeights along_y = grid.Footprint(cx, cy, M_PI / 2, 0.25, 0.05);
  EXPECT_FLOAT_EQ(static_cast<float>(along_y.max_m), 0.25f);
  EXPECT_FLOAT_EQ(static_cast<float>(along_y.min_m), 0.0f);
  // A footprint smaller than a cell reads the cell under its centre.
  FootprintHeights tiny = grid.Footprint(cx + 0.02, cy - 0.02, 0.3, 0.01, 0.01);
  EXPECT_EQ(tiny.known_cells, 1u);
  EXPECT_FLOAT_EQ(static_cast<float>(tiny.max_m), 0.25f);
  // Unknown and outside cells are counted, not used.
  grid.set_height(21, 15, kUnknown);
  FootprintHeights with_unknown = grid.Footprint(cx + 0.1, cy, 0.0, 0.25, 0.05);
  EXPECT_EQ(with_unknown.known_cells, 4u);
  EXPECT_EQ(with_unknown.unknown_cells, 1u);
  FootprintHeights outside = grid.Footprint(-5.0, -5.0, 0.0, 0.2, 0.2);
  EXPECT_EQ(outside.known_cells, 0u);
  EXPECT_GT(outside.unknown_cells, 0u);
  EXPECT_TRUE(std::isnan(outside.max_m));
  EXPECT_THROW(grid.Footprint(cx, cy, 0.0, -0.1, 0.1), std::invalid_argument);
  EXPECT_THROW(grid.Footprint(cx, cy, 0.0, 0.1, 1e9), std::invalid_argument);
}

// Found by fuzz/path_csv (footprint-max sampling of a path point at 4.4e79 m): the footprint's cell
// bounds were converted to long long without a range check (UB). Far footprints are unknown now.
TEST(HeightGrid, FootprintFarOutsideTheGridIsUnknown) {
  HeightGrid grid("map", 0.0, 0.0, 0.1, 10, 10);
  grid.set_height(0, 0, 1.0f);
  for (const double x : {4.4444e79, -1e300, 2.2e8, 1.7e308}) {
    const FootprintHeights far = grid.Footprint(x, 0.05, 0.3, 0.15, 0.15);
    EXPECT_EQ(far.known_cells, 0u) << x;
    EXPECT_EQ(far.unknown_cells, 1u) << x;
    EXPECT_TRUE(std::isnan(far.max_m)) << x;
    EXPECT_TRUE(std::isnan(grid.Footprint(0.05, x, 0.0, 0.15, 0.15).min_m)) << x;
  }
  // Near the grid the footprint still counts every cell centre outside it.
  const FootprintHeights near = grid.Footprint(-0.52, 0.05, 0.0, 0.15, 0.15);
  EXPECT_EQ(near.known_cells, 0u);
  EXPECT_EQ(near.unknown_cells, 9u);
}

TEST(AlignedGeometry, CoversItsBoundsOnMultiplesOfTheResolution) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  for (int k = 0; k < 2000; ++k) {
    double lo = u(rng);
    double hi = lo + std::abs(u(rng));
    // Values that sit on cell boundaries up to rounding are the hard case.
    if (k % 3 == 0) {
      lo = std::round(lo * 10.0) / 10.0;
      hi = std::round(hi * 10.0) / 10.0;
    }
    const GridGeometry g = AlignedGeometry(lo, hi, lo, hi, 0.1);
    EXPECT_NEAR(std::remainder(g.origin_x_m, 0.1), 0.0, 1e-9);
    EXPECT_LE(g.origin_x_m, lo);
    EXPECT_GE(g.origin_x_m + g.size_x * 0.1, hi - 1e-9);
    HeightAccumulator accumulator(g, CellStatistic::kMean);
    accumulator.Add(lo, lo, 1.0f);
    accumulator.Add(hi, hi, 1.0f);
    EXPECT_EQ(accumulator.outside_count(), 0u) << lo << " .. " << hi;
  }
  EXPECT_THROW(AlignedGeometry(1.0, 0.0, 0.0, 1.0, 0.1), std::invalid_argument);
  EXPECT_THROW(AlignedGeometry(0.0, 1.0, 0.0, std::nan(""), 0.1), std::invalid_argument);
  EXPECT_THROW(AlignedGeometry(0.0, 1.0, 0.0, 1.0, 0.0), std::invalid_argument);
  // Far-apart bounds give a huge count that the accumulator then refuses.
  const GridGeometry huge = AlignedGeometry(-1e30, 1e30, 0.0, 1.0, 0.1);
  EXPECT_GT(huge.CellCount(), 1e18);
  EXPECT_THROW(HeightAccumulator(huge, CellStatistic::kMean), std::invalid_argument);
}

// Found by fuzz/octomap_binary: with a resolution whose inverse overflows, or bounds whose scaled value
// does, the cell count was inf or NaN and its conversion to int64 was undefined behaviour (UBSan:
// "-inf is outside the range of representable values"). Such axes now get the cap, which every
// caller refuses through CellCount().
TEST(AlignedGeometry, OverflowingResolutionsAndBoundsGiveACountAboveEveryCap) {
  const struct {
    double lo, hi, resolution;
  } cases[] = {{0.0, 1.0, 5e-324}, {-1.0, 1.0, 1e-314}, {-1e308, 1e308, 0.1}, {1.7e308, 1.7e308, 0.01},
               {-1e300, 1e300, 1e-10},
               // Found by fuzz/pointcloud2_wire after the first fix: a resolution below the spacing of
               // doubles at the bounds leaves the origin above lo and the count negative (-2.4e25, -20479).
               {1.293482871556498e+40, 1.293482871556498e+40, 0.1}, {9.758176600844726e+18, 9.758176600844726e+18, 0.1}};
  for (const auto& c : cases) {
    const GridGeometry g = AlignedGeometry(c.lo, c.hi, 0.0, 0.0, c.resolution);
    EXPECT_GE(g.CellCount(), 1e18) << c.lo << " .. " << c.hi << " at " << c.resolution;
    EXPECT_GE(g.size_x, 1) << c.lo << " .. " << c.hi << " at " << c.resolution;
    EXPECT_THROW(HeightAccumulator(g, CellStatistic::kMean), std::invalid_argument);
  }
}

TEST(HeightAccumulator, ReducesEachCellWithItsStatistic) {
  const GridGeometry g = AlignedGeometry(0.0, 0.99, 0.0, 0.49, 0.5);
  ASSERT_EQ(g.size_x, 2);
  ASSERT_EQ(g.size_y, 1);
  for (CellStatistic statistic : {CellStatistic::kMean, CellStatistic::kMax, CellStatistic::kMin}) {
    HeightAccumulator accumulator(g, statistic);
    accumulator.Add(0.1, 0.1, 1.0f);
    accumulator.Add(0.2, 0.3, 3.0f);
    accumulator.Add(0.4, 0.2, 2.0f);
    accumulator.Add(5.0, 0.2, 9.0f);  // outside
    const HeightGrid grid = accumulator.Finish("odom");
    EXPECT_EQ(grid.frame_id(), "odom");
    EXPECT_EQ(accumulator.outside_count(), 1u);
    const float expected = statistic == CellStatistic::kMean ? 2.0f : statistic == CellStatistic::kMax ? 3.0f : 1.0f;
    EXPECT_FLOAT_EQ(grid.height(0, 0), expected) << CellStatisticName(statistic);
    EXPECT_TRUE(std::isnan(grid.height(1, 0)));
    EXPECT_DOUBLE_EQ(grid.KnownFraction(), 0.5);
  }
}

TEST(HeightAccumulator, MeanIsUnbiasedOnANoisyPlaneWhileMaxIsBiasedUp) {
  // Physical property: symmetric sensor noise averages out under `mean`; `max` sits above the surface.
  const GridGeometry g = AlignedGeometry(0.0, 1.999, 0.0, 1.999, 0.1);
  HeightAccumulator mean(g, CellStatistic::kMean);
  HeightAccumulator max(g, CellStatistic::kMax);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(0.0, 1.999);
  std::normal_distribution<double> noise(0.0, 0.02);
  const auto surface = [](double x, double y) { return 0.5 + 0.1 * x - 0.2 * y; };
  for (int k = 0; k < 400000; ++k) {
    const double x = u(rng);
    const double y = u(rng);
    const float z = static_cast<float>(surface(x, y) + noise(rng));
    mean.Add(x, y, z);
    max.Add(x, y, z);
  }
  const HeightGrid mean_grid = mean.Finish("map");
  const HeightGrid max_grid = max.Finish("map");
  double sum_error = 0.0;
  double sum_max_excess = 0.0;
  for (int iy = 0; iy < mean_grid.size_y(); ++iy) {
    for (int ix = 0; ix < mean_grid.size_x(); ++ix) {
      const double exact = surface(mean_grid.CellCenterX(ix), mean_grid.CellCenterY(iy));
      sum_error += mean_grid.height(ix, iy) - exact;
      sum_max_excess += max_grid.height(ix, iy) - exact;
    }
  }
  const double cells = static_cast<double>(mean_grid.cell_count());
  EXPECT_NEAR(sum_error / cells, 0.0, 5e-4);
  EXPECT_GT(sum_max_excess / cells, 0.04);  // about 2.5 sigma for 1000 points per cell
}

TEST(HeightAccumulator, StaysExactAtAnAltitudeWithAReferenceHeight) {
  // A map frame at 2 km altitude: float cells relative to the reference keep the mean within 0.1 mm.
  const GridGeometry g = AlignedGeometry(0.0, 0.099, 0.0, 0.099, 0.1);
  HeightAccumulator accumulator(g, CellStatistic::kMean, HeightGrid::kDefaultMaxCells, 2000.0);
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> z(2000.0, 2000.5);
  double sum = 0.0;
  for (int k = 0; k < 10000; ++k) {
    const float value = static_cast<float>(z(rng));
    sum += value;
    accumulator.Add(0.05, 0.05, value);
  }
  EXPECT_NEAR(accumulator.Finish("map").height(0, 0), sum / 10000.0, 1e-4);
  EXPECT_THROW(HeightAccumulator(g, CellStatistic::kMean, 100, std::nan("")), std::invalid_argument);
}

TEST(CellStatistic, ParsesItsNames) {
  EXPECT_EQ(ParseCellStatistic("mean"), CellStatistic::kMean);
  EXPECT_EQ(ParseCellStatistic("max"), CellStatistic::kMax);
  EXPECT_EQ(ParseCellStatistic("min"), CellStatistic::kMin);
  EXPECT_STREQ(CellStatisticName(CellStatistic::kMax), "max");
  EXPECT_THROW(ParseCellStatistic("median"), std::invalid_argument);
}

}  // namespace
}  // namespace tsa
