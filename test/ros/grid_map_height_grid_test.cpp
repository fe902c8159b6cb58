// GridMap -> HeightGrid: grid_map's geometry and circular buffer, and every malformed map rejected with a reason.
#include "terrain_speed_arbiter/adapters/grid_map_height_grid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <std_msgs/MultiArrayDimension.h>

namespace tsa {
namespace {

using Surface = std::function<double(double, double)>;

// A GridMap message written the way grid_map_ros' GridMapRosConverter::toMessage does: the cell at
// unwrapped index (r, c) has its centre at position + 0.5 * length - (0.5 + (r, c)) * resolution and is
// stored at buffer index ((r + outer_start) mod rows, (c + inner_start) mod cols), column-major.
grid_map_msgs::GridMap MakeGridMap(int rows, int cols, double resolution, double px, double py, int outer_start,
                                   int inner_start, const Surface& surface) {
  grid_map_msgs::GridMap map;
  map.info.header.frame_id = "/map";
  map.info.resolution = resolution;
  map.info.length_x = rows * resolution;
  map.info.length_y = cols * resolution;
  map.info.pose.position.x = px;
  map.info.pose.position.y = py;
  map.info.pose.position.z = 12.0;      // ignored, as grid_map does
  map.info.pose.orientation.z = 0.38;   // ignored too
  map.info.pose.orientation.w = 0.92;
  map.layers = {"variance", "elevation"};
  map.basic_layers = {"elevation"};
  map.outer_start_index = static_cast<std::uint16_t>(outer_start);
  map.inner_start_index = static_cast<std::uint16_t>(inner_start);
  for (std::size_t layer = 0; layer < map.layers.size(); ++layer) {
    std_msgs::Float32MultiArray array;
    array.layout.dim.resize(2);
    array.layout.dim[0].label = "column_index";
    array.layout.dim[0].size = static_cast<std::uint32_t>(cols);
    array.layout.dim[0].stride = static_cast<std::uint32_t>(rows * cols);
    array.layout.dim[1].label = "row_index";
    array.layout.dim[1].size = static_cast<std::uint32_t>(rows);
    array.layout.dim[1].stride = static_cast<std::uint32_t>(rows);
    array.data.assign(static_cast<std::size_t>(rows) * cols, 0.0f);
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < cols; ++c) {
        const double x = px + 0.5 * rows * resolution - (0.5 + r) * resolution;
        const double y = py + 0.5 * cols * resolution - (0.5 + c) * resolution;
        const int rb = (r + outer_start) % rows;
        const int cb = (c + inner_start) % cols;
        array.data[static_cast<std::size_t>(cb) * rows + rb] = layer == 1 ? static_cast<float>(surface(x, y)) : 99.0f;
      }
    }
    map.data.push_back(array);
  }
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
  const HeightGridResult result = GridMapToHeightGrid(map, GridMapOptions{});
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
  const auto result = GridMapToHeightGrid(map, options);
  ASSERT_TRUE(result.status.ok);
  EXPECT_FLOAT_EQ(result.grid.height(2, 2), 99.0f);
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

}  // namespace
}  // namespace tsa
