// The result every map adapter returns (run-time outcomes in a result struct whose status starts as
// failure). The ROS node calls an adapter per message and checks status.
#pragma once

#include <cstddef>

#include "terrain_speed_arbiter/core/common/status.h"
#include "terrain_speed_arbiter/core/terrain/height_grid.h"

namespace tsa {

/// Upper bound on the cells an adapter builds by default (16 M cells: 410 m x 410 m at 0.1 m).
constexpr std::size_t kDefaultAdapterMaxCells = std::size_t{1} << 24;

/// A height grid made from a map message or file.
struct HeightGridResult {
  Status status;       ///< failure with the reason on any malformed or unusable input
  HeightGrid grid;     ///< valid only when status.ok; frame id without a leading '/'
  std::size_t used = 0;     ///< inputs that went into the grid: points, cells or occupied voxels
  std::size_t skipped = 0;  ///< inputs left out: non-finite points/cells, points and voxels outside the z band
  std::size_t above_band = 0;  ///< of those, points or occupied voxels above the band's top (ceilings, canopies)
  bool outside_region = false;  ///< failed because the requested region of interest misses the map
  std::size_t filled_cells = 0;  ///< unknown cells filled across small holes (FillHoles; HeightGrid::filled)
  /// GridMap: the configured variance layer is not in the map, so the grid states no variance. Not an
  /// error: only some producers publish one (elevation_mapping does).
  bool variance_layer_absent = false;
  /// GridMap: known cells whose stated variance was negative, NaN or infinite; their variance is
  /// unknown, their height is kept.
  std::size_t invalid_variances = 0;
};

}  // namespace tsa
