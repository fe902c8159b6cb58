// sensor_msgs/PointCloud2 (and PCL's PCLPointCloud2, and .pcd files) to a HeightGrid.
//
// The raw point buffer is read directly (x, y, z found by name, FLOAT32 or FLOAT64), after every size
// has been checked in 64-bit arithmetic: a malformed message is rejected with a reason, never read
// out of bounds. Organized (height > 1, row_step with padding) and unorganized clouds are accepted;
// NaN/Inf points are skipped. The grid is aligned on multiples of the resolution and covers the
// finite points; a point on a cell boundary (up to rounding) belongs to the cell above it
// (CellCoordinate), so a lattice of points at the resolution fills every cell once. Then small holes
// are filled (FillHoles) and, with the mean statistic, each cell states the variance of its mean.
#pragma once

#include <cstddef>
#include <limits>
#include <string>

#include <pcl/PCLPointCloud2.h>
#include <sensor_msgs/PointCloud2.h>

#include "terrain_speed_arbiter/adapters/height_grid_result.h"
#include "terrain_speed_arbiter/core/terrain/height_grid.h"

namespace tsa {

/// Options of the point-cloud adapters.
struct CloudGridOptions {
  double resolution_m = 0.1;                        ///< cell side [m], finite > 0
  CellStatistic statistic = CellStatistic::kMean;   ///< cell height from its points
  std::size_t max_cells = kDefaultAdapterMaxCells;  ///< refuse clouds whose extent needs more cells, >= 1
  /// Points above this height are left out and counted in HeightGridResult::above_band: ceilings, canopies
  /// and overhangs are not the ground [m], not NaN.
  double z_max_m = std::numeric_limits<double>::infinity();
  /// With the mean statistic, state each cell's variance of the mean, s^2 / n from the spread of its n
  /// points (CellVariance::kSpread; one point: unknown). The other statistics state none.
  bool cell_variance = true;
  /// Holes of up to this many cells along a row or a column are filled from their neighbours after
  /// binning (FillHoles), in [0, kMaxFillHolesCells]; 0 = off.
  int fill_holes_max_cells = 2;

  bool IsValid(std::string* why) const;
};

/// Largest |z| of a point the cloud adapters accept [m]: 1e7 m holds every map frame up to ECEF. Cells
/// are float; a finite double z beyond float's range would become an infinite height.
constexpr double kMaxCloudAbsHeight_m = 1e7;

/// Bins a PointCloud2 into a height grid. Throws std::invalid_argument on invalid options only.
/// `used` counts the finite points binned, `skipped` the NaN/Inf ones and those above z_max_m
/// (`above_band` those alone). A finite point with |z| above
/// kMaxCloudAbsHeight_m fails the whole cloud (a corrupt message is not used in part).
HeightGridResult CloudToHeightGrid(const sensor_msgs::PointCloud2& cloud, const CloudGridOptions& options);

/// The same for PCL's PCLPointCloud2 (what pcl::io and pcl_conversions::toPCL produce).
HeightGridResult CloudToHeightGrid(const pcl::PCLPointCloud2& cloud, const CloudGridOptions& options);

/// Loads a .pcd file (pcl::io) and bins it; a file that cannot be read is a failed status.
HeightGridResult LoadPcdHeightGrid(const std::string& path, const CloudGridOptions& options);

}  // namespace tsa
