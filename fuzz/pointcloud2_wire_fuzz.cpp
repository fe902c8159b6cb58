// sensor_msgs/PointCloud2 as it arrives on the wire -> CloudToHeightGrid.
//
// The input is a serialized PointCloud2 (ros::serialization, as roscpp hands it to the callback).
// Options come from header.seq (a field the adapter ignores): statistic = seq % 3, resolution from a
// table by (seq / 3) % 4, hole filling (seq / 12) % 4 cells (0 = off), no cell variance when
// (seq / 48) % 2 is 1. max_cells is 2^20 (the checks are the same as with the default, each run
// stays small).
#include <cstddef>
#include <cstdint>

#include <ros/serialization.h>
#include <sensor_msgs/PointCloud2.h>

#include "grid_checks.h"
#include "terrain_speed_arbiter/adapters/pcl_height_grid.h"

namespace {

// ros::serialization resizes a vector to its length prefix before it checks the bytes are there, so
// a few bytes claiming 4 G elements allocate gigabytes inside roscpp (not the adapter). roscpp
// deserializes only messages whose every byte has arrived; this walk skips inputs whose length
// prefixes cannot be satisfied by the bytes, so the fuzzer spends its time in the adapter.
class WireWalk {
 public:
  WireWalk(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  bool Skip(std::size_t n) {
    if (size_ - pos_ < n) return false;
    pos_ += n;
    return true;
  }
  bool Length(std::size_t element_min_bytes, std::uint32_t* length) {
    if (size_ - pos_ < 4) return false;
    std::memcpy(length, data_ + pos_, 4);
    pos_ += 4;
    return std::uint64_t{*length} * element_min_bytes <= size_ - pos_;
  }
  bool String() {
    std::uint32_t n = 0;
    return Length(1, &n) && Skip(n);
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

bool LengthsFit(const std::uint8_t* data, std::size_t size) {
  WireWalk w(data, size);
  std::uint32_t n = 0;
  if (!(w.Skip(12) && w.String() && w.Skip(8) && w.Length(13, &n))) return false;  // header, height, width, fields
  for (std::uint32_t i = 0; i < n; ++i) {
    if (!(w.String() && w.Skip(9))) return false;  // name, offset, datatype, count
  }
  return w.Skip(9) && w.Length(1, &n);  // is_bigendian, point_step, row_step, data
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (!LengthsFit(data, size)) return -1;  // -1: not added to the corpus
  sensor_msgs::PointCloud2 cloud;
  try {
    ros::serialization::IStream stream(const_cast<std::uint8_t*>(data), static_cast<std::uint32_t>(size));
    ros::serialization::deserialize(stream, cloud);
  } catch (const ros::serialization::StreamOverrunException&) {
    return -1;
  }
  static const double kResolutions_m[] = {0.1, 0.05, 0.5, 2.0};
  tsa::CloudGridOptions options;
  options.statistic = static_cast<tsa::CellStatistic>(cloud.header.seq % 3);
  options.resolution_m = kResolutions_m[(cloud.header.seq / 3) % 4];
  options.max_cells = std::size_t{1} << 20;
  options.fill_holes_max_cells = static_cast<int>((cloud.header.seq / 12) % 4);
  options.cell_variance = (cloud.header.seq / 48) % 2 == 0;
  tsa_fuzz::CheckHeightGridResult(tsa::CloudToHeightGrid(cloud, options));
  return 0;
}
