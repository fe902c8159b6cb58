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
#include <limits>
#include <string>

#include <grid_map_msgs/GridMap.h>

#include "terrain_speed_arbiter/adapters/height_grid_result.h"

namespace tsa {

/// Options of GridMapToHeightGrid.
struct GridMapOptions {
  std::string layer = "elevation";                  ///< layer holding the heights [m], non-empty
  std::size_t max_cells = kDefaultAdapterMaxCells;  ///< refuse larger maps, >= 1
  /// Region of interest in the map frame [m] (min <= max, or infinite for the whole map): only the
  /// cells overlapping it, plus region_border_cells around them, are converted. The node passes the
  /// preview corridor (TrackCorridorBounds) so a 200 m map costs what its 30 m preview needs.
  double region_min_x_m = -std::numeric_limits<double>::infinity();
  double region_max_x_m = std::numeric_limits<double>::infinity();
  double region_min_y_m = -std::numeric_limits<double>::infinity();
  double region_max_y_m = std::numeric_limits<double>::infinity();
  int region_border_cells = 2;  ///< cells added around the region (bilinear neighbours), >= 0
  /// Layer holding each cell's height variance [m^2] (elevation_mapping publishes "variance"); empty =
  /// none, else a name other than `layer`. A map without it is converted without variances
  /// (HeightGridResult::variance_layer_absent); one of another size than `layer` is refused.
  std::string variance_layer = "variance";
  /// Holes of up to this many cells along a row or a column are filled from their neighbours
  /// (FillHoles), in [0, kMaxFillHolesCells]; 0 = off. With a region, the cells beyond it that a fill
  /// inside it reads are read too, so the region's cells are those of the whole conversion.
  int fill_holes_max_cells = 2;

  bool IsValid(std::string* why) const;
};

/// Converts one layer of a GridMap message, with the variance layer when the map has it. Throws
/// std::invalid_argument on invalid options only; row-major data, layer/data count mismatch, size
/// mismatch (of either layer) and out-of-range start indices are failed statuses with the reason.
/// `used` counts the finite cells, `skipped` the others (of the region). A negative, NaN or infinite
/// variance makes that cell's variance unknown, not its height (counted in `invalid_variances`).
/// The whole message is validated whatever the region. With a region, the grid covers the cells of the
/// map inside it (same cell boundaries and heights as the whole conversion); a region that misses the
/// map is a failure with `outside_region` set, and a region of unknown cells only is not a failure
/// (the rest of the map may be known: the track extraction reports the unknown preview).
HeightGridResult GridMapToHeightGrid(const grid_map_msgs::GridMap& map, const GridMapOptions& options);

}  // namespace tsa
