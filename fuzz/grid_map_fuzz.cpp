// grid_map_msgs/GridMap built from a structured prefix -> GridMapToHeightGrid.
//
// Input layout (fuzz_input.h, little-endian): f64 resolution, f64 length_x, f64 length_y, f64 position x,
// f64 position y, u16 outer_start_index, u16 inner_start_index, u8 layer byte: the layer count (bits
// 0-1), the variance layer the options name (bits 2-3, index into kVarianceLayers: present, absent or
// none), the hole filling (bits 4-5: 0 = off, else 1 .. 3 cells); per layer a u8 name (index into
// kLayers), u8 data array count (mod 4) and per array: u8 dim count (mod 4), per dim u8 label (index
// into kLabels), u32 size, u32 stride; u32 data_offset, u32 value count, then the values as f32 (as
// many as the count asks and the input holds). The variance layer may be absent, of another size than
// the elevation or hold negative, NaN and infinite values: every case must come back as a valid grid or
// a failure with a reason.
#include <cstddef>
#include <cstdint>

#include <grid_map_msgs/GridMap.h>

#include "fuzz_input.h"
#include "grid_checks.h"
#include "terrain_speed_arbiter/adapters/grid_map_height_grid.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const char* const kLayers[] = {"elevation", "variance", "", "elevation "};
  static const char* const kLabels[] = {"column_index", "row_index", "", "x"};
  static const char* const kVarianceLayers[] = {"variance", "", "elevation ", "height_variance"};
  tsa_fuzz::ByteReader in(data, size);
  grid_map_msgs::GridMap map;
  map.info.header.frame_id = "/odom";
  map.info.resolution = in.F64();
  map.info.length_x = in.F64();
  map.info.length_y = in.F64();
  map.info.pose.position.x = in.F64();
  map.info.pose.position.y = in.F64();
  map.info.pose.orientation.w = 1.0;
  map.outer_start_index = in.U16();
  map.inner_start_index = in.U16();
  const std::uint8_t layer_byte = in.U8();
  const int layers = layer_byte % 4;
  for (int i = 0; i < layers; ++i) map.layers.push_back(kLayers[in.U8() % 4]);
  const int arrays = in.U8() % 4;
  for (int a = 0; a < arrays; ++a) {
    std_msgs::Float32MultiArray array;
    const int dims = in.U8() % 4;
    for (int d = 0; d < dims; ++d) {
      std_msgs::MultiArrayDimension dim;
      dim.label = kLabels[in.U8() % 4];
      dim.size = in.U32();
      dim.stride = in.U32();
      array.layout.dim.push_back(dim);
    }
    array.layout.data_offset = in.U32();
    const std::size_t values = std::min<std::size_t>(in.U32(), in.remaining() / sizeof(float));
    array.data.resize(values);
    for (float& v : array.data) v = in.F32();
    map.data.push_back(array);
  }
  tsa::GridMapOptions options;
  options.max_cells = std::size_t{1} << 20;
  options.variance_layer = kVarianceLayers[(layer_byte >> 2) % 4];
  options.fill_holes_max_cells = (layer_byte >> 4) % 4;
  tsa_fuzz::CheckHeightGridResult(tsa::GridMapToHeightGrid(map, options));
  return 0;
}
