// A 2-D terrain height grid in one frame (doc/design.md, Data flow: every map producer becomes one),
// and the accumulator the producers use to bin points into cells.
//
// Geometry: cell (ix, iy) covers [origin_x + ix*res, origin_x + (ix+1)*res) x [origin_y + iy*res, ...),
// each boundary lowered by kCellBoundaryTolerance cells (CellCoordinate), and its centre is at
// origin + (ix + 0.5, iy + 0.5) * res. Heights are stored x-fastest (index iy * size_x + ix) as float,
// NaN = unknown; beside them an optional variance per cell and the cells filled by FillHoles
// (doc/terrain.md, Cell boundaries, Holes, Stated variance).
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

/// A coordinate less than this fraction of a cell below a cell boundary belongs to the cell above the
/// boundary. It covers the rounding of the coordinates of points that sit on the boundaries: float32
/// coordinates up to 8 km from the origin at 0.1 m cells, float64 everywhere. A power of two, so that
/// adding it is exact near the boundaries.
constexpr double kCellBoundaryTolerance = 1.0 / 256.0;

/// The continuous cell coordinate of x along one axis whose cell 0 starts at origin_m: cell k holds the
/// coordinates in [k, k + 1). Every binning (HeightAccumulator, AlignedGeometry, HeightGrid::CellAt)
/// computes it with this arithmetic, so a point lands in the same cell wherever it is binned.
inline double CellCoordinate(double x_m, double origin_m, double inv_resolution) {
  return (x_m - origin_m) * inv_resolution + kCellBoundaryTolerance;
}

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
  /// Stated variance of the highest known cell [m^2]; NaN when none is known, its variance is unknown
  /// or the grid has no variance layer.
  double max_variance_m2 = std::numeric_limits<double>::quiet_NaN();
  std::size_t known_cells = 0;    ///< cells in the footprint with a known height
  std::size_t unknown_cells = 0;  ///< cells in the footprint that are unknown or outside the grid
  std::size_t filled_cells = 0;   ///< of the known cells, those filled by FillHoles
  bool max_filled = false;        ///< the highest known cell is one filled by FillHoles
};

/// A bilinear sample of a HeightGrid (HeightGrid::SampleDetailed).
struct HeightSample {
  double height_m = std::numeric_limits<double>::quiet_NaN();  ///< [m], NaN = unknown
  /// Variance of the sample's height error as the grid states it [m^2]: sum over the corners used of
  /// (w_i / W)^2 var_i. NaN when the height is unknown, the grid has no variance layer or a corner used
  /// has an unknown variance (filled cells among them).
  double variance_m2 = std::numeric_limits<double>::quiet_NaN();
  double known_weight = 0.0;  ///< W: the bilinear weight of the known corners, in [0, 1]
  bool used_filled = false;   ///< a corner used (known, weight > 0) is a cell filled by FillHoles
  bool inside = false;        ///< the point lies in the grid (HeightGrid::CellAt)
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

  /// True when the grid carries a variance layer: the variance of each cell's height error as the map
  /// states it. Without one the map states no noise.
  bool has_variance() const { return !variances_m2_.empty(); }
  /// Stated variance of cell (ix, iy) [m^2]: NaN when unknown for that cell (its height may still be
  /// known) or when the grid has no variance layer. Indices must be in range (not checked).
  float variance_m2(int ix, int iy) const {
    return variances_m2_.empty() ? std::numeric_limits<float>::quiet_NaN() : variances_m2_[Index(ix, iy)];
  }
  /// Sets a cell's variance [m^2] (NaN = unknown), adding a layer of unknown variances first if needed.
  void set_variance_m2(int ix, int iy, float variance_m2);
  /// Adds a variance layer of unknown (NaN) variances when the grid has none.
  void AddVarianceLayer();
  /// Drops the variance layer: the grid then states no noise.
  void ClearVarianceLayer() { variances_m2_.clear(); }
  /// Empty without a variance layer, else dim size_x * size_y like heights_m(), NaN = unknown.
  const std::vector<float>& variances_m2() const { return variances_m2_; }
  std::vector<float>& mutable_variances_m2() { return variances_m2_; }

  /// True when cell (ix, iy)'s height was filled from its neighbours (FillHoles), not measured.
  bool filled(int ix, int iy) const { return !filled_.empty() && filled_[Index(ix, iy)] != 0; }
  /// Marks or unmarks a cell as filled (the flags are allocated on the first mark).
  void set_filled(int ix, int iy, bool filled);
  /// Empty when no cell was ever marked, else dim size_x * size_y, 1 = filled.
  const std::vector<std::uint8_t>& filled_flags() const { return filled_; }
  /// The flags for writing, dim size_x * size_y (allocated, all 0, on the first call).
  std::vector<std::uint8_t>& mutable_filled_flags() {
    if (filled_.empty()) filled_.assign(heights_m_.size(), 0);
    return filled_;
  }
  /// Number of cells marked as filled.
  std::size_t FilledCount() const;

  /// The cells [ix0, ix0 + size_x) x [iy0, iy0 + size_y) as a grid of their own (heights, variances
  /// and filled flags); throws std::invalid_argument when the window is empty or leaves the grid.
  HeightGrid SubGrid(int ix0, int iy0, int size_x, int size_y) const;

  /// x, y of the centre of cell (ix, iy) [m].
  double CellCenterX(int ix) const { return origin_x_m_ + (ix + 0.5) * resolution_m_; }
  double CellCenterY(int iy) const { return origin_y_m_ + (iy + 0.5) * resolution_m_; }
  /// The cell containing (x, y); false when the point is outside the grid or not finite.
  bool CellAt(double x_m, double y_m, int* ix, int* iy) const;

  /// Bilinear interpolation between cell centres at (x, y) [m], renormalised over the known corners:
  /// with W the bilinear weight of the corners whose height is known, the height is
  /// sum(w_i h_i) / W over them when W >= kMinKnownWeight, else unknown; it is also unknown outside the
  /// grid. One unknown cell therefore leaves unknown only the points around its centre where its own
  /// weight exceeds 1 - kMinKnownWeight, not every point whose stencil holds it. Within the outer
  /// half cell the edge cells are held constant (the value of a cell covers the whole cell).
  HeightSample SampleDetailed(double x_m, double y_m) const;
  /// SampleDetailed(x, y).height_m.
  double Sample(double x_m, double y_m) const { return SampleDetailed(x_m, y_m).height_m; }
  /// The least weight of known corners with which Sample gives a height (a majority of the stencil).
  static constexpr double kMinKnownWeight = 0.5;

  /// Largest footprint half size accepted by Footprint [m] (a wheel patch is well below it).
  static constexpr double kMaxFootprintHalfSize_m = 5.0;

  /// Lowest and highest known cell whose centre lies in the rectangle centred at (x, y) with the given
  /// yaw [rad] (length along the heading), half_length_m and half_width_m in [0, 5] [m] (else
  /// std::invalid_argument), with the highest cell's stated variance and the filled cells counted.
  /// A footprint containing no cell centre uses the cell containing (x, y); one 2^31 cells or more
  /// away from the grid is a single unknown cell.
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
  std::vector<float> variances_m2_;  // empty = the map states no variance
  std::vector<std::uint8_t> filled_;  // empty = no cell filled
};

/// Largest hole FillHoles accepts to fill [cells].
constexpr int kMaxFillHolesCells = 32;

/// Fills the small holes of a grid from their known neighbours, in one pass against the grid as it is
/// (a filled cell never feeds another): along each row, a run of at most max_cells unknown cells with
/// known cells at both ends is interpolated linearly between those two cells, and likewise along each
/// column; a cell that both its row and its column fill gets the mean of the two. Larger holes, and
/// runs that reach the edge of the grid, stay unknown. Filled cells are marked (HeightGrid::filled) and
/// their variance is unknown (NaN) when the grid has a variance layer: an interpolation's error is the
/// terrain's, not the sensor's. Returns the number of cells filled; max_cells = 0 fills none. Throws
/// std::invalid_argument unless 0 <= max_cells <= kMaxFillHolesCells.
std::size_t FillHoles(HeightGrid* grid, int max_cells);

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
/// with the arithmetic of HeightAccumulator (CellCoordinate): a bound within kCellBoundaryTolerance
/// cells below a multiple of the resolution starts its cell there, so a lattice of points at the
/// resolution gets one cell per point and no empty edge row or column. Bounds must be finite with min <= max, resolution > 0.
/// When the resolution is too fine for the bounds to count their cells in double, an axis gets a size
/// of 4e18 (more than any max_cells), so callers checking CellCount() refuse it.
GridGeometry AlignedGeometry(double min_x_m, double max_x_m, double min_y_m, double max_y_m, double resolution_m);

/// What HeightAccumulator::Finish states as each cell's variance (HeightGrid::variance_m2).
enum class CellVariance {
  kNone,    ///< no variance layer
  /// kMean only: the variance of the cell's mean, s^2 / n, with s^2 the sample variance of its n
  /// points' heights (n >= 2; one point: unknown). The spread holds the sensor's noise and also the
  /// terrain's own relief inside the cell (a plane of slope g adds g^2 r^2 / 12 to s^2 in a cell of side
  /// r with points spread uniformly), so on sloped or rough ground it overstates the noise.
  kSpread,
  /// Every point's height has the same error variance point_variance_m2 (a quantization): kMean
  /// states point_variance_m2 / n, kMax and kMin point_variance_m2.
  kPointVariance,
};

/// Bins (x, y, z) points into the cells of a grid and reduces each cell with a CellStatistic.
/// Built once for a geometry; Add is inline and does not allocate (the hot loop of every adapter).
class HeightAccumulator {
 public:
  /// Throws std::invalid_argument on a bad geometry, more than max_cells cells, a non-finite
  /// z_reference_m, kSpread with another statistic than kMean, or a point_variance_m2 that is not
  /// finite and >= 0 with kPointVariance. Cells hold float sums of z - z_reference_m (8-byte cells keep
  /// the hot loop in cache; with kSpread, 16-byte cells of double sums and squares and the counts
  /// apart); a reference near the points' heights [m] keeps them exact to well below a
  /// millimetre even for map frames at an altitude of kilometres.
  HeightAccumulator(const GridGeometry& geometry, CellStatistic statistic,
                    std::size_t max_cells = HeightGrid::kDefaultMaxCells, double z_reference_m = 0.0,
                    CellVariance variance = CellVariance::kNone, double point_variance_m2 = 0.0);

  CellStatistic statistic() const { return statistic_; }
  CellVariance variance() const { return variance_; }

  /// Adds one point [m]; points outside the grid are counted in outside_count() and ignored.
  /// The caller skips non-finite points.
  template <CellStatistic kStatistic>
  void AddAs(double x_m, double y_m, float z_m) {
    // In range the index is non-negative, so truncation is floor (and cheaper than a libm call).
    const double fx = CellCoordinate(x_m, origin_x_m_, inv_resolution_);
    const double fy = CellCoordinate(y_m, origin_y_m_, inv_resolution_);
    if (!(fx >= 0.0 && fx < size_x_d_ && fy >= 0.0 && fy < size_y_d_)) {
      ++outside_count_;
      return;
    }
    const std::size_t index = static_cast<std::size_t>(fy) * size_x_ + static_cast<std::size_t>(fx);
    const float dz = z_m - z_reference_f_;
    if (kStatistic == CellStatistic::kMean && spread_) {
      // Double sums: the spread of a few millimetres stays exact beside heights metres from the
      // reference. Few operations wait on the cell's (often cache-missing) load, so that many points
      // stay in flight.
      SpreadCell& cell = spread_cells_[index];
      const double d = dz;
      cell.sum += d;
      cell.sum_squares += d * d;
      ++spread_counts_[index];
      return;
    }
    Cell& cell = cells_[index];
    // Cells start at 0 (mean), -inf (max) or +inf (min), so the update has no branch to mispredict.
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
  /// The grid: each cell's statistic, NaN where no point fell, and a variance layer unless kNone.
  HeightGrid Finish(std::string frame_id) const;

 private:
  struct Cell {
    float value = 0.0f;      // of z - z_reference: sum for kMean, extreme for kMax/kMin (set by the constructor)
    std::uint32_t count = 0;
  };
  struct SpreadCell {        // kSpread: sums of z - z_reference and of its square; counts apart
    double sum = 0.0;
    double sum_squares = 0.0;
  };
  GridGeometry geometry_;
  CellStatistic statistic_;
  CellVariance variance_;
  double point_variance_m2_;
  bool spread_;
  double origin_x_m_;
  double origin_y_m_;
  double inv_resolution_;
  double size_x_d_;
  double size_y_d_;
  float z_reference_f_;
  std::size_t size_x_;
  std::size_t max_cells_;
  std::size_t outside_count_ = 0;
  std::vector<Cell> cells_;              // empty with kSpread
  std::vector<SpreadCell> spread_cells_;  // kSpread only
  std::vector<std::uint32_t> spread_counts_;  // kSpread only: points per cell
};

}  // namespace tsa
