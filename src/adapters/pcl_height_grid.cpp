#include "terrain_speed_arbiter/adapters/pcl_height_grid.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include <pcl/io/pcd_io.h>

#include "terrain_speed_arbiter/adapters/frame_id.h"
#include "terrain_speed_arbiter/core/common/check.h"

namespace tsa {
namespace {

constexpr std::uint8_t kFloat32 = 7;  // sensor_msgs/PointField and pcl::PCLPointField datatype codes
constexpr std::uint8_t kFloat64 = 8;

// The layout of x, y, z within a point, checked against the message.
struct XyzLayout {
  std::uint32_t offset[3] = {0, 0, 0};
  std::uint8_t datatype = kFloat32;
};

// The buffer geometry after every size check passed.
struct CloudView {
  const std::uint8_t* data = nullptr;
  std::uint64_t width = 0;
  std::uint64_t height = 0;
  std::uint64_t point_step = 0;
  std::uint64_t row_step = 0;
};

bool HostIsBigEndian() {
  const std::uint16_t probe = 1;
  std::uint8_t first = 0;
  std::memcpy(&first, &probe, 1);
  return first == 0;
}

std::string DatatypeName(unsigned datatype) {
  static const char* const kNames[] = {"?", "INT8", "UINT8", "INT16", "UINT16", "INT32", "UINT32", "FLOAT32", "FLOAT64"};
  return std::to_string(datatype) + " (" + (datatype <= 8 ? kNames[datatype] : "unknown") + ")";
}

// Checks fields and sizes of a PointCloud2 or PCLPointCloud2 (same member names) before any point is read.
template <typename Cloud>
Status CheckCloud(const Cloud& cloud, XyzLayout* layout, CloudView* view) {
  if (static_cast<bool>(cloud.is_bigendian) != HostIsBigEndian()) {
    return Status::Failure(std::string("the cloud is ") + (cloud.is_bigendian ? "big" : "little") +
                           "-endian and this host is not; byte-swapped clouds are not supported");
  }
  const char* const names[3] = {"x", "y", "z"};
  bool found[3] = {false, false, false};
  std::uint8_t types[3] = {0, 0, 0};
  for (const auto& field : cloud.fields) {
    for (int axis = 0; axis < 3; ++axis) {
      if (field.name != names[axis]) continue;
      if (found[axis]) return Status::Failure(std::string("field '") + names[axis] + "' appears more than once");
      found[axis] = true;
      if (field.datatype != kFloat32 && field.datatype != kFloat64) {
        return Status::Failure(std::string("field '") + names[axis] + "' has datatype " + DatatypeName(field.datatype) +
                               "; expected FLOAT32 (7) or FLOAT64 (8)");
      }
      if (field.count != 1) {
        return Status::Failure(std::string("field '") + names[axis] + "' has count " + std::to_string(field.count) +
                               "; expected 1");
      }
      types[axis] = field.datatype;
      layout->offset[axis] = field.offset;
    }
  }
  for (int axis = 0; axis < 3; ++axis) {
    if (!found[axis]) return Status::Failure(std::string("the cloud has no field '") + names[axis] + "'");
  }
  if (types[0] != types[1] || types[0] != types[2]) {
    return Status::Failure("fields x, y, z must share one datatype, got " + DatatypeName(types[0]) + ", " +
                           DatatypeName(types[1]) + ", " + DatatypeName(types[2]));
  }
  layout->datatype = types[0];
  const std::uint64_t value_bytes = layout->datatype == kFloat32 ? 4 : 8;
  const std::uint64_t point_step = cloud.point_step;
  for (int axis = 0; axis < 3; ++axis) {
    if (std::uint64_t{layout->offset[axis]} + value_bytes > point_step) {
      return Status::Failure(std::string("field '") + names[axis] + "' (offset " + std::to_string(layout->offset[axis]) +
                             ", " + std::to_string(value_bytes) + " bytes) does not fit in point_step " +
                             std::to_string(point_step));
    }
  }
  const std::uint64_t width = cloud.width;
  const std::uint64_t height = cloud.height;
  if (width == 0 || height == 0) {
    return Status::Failure("the cloud is empty (width " + std::to_string(width) + ", height " + std::to_string(height) + ")");
  }
  // Every factor is below 2^32, so each product of two fits in 64 bits; the triple product is checked.
  const std::uint64_t points = width * height;
  std::uint64_t point_bytes = 0;
  if (__builtin_mul_overflow(points, point_step, &point_bytes) || point_bytes > cloud.data.size()) {
    return Status::Failure("width*height*point_step = " + std::to_string(width) + "*" + std::to_string(height) + "*" +
                           std::to_string(point_step) + " exceeds the " + std::to_string(cloud.data.size()) +
                           " data bytes");
  }
  const std::uint64_t row_step = cloud.row_step;
  if (row_step < width * point_step) {
    return Status::Failure("row_step " + std::to_string(row_step) + " is smaller than width*point_step = " +
                           std::to_string(width * point_step));
  }
  if (row_step * height != cloud.data.size()) {
    return Status::Failure("data has " + std::to_string(cloud.data.size()) + " bytes, expected row_step*height = " +
                           std::to_string(row_step * height));
  }
  view->data = cloud.data.data();
  view->width = width;
  view->height = height;
  view->point_step = point_step;
  view->row_step = row_step;
  return Status::Ok();
}

template <typename T>
inline T Load(const std::uint8_t* p) {
  T value;
  std::memcpy(&value, p, sizeof(T));
  return value;
}

// Calls visit(x, y, z) for every point with finite coordinates; returns the number of non-finite ones.
template <typename T, typename Visit>
std::uint64_t ForEachFinitePoint(const CloudView& view, const XyzLayout& layout, Visit&& visit) {
  std::uint64_t skipped = 0;
  // A cloud without row padding is one run of width*height points.
  const bool dense_rows = view.row_step == view.width * view.point_step;
  const std::uint64_t runs = dense_rows ? 1 : view.height;
  const std::uint64_t run_points = dense_rows ? view.width * view.height : view.width;
  const std::uint32_t ox = layout.offset[0];
  const std::uint32_t oy = layout.offset[1];
  const std::uint32_t oz = layout.offset[2];
  for (std::uint64_t run = 0; run < runs; ++run) {
    const std::uint8_t* p = view.data + run * view.row_step;
    for (std::uint64_t i = 0; i < run_points; ++i, p += view.point_step) {
      const T x = Load<T>(p + ox);
      const T y = Load<T>(p + oy);
      const T z = Load<T>(p + oz);
      // x - x is 0 only for finite x (NaN and Inf give NaN).
      if ((x - x) == 0 && (y - y) == 0 && (z - z) == 0) {
        visit(x, y, z);
      } else {
        ++skipped;
      }
    }
  }
  return skipped;
}

template <typename T, CellStatistic kStatistic>
void Accumulate(const CloudView& view, const XyzLayout& layout, double z_max_m, HeightAccumulator* accumulator) {
  ForEachFinitePoint<T>(view, layout, [accumulator, z_max_m](T x, T y, T z) {
    if (static_cast<double>(z) > z_max_m) return;
    accumulator->AddAs<kStatistic>(static_cast<double>(x), static_cast<double>(y), static_cast<float>(z));
  });
}

template <typename T>
HeightGridResult Bin(const CloudView& view, const XyzLayout& layout, const CloudGridOptions& options,
                     const std::string& frame_id) {
  HeightGridResult result;
  T min_x = std::numeric_limits<T>::max();
  T max_x = std::numeric_limits<T>::lowest();
  T min_y = min_x;
  T max_y = max_x;
  T min_z = min_x;
  T max_z = max_x;
  std::uint64_t finite = 0, above = 0;
  const std::uint64_t skipped = ForEachFinitePoint<T>(view, layout, [&](T x, T y, T z) {
    if (static_cast<double>(z) > options.z_max_m) {
      ++above;
      return;
    }
    min_x = std::min(min_x, x);
    max_x = std::max(max_x, x);
    min_y = std::min(min_y, y);
    max_y = std::max(max_y, y);
    min_z = std::min(min_z, z);
    max_z = std::max(max_z, z);
    ++finite;
  });
  if (finite == 0) {
    result.status = above > 0 ? Status::Failure("every finite point of the cloud (" + std::to_string(above) +
                                                ") lies above the band's top z " + DescribeValue(options.z_max_m) + " m")
                              : Status::Failure("the cloud has no finite point (all " + std::to_string(skipped) +
                                                " are NaN or Inf)");
    return result;
  }
  const double highest_abs_z_m = std::max(std::abs(double(min_z)), std::abs(double(max_z)));
  if (highest_abs_z_m > kMaxCloudAbsHeight_m) {
    result.status = Status::Failure("point heights reach " + DescribeValue(highest_abs_z_m) + " m, beyond +-" +
                                    DescribeValue(kMaxCloudAbsHeight_m) + " m (a corrupt cloud, not terrain)");
    return result;
  }
  const GridGeometry geometry = AlignedGeometry(min_x, max_x, min_y, max_y, options.resolution_m);
  if (geometry.CellCount() > static_cast<double>(options.max_cells)) {
    result.status = Status::Failure("the points span " + DescribeValue(double(max_x) - min_x) + " m x " +
                                    DescribeValue(double(max_y) - min_y) + " m, " + DescribeValue(geometry.CellCount()) +
                                    " cells at " + DescribeValue(options.resolution_m) + " m, more than max_cells " +
                                    std::to_string(options.max_cells));
    return result;
  }
  // Heights are accumulated relative to the middle of their range (float cells stay exact).
  const CellVariance variance =
      options.cell_variance && options.statistic == CellStatistic::kMean ? CellVariance::kSpread : CellVariance::kNone;
  HeightAccumulator accumulator(geometry, options.statistic, options.max_cells, 0.5 * (double(min_z) + double(max_z)),
                                variance);
  switch (options.statistic) {
    case CellStatistic::kMean: Accumulate<T, CellStatistic::kMean>(view, layout, options.z_max_m, &accumulator); break;
    case CellStatistic::kMax: Accumulate<T, CellStatistic::kMax>(view, layout, options.z_max_m, &accumulator); break;
    case CellStatistic::kMin: Accumulate<T, CellStatistic::kMin>(view, layout, options.z_max_m, &accumulator); break;
  }
  result.grid = accumulator.Finish(frame_id);
  result.filled_cells = FillHoles(&result.grid, options.fill_holes_max_cells);
  result.used = finite - accumulator.outside_count();
  result.skipped = skipped + above;
  result.above_band = above;
  result.status = Status::Ok();
  return result;
}

template <typename Cloud>
HeightGridResult Convert(const Cloud& cloud, const CloudGridOptions& options) {
  RequireValid(options, "CloudGridOptions");
  XyzLayout layout;
  CloudView view;
  const Status check = CheckCloud(cloud, &layout, &view);
  if (!check.ok) {
    HeightGridResult result;
    result.status = Status::Failure("PointCloud2: " + check.reason);
    return result;
  }
  const std::string frame_id = NormalizeFrameId(cloud.header.frame_id);
  return layout.datatype == kFloat32 ? Bin<float>(view, layout, options, frame_id)
                                     : Bin<double>(view, layout, options, frame_id);
}

}  // namespace

bool CloudGridOptions::IsValid(std::string* why) const {
  if (!(std::isfinite(resolution_m) && resolution_m > 0.0)) {
    return Invalid(why, "resolution_m must be finite and > 0, got " + DescribeValue(resolution_m));
  }
  if (max_cells == 0) return Invalid(why, "max_cells must be >= 1");
  if (std::isnan(z_max_m)) return Invalid(why, "z_max_m must not be NaN");
  if (fill_holes_max_cells < 0 || fill_holes_max_cells > kMaxFillHolesCells) {
    return Invalid(why, "fill_holes_max_cells must be in [0, " + std::to_string(kMaxFillHolesCells) + "] cells, got " +
                            std::to_string(fill_holes_max_cells));
  }
  return true;
}

HeightGridResult CloudToHeightGrid(const sensor_msgs::PointCloud2& cloud, const CloudGridOptions& options) {
  return Convert(cloud, options);
}

HeightGridResult CloudToHeightGrid(const pcl::PCLPointCloud2& cloud, const CloudGridOptions& options) {
  return Convert(cloud, options);
}

HeightGridResult LoadPcdHeightGrid(const std::string& path, const CloudGridOptions& options) {
  RequireValid(options, "CloudGridOptions");
  pcl::PCLPointCloud2 cloud;
  pcl::PCDReader reader;
  if (reader.read(path, cloud) < 0) {
    HeightGridResult result;
    result.status = Status::Failure("cannot read the point cloud file '" + path + "'");
    return result;
  }
  HeightGridResult result = CloudToHeightGrid(cloud, options);
  if (!result.status.ok) result.status.reason = path + ": " + result.status.reason;
  return result;
}

}  // namespace tsa
