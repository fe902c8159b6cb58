#include "terrain_speed_arbiter/core/terrain/height_grid.h"

#include <algorithm>
#include <climits>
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

bool HeightGrid::CellAt(double x_m, double y_m, int* ix, int* iy) const {
  if (empty()) return false;
  const double fx = std::floor((x_m - origin_x_m_) / resolution_m_);
  const double fy = std::floor((y_m - origin_y_m_) / resolution_m_);
  if (!(fx >= 0.0 && fx < size_x_ && fy >= 0.0 && fy < size_y_)) return false;
  *ix = static_cast<int>(fx);
  *iy = static_cast<int>(fy);
  return true;
}

double HeightGrid::Sample(double x_m, double y_m) const {
  constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();
  int cell_x = 0;
  int cell_y = 0;
  if (!CellAt(x_m, y_m, &cell_x, &cell_y)) return kUnknown;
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
  const float values[4] = {height(ix0, iy0), height(ix1, iy0), height(ix0, iy1), height(ix1, iy1)};
  double sum = 0.0;
  for (int k = 0; k < 4; ++k) {
    if (weights[k] == 0.0) continue;
    if (!std::isfinite(values[k])) return kUnknown;
    sum += weights[k] * values[k];
  }
  return sum;
}

FootprintHeights HeightGrid::Footprint(double x_m, double y_m, double yaw_rad, double half_length_m,
                                       double half_width_m) const {
  RequireInRange(half_length_m, 0.0, kMaxFootprintHalfSize_m, "footprint half_length_m");
  RequireInRange(half_width_m, 0.0, kMaxFootprintHalfSize_m, "footprint half_width_m");
  FootprintHeights result;
  const auto take = [&result](float value) {
    if (!std::isfinite(value)) {
      ++result.unknown_cells;
      return;
    }
    if (result.known_cells == 0 || value < result.min_m) result.min_m = value;
    if (result.known_cells == 0 || value > result.max_m) result.max_m = value;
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
        take(height(static_cast<int>(ix), static_cast<int>(iy)));
      }
    }
  }
  if (!any_centre) {
    int ix = 0;
    int iy = 0;
    if (CellAt(x_m, y_m, &ix, &iy)) {
      take(height(ix, iy));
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
    *origin = std::floor(lo * inv) * resolution_m;
    if (*origin > lo) *origin -= resolution_m;  // floor(lo / r) * r may round above lo
    const double cells = std::floor((hi - *origin) * inv) + 1.0;
    // A resolution too fine for the bounds overflows here (inf, or NaN from inf - inf), and far from 0
    // the resolution falls below the spacing of doubles so that no origin <= lo is found (cells then
    // goes negative). Such an axis cannot be gridded: it gets the cap, which every caller refuses
    // through CellCount().
    const bool representable = std::isfinite(*origin) && *origin <= lo && cells >= 1.0 && cells < kCap;
    *size = representable ? static_cast<std::int64_t>(cells) : static_cast<std::int64_t>(kCap);
  };
  axis(min_x_m, max_x_m, &geometry.origin_x_m, &geometry.size_x);
  axis(min_y_m, max_y_m, &geometry.origin_y_m, &geometry.size_y);
  return geometry;
}

HeightAccumulator::HeightAccumulator(const GridGeometry& geometry, CellStatistic statistic, std::size_t max_cells,
                                     double z_reference_m)
    : geometry_(geometry),
      statistic_(statistic),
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
  Cell empty;
  if (statistic == CellStatistic::kMax) empty.value = -std::numeric_limits<float>::infinity();
  if (statistic == CellStatistic::kMin) empty.value = std::numeric_limits<float>::infinity();
  cells_.assign(static_cast<std::size_t>(geometry.size_x) * static_cast<std::size_t>(geometry.size_y), empty);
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
  for (std::size_t k = 0; k < cells_.size(); ++k) {
    const Cell& cell = cells_[k];
    if (cell.count == 0) continue;
    const double offset = statistic_ == CellStatistic::kMean ? static_cast<double>(cell.value) / cell.count : cell.value;
    heights[k] = static_cast<float>(static_cast<double>(z_reference_f_) + offset);
  }
  return grid;
}

}  // namespace tsa
