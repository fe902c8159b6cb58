#include "terrain_speed_arbiter/adapters/grid_map_height_grid.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>

#include "terrain_speed_arbiter/adapters/frame_id.h"
#include "terrain_speed_arbiter/core/common/check.h"

namespace tsa {
namespace {

HeightGridResult Fail(const std::string& why) {
  HeightGridResult result;
  result.status = Status::Failure("GridMap: " + why);
  return result;
}

constexpr std::size_t kNoLayer = SIZE_MAX;

// Index of layer `name` in the map, kNoLayer when absent; a failure when it appears more than once.
Status FindLayer(const grid_map_msgs::GridMap& map, const std::string& name, std::size_t* index) {
  *index = kNoLayer;
  for (std::size_t i = 0; i < map.layers.size(); ++i) {
    if (map.layers[i] != name) continue;
    if (*index != kNoLayer) return Status::Failure("layer '" + name + "' appears more than once");
    *index = i;
  }
  return Status::Ok();
}

// Checks a layer's array against the geometry (rows along x, cols along y): grid_map's column-major
// layout, sizes, strides, offset and value count.
Status CheckLayer(const std_msgs::Float32MultiArray& array, const std::string& name, std::uint64_t rows,
                  std::uint64_t cols) {
  const auto& dims = array.layout.dim;
  if (dims.size() != 2) {
    return Status::Failure("layer '" + name + "' has " + std::to_string(dims.size()) + " dimensions, expected 2");
  }
  if (dims[0].label == "row_index") {
    return Status::Failure("layer '" + name + "' is row-major (dim[0] is 'row_index'); grid_map publishes column-major");
  }
  if (dims[0].label != "column_index" || dims[1].label != "row_index") {
    return Status::Failure("layer '" + name + "' has layout labels '" + dims[0].label + "', '" + dims[1].label +
                           "'; expected 'column_index', 'row_index'");
  }
  if (dims[0].size != cols || dims[1].size != rows) {
    return Status::Failure("layer '" + name + "' is " + std::to_string(dims[1].size) + " rows x " +
                           std::to_string(dims[0].size) + " columns but the geometry gives " + std::to_string(rows) +
                           " x " + std::to_string(cols));
  }
  if (dims[0].stride != rows * cols || dims[1].stride != rows) {
    return Status::Failure("layer '" + name + "' has strides " + std::to_string(dims[0].stride) + ", " +
                           std::to_string(dims[1].stride) + "; expected " + std::to_string(rows * cols) + ", " +
                           std::to_string(rows));
  }
  if (array.layout.data_offset != 0) {
    return Status::Failure("layer '" + name + "' has data_offset " + std::to_string(array.layout.data_offset) +
                           "; expected 0");
  }
  if (array.data.size() != rows * cols) {
    return Status::Failure("layer '" + name + "' has " + std::to_string(array.data.size()) + " values, expected " +
                           std::to_string(rows * cols));
  }
  return Status::Ok();
}

// "R rows x C columns" of a layer whose layout has two dimensions, else "D dimensions".
std::string LayerSize(const std_msgs::Float32MultiArray& array) {
  const auto& dims = array.layout.dim;
  if (dims.size() != 2) return std::to_string(dims.size()) + " dimensions";
  return std::to_string(dims[1].size) + " rows x " + std::to_string(dims[0].size) + " columns";
}

}  // namespace

bool GridMapOptions::IsValid(std::string* why) const {
  if (layer.empty()) return Invalid(why, "layer must name a layer, got an empty string");
  if (max_cells == 0) return Invalid(why, "max_cells must be >= 1");
  if (std::isnan(region_min_x_m) || std::isnan(region_max_x_m) || std::isnan(region_min_y_m) ||
      std::isnan(region_max_y_m) || !(region_min_x_m <= region_max_x_m) || !(region_min_y_m <= region_max_y_m)) {
    return Invalid(why, "the region must have min <= max on both axes, got x " + DescribeValue(region_min_x_m) + " .. " +
                            DescribeValue(region_max_x_m) + ", y " + DescribeValue(region_min_y_m) + " .. " +
                            DescribeValue(region_max_y_m) + " m");
  }
  if (region_border_cells < 0) return Invalid(why, "region_border_cells must be >= 0, got " + std::to_string(region_border_cells));
  if (variance_layer == layer) {
    return Invalid(why, "variance_layer must name another layer than layer '" + layer + "' (or be empty for none)");
  }
  if (fill_holes_max_cells < 0 || fill_holes_max_cells > kMaxFillHolesCells) {
    return Invalid(why, "fill_holes_max_cells must be in [0, " + std::to_string(kMaxFillHolesCells) + "] cells, got " +
                            std::to_string(fill_holes_max_cells));
  }
  return true;
}

HeightGridResult GridMapToHeightGrid(const grid_map_msgs::GridMap& map, const GridMapOptions& options) {
  RequireValid(options, "GridMapOptions");
  const auto& info = map.info;
  if (!(std::isfinite(info.resolution) && info.resolution > 0.0)) {
    return Fail("resolution must be finite and > 0, got " + DescribeValue(info.resolution));
  }
  if (!(std::isfinite(info.length_x) && info.length_x > 0.0 && std::isfinite(info.length_y) && info.length_y > 0.0)) {
    return Fail("length_x and length_y must be finite and > 0, got " + DescribeValue(info.length_x) + " x " +
                DescribeValue(info.length_y));
  }
  if (!std::isfinite(info.pose.position.x) || !std::isfinite(info.pose.position.y)) {
    return Fail("the map position is not finite");
  }
  // Sizes as grid_map computes them (GridMap::setGeometry rounds length / resolution).
  const double rows_d = std::round(info.length_x / info.resolution);
  const double cols_d = std::round(info.length_y / info.resolution);
  if (rows_d < 1.0 || cols_d < 1.0) {
    return Fail("the map is smaller than one cell (" + DescribeValue(info.length_x) + " x " +
                DescribeValue(info.length_y) + " m at " + DescribeValue(info.resolution) + " m)");
  }
  if (rows_d * cols_d > static_cast<double>(options.max_cells) || rows_d > INT_MAX || cols_d > INT_MAX) {
    return Fail(DescribeValue(rows_d) + " x " + DescribeValue(cols_d) + " cells, more than max_cells " +
                std::to_string(options.max_cells));
  }
  const std::uint64_t rows = static_cast<std::uint64_t>(rows_d);
  const std::uint64_t cols = static_cast<std::uint64_t>(cols_d);
  if (map.layers.size() != map.data.size()) {
    return Fail(std::to_string(map.layers.size()) + " layers but " + std::to_string(map.data.size()) + " data arrays");
  }
  std::size_t layer_index = kNoLayer;
  Status found = FindLayer(map, options.layer, &layer_index);
  if (!found.ok) return Fail(found.reason);
  if (layer_index == kNoLayer) {
    std::string names;
    for (const auto& name : map.layers) names += (names.empty() ? "" : ", ") + name;
    return Fail("no layer '" + options.layer + "' (layers: " + (names.empty() ? "none" : names) + ")");
  }
  const auto& array = map.data[layer_index];
  const Status layer_fits = CheckLayer(array, options.layer, rows, cols);
  if (!layer_fits.ok) return Fail(layer_fits.reason);
  std::size_t variance_index = kNoLayer;
  if (!options.variance_layer.empty()) {
    found = FindLayer(map, options.variance_layer, &variance_index);
    if (!found.ok) return Fail(found.reason);
  }
  const std_msgs::Float32MultiArray* variance_array = variance_index == kNoLayer ? nullptr : &map.data[variance_index];
  if (variance_array != nullptr) {
    const auto& dims = variance_array->layout.dim;
    if (dims.size() == 2 && (dims[0].size != cols || dims[1].size != rows)) {
      return Fail("variance layer '" + options.variance_layer + "' is " + LayerSize(*variance_array) + " but layer '" +
                  options.layer + "' is " + LayerSize(array) + ": the variances do not belong to the heights");
    }
    const Status variance_fits = CheckLayer(*variance_array, options.variance_layer, rows, cols);
    if (!variance_fits.ok) return Fail(variance_fits.reason);
  }
  if (map.outer_start_index >= rows || map.inner_start_index >= cols) {
    return Fail("start indices (" + std::to_string(map.outer_start_index) + ", " + std::to_string(map.inner_start_index) +
                ") out of range for " + std::to_string(rows) + " x " + std::to_string(cols) + " cells");
  }

  HeightGridResult result;
  const double r = info.resolution;
  const double origin_x = info.pose.position.x - 0.5 * rows * r;
  const double origin_y = info.pose.position.y - 0.5 * cols * r;
  // Grid cells ix in [ix0, ix1], iy in [iy0, iy1] overlap the region (computed in double: the region
  // may be infinite or far away).
  const double border = options.region_border_cells;
  const double ix0 = std::max(0.0, std::floor((options.region_min_x_m - origin_x) / r) - border);
  const double ix1 = std::min(rows_d - 1.0, std::floor((options.region_max_x_m - origin_x) / r) + border);
  const double iy0 = std::max(0.0, std::floor((options.region_min_y_m - origin_y) / r) - border);
  const double iy1 = std::min(cols_d - 1.0, std::floor((options.region_max_y_m - origin_y) / r) + border);
  const bool whole_map = ix0 == 0.0 && iy0 == 0.0 && ix1 == rows_d - 1.0 && iy1 == cols_d - 1.0;
  if (!(ix0 <= ix1 && iy0 <= iy1)) {
    result.outside_region = true;
    result.status = Status::Failure("GridMap: the region x " + DescribeValue(options.region_min_x_m) + " .. " +
                                    DescribeValue(options.region_max_x_m) + ", y " + DescribeValue(options.region_min_y_m) +
                                    " .. " + DescribeValue(options.region_max_y_m) + " m lies outside the map (x " +
                                    DescribeValue(origin_x) + " .. " + DescribeValue(origin_x + rows * r) + ", y " +
                                    DescribeValue(origin_y) + " .. " + DescribeValue(origin_y + cols * r) + " m)");
    return result;
  }
  const int x_begin = static_cast<int>(ix0), x_end = static_cast<int>(ix1) + 1;
  const int y_begin = static_cast<int>(iy0), y_end = static_cast<int>(iy1) + 1;
  // A hole inside the region is filled from known cells up to fill_holes_max_cells + 1 beyond it: the
  // conversion reads that much more, fills, then keeps the region.
  const int reach = options.fill_holes_max_cells > 0 ? options.fill_holes_max_cells + 1 : 0;
  const int wx_begin = std::max(0, x_begin - reach), wx_end = static_cast<int>(std::min<std::int64_t>(rows, std::int64_t{x_end} + reach));
  const int wy_begin = std::max(0, y_begin - reach), wy_end = static_cast<int>(std::min<std::int64_t>(cols, std::int64_t{y_end} + reach));
  HeightGrid window(NormalizeFrameId(info.header.frame_id), origin_x + wx_begin * r, origin_y + wy_begin * r, r,
                    wx_end - wx_begin, wy_end - wy_begin, options.max_cells);
  result.variance_layer_absent = !options.variance_layer.empty() && variance_array == nullptr;
  if (variance_array != nullptr) window.AddVarianceLayer();
  // Grid cell (ix, iy) is unwrapped cell (row, c) = (rows - 1 - ix, cols - 1 - iy) (rows grow toward
  // -x, columns toward -y), stored at buffer (row + outer, c + inner) mod (rows, cols): along ix the
  // buffer index steps down by one, wrapping from 0 to rows - 1.
  const std::uint64_t outer = map.outer_start_index;
  const std::uint64_t inner = map.inner_start_index;
  const std::size_t window_x = static_cast<std::size_t>(wx_end - wx_begin);
  float* heights = window.mutable_heights_m().data();
  float* stated = variance_array != nullptr ? window.mutable_variances_m2().data() : nullptr;
  const std::uint64_t first_k = (rows - 1 - static_cast<std::uint64_t>(wx_begin) + outer) % rows;
  std::size_t used = 0;
  std::size_t window_known = 0;  // in the whole window: no hole to fill when all are known
  std::size_t invalid_variances = 0;
  for (int iy = wy_begin; iy < wy_end; ++iy) {
    const std::uint64_t c = cols - 1 - static_cast<std::uint64_t>(iy);
    const std::size_t column_offset = static_cast<std::size_t>(((c + inner) % cols) * rows);
    const float* column = array.data.data() + column_offset;
    const float* variances = variance_array != nullptr ? variance_array->data.data() + column_offset : nullptr;
    float* out = heights + static_cast<std::size_t>(iy - wy_begin) * window_x;
    float* out_variance = stated != nullptr ? stated + static_cast<std::size_t>(iy - wy_begin) * window_x : nullptr;
    const bool row_in_region = iy >= y_begin && iy < y_end;
    std::uint64_t k = first_k;
    for (int ix = wx_begin; ix < wx_end; ++ix, k = k == 0 ? rows - 1 : k - 1) {
      const float value = column[k];
      if (!std::isfinite(value)) continue;
      const bool in_region = row_in_region && ix >= x_begin && ix < x_end;
      used += in_region ? 1 : 0;
      ++window_known;
      out[ix - wx_begin] = value;
      if (variances == nullptr) continue;
      const float variance = variances[k];
      if (std::isfinite(variance) && variance >= 0.0f) {
        out_variance[ix - wx_begin] = variance;
      } else if (in_region) {
        ++invalid_variances;
      }
    }
  }
  result.used = used;
  result.skipped = static_cast<std::size_t>(x_end - x_begin) * static_cast<std::size_t>(y_end - y_begin) - used;
  result.invalid_variances = invalid_variances;
  const std::size_t window_unknown = window.cell_count() - window_known;
  if (window_unknown > 0) FillHoles(&window, options.fill_holes_max_cells);
  const bool cropped = wx_begin != x_begin || wy_begin != y_begin || wx_end != x_end || wy_end != y_end;
  result.grid = cropped ? window.SubGrid(x_begin - wx_begin, y_begin - wy_begin, x_end - x_begin, y_end - y_begin)
                        : std::move(window);
  result.filled_cells = result.grid.FilledCount();
  if (!whole_map) {
    result.status = Status::Ok();
    return result;
  }
  if (result.used == 0) {
    result.status = Status::Failure("GridMap: layer '" + options.layer + "' has no finite cell");
    return result;
  }
  result.status = Status::Ok();
  return result;
}

}  // namespace tsa
