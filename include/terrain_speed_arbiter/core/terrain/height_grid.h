// A 2-D terrain height grid in one frame (doc/design.md, Data flow: every map producer becomes one),
// and the accumulator the producers use to bin points into cells.
//
// Geometry: cell (ix, iy) covers [origin_x + ix*res, origin_x + (ix+1)*res) x [origin_y + iy*res, ...),
// its centre is at origin + (ix + 0.5, iy + 0.5) * res. Heights are stored x-fastest
// (index iy * size_x + ix) as float, NaN = unknown.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace tsa {

/// How a cell's height is made from the points that fall into it.
enum class CellStatistic {
  kMean,  ///< mean of the heights (unbiased on a smooth surface with symmetric noise); the default
  kMax,   ///< highest point (conservative for obstacles, biased up by the noise)
  kMin,   ///< lowest point
};

/// Parses "mean", "max" or "min"; throws std::invalid_argument naming the expected values otherwise.
CellStatistic ParseCellStatistic(const std::string& name);
/// "mean", "max" or "min".
const char* CellStatisticName(CellStatistic statistic);

/// Heights over a wheel footprint (HeightGrid::Footprint).
struct FootprintHeights {
  double min_m = std::numeric_limits<double>::quiet_NaN();  ///< lowest known cell [m], NaN when none known
  double max_m = std::numeric_limits<double>::quiet_NaN();  ///< highest known cell [m], NaN when none known
  std::size_t known_cells = 0;    ///< cells in the footprint with a known height
  std::size_t unknown_cells = 0;  ///< cells in the footprint that are unknown or outside the grid
};

/// A regular grid of terrain heights in one frame. A default-constructed grid is empty (0 x 0).
class HeightGrid {
 public:
  HeightGrid() = default;
  /// A grid of size_x * size_y unknown cells. Throws std::invalid_argument on a non-finite origin,
  /// a resolution that is not finite and > 0, a zero size, or more than `max_cells` cells.
  HeightGrid(std::string frame_id, double origin_x_m, double origin_y_m, double resolution_m, int size_x,
             int size_y, std::size_t max_cells = kDefaultMaxCells);

  /// Upper bound on the cell count accepted by default (64 M cells = 256 MB of heights).
  static constexpr std::size_t kDefaultMaxCells = std::size_t{1} << 26;

  const std::string& frame_id() const { return frame_id_; }
  void set_frame_id(std::string frame_id) { frame_id_ = std::move(frame_id); }
  double origin_x_m() const { return origin_x_m_; }  ///< x of the min corner of cell (0, 0) [m]
  double origin_y_m() const { return origin_y_m_; }  ///< y of the min corner of cell (0, 0) [m]
  double resolution_m() const { return resolution_m_; }  ///< side of a square cell [m]
  int size_x() const { return size_x_; }  ///< cells along x
  int size_y() const { return size_y_; }  ///< cells along y
  std::size_t cell_count() const { return heights_m_.size(); }
  bool empty() const { return heights_m_.empty(); }

  /// Height of cell (ix, iy) [m], NaN = unknown. Indices must be in range (not checked).
  float height(int ix, int iy) const { return heights_m_[Index(ix, iy)]; }
  void set_height(int ix, int iy, float height_m) { heights_m_[Index(ix, iy)] = height_m; }
  /// dim size_x * size_y, x-fastest: element iy * size_x + ix.
  const std::vector<float>& heights_m() const { return heights_m_; }
  std::vector<float>& mutable_heights_m() { return heights_m_; }

  /// x, y of the centre of cell (ix, iy) [m].
  double CellCenterX(int ix) const { return origin_x_m_ + (ix + 0.5) * resolution_m_; }
  double CellCenterY(int iy) const { return origin_y_m_ + (iy + 0.5) * resolution_m_; }
  /// The cell containing (x, y); false when the point is outside the grid or not finite.
  bool CellAt(double x_m, double y_m, int* ix, int* iy) const;

  /// Bilinear interpolation between cell centres at (x, y) [m]. NaN (unknown) when the point lies
  /// outside the grid or any cell with a non-zero weight is unknown. Within the outer half cell the
  /// edge cells are held constant (the value of a cell covers the whole cell).
  double Sample(double x_m, double y_m) const;

  /// Largest footprint half size accepted by Footprint [m] (a wheel patch is well below it).
  static constexpr double kMaxFootprintHalfSize_m = 5.0;

  /// Lowest and highest known cell whose centre lies in the rectangle centred at (x, y) with the given
  /// yaw [rad] (length along the heading), half_length_m and half_width_m in [0, 5] [m] (else
  /// std::invalid_argument). A footprint containing no cell centre uses the cell containing (x, y);
  /// one 2^31 cells or more away from the grid is a single unknown cell.
  FootprintHeights Footprint(double x_m, double y_m, double yaw_rad, double half_length_m,
                             double half_width_m) const;

  /// Fraction of cells with a known height, in [0, 1]; 0 when empty.
  double KnownFraction() const;

 private:
  std::size_t Index(int ix, int iy) const {
    return static_cast<std::size_t>(iy) * static_cast<std::size_t>(size_x_) + static_cast<std::size_t>(ix);
  }

  std::string frame_id_;
  double origin_x_m_ = 0.0;
  double origin_y_m_ = 0.0;
  double resolution_m_ = 0.0;
  int size_x_ = 0;
  int size_y_ = 0;
  std::vector<float> heights_m_;
};

/// Geometry of a grid aligned on multiples of the resolution that covers [min_x, max_x] x [min_y, max_y]
/// (so grids made from different producers at the same resolution share their cell boundaries).
struct GridGeometry {
  double origin_x_m = 0.0;     ///< min corner of cell (0, 0) [m]
  double origin_y_m = 0.0;     ///< [m]
  double resolution_m = 0.0;   ///< [m]
  std::int64_t size_x = 0;     ///< cells along x
  std::int64_t size_y = 0;     ///< cells along y
  /// size_x * size_y, computed without overflow for any finite bounds.
  double CellCount() const { return static_cast<double>(size_x) * static_cast<double>(size_y); }
};

/// The aligned geometry covering the bounds; every point inside the bounds maps to a cell in range
/// with the arithmetic of HeightAccumulator. Bounds must be finite with min <= max, resolution > 0.
/// When the resolution is too fine for the bounds to count their cells in double, an axis gets a size
/// of 4e18 (more than any max_cells), so callers checking CellCount() refuse it.
GridGeometry AlignedGeometry(double min_x_m, double max_x_m, double min_y_m, double max_y_m, double resolution_m);

/// Bins (x, y, z) points into the cells of a grid and reduces each cell with a CellStatistic.
/// Built once for a geometry; Add is inline and does not allocate (the hot loop of every adapter).
class HeightAccumulator {
 public:
  /// Throws std::invalid_argument on a bad geometry, more than max_cells cells or a non-finite
  /// z_reference_m. Cells hold float sums of z - z_reference_m (8-byte cells keep the hot loop in cache);
  /// a reference near the points' heights [m] keeps them exact to well below a millimetre even for
  /// map frames at an altitude of kilometres.
  HeightAccumulator(const GridGeometry& geometry, CellStatistic statistic,
                    std::size_t max_cells = HeightGrid::kDefaultMaxCells, double z_reference_m = 0.0);

  CellStatistic statistic() const { return statistic_; }

  /// Adds one point [m]; points outside the grid are counted in outside_count() and ignored.
  /// The caller skips non-finite points.
  template <CellStatistic kStatistic>
  void AddAs(double x_m, double y_m, float z_m) {
    // In range the index is non-negative, so truncation is floor (and cheaper than a libm call).
    const double fx = (x_m - origin_x_m_) * inv_resolution_;
    const double fy = (y_m - origin_y_m_) * inv_resolution_;
    if (!(fx >= 0.0 && fx < size_x_d_ && fy >= 0.0 && fy < size_y_d_)) {
      ++outside_count_;
      return;
    }
    Cell& cell = cells_[static_cast<std::size_t>(fy) * size_x_ + static_cast<std::size_t>(fx)];
    // Cells start at 0 (mean), -inf (max) or +inf (min), so the update has no branch to mispredict.
    const float dz = z_m - z_reference_f_;
    if (kStatistic == CellStatistic::kMean) {
      cell.value += dz;
    } else if (kStatistic == CellStatistic::kMax) {
      cell.value = std::max(cell.value, dz);
    } else {
      cell.value = std::min(cell.value, dz);
    }
    ++cell.count;
  }
  /// Adds one point with the accumulator's own statistic (a switch per call; adapters that loop over
  /// millions of points call AddAs with the statistic fixed outside the loop).
  void Add(double x_m, double y_m, float z_m);

  std::size_t outside_count() const { return outside_count_; }
  /// The grid: each cell's statistic, NaN where no point fell.
  HeightGrid Finish(std::string frame_id) const;

 private:
  struct Cell {
    float value = 0.0f;      // of z - z_reference: sum for kMean, extreme for kMax/kMin (set by the constructor)
    std::uint32_t count = 0;
  };
  GridGeometry geometry_;
  CellStatistic statistic_;
  double origin_x_m_;
  double origin_y_m_;
  double inv_resolution_;
  double size_x_d_;
  double size_y_d_;
  float z_reference_f_;
  std::size_t size_x_;
  std::size_t max_cells_;
  std::size_t outside_count_ = 0;
  std::vector<Cell> cells_;
};

}  // namespace tsa
