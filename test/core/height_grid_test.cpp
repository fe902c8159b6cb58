#include "terrain_speed_arbiter/core/terrain/height_grid.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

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

TEST(HeightGrid, SamplingRenormalisesOverTheKnownCornersWhenTheyHoldHalfTheWeight) {
  HeightGrid grid = PlaneGrid(0.3, 0.05, -0.12);
  grid.set_height(10, 10, kUnknown);
  const double cx = grid.CellCenterX(10);
  const double cy = grid.CellCenterY(10);
  // At the unknown cell's centre it holds all the weight: unknown.
  EXPECT_TRUE(std::isnan(grid.Sample(cx, cy)));
  // 0.2 cell from its centre on both axes it holds 0.8 * 0.8 = 0.64 > 0.5: still unknown.
  const HeightSample near = grid.SampleDetailed(cx + 0.02, cy + 0.02);
  EXPECT_TRUE(std::isnan(near.height_m));
  EXPECT_NEAR(near.known_weight, 0.36, 1e-9);
  EXPECT_TRUE(near.inside);
  // 0.4 and 0.3 cell away it holds 0.6 * 0.7 = 0.42: the other three corners (0.58) give the height,
  // their bilinear weights divided by 0.58.
  const double x = cx + 0.04;
  const double y = cy + 0.03;
  const double w[3] = {0.4 * 0.7, 0.6 * 0.3, 0.4 * 0.3};  // (11, 10), (10, 11), (11, 11)
  const double expected =
      (w[0] * grid.height(11, 10) + w[1] * grid.height(10, 11) + w[2] * grid.height(11, 11)) / (w[0] + w[1] + w[2]);
  const HeightSample far = grid.SampleDetailed(x, y);
  EXPECT_NEAR(far.known_weight, 0.58, 1e-9);
  EXPECT_NEAR(far.height_m, expected, 1e-6);
  EXPECT_FALSE(far.used_filled);
  EXPECT_TRUE(std::isnan(far.variance_m2));  // the grid states no variance
  // Fully known stencils interpolate as before: at the centre of a neighbour the unknown cell has
  // weight zero, and one cell spacing away it is not in the stencil.
  EXPECT_NEAR(grid.Sample(grid.CellCenterX(11), cy), grid.height(11, 10), 1e-6);
  EXPECT_NEAR(grid.Sample(cx + 0.101, cy), 0.3 + 0.05 * (cx + 0.101) - 0.12 * cy, 2e-6);
  // Two unknown corners holding half the weight or more between them: unknown.
  grid.set_height(11, 10, kUnknown);
  EXPECT_TRUE(std::isnan(grid.Sample(cx + 0.05, cy + 0.03)));   // unknown weight 0.7
  EXPECT_FALSE(std::isnan(grid.Sample(cx + 0.05, cy + 0.07)));  // unknown weight 0.3
}

TEST(HeightGrid, SampleVarianceIsTheWeightedSumOfTheCornersVariances) {
  HeightGrid grid = PlaneGrid(0.0, 0.0, 0.0);
  EXPECT_FALSE(grid.has_variance());
  EXPECT_TRUE(std::isnan(grid.variance_m2(3, 3)));
  grid.AddVarianceLayer();
  ASSERT_TRUE(grid.has_variance());
  for (int iy = 0; iy < grid.size_y(); ++iy) {
    for (int ix = 0; ix < grid.size_x(); ++ix) grid.set_variance_m2(ix, iy, 1e-4f * static_cast<float>(1 + ix % 3));
  }
  // At a quarter cell from (10, 10) toward (11, 11): weights 0.5625, 0.1875, 0.1875, 0.0625.
  const double x = grid.CellCenterX(10) + 0.025;
  const double y = grid.CellCenterY(10) + 0.025;
  const double v00 = grid.variance_m2(10, 10), v10 = grid.variance_m2(11, 10);
  const double v01 = grid.variance_m2(10, 11), v11 = grid.variance_m2(11, 11);
  const double expected = 0.5625 * 0.5625 * v00 + 0.1875 * 0.1875 * v10 + 0.1875 * 0.1875 * v01 + 0.0625 * 0.0625 * v11;
  EXPECT_NEAR(grid.SampleDetailed(x, y).variance_m2, expected, 1e-12);
  // With one corner unknown the others' shares are renormalised: (w_i / W)^2 var_i.
  grid.set_height(11, 11, kUnknown);
  const double known = 0.9375;
  const double renormalised = std::pow(0.5625 / known, 2) * v00 + std::pow(0.1875 / known, 2) * (v10 + v01);
  EXPECT_NEAR(grid.SampleDetailed(x, y).variance_m2, renormalised, 1e-12);
  // A used corner of unknown variance leaves the sample's variance unknown, not its height.
  grid.set_variance_m2(10, 11, kUnknown);
  const HeightSample sample = grid.SampleDetailed(x, y);
  EXPECT_TRUE(std::isnan(sample.variance_m2));
  EXPECT_NEAR(sample.height_m, 0.0, 1e-9);
  grid.ClearVarianceLayer();
  EXPECT_FALSE(grid.has_variance());
}

TEST(HeightGrid, CellBoundariesTakeRoundedCoordinatesIntoTheCellAbove) {
  const HeightGrid grid("map", 12.3, -7.7, 0.1, 50, 50);
  for (int k = 0; k < 50; ++k) {
    int ix = -1;
    int iy = -1;
    // The lattice points k * 0.1 from the origin, computed two ways, and nudged by float rounding.
    for (const double x : {12.3 + 0.1 * k, 12.3 + k / 10.0, static_cast<double>(static_cast<float>(12.3 + 0.1 * k))}) {
      const double y = -7.7 + 0.1 * k;
      ASSERT_TRUE(grid.CellAt(x, y, &ix, &iy)) << k;
      EXPECT_EQ(ix, k) << x;
      EXPECT_EQ(iy, k) << y;
    }
  }
  // A hundredth of a cell below a boundary is below it.
  int ix = -1;
  int iy = -1;
  ASSERT_TRUE(grid.CellAt(12.3 + 0.5 - 0.001, -7.7 + 0.05, &ix, &iy));
  EXPECT_EQ(ix, 4);
  EXPECT_EQ(iy, 0);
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
    // lo lies in cell 0 by the binning rule (at most the boundary tolerance below the origin).
    const double lo_cell = CellCoordinate(lo, g.origin_x_m, 1.0 / 0.1);
    EXPECT_GE(lo_cell, 0.0) << lo;
    EXPECT_LT(lo_cell, 1.0) << lo;
    EXPECT_GE(g.origin_x_m, lo - 0.1) << lo;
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

// A lattice of points at exactly the grid resolution: one point per cell, every cell known, whatever
// the lattice's origin, the coordinates' type or the distance from the frame's origin.
TEST(HeightAccumulator, ALatticeAtTheResolutionFillsEveryCellOnce) {
  struct Case {
    double x0_m, y0_m;
    bool float32;
  };
  const Case cases[] = {{0.0, 0.0, true},       {12.3, -7.7, true},      {-7.7, 12.3, true},  {0.05, 0.05, true},
                        {1000.0, -1000.3, true}, {0.0, 0.0, false},       {12.3, -7.7, false}, {1000.1, 999.9, false},
                        {1e5, -1e5 + 0.3, false}, {123456.7, -98765.4, false}};
  constexpr int kSide = 60;
  for (const Case& c : cases) {
    std::vector<std::array<double, 2>> points;
    for (int j = 0; j < kSide; ++j) {
      for (int i = 0; i < kSide; ++i) {
        double x = c.x0_m + 0.1 * i;
        double y = c.y0_m + j * 0.1;
        if (c.float32) {
          x = static_cast<float>(x);
          y = static_cast<float>(y);
        }
        points.push_back({x, y});
      }
    }
    double lo_x = points[0][0], hi_x = lo_x, lo_y = points[0][1], hi_y = lo_y;
    for (const auto& p : points) {
      lo_x = std::min(lo_x, p[0]);
      hi_x = std::max(hi_x, p[0]);
      lo_y = std::min(lo_y, p[1]);
      hi_y = std::max(hi_y, p[1]);
    }
    const GridGeometry g = AlignedGeometry(lo_x, hi_x, lo_y, hi_y, 0.1);
    const std::string what = std::to_string(c.x0_m) + ", " + std::to_string(c.y0_m) + (c.float32 ? " float32" : " float64");
    EXPECT_EQ(g.size_x, kSide) << what;
    EXPECT_EQ(g.size_y, kSide) << what;
    HeightAccumulator accumulator(g, CellStatistic::kMean);
    for (const auto& p : points) accumulator.Add(p[0], p[1], 1.0f);
    EXPECT_EQ(accumulator.outside_count(), 0u) << what;
    const HeightGrid grid = accumulator.Finish("map");
    EXPECT_DOUBLE_EQ(grid.KnownFraction(), 1.0) << what;
  }
}

TEST(HeightAccumulator, SpreadStatesTheVarianceOfEachCellsMean) {
  const GridGeometry g = AlignedGeometry(0.0, 0.99, 0.0, 0.49, 0.5);
  HeightAccumulator accumulator(g, CellStatistic::kMean, HeightGrid::kDefaultMaxCells, 0.0, CellVariance::kSpread);
  // Cell (0, 0): heights 1.00, 1.02, 0.97, 1.05 a kilometre up, so the sums must not cancel.
  const float heights[4] = {1001.00f, 1001.02f, 1000.97f, 1001.05f};
  double mean = 0.0;
  for (const float z : heights) {
    accumulator.Add(0.2, 0.2, z);
    mean += z / 4.0;
  }
  double s2 = 0.0;
  for (const float z : heights) s2 += (z - mean) * (z - mean) / 3.0;
  accumulator.Add(0.7, 0.2, 1000.0f);  // cell (1, 0): one point, variance unknown
  const HeightGrid grid = accumulator.Finish("map");
  ASSERT_TRUE(grid.has_variance());
  EXPECT_NEAR(grid.height(0, 0), mean, 1e-4);
  EXPECT_NEAR(grid.variance_m2(0, 0), s2 / 4.0, 1e-3 * s2 / 4.0);
  EXPECT_FLOAT_EQ(grid.height(1, 0), 1000.0f);
  EXPECT_TRUE(std::isnan(grid.variance_m2(1, 0)));
  // Spread is for the mean only; the quantization variance goes with every statistic.
  EXPECT_THROW(HeightAccumulator(g, CellStatistic::kMax, HeightGrid::kDefaultMaxCells, 0.0, CellVariance::kSpread),
               std::invalid_argument);
  EXPECT_THROW(HeightAccumulator(g, CellStatistic::kMean, HeightGrid::kDefaultMaxCells, 0.0,
                                 CellVariance::kPointVariance, -1.0),
               std::invalid_argument);
  for (const CellStatistic statistic : {CellStatistic::kMean, CellStatistic::kMax}) {
    HeightAccumulator quantized(g, statistic, HeightGrid::kDefaultMaxCells, 0.0, CellVariance::kPointVariance, 0.003);
    for (int k = 0; k < 3; ++k) quantized.Add(0.1 + 0.1 * k, 0.1, 1.0f);
    const HeightGrid q = quantized.Finish("map");
    EXPECT_NEAR(q.variance_m2(0, 0), statistic == CellStatistic::kMean ? 0.001 : 0.003, 1e-9);
    EXPECT_TRUE(std::isnan(q.height(1, 0)));
  }
  HeightAccumulator plain(g, CellStatistic::kMean);
  plain.Add(0.2, 0.2, 1.0f);
  EXPECT_FALSE(plain.Finish("map").has_variance());
}

// The spread of points on a plane tilted by g inside a cell of side r is g^2 r^2 / 12 beside the
// noise (doc/terrain.md, Stated variance): the stated variance holds the terrain's own slope.
TEST(HeightAccumulator, SpreadHoldsTheNoiseAndTheSlopeInsideTheCell) {
  const GridGeometry g = AlignedGeometry(0.0, 0.999, 0.0, 0.999, 1.0);
  HeightAccumulator accumulator(g, CellStatistic::kMean, HeightGrid::kDefaultMaxCells, 0.0, CellVariance::kSpread);
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.01);
  constexpr int kPoints = 200000;
  for (int k = 0; k < kPoints; ++k) {
    const double x = u(rng);
    accumulator.Add(x, u(rng), static_cast<float>(0.3 * x + noise(rng)));
  }
  const double expected_s2 = 0.3 * 0.3 / 12.0 + 0.01 * 0.01;
  EXPECT_NEAR(accumulator.Finish("map").variance_m2(0, 0) * kPoints, expected_s2, 0.02 * expected_s2);
}

TEST(FillHoles, FillsShortRunsBetweenKnownCellsAndLeavesLargerHoles) {
  HeightGrid grid("map", 0.0, 0.0, 0.1, 20, 20);
  for (int iy = 0; iy < 20; ++iy) {
    for (int ix = 0; ix < 20; ++ix) grid.set_height(ix, iy, static_cast<float>(0.1 * ix + 0.01 * iy));
  }
  grid.AddVarianceLayer();
  for (int iy = 0; iy < 20; ++iy) {
    for (int ix = 0; ix < 20; ++ix) grid.set_variance_m2(ix, iy, 1e-4f);
  }
  HeightGrid holes = grid;
  holes.set_height(3, 3, kUnknown);                                        // one cell
  for (int ix = 8; ix < 10; ++ix) holes.set_height(ix, 2, kUnknown);      // two along a row
  for (int iy = 10; iy < 13; ++iy) {
    for (int ix = 10; ix < 13; ++ix) holes.set_height(ix, iy, kUnknown);  // a 3 x 3 hole
  }
  for (int iy = 5; iy < 8; ++iy) holes.set_height(15, iy, kUnknown);      // three along a column...
  holes.set_height(16, 6, kUnknown);                                       // ...with a neighbour
  holes.set_height(0, 17, kUnknown);                                       // at the edge
  holes.set_height(1, 17, kUnknown);
  const std::size_t filled = FillHoles(&holes, 2);
  // One cell and the row pair: the plane back exactly (linear along either axis).
  for (const auto& cell : std::vector<std::array<int, 2>>{{3, 3}, {8, 2}, {9, 2}}) {
    EXPECT_NEAR(holes.height(cell[0], cell[1]), grid.height(cell[0], cell[1]), 1e-6);
    EXPECT_TRUE(holes.filled(cell[0], cell[1]));
    EXPECT_TRUE(std::isnan(holes.variance_m2(cell[0], cell[1])));  // interpolated: no stated variance
  }
  // The 3 x 3 hole stays: every row and column run through it is 3 cells long.
  for (int iy = 10; iy < 13; ++iy) {
    for (int ix = 10; ix < 13; ++ix) {
      EXPECT_TRUE(std::isnan(holes.height(ix, iy))) << ix << ", " << iy;
      EXPECT_FALSE(holes.filled(ix, iy));
    }
  }
  // The column of three: (15, 6) is filled along its row (run 2: 15, 16), and (16, 6) too; (15, 5)
  // and (15, 7) are single cells along their rows.
  for (const auto& cell : std::vector<std::array<int, 2>>{{15, 5}, {15, 6}, {15, 7}, {16, 6}}) {
    EXPECT_TRUE(holes.filled(cell[0], cell[1])) << cell[0] << ", " << cell[1];
    EXPECT_NEAR(holes.height(cell[0], cell[1]), grid.height(cell[0], cell[1]), 1e-6);
  }
  // At the edge a run has no known cell on one side along the row; along the column each is single.
  EXPECT_TRUE(holes.filled(0, 17));
  EXPECT_TRUE(holes.filled(1, 17));
  EXPECT_EQ(filled, 3u + 4u + 2u);
  EXPECT_EQ(holes.FilledCount(), filled);
  EXPECT_FALSE(holes.filled(4, 4));
  EXPECT_FLOAT_EQ(holes.variance_m2(4, 4), 1e-4f);
  // 0 fills nothing; limits are checked.
  HeightGrid untouched = grid;
  untouched.set_height(3, 3, kUnknown);
  EXPECT_EQ(FillHoles(&untouched, 0), 0u);
  EXPECT_TRUE(std::isnan(untouched.height(3, 3)));
  EXPECT_TRUE(untouched.filled_flags().empty());
  EXPECT_THROW(FillHoles(&untouched, -1), std::invalid_argument);
  EXPECT_THROW(FillHoles(&untouched, kMaxFillHolesCells + 1), std::invalid_argument);
}

TEST(FillHoles, ACellFilledAlongItsRowAndItsColumnGetsTheMeanAndNoFillFeedsAnother) {
  // z = x^2 + 3 y^2 on unit cells: linear interpolation overshoots differently along x and y.
  HeightGrid grid("map", 0.0, 0.0, 1.0, 5, 5);
  for (int iy = 0; iy < 5; ++iy) {
    for (int ix = 0; ix < 5; ++ix) grid.set_height(ix, iy, static_cast<float>(ix * ix + 3 * iy * iy));
  }
  grid.set_height(2, 2, kUnknown);
  grid.set_height(2, 1, kUnknown);  // (2, 1) and (2, 2) form a column run of two
  ASSERT_EQ(FillHoles(&grid, 2), 2u);
  // (2, 2): along its row 0.5 (1 + 3 * 4 + 9 + 3 * 4) = 17, along its column between rows 0 and 3:
  // 4 + (31 - 4) * 2 / 3 = 22; the mean 19.5.
  EXPECT_NEAR(grid.height(2, 2), 19.5, 1e-5);
  // (2, 1): along its row 0.5 (1 + 3 + 9 + 3) = 8, along its column 4 + 27 / 3 = 13: 10.5.
  EXPECT_NEAR(grid.height(2, 1), 10.5, 1e-5);
  // One pass against the unfilled grid: row 1 holds a run of three (1..3, 1), columns 1 and 3 runs
  // of three (rows 1..3); (2, 1) is filled along its column, but that does not shorten the row run,
  // so (1, 1) and (3, 1) stay unknown (an iterated fill would have filled them next).
  HeightGrid once("map", 0.0, 0.0, 1.0, 5, 5);
  for (int iy = 0; iy < 5; ++iy) {
    for (int ix = 0; ix < 5; ++ix) once.set_height(ix, iy, 1.0f);
  }
  for (const auto& cell : std::vector<std::array<int, 2>>{{1, 1}, {2, 1}, {3, 1}, {1, 2}, {1, 3}, {3, 2}, {3, 3}}) {
    once.set_height(cell[0], cell[1], kUnknown);
  }
  EXPECT_EQ(FillHoles(&once, 2), 5u);  // (2, 1) by its column; (1, 2), (3, 2), (1, 3), (3, 3) by their rows
  EXPECT_TRUE(once.filled(2, 1));
  EXPECT_TRUE(std::isnan(once.height(1, 1)));
  EXPECT_TRUE(std::isnan(once.height(3, 1)));
}

TEST(HeightGrid, SubGridKeepsHeightsVariancesAndFilledFlags) {
  HeightGrid grid("odom", 1.0, 2.0, 0.5, 6, 4);
  grid.set_height(3, 2, 4.0f);
  grid.set_variance_m2(3, 2, 0.25f);
  grid.set_filled(3, 2, true);
  const HeightGrid sub = grid.SubGrid(2, 1, 3, 2);
  EXPECT_EQ(sub.frame_id(), "odom");
  EXPECT_DOUBLE_EQ(sub.origin_x_m(), 2.0);
  EXPECT_DOUBLE_EQ(sub.origin_y_m(), 2.5);
  EXPECT_EQ(sub.size_x(), 3);
  EXPECT_EQ(sub.size_y(), 2);
  EXPECT_FLOAT_EQ(sub.height(1, 1), 4.0f);
  EXPECT_FLOAT_EQ(sub.variance_m2(1, 1), 0.25f);
  EXPECT_TRUE(sub.filled(1, 1));
  EXPECT_EQ(sub.FilledCount(), 1u);
  EXPECT_THROW(grid.SubGrid(4, 0, 3, 2), std::invalid_argument);
  EXPECT_THROW(grid.SubGrid(0, 0, 0, 2), std::invalid_argument);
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
