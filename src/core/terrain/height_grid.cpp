#include "terrain_speed_arbiter/core/terrain/height_grid.h"

#include <algorithm>
#include <climits>
#include <cstring>
#include <stdexcept>

#include "terrain_speed_arbiter/core/common/check.h"

namespace tsa {
namespace {

void RequireGridSize(double size_x, double size_y, std::size_t max_cells, const std::string& what) {
  Require(size_x >= 1.0 && size_x <= static_cast<double>(INT_MAX), what + " size_x",
          "1 .. " + std::to_string(INT_MAX) + " cells", size_x);
  Require(size_y >= 1.0 && size_y <= static_cast<double>(INT_MAX), what + " size_y",
          "1 .. " + std::to_string(INT_MAX) + " cells", size_y);
  Require(size_x * size_y <= static_cast<double>(max_cells), what + " cell count",
          "at most " + std::to_string(max_cells) + " cells", size_x * size_y);
}

}  // namespace

CellStatistic ParseCellStatistic(const std::string& name) {
  if (name == "mean") return CellStatistic::kMean;
  if (name == "max") return CellStatistic::kMax;
  if (name == "min") return CellStatistic::kMin;
  throw std::invalid_argument("cell statistic: expected mean, max or min, got '" + name + "'");
}

const char* CellStatisticName(CellStatistic statistic) {
  switch (statistic) {
    case CellStatistic::kMean: return "mean";
    case CellStatistic::kMax: return "max";
    case CellStatistic::kMin: return "min";
  }
  return "unknown";
}

HeightGrid::HeightGrid(std::string frame_id, double origin_x_m, double origin_y_m, double resolution_m,
                       int size_x, int size_y, std::size_t max_cells)
    : frame_id_(std::move(frame_id)),
      origin_x_m_(origin_x_m),
      origin_y_m_(origin_y_m),
      resolution_m_(resolution_m) {
  Require(std::isfinite(origin_x_m) && std::isfinite(origin_y_m), "height grid origin", "finite x and y",
          DescribeValue(origin_x_m) + ", " + DescribeValue(origin_y_m));
  RequirePositive(resolution_m, "height grid resolution_m");
  RequireGridSize(size_x, size_y, max_cells, "height grid");
  size_x_ = size_x;
  size_y_ = size_y;
  heights_m_.assign(static_cast<std::size_t>(size_x) * static_cast<std::size_t>(size_y),
                    std::numeric_limits<float>::quiet_NaN());
}

void HeightGrid::set_variance_m2(int ix, int iy, float variance_m2) {
  AddVarianceLayer();
  variances_m2_[Index(ix, iy)] = variance_m2;
}

void HeightGrid::AddVarianceLayer() {
  if (variances_m2_.empty()) variances_m2_.assign(heights_m_.size(), std::numeric_limits<float>::quiet_NaN());
}

void HeightGrid::set_filled(int ix, int iy, bool filled) {
  if (filled_.empty()) {
    if (!filled) return;
    filled_.assign(heights_m_.size(), 0);
  }
  filled_[Index(ix, iy)] = filled ? 1 : 0;
}

std::size_t HeightGrid::FilledCount() const {
  return static_cast<std::size_t>(std::count(filled_.begin(), filled_.end(), std::uint8_t{1}));
}

HeightGrid HeightGrid::SubGrid(int ix0, int iy0, int size_x, int size_y) const {
  Require(ix0 >= 0 && iy0 >= 0 && size_x >= 1 && size_y >= 1 && ix0 <= size_x_ - size_x && iy0 <= size_y_ - size_y,
          "SubGrid window", "a non-empty window inside the " + std::to_string(size_x_) + " x " + std::to_string(size_y_) + " cells",
          std::to_string(size_x) + " x " + std::to_string(size_y) + " cells at (" + std::to_string(ix0) + ", " +
              std::to_string(iy0) + ")");
  HeightGrid sub(frame_id_, origin_x_m_ + ix0 * resolution_m_, origin_y_m_ + iy0 * resolution_m_, resolution_m_, size_x,
                 size_y, heights_m_.size());
  if (has_variance()) sub.AddVarianceLayer();
  if (!filled_.empty()) sub.filled_.assign(sub.heights_m_.size(), 0);
  for (int iy = 0; iy < size_y; ++iy) {
    const std::size_t from = Index(ix0, iy0 + iy);
    const std::size_t to = sub.Index(0, iy);
    std::copy_n(heights_m_.begin() + from, size_x, sub.heights_m_.begin() + to);
    if (has_variance()) std::copy_n(variances_m2_.begin() + from, size_x, sub.variances_m2_.begin() + to);
    if (!filled_.empty()) std::copy_n(filled_.begin() + from, size_x, sub.filled_.begin() + to);
  }
  return sub;
}

bool HeightGrid::CellAt(double x_m, double y_m, int* ix, int* iy) const {
  if (empty()) return false;
  const double inv = 1.0 / resolution_m_;
  const double fx = std::floor(CellCoordinate(x_m, origin_x_m_, inv));
  const double fy = std::floor(CellCoordinate(y_m, origin_y_m_, inv));
  if (!(fx >= 0.0 && fx < size_x_ && fy >= 0.0 && fy < size_y_)) return false;
  *ix = static_cast<int>(fx);
  *iy = static_cast<int>(fy);
  return true;
}

HeightSample HeightGrid::SampleDetailed(double x_m, double y_m) const {
  HeightSample sample;
  int cell_x = 0;
  int cell_y = 0;
  if (!CellAt(x_m, y_m, &cell_x, &cell_y)) return sample;
  sample.inside = true;
  // Continuous index with cell centres at integers, clamped to the outermost centres.
  const double u = std::clamp((x_m - origin_x_m_) / resolution_m_ - 0.5, 0.0, size_x_ - 1.0);
  const double v = std::clamp((y_m - origin_y_m_) / resolution_m_ - 0.5, 0.0, size_y_ - 1.0);
  const int ix0 = std::min(static_cast<int>(u), size_x_ - 1);
  const int iy0 = std::min(static_cast<int>(v), size_y_ - 1);
  const double wx = u - ix0;
  const double wy = v - iy0;
  const int ix1 = std::min(ix0 + 1, size_x_ - 1);
  const int iy1 = std::min(iy0 + 1, size_y_ - 1);
  const double weights[4] = {(1.0 - wx) * (1.0 - wy), wx * (1.0 - wy), (1.0 - wx) * wy, wx * wy};
  const int xs[4] = {ix0, ix1, ix0, ix1};
  const int ys[4] = {iy0, iy0, iy1, iy1};
  bool used[4] = {false, false, false, false};
  bool any_unknown = false;
  double sum = 0.0;
  for (int k = 0; k < 4; ++k) {
    if (weights[k] == 0.0) continue;
    const float value = height(xs[k], ys[k]);
    if (!std::isfinite(value)) {
      any_unknown = true;
      continue;
    }
    used[k] = true;
    sample.known_weight += weights[k];
    sum += weights[k] * value;
  }
  if (sample.known_weight < kMinKnownWeight) return sample;
  // With every corner known the weights sum to 1: no division, so a fully known stencil interpolates
  // exactly as plain bilinear interpolation does.
  const double w = any_unknown ? sample.known_weight : 1.0;
  sample.height_m = any_unknown ? sum / w : sum;
  if (!has_variance() && filled_.empty()) return sample;
  double variance = 0.0;
  for (int k = 0; k < 4; ++k) {
    if (!used[k]) continue;
    if (filled(xs[k], ys[k])) sample.used_filled = true;
    const double share = weights[k] / w;
    variance += share * share * variance_m2(xs[k], ys[k]);  // NaN when unknown or not stated
  }
  sample.variance_m2 = has_variance() ? variance : std::numeric_limits<double>::quiet_NaN();
  return sample;
}

FootprintHeights HeightGrid::Footprint(double x_m, double y_m, double yaw_rad, double half_length_m,
                                       double half_width_m) const {
  RequireInRange(half_length_m, 0.0, kMaxFootprintHalfSize_m, "footprint half_length_m");
  RequireInRange(half_width_m, 0.0, kMaxFootprintHalfSize_m, "footprint half_width_m");
  FootprintHeights result;
  const auto take = [this, &result](int ix, int iy) {
    const float value = height(ix, iy);
    if (!std::isfinite(value)) {
      ++result.unknown_cells;
      return;
    }
    if (result.known_cells == 0 || value < result.min_m) result.min_m = value;
    if (result.known_cells == 0 || value > result.max_m) {
      result.max_m = value;
      result.max_variance_m2 = variance_m2(ix, iy);
      result.max_filled = filled(ix, iy);
    }
    if (filled(ix, iy)) ++result.filled_cells;
    ++result.known_cells;
  };
  if (!std::isfinite(x_m) || !std::isfinite(y_m) || !std::isfinite(yaw_rad)) {
    result.unknown_cells = 1;
    return result;
  }
  const double c = std::cos(yaw_rad);
  const double s = std::sin(yaw_rad);
  // Axis-aligned bounds of the rotated rectangle, in cells; cells outside the grid count as unknown.
  const double extent_x = std::abs(c) * half_length_m + std::abs(s) * half_width_m;
  const double extent_y = std::abs(s) * half_length_m + std::abs(c) * half_width_m;
  const double r = resolution_m_;
  const double fx_lo = std::ceil((x_m - extent_x - origin_x_m_) / r - 0.5);
  const double fx_hi = std::floor((x_m + extent_x - origin_x_m_) / r - 0.5);
  const double fy_lo = std::ceil((y_m - extent_y - origin_y_m_) / r - 0.5);
  const double fy_hi = std::floor((y_m + extent_y - origin_y_m_) / r - 0.5);
  // A footprint 2^31 cells or more from the grid (sizes are int) lies wholly outside it, and its cell
  // indices may not fit an integer: it is one unknown cell, like a footprint without a centre outside.
  constexpr double kFar = 2147483648.0;
  if (!(std::abs(fx_lo) < kFar && std::abs(fx_hi) < kFar && std::abs(fy_lo) < kFar && std::abs(fy_hi) < kFar)) {
    result.unknown_cells = 1;
    return result;
  }
  const long long ix_lo = static_cast<long long>(fx_lo);
  const long long ix_hi = static_cast<long long>(fx_hi);
  const long long iy_lo = static_cast<long long>(fy_lo);
  const long long iy_hi = static_cast<long long>(fy_hi);
  bool any_centre = false;
  for (long long iy = iy_lo; iy <= iy_hi; ++iy) {
    for (long long ix = ix_lo; ix <= ix_hi; ++ix) {
      const double dx = origin_x_m_ + (ix + 0.5) * r - x_m;
      const double dy = origin_y_m_ + (iy + 0.5) * r - y_m;
      const double along = c * dx + s * dy;
      const double across = -s * dx + c * dy;
      if (std::abs(along) > half_length_m || std::abs(across) > half_width_m) continue;
      any_centre = true;
      if (ix < 0 || iy < 0 || ix >= size_x_ || iy >= size_y_) {
        ++result.unknown_cells;
      } else {
        take(static_cast<int>(ix), static_cast<int>(iy));
      }
    }
  }
  if (!any_centre) {
    int ix = 0;
    int iy = 0;
    if (CellAt(x_m, y_m, &ix, &iy)) {
      take(ix, iy);
    } else {
      ++result.unknown_cells;
    }
  }
  return result;
}

double HeightGrid::KnownFraction() const {
  if (empty()) return 0.0;
  const auto known = std::count_if(heights_m_.begin(), heights_m_.end(), [](float h) { return std::isfinite(h); });
  return static_cast<double>(known) / static_cast<double>(heights_m_.size());
}

GridGeometry AlignedGeometry(double min_x_m, double max_x_m, double min_y_m, double max_y_m, double resolution_m) {
  RequirePositive(resolution_m, "grid resolution_m");
  Require(std::isfinite(min_x_m) && std::isfinite(max_x_m) && min_x_m <= max_x_m, "grid x bounds",
          "finite min <= max", DescribeValue(min_x_m) + " .. " + DescribeValue(max_x_m));
  Require(std::isfinite(min_y_m) && std::isfinite(max_y_m) && min_y_m <= max_y_m, "grid y bounds",
          "finite min <= max", DescribeValue(min_y_m) + " .. " + DescribeValue(max_y_m));
  const double inv = 1.0 / resolution_m;
  GridGeometry geometry;
  geometry.resolution_m = resolution_m;
  // Cell counts are capped far above any accepted grid so the conversion never overflows.
  constexpr double kCap = 4.0e18;
  const auto axis = [&](double lo, double hi, double* origin, std::int64_t* size) {
    // The cell boundary at or just below lo, by the rule of CellCoordinate: lo within the tolerance
    // below a multiple of the resolution starts the cell at that multiple.
    *origin = std::floor(lo * inv + kCellBoundaryTolerance) * resolution_m;
    if (CellCoordinate(lo, *origin, inv) < 0.0) *origin -= resolution_m;  // the product may round above
    const double cells = std::floor(CellCoordinate(hi, *origin, inv)) + 1.0;
    // A resolution too fine for the bounds overflows here (inf, or NaN from inf - inf), and far from 0
    // the resolution falls below the spacing of doubles so that no origin at or below lo is found
    // (cells then goes negative). Such an axis cannot be gridded: it gets the cap, which every caller
    // refuses through CellCount().
    const bool representable = std::isfinite(*origin) && CellCoordinate(lo, *origin, inv) >= 0.0 && cells >= 1.0 &&
                               cells < kCap;
    *size = representable ? static_cast<std::int64_t>(cells) : static_cast<std::int64_t>(kCap);
  };
  axis(min_x_m, max_x_m, &geometry.origin_x_m, &geometry.size_x);
  axis(min_y_m, max_y_m, &geometry.origin_y_m, &geometry.size_y);
  return geometry;
}

HeightAccumulator::HeightAccumulator(const GridGeometry& geometry, CellStatistic statistic, std::size_t max_cells,
                                     double z_reference_m, CellVariance variance, double point_variance_m2)
    : geometry_(geometry),
      statistic_(statistic),
      variance_(variance),
      point_variance_m2_(point_variance_m2),
      spread_(variance == CellVariance::kSpread),
      origin_x_m_(geometry.origin_x_m),
      origin_y_m_(geometry.origin_y_m),
      inv_resolution_(1.0 / geometry.resolution_m),
      size_x_d_(static_cast<double>(geometry.size_x)),
      size_y_d_(static_cast<double>(geometry.size_y)),
      z_reference_f_(static_cast<float>(z_reference_m)),
      size_x_(static_cast<std::size_t>(std::max<std::int64_t>(geometry.size_x, 0))),
      max_cells_(max_cells) {
  Require(std::isfinite(geometry.origin_x_m) && std::isfinite(geometry.origin_y_m), "accumulator origin",
          "finite x and y", DescribeValue(geometry.origin_x_m) + ", " + DescribeValue(geometry.origin_y_m));
  RequirePositive(geometry.resolution_m, "accumulator resolution_m");
  Require(std::isfinite(z_reference_m) && std::abs(z_reference_m) < 1e30, "accumulator z_reference_m",
          "a finite height", z_reference_m);
  RequireGridSize(size_x_d_, size_y_d_, max_cells, "accumulator");
  Require(!spread_ || statistic == CellStatistic::kMean, "accumulator variance", "kSpread with the mean statistic",
          CellStatisticName(statistic));
  if (variance == CellVariance::kPointVariance) {
    Require(std::isfinite(point_variance_m2) && point_variance_m2 >= 0.0, "accumulator point_variance_m2",
            "a finite value >= 0", point_variance_m2);
  }
  const std::size_t count = static_cast<std::size_t>(geometry.size_x) * static_cast<std::size_t>(geometry.size_y);
  if (spread_) {
    spread_cells_.assign(count, SpreadCell{});
    spread_counts_.assign(count, 0);
    return;
  }
  Cell empty;
  if (statistic == CellStatistic::kMax) empty.value = -std::numeric_limits<float>::infinity();
  if (statistic == CellStatistic::kMin) empty.value = std::numeric_limits<float>::infinity();
  cells_.assign(count, empty);
}

void HeightAccumulator::Add(double x_m, double y_m, float z_m) {
  switch (statistic_) {
    case CellStatistic::kMean: AddAs<CellStatistic::kMean>(x_m, y_m, z_m); break;
    case CellStatistic::kMax: AddAs<CellStatistic::kMax>(x_m, y_m, z_m); break;
    case CellStatistic::kMin: AddAs<CellStatistic::kMin>(x_m, y_m, z_m); break;
  }
}

HeightGrid HeightAccumulator::Finish(std::string frame_id) const {
  HeightGrid grid(std::move(frame_id), geometry_.origin_x_m, geometry_.origin_y_m, geometry_.resolution_m,
                  static_cast<int>(geometry_.size_x), static_cast<int>(geometry_.size_y), max_cells_);
  std::vector<float>& heights = grid.mutable_heights_m();
  if (variance_ != CellVariance::kNone) grid.AddVarianceLayer();
  std::vector<float>& variances = grid.mutable_variances_m2();
  if (spread_) {
    for (std::size_t k = 0; k < spread_cells_.size(); ++k) {
      const std::uint32_t count = spread_counts_[k];
      if (count == 0) continue;
      const SpreadCell& cell = spread_cells_[k];
      const double n = count;
      const double mean = cell.sum / n;
      heights[k] = static_cast<float>(static_cast<double>(z_reference_f_) + mean);
      if (count < 2) continue;  // one point: no spread to tell the noise
      const double sample_variance = std::max(0.0, (cell.sum_squares - cell.sum * mean) / (n - 1.0));
      variances[k] = static_cast<float>(sample_variance / n);
    }
    return grid;
  }
  const bool mean = statistic_ == CellStatistic::kMean;
  for (std::size_t k = 0; k < cells_.size(); ++k) {
    const Cell& cell = cells_[k];
    if (cell.count == 0) continue;
    const double offset = mean ? static_cast<double>(cell.value) / cell.count : cell.value;
    heights[k] = static_cast<float>(static_cast<double>(z_reference_f_) + offset);
    if (variance_ == CellVariance::kPointVariance) {
      variances[k] = static_cast<float>(mean ? point_variance_m2_ / cell.count : point_variance_m2_);
    }
  }
  return grid;
}

std::size_t FillHoles(HeightGrid* grid, int max_cells) {
  Require(grid != nullptr, "FillHoles grid", "a grid", "null");
  Require(max_cells >= 0 && max_cells <= kMaxFillHolesCells, "FillHoles max_cells",
          "0 .. " + std::to_string(kMaxFillHolesCells) + " cells", max_cells);
  if (max_cells == 0 || grid->empty()) return 0;
  const std::vector<float>& heights = grid->heights_m();
  const std::size_t nx = static_cast<std::size_t>(grid->size_x());
  const std::size_t ny = static_cast<std::size_t>(grid->size_y());
  const std::size_t run_limit = static_cast<std::size_t>(max_cells);
  struct Estimate {
    std::size_t index;
    float height_m;
  };
  const auto known = [&heights](std::size_t index) { return std::isfinite(heights[index]); };
  const auto interpolate = [](float z0, float z1, std::size_t k, std::size_t run) {
    return static_cast<float>(z0 + (static_cast<double>(z1) - z0) * static_cast<double>(k) / static_cast<double>(run + 1));
  };
  // Sixteen cells known, tested without a branch per cell (the common case of a mostly known grid).
  constexpr std::size_t kBlock = 16;
  const auto block_known = [&heights](std::size_t index) {
    std::uint32_t unknown = 0;
    for (std::size_t k = 0; k < kBlock; ++k) {
      std::uint32_t bits = 0;
      std::memcpy(&bits, &heights[index + k], sizeof bits);
      unknown |= static_cast<std::uint32_t>((bits & 0x7f800000u) == 0x7f800000u);  // NaN or Inf
    }
    return unknown == 0;
  };
  // Each unknown cell lies in at most one run along its row and one along its column. Rows are read in
  // order; a column run found in row iy holds cells of rows iy .. iy + run_limit - 1, whose estimates
  // wait in `ahead` until their row is done, so the estimates come out in index order. Every estimate
  // is computed from the grid as it is and applied at the end.
  std::vector<std::vector<Estimate>> ahead(run_limit + 1);
  std::vector<Estimate> along_row;
  std::vector<Estimate> filled;
  for (std::size_t iy = 0; iy < ny; ++iy) {
    const std::size_t row = iy * nx;
    along_row.clear();
    std::size_t ix = 0;
    while (ix < nx) {
      // Skip known cells: a block at a time, then the block holding an unknown one cell at a time.
      if (ix + kBlock <= nx && block_known(row + ix)) {
        ix += kBlock;
        continue;
      }
      const std::size_t block_end = std::min(nx, ix + kBlock);
      while (ix < block_end && known(row + ix)) ++ix;
      if (ix == block_end) continue;
      const std::size_t begin = ix;
      while (ix < nx && !known(row + ix)) ++ix;
      const std::size_t run = ix - begin;
      if (begin > 0 && ix < nx && run <= run_limit) {
        for (std::size_t k = 1; k <= run; ++k) {
          along_row.push_back({row + begin + k - 1, interpolate(heights[row + begin - 1], heights[row + ix], k, run)});
        }
      }
      // The column runs that start in this row: below a known cell, ended by one at most run_limit below.
      for (std::size_t cx = begin; cx < ix && iy > 0; ++cx) {
        if (!known(row - nx + cx)) continue;
        const std::size_t end_row = std::min(ny, iy + run_limit + 1);
        std::size_t below = iy + 1;
        while (below < end_row && !known(below * nx + cx)) ++below;
        if (below == end_row) continue;  // longer than run_limit, or reaching the grid's edge
        const std::size_t column_run = below - iy;
        for (std::size_t k = 1; k <= column_run; ++k) {
          ahead[(iy + k - 1) % ahead.size()].push_back(
              {(iy + k - 1) * nx + cx, interpolate(heights[row - nx + cx], heights[below * nx + cx], k, column_run)});
        }
      }
    }
    // This row's estimates: along the row (in order of x) and along the columns (sorted here).
    std::vector<Estimate>& along_column = ahead[iy % ahead.size()];
    std::sort(along_column.begin(), along_column.end(),
              [](const Estimate& a, const Estimate& b) { return a.index < b.index; });
    std::size_t r = 0;
    std::size_t c = 0;
    while (r < along_row.size() || c < along_column.size()) {
      if (c == along_column.size() || (r < along_row.size() && along_row[r].index < along_column[c].index)) {
        filled.push_back(along_row[r++]);
      } else if (r == along_row.size() || along_column[c].index < along_row[r].index) {
        filled.push_back(along_column[c++]);
      } else {  // both ways: the mean
        const double mean = 0.5 * (static_cast<double>(along_row[r].height_m) + along_column[c].height_m);
        filled.push_back({along_row[r].index, static_cast<float>(mean)});
        ++r;
        ++c;
      }
    }
    along_column.clear();
  }
  if (filled.empty()) return 0;
  std::vector<float>& out = grid->mutable_heights_m();
  std::vector<std::uint8_t>& flags = grid->mutable_filled_flags();
  std::vector<float>& variances = grid->mutable_variances_m2();  // empty without a variance layer
  for (const Estimate& estimate : filled) {
    out[estimate.index] = estimate.height_m;
    flags[estimate.index] = 1;
    if (!variances.empty()) variances[estimate.index] = std::numeric_limits<float>::quiet_NaN();
  }
  return filled.size();
}

}  // namespace tsa
