// octomap_msgs/Octomap (octomap_server) and .bt/.ot files to a HeightGrid, through liboctomap.
//
// liboctomap's readers trust their input: they recurse without a depth limit and read past the end of
// a truncated stream. Every stream is therefore walked here first, iteratively, with the tree depth
// (16), the node count (max_nodes) and the exact byte count checked; only a stream that passes is
// handed to liboctomap, so a malformed map fails cleanly and the tree's size is bounded.
//
// The height of a column is the top of its highest occupied voxel whose centre lies in the z band
// [z_min_m, z_max_m] (the band keeps canopies and ceilings out). Columns are the octree's voxel columns;
// with a coarser output resolution each cell reduces the column tops inside it with a CellStatistic
// (a column centre on a cell boundary belongs to the cell above it, as in every binning:
// CellCoordinate). The grid is aligned on multiples of the resolution; small holes are then filled
// (FillHoles) and each cell states its quantization variance.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>

#include <octomap_msgs/Octomap.h>

#include "terrain_speed_arbiter/adapters/height_grid_result.h"
#include "terrain_speed_arbiter/core/terrain/height_grid.h"

namespace tsa {

/// Voxel sizes the adapters accept [m]. liboctomap keeps voxel centres in float (65536 voxels per axis):
/// far above the upper bound they overflow to infinity; below the lower bound the grid arithmetic
/// (1 / resolution over the map's extent) leaves double's range. Real octrees use 0.02 .. 1 m.
constexpr double kMinOctreeResolution_m = 1e-4;
constexpr double kMaxOctreeResolution_m = 1e4;

/// Options of the OctoMap adapters.
struct OctomapGridOptions {
  double resolution_m = 0.0;  ///< output cell side [m]: 0 = the octree's, else finite >= the octree's
  double z_min_m = -std::numeric_limits<double>::infinity();  ///< lower end of the z band [m], < z_max_m
  double z_max_m = std::numeric_limits<double>::infinity();   ///< upper end of the z band [m]
  CellStatistic statistic = CellStatistic::kMean;  ///< reduces column tops when the cell is coarser
  std::size_t max_nodes = std::size_t{1} << 23;      ///< refuse trees with more nodes (8.4 M, ~200 MB), >= 1
  std::size_t max_cells = kDefaultAdapterMaxCells;   ///< refuse grids needing more cells, >= 1
  /// State each cell's variance: the voxel quantization of a column top, r^2 / 12 for the octree's
  /// voxel side r (CellVariance::kPointVariance), divided by the number of column tops a coarser cell
  /// averages with the mean statistic.
  bool cell_variance = true;
  /// Holes of up to this many cells along a row or a column are filled from their neighbours
  /// (FillHoles), in [0, kMaxFillHolesCells]; 0 = off.
  int fill_holes_max_cells = 2;

  bool IsValid(std::string* why) const;
};

/// Converts an Octomap message, binary or full. Checks resolution (finite, in [kMinOctreeResolution_m,
/// kMaxOctreeResolution_m]), id (OcTree, ColorOcTree or OcTreeStamped), non-empty data and the stream's
/// structure before liboctomap reads it. Throws std::invalid_argument on invalid options only. `used` counts the occupied voxels in the
/// band, `skipped` the occupied voxels outside it.
HeightGridResult OctomapToHeightGrid(const octomap_msgs::Octomap& map, const OctomapGridOptions& options);

/// Loads a .bt (binary) or .ot (full) OctoMap file, with the same checks plus its header's node count.
/// `frame_id` is given to the grid (files carry none).
HeightGridResult LoadOctomapFile(const std::string& path, const OctomapGridOptions& options,
                                 const std::string& frame_id = "map");

/// Walks a serialized octree without building it: `binary` = the two-bits-per-child stream of
/// writeBinaryData, else the full stream of writeData with `payload_bytes` per node (4 for OcTree and
/// OcTreeStamped, 7 for ColorOcTree). Ok when the bytes are exactly one tree of depth <= 16 with at
/// most max_nodes nodes (its node count in *node_count), else the reason.
Status ValidateOctreeStream(const std::uint8_t* data, std::size_t size, bool binary, std::size_t payload_bytes,
                            std::size_t max_nodes, std::size_t* node_count);

}  // namespace tsa
