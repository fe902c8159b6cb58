// grid_map_msgs/GridMap (elevation_mapping, grid_map) to a HeightGrid.
//
// grid_map's conventions, followed here: each layer is a column-major Float32MultiArray with
// layout.dim[0] = "column_index" (size = columns, stride = rows * columns) and dim[1] = "row_index"
// (size = rows, stride = rows); rows = round(length_x / resolution) run along x, columns along y. The
// buffer is circular: stored cell (r, c) is unwrapped cell ((r - outer_start_index) mod rows,
// (c - inner_start_index) mod columns). Unwrapped (0, 0) is the cell at the +x,+y corner; the row index
// grows toward -x, the column index toward -y. info.pose.position is the centre of the map; the
// orientation and z are ignored, as grid_map does. NaN (and Inf) values are unknown cells.
#pragma once

#include <cstddef>
#include <string>

#include <grid_map_msgs/GridMap.h>

#include "terrain_speed_arbiter/adapters/height_grid_result.h"

namespace tsa {

/// Options of GridMapToHeightGrid.
struct GridMapOptions {
  std::string layer = "elevation";                  ///< layer holding the heights [m], non-empty
  std::size_t max_cells = kDefaultAdapterMaxCells;  ///< refuse larger maps, >= 1

  bool IsValid(std::string* why) const;
};

/// Converts one layer of a GridMap message. Throws std::invalid_argument on invalid options only;
/// row-major data, layer/data count mismatch, size mismatch and out-of-range start indices are failed
/// statuses with the reason. `used` counts the finite cells, `skipped` the others.
HeightGridResult GridMapToHeightGrid(const grid_map_msgs::GridMap& map, const GridMapOptions& options);

}  // namespace tsa
