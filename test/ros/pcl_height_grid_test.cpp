// PointCloud2 -> HeightGrid: binning, layouts, and every malformed message class rejected with a reason.
#include "terrain_speed_arbiter/adapters/pcl_height_grid.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl_conversions/pcl_conversions.h>
#include <sensor_msgs/PointField.h>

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

TEST(CloudToHeightGrid, RejectsInvalidOptions) {
  CloudGridOptions options;
  options.resolution_m = std::nan("");
  EXPECT_THROW(CloudToHeightGrid(MakeCloud(SamplePoints(), 6), options), std::invalid_argument);
  options.resolution_m = 0.1;
  options.max_cells = 0;
  std::string why;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_NE(why.find("max_cells"), std::string::npos);
}

}  // namespace
}  // namespace tsa
