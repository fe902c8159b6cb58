// sensor_msgs/PointCloud2 built field by field -> CloudToHeightGrid.
//
// Input layout (fuzz_input.h, little-endian): u8 flags (bit 0 is_bigendian, bits 1-2 statistic,
// bits 3-4 resolution, bits 5-6 hole filling: 0 = off, else 1 .. 3 cells, bit 7 no cell variance), u32 height, u32 width, u32 point_step, u32 row_step, u8 field count (mod 8),
// then per field u8 name (index into kNames), u32 offset, u8 datatype, u32 count; the rest is data.
// The sizes are free, so every size check of the adapter is reached without the wire format's
// length prefixes in the way.
#include <cstddef>
#include <cstdint>

#include <sensor_msgs/PointCloud2.h>

#include "fuzz_input.h"
#include "grid_checks.h"
#include "terrain_speed_arbiter/adapters/pcl_height_grid.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const char* const kNames[] = {"x", "y", "z", "intensity", "", "X", "rgb", "z "};
  static const double kResolutions_m[] = {0.1, 0.05, 0.5, 2.0};
  tsa_fuzz::ByteReader in(data, size);
  const std::uint8_t flags = in.U8();
  sensor_msgs::PointCloud2 cloud;
  cloud.header.frame_id = "/map";
  cloud.is_bigendian = flags & 1;
  cloud.height = in.U32();
  cloud.width = in.U32();
  cloud.point_step = in.U32();
  cloud.row_step = in.U32();
  const int fields = in.U8() % 8;
  for (int i = 0; i < fields; ++i) {
    sensor_msgs::PointField field;
    field.name = kNames[in.U8() % 8];
    field.offset = in.U32();
    field.datatype = in.U8();
    field.count = in.U32();
    cloud.fields.push_back(field);
  }
  cloud.data = in.Bytes(in.remaining());
  tsa::CloudGridOptions options;
  options.statistic = static_cast<tsa::CellStatistic>(((flags >> 1) & 3) % 3);
  options.resolution_m = kResolutions_m[(flags >> 3) & 3];
  options.max_cells = std::size_t{1} << 20;
  options.fill_holes_max_cells = (flags >> 5) & 3;
  options.cell_variance = (flags & 0x80) == 0;
  tsa_fuzz::CheckHeightGridResult(tsa::CloudToHeightGrid(cloud, options));
  return 0;
}
