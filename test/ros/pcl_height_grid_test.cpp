// PointCloud2 -> HeightGrid: binning, layouts, and every malformed message class rejected with a reason.
#include "terrain_speed_arbiter/adapters/pcl_height_grid.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl_conversions/pcl_conversions.h>
#include <sensor_msgs/PointField.h>

#include "terrain_speed_arbiter/core/terrain/track_extraction.h"

#include <unistd.h>

namespace tsa {
namespace {

struct Point {
  float x, y, z;
};

sensor_msgs::PointField Field(const std::string& name, std::uint32_t offset, std::uint8_t datatype = 7) {
  sensor_msgs::PointField field;
  field.name = name;
  field.offset = offset;
  field.datatype = datatype;
  field.count = 1;
  return field;
}

// A cloud laid out by hand: x, y, z float32 at 0, 4, 8, an intensity at 12, point_step 16,
// `width` points per row and `row_padding` spare bytes at the end of each row.
sensor_msgs::PointCloud2 MakeCloud(const std::vector<Point>& points, std::uint32_t width, std::uint32_t row_padding = 0) {
  sensor_msgs::PointCloud2 cloud;
  cloud.header.frame_id = "/odom";
  cloud.fields = {Field("x", 0), Field("y", 4), Field("z", 8), Field("intensity", 12)};
  cloud.point_step = 16;
  cloud.width = width;
  cloud.height = static_cast<std::uint32_t>(points.size() / width);
  cloud.row_step = width * cloud.point_step + row_padding;
  cloud.is_bigendian = false;
  cloud.is_dense = false;
  cloud.data.assign(static_cast<std::size_t>(cloud.row_step) * cloud.height, 0xAB);
  for (std::size_t i = 0; i < points.size(); ++i) {
    std::uint8_t* p = cloud.data.data() + (i / width) * cloud.row_step + (i % width) * cloud.point_step;
    std::memcpy(p, &points[i], sizeof(Point));
  }
  return cloud;
}

std::vector<Point> SamplePoints() {
  // Cells at 0.5 m: (0,0) gets z 1, 3, 2; (1,0) gets 5; (0,1) gets -1.
  return {{0.1f, 0.1f, 1.0f}, {0.3f, 0.2f, 3.0f}, {0.4f, 0.4f, 2.0f}, {0.7f, 0.1f, 5.0f}, {0.2f, 0.9f, -1.0f}, {0.9f, 0.9f, NAN}};
}

CloudGridOptions HalfMetre() {
  CloudGridOptions options;
  options.resolution_m = 0.5;
  return options;
}

TEST(CloudToHeightGrid, BinsPointsWithEachStatistic) {
  const auto cloud = MakeCloud(SamplePoints(), 6);
  for (CellStatistic statistic : {CellStatistic::kMean, CellStatistic::kMax, CellStatistic::kMin}) {
    CloudGridOptions options = HalfMetre();
    options.statistic = statistic;
    const HeightGridResult result = CloudToHeightGrid(cloud, options);
    ASSERT_TRUE(result.status.ok) << result.status.reason;
    EXPECT_EQ(result.grid.frame_id(), "odom");
    EXPECT_EQ(result.used, 5u);
    EXPECT_EQ(result.skipped, 1u);
    ASSERT_EQ(result.grid.size_x(), 2);
    ASSERT_EQ(result.grid.size_y(), 2);
    EXPECT_DOUBLE_EQ(result.grid.origin_x_m(), 0.0);
    const float expected = statistic == CellStatistic::kMean ? 2.0f : statistic == CellStatistic::kMax ? 3.0f : 1.0f;
    EXPECT_FLOAT_EQ(result.grid.height(0, 0), expected);
    EXPECT_FLOAT_EQ(result.grid.height(1, 0), 5.0f);
    EXPECT_FLOAT_EQ(result.grid.height(0, 1), -1.0f);
    EXPECT_TRUE(std::isnan(result.grid.height(1, 1)));
  }
}

// Points of a ceiling above the band are left out and counted; a cloud of nothing but them fails with
// the reason.
TEST(CloudToHeightGrid, PointsAboveTheBandAreSkippedAndCounted) {
  std::vector<Point> points = SamplePoints();
  points.push_back({0.1f, 0.1f, 9.0f});
  points.push_back({0.7f, 0.1f, 8.0f});
  CloudGridOptions options = HalfMetre();
  options.z_max_m = 6.0;
  const HeightGridResult result = CloudToHeightGrid(MakeCloud(points, 8), options);
  ASSERT_TRUE(result.status.ok) << result.status.reason;
  EXPECT_EQ(result.used, 5u);
  EXPECT_EQ(result.above_band, 2u);
  EXPECT_EQ(result.skipped, 3u);  // the NaN point and the two above
  EXPECT_FLOAT_EQ(result.grid.height(0, 0), 2.0f);
  EXPECT_FLOAT_EQ(result.grid.height(1, 0), 5.0f);
  options.z_max_m = -5.0;
  const HeightGridResult none = CloudToHeightGrid(MakeCloud(points, 8), options);
  EXPECT_FALSE(none.status.ok);
  EXPECT_NE(none.status.reason.find("above the band's top"), std::string::npos) << none.status.reason;
}

TEST(CloudToHeightGrid, ReadsOrganizedCloudsWithRowPadding) {
  auto points = SamplePoints();
  const auto flat = CloudToHeightGrid(MakeCloud(points, 6), HalfMetre());
  const auto organized = CloudToHeightGrid(MakeCloud(points, 3, 24), HalfMetre());  // 2 rows of 3, 24 bytes of padding
  ASSERT_TRUE(flat.status.ok && organized.status.ok) << organized.status.reason;
  EXPECT_EQ(flat.grid.heights_m().size(), organized.grid.heights_m().size());
  for (std::size_t k = 0; k < flat.grid.cell_count(); ++k) {
    const float a = flat.grid.heights_m()[k];
    const float b = organized.grid.heights_m()[k];
    EXPECT_TRUE((std::isnan(a) && std::isnan(b)) || a == b) << k;
  }
}

TEST(CloudToHeightGrid, ReadsFloat64AndAnyFieldOrder) {
  sensor_msgs::PointCloud2 cloud;
  cloud.fields = {Field("z", 0, 8), Field("rgb", 8, 7), Field("y", 12, 8), Field("x", 20, 8)};
  cloud.point_step = 28;
  cloud.width = 2;
  cloud.height = 1;
  cloud.row_step = 56;
  cloud.data.resize(56);
  const double values[2][3] = {{0.2, 0.3, 4.5}, {1.2, 0.3, -2.0}};  // x, y, z
  for (int i = 0; i < 2; ++i) {
    std::memcpy(cloud.data.data() + i * 28 + 20, &values[i][0], 8);
    std::memcpy(cloud.data.data() + i * 28 + 12, &values[i][1], 8);
    std::memcpy(cloud.data.data() + i * 28 + 0, &values[i][2], 8);
  }
  const auto result = CloudToHeightGrid(cloud, HalfMetre());
  ASSERT_TRUE(result.status.ok) << result.status.reason;
  EXPECT_EQ(result.grid.size_x(), 3);
  EXPECT_FLOAT_EQ(result.grid.height(0, 0), 4.5f);
  EXPECT_FLOAT_EQ(result.grid.height(2, 0), -2.0f);
}

TEST(CloudToHeightGrid, AgreesWithThePclConversionsRoute) {
  pcl::PointCloud<pcl::PointXYZ> pcl_cloud;
  for (const Point& p : SamplePoints()) pcl_cloud.push_back(pcl::PointXYZ(p.x, p.y, p.z));
  pcl_cloud.header.frame_id = "map";
  sensor_msgs::PointCloud2 message;
  pcl::toROSMsg(pcl_cloud, message);
  pcl::PCLPointCloud2 pcl2;
  pcl_conversions::toPCL(message, pcl2);
  const auto from_message = CloudToHeightGrid(message, HalfMetre());
  const auto from_pcl2 = CloudToHeightGrid(pcl2, HalfMetre());
  ASSERT_TRUE(from_message.status.ok) << from_message.status.reason;
  ASSERT_TRUE(from_pcl2.status.ok) << from_pcl2.status.reason;
  EXPECT_FLOAT_EQ(from_message.grid.height(0, 0), 2.0f);
  EXPECT_FLOAT_EQ(from_pcl2.grid.height(0, 0), 2.0f);
  EXPECT_EQ(from_message.used, from_pcl2.used);
}

TEST(LoadPcdHeightGrid, ReadsAPcdFile) {
  pcl::PointCloud<pcl::PointXYZ> pcl_cloud;
  for (const Point& p : SamplePoints()) pcl_cloud.push_back(pcl::PointXYZ(p.x, p.y, p.z));
  pcl_cloud.is_dense = false;
  const std::string path = (std::filesystem::temp_directory_path() / ("tsa_cloud_" + std::to_string(::getpid()) + ".pcd")).string();
  ASSERT_EQ(pcl::io::savePCDFileBinary(path, pcl_cloud), 0);
  const auto result = LoadPcdHeightGrid(path, HalfMetre());
  std::filesystem::remove(path);
  ASSERT_TRUE(result.status.ok) << result.status.reason;
  EXPECT_FLOAT_EQ(result.grid.height(1, 0), 5.0f);
  const auto missing = LoadPcdHeightGrid("/nonexistent/cloud.pcd", HalfMetre());
  EXPECT_FALSE(missing.status.ok);
  EXPECT_NE(missing.status.reason.find("cannot read"), std::string::npos);
}

// Each malformed cloud (doc/reliability.md, rows 89-107), with the words its reason must contain.
TEST(CloudToHeightGrid, RejectsMalformedCloudsWithAReason) {
  const auto good = MakeCloud(SamplePoints(), 6);
  struct Case {
    const char* name;
    sensor_msgs::PointCloud2 cloud;
    const char* reason_part;
  };
  std::vector<Case> cases;
  const auto with = [&](const char* name, const char* reason, auto&& edit) {
    sensor_msgs::PointCloud2 cloud = good;
    edit(cloud);
    cases.push_back({name, cloud, reason});
  };
  with("width 0xFFFFFFFF", "width*height*point_step", [](auto& c) { c.width = 0xFFFFFFFFu; });
  with("height 0xFFFFFFFF", "width*height*point_step", [](auto& c) { c.height = 0xFFFFFFFFu; });
  with("both 0xFFFFFFFF", "width*height*point_step", [](auto& c) {
    c.width = 0xFFFFFFFFu;
    c.height = 0xFFFFFFFFu;
  });
  with("row_step 0", "row_step 0 is smaller", [](auto& c) { c.row_step = 0; });
  with("row_step too small", "is smaller than width*point_step", [](auto& c) { c.row_step = 80; });
  with("row_step too large", "expected row_step*height", [](auto& c) { c.row_step = 112; });
  with("point_step smaller than the fields", "does not fit in point_step 8", [](auto& c) {
    c.point_step = 8;
    c.row_step = 48;
    c.data.resize(48);
  });
  with("point_step 0", "does not fit in point_step 0", [](auto& c) { c.point_step = 0; });
  with("truncated data", "exceeds the 95 data bytes", [](auto& c) { c.data.resize(95); });
  with("trailing data", "expected row_step*height", [](auto& c) { c.data.resize(97); });
  with("missing x", "no field 'x'", [](auto& c) { c.fields.erase(c.fields.begin()); });
  with("missing z", "no field 'z'", [](auto& c) { c.fields[2].name = "height"; });
  with("duplicate y", "field 'y' appears more than once", [](auto& c) { c.fields[3].name = "y"; });
  with("wrong datatype", "datatype 5 (INT32)", [](auto& c) { c.fields[1].datatype = 5; });
  with("unknown datatype", "datatype 42 (unknown)", [](auto& c) { c.fields[0].datatype = 42; });
  with("mixed datatypes", "share one datatype", [](auto& c) {
    c.fields[2].datatype = 8;
    c.fields[2].offset = 8;
  });
  with("count 2", "has count 2", [](auto& c) { c.fields[0].count = 2; });
  with("big-endian", "big-endian", [](auto& c) { c.is_bigendian = true; });
  with("empty", "the cloud is empty", [](auto& c) {
    c.width = 0;
    c.row_step = 0;
    c.data.clear();
  });
  with("zero height", "the cloud is empty", [](auto& c) { c.height = 0; });
  with("all NaN", "no finite point (all 6", [](auto& c) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (int i = 0; i < 6; ++i) std::memcpy(c.data.data() + i * 16 + 4 * (i % 3), &nan, 4);
  });
  with("all Inf", "no finite point", [](auto& c) {
    const float inf = std::numeric_limits<float>::infinity();
    for (int i = 0; i < 6; ++i) std::memcpy(c.data.data() + i * 16 + 8, &inf, 4);
  });
  with("far outlier", "more than max_cells", [](auto& c) {
    const float far = 1e7f;
    std::memcpy(c.data.data() + 16, &far, 4);
  });
  for (const Case& c : cases) {
    const HeightGridResult result = CloudToHeightGrid(c.cloud, HalfMetre());
    EXPECT_FALSE(result.status.ok) << c.name;
    EXPECT_NE(result.status.reason.find(c.reason_part), std::string::npos)
        << c.name << ": expected '" << c.reason_part << "' in: " << result.status.reason;
    EXPECT_TRUE(result.grid.empty()) << c.name;
  }
}

// x, y, z float64 at 0, 8, 16 (point_step 24), one point per entry.
sensor_msgs::PointCloud2 MakeCloud64(const std::vector<std::array<double, 3>>& points) {
  sensor_msgs::PointCloud2 cloud;
  cloud.header.frame_id = "map";
  cloud.fields = {Field("x", 0, 8), Field("y", 8, 8), Field("z", 16, 8)};
  cloud.point_step = 24;
  cloud.width = static_cast<std::uint32_t>(points.size());
  cloud.height = 1;
  cloud.row_step = cloud.width * cloud.point_step;
  cloud.data.resize(cloud.row_step);
  for (std::size_t i = 0; i < points.size(); ++i) std::memcpy(cloud.data.data() + 24 * i, points[i].data(), 24);
  return cloud;
}

// Found by fuzz/pointcloud2_wire and pointcloud2_fields: a finite height beyond float's range (or near
// it) threw std::invalid_argument out of the adapter (the accumulator's reference check), which would
// have taken the node down on one corrupt message. A far x overflowed AlignedGeometry's cell count
// (UB in the float-to-integer conversion). Each is now a failed status.
TEST(CloudToHeightGrid, ImplausibleCoordinatesFailWithAReason) {
  struct Case {
    const char* name;
    sensor_msgs::PointCloud2 cloud;
    const char* reason_part;
  };
  const Case cases[] = {
      {"float64 z beyond float", MakeCloud64({{0.1, 0.1, 1.971325373e+234}, {0.2, 0.2, 0.0}}), "point heights reach"},
      {"float64 z at -1e8", MakeCloud64({{0.1, 0.1, -1e8}}), "beyond +-10000000 m"},
      {"float32 z near FLT_MAX", MakeCloud({{0.1f, 0.1f, 9.171235e37f}, {0.2f, 0.2f, -9.171235e37f}}, 2), "point heights reach"},
      {"float64 x at 1e308", MakeCloud64({{1e308, 0.0, 0.0}, {-1e308, 0.0, 0.0}}), "more than max_cells"},
      {"float64 x beyond the cell count", MakeCloud64({{1.7e308, 0.0, 0.0}, {0.0, 0.0, 0.0}}), "more than max_cells"},
  };
  for (const Case& c : cases) {
    for (CellStatistic statistic : {CellStatistic::kMean, CellStatistic::kMax, CellStatistic::kMin}) {
      CloudGridOptions options;
      options.statistic = statistic;
      HeightGridResult result;
      ASSERT_NO_THROW(result = CloudToHeightGrid(c.cloud, options)) << c.name;
      EXPECT_FALSE(result.status.ok) << c.name;
      EXPECT_NE(result.status.reason.find(c.reason_part), std::string::npos)
          << c.name << ": expected '" << c.reason_part << "' in: " << result.status.reason;
    }
  }
  // Heights within the bound still bin: 9 km above the sea.
  const auto high = CloudToHeightGrid(MakeCloud64({{0.1, 0.1, 9000.25}, {0.2, 0.2, 9000.75}}), HalfMetre());
  ASSERT_TRUE(high.status.ok) << high.status.reason;
  EXPECT_FLOAT_EQ(high.grid.height(0, 0), 9000.5f);
}

// The AlignedGeometry overflow found through fuzz/octomap_binary, reached here through the options: a
// resolution that IsValid accepts but whose inverse overflows (the smallest denormal) must give a clean
// failure too, not an exception or UB.
TEST(CloudToHeightGrid, ATooFineResolutionFailsOnCellCount) {
  CloudGridOptions options;
  options.resolution_m = 5e-324;
  HeightGridResult result;
  ASSERT_NO_THROW(result = CloudToHeightGrid(MakeCloud(SamplePoints(), 6), options));
  EXPECT_FALSE(result.status.ok);
  EXPECT_NE(result.status.reason.find("more than max_cells"), std::string::npos) << result.status.reason;
}

// x, y, z of one type (float32 or float64) at offsets 0, 1, 2 values, point_step 3 values.
template <typename T>
sensor_msgs::PointCloud2 TypedCloud(const std::vector<std::array<double, 3>>& points) {
  const std::uint8_t datatype = sizeof(T) == 4 ? 7 : 8;
  sensor_msgs::PointCloud2 cloud;
  cloud.header.frame_id = "map";
  cloud.fields = {Field("x", 0, datatype), Field("y", sizeof(T), datatype), Field("z", 2 * sizeof(T), datatype)};
  cloud.point_step = 3 * sizeof(T);
  cloud.width = static_cast<std::uint32_t>(points.size());
  cloud.height = 1;
  cloud.row_step = cloud.width * cloud.point_step;
  cloud.data.resize(cloud.row_step);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const T xyz[3] = {static_cast<T>(points[i][0]), static_cast<T>(points[i][1]), static_cast<T>(points[i][2])};
    std::memcpy(cloud.data.data() + i * cloud.point_step, xyz, sizeof(xyz));
  }
  return cloud;
}

// What grid_map's cloud conversion or a 0.1 m voxel filter publishes: a lattice at exactly the
// resolution, its points on the cell boundaries up to rounding. Every cell gets one point, with the
// hole filling off, for float32 and float64 and lattices anywhere.
TEST(CloudToHeightGrid, ALatticeAtTheResolutionIsFullyKnown) {
  struct Case {
    double x0_m, y0_m;
    bool float64;
  };
  const Case cases[] = {{0.0, 0.0, false},    {12.3, -7.7, false},     {-7.7, 12.3, false},
                        {1000.0, 1000.0, false}, {0.0, 0.0, true},     {12.3, -7.7, true},
                        {1000.1, -999.9, true}, {1e5, 1e5 + 0.3, true}, {-123456.7, 54321.2, true}};
  CloudGridOptions options;
  options.fill_holes_max_cells = 0;
  for (const Case& c : cases) {
    std::vector<std::array<double, 3>> points;
    for (int j = 0; j < 80; ++j) {
      for (int i = 0; i < 120; ++i) points.push_back({c.x0_m + i * 0.1, c.y0_m + 0.1 * j, 0.01 * i});
    }
    const auto result = c.float64 ? CloudToHeightGrid(TypedCloud<double>(points), options)
                                  : CloudToHeightGrid(TypedCloud<float>(points), options);
    const std::string what = std::to_string(c.x0_m) + ", " + std::to_string(c.y0_m) + (c.float64 ? " float64" : " float32");
    ASSERT_TRUE(result.status.ok) << what << ": " << result.status.reason;
    EXPECT_EQ(result.grid.size_x(), 120) << what;
    EXPECT_EQ(result.grid.size_y(), 80) << what;
    EXPECT_DOUBLE_EQ(result.grid.KnownFraction(), 1.0) << what;
    EXPECT_EQ(result.used, points.size()) << what;
    // One point per cell: the cell keeps its point's height, so column ix holds 0.01 ix.
    EXPECT_NEAR(result.grid.height(37, 11), 0.37, 1e-6) << what;
    EXPECT_EQ(result.filled_cells, 0u);
  }
}

// The same lattice jittered by +-5 cm: about a third of the cells get no point. Hole filling brings the
// cells within the lattice's extent to >= 99 % known (the fringe of cells beyond it, which only the
// outermost points jitter into, stays sparse) and a 30 m path's samples to >= 95 % valid.
TEST(CloudToHeightGrid, AJitteredLatticeIsKnownAfterHoleFilling) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> jitter(-0.05, 0.05);
  std::vector<std::array<double, 3>> points;
  const auto height = [](double x, double y) { return 0.02 * x + 0.05 * std::sin(0.7 * y) + 0.01 * std::cos(3.0 * x); };
  for (int j = 0; j < 80; ++j) {
    for (int i = 0; i < 360; ++i) {
      const double x = 12.3 + 0.1 * i + jitter(rng);
      const double y = -7.7 + 0.1 * j + jitter(rng);
      points.push_back({x, y, height(x, y)});
    }
  }
  const auto cloud = TypedCloud<float>(points);
  CloudGridOptions unfilled;
  unfilled.fill_holes_max_cells = 0;
  const HeightGridResult raw = CloudToHeightGrid(cloud, unfilled);
  ASSERT_TRUE(raw.status.ok) << raw.status.reason;
  EXPECT_LT(raw.grid.KnownFraction(), 0.75);  // (3/4)^4 of the cells get none of their four points
  const HeightGridResult filled = CloudToHeightGrid(cloud, CloudGridOptions{});
  ASSERT_TRUE(filled.status.ok) << filled.status.reason;
  const auto known_within_lattice = [](const HeightGrid& grid) {
    std::size_t cells = 0;
    std::size_t known = 0;
    for (int iy = 0; iy < grid.size_y(); ++iy) {
      for (int ix = 0; ix < grid.size_x(); ++ix) {
        const double x = grid.CellCenterX(ix);
        const double y = grid.CellCenterY(iy);
        if (x < 12.3 || x > 12.3 + 35.9 || y < -7.7 || y > -7.7 + 7.9) continue;
        ++cells;
        if (std::isfinite(grid.height(ix, iy))) ++known;
      }
    }
    return static_cast<double>(known) / static_cast<double>(cells);
  };
  EXPECT_LT(known_within_lattice(raw.grid), 0.75);
  EXPECT_GE(known_within_lattice(filled.grid), 0.99);
  EXPECT_GE(filled.grid.KnownFraction(), 0.98);  // the whole grid, fringe included
  EXPECT_EQ(filled.filled_cells, filled.grid.FilledCount());
  EXPECT_EQ(static_cast<double>(filled.filled_cells),
            std::round((filled.grid.KnownFraction() - raw.grid.KnownFraction()) * filled.grid.cell_count()));
  // 30 m along the strip, with a gentle curve.
  std::vector<Eigen::Vector2d> path;
  for (double x = 13.5; x <= 46.0; x += 0.5) path.emplace_back(x, -3.7 + 0.8 * std::sin(x / 6.0));
  TrackExtractionOptions tracks;
  tracks.preview_length_m = 30.0;
  const TrackExtractionResult on_raw = ExtractTrackProfiles(raw.grid, path, tracks);
  const TrackExtractionResult on_filled = ExtractTrackProfiles(filled.grid, path, tracks);
  ASSERT_TRUE(on_filled.status.ok) << on_filled.status.reason;
  EXPECT_NEAR(on_filled.profiles.length_m(), 30.0, 0.06);
  EXPECT_GE(on_filled.valid_fraction, 0.95);
  EXPECT_GT(on_filled.hole_filled_samples, 0u);
  EXPECT_GE(on_filled.valid_fraction, on_raw.valid_fraction);
  // The heights stay close to the terrain: cell means of points spread over a cell, interpolated.
  double sum_squares = 0.0;
  std::size_t known = 0;
  for (std::size_t k = 0; k < on_filled.profiles.size(); ++k) {
    const double z = on_filled.profiles.z_left_m[k];
    if (!std::isfinite(z)) continue;
    const double e = z - height(on_filled.left_xy_m[k].x(), on_filled.left_xy_m[k].y());
    sum_squares += e * e;
    ++known;
  }
  EXPECT_LT(std::sqrt(sum_squares / known), 0.005);
}

TEST(CloudToHeightGrid, TheMeanStatesTheVarianceOfEachCellsMean) {
  // Cell (0, 0) holds z 1, 3, 2: mean 2, sample variance 1, variance of the mean 1/3. Cells of one
  // point state no variance.
  const auto cloud = MakeCloud(SamplePoints(), 6);
  const HeightGridResult mean = CloudToHeightGrid(cloud, HalfMetre());
  ASSERT_TRUE(mean.status.ok) << mean.status.reason;
  ASSERT_TRUE(mean.grid.has_variance());
  EXPECT_NEAR(mean.grid.variance_m2(0, 0), 1.0 / 3.0, 1e-6);
  EXPECT_TRUE(std::isnan(mean.grid.variance_m2(1, 0)));
  EXPECT_TRUE(std::isnan(mean.grid.variance_m2(0, 1)));
  CloudGridOptions options = HalfMetre();
  options.statistic = CellStatistic::kMax;
  EXPECT_FALSE(CloudToHeightGrid(cloud, options).grid.has_variance());
  options.statistic = CellStatistic::kMean;
  options.cell_variance = false;
  const HeightGridResult without = CloudToHeightGrid(cloud, options);
  EXPECT_FALSE(without.grid.has_variance());
  EXPECT_FLOAT_EQ(without.grid.height(0, 0), mean.grid.height(0, 0));
}

TEST(CloudToHeightGrid, RejectsInvalidOptions) {
  CloudGridOptions options;
  options.resolution_m = std::nan("");
  EXPECT_THROW(CloudToHeightGrid(MakeCloud(SamplePoints(), 6), options), std::invalid_argument);
  options.resolution_m = 0.1;
  options.max_cells = 0;
  std::string why;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_NE(why.find("max_cells"), std::string::npos);
  options = CloudGridOptions{};
  options.fill_holes_max_cells = -1;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_NE(why.find("fill_holes_max_cells must be in [0, 32] cells, got -1"), std::string::npos) << why;
  options.fill_holes_max_cells = 33;
  EXPECT_THROW(CloudToHeightGrid(MakeCloud(SamplePoints(), 6), options), std::invalid_argument);
}

}  // namespace
}  // namespace tsa
