// octomap_msgs/Octomap from a structured prefix -> OctomapToHeightGrid; shared by the binary and the
// full target (octomap_binary_fuzz.cpp, octomap_full_fuzz.cpp), which fix map.binary.
//
// Input layout (fuzz_input.h, little-endian): u8 id (index into kIds), u8 output resolution (0 = the
// octree's, k = the octree's * (1 + k / 32)), u8 band (0 = unbounded, else the f32 pair below), u8
// statistic (mod 3; bits 2-3: hole filling, 0 = off, else 1 .. 3 cells), f64 octree resolution, f32 z_min, f32 z_max; the rest is the octree stream.
// max_nodes is 2^16 and max_cells 2^20 so each run stays small (the checks are the same).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include <octomap_msgs/Octomap.h>

#include "fuzz_input.h"
#include "grid_checks.h"
#include "terrain_speed_arbiter/adapters/octomap_height_grid.h"

namespace tsa_fuzz {

inline int FuzzOctomap(const std::uint8_t* data, std::size_t size, bool binary) {
  static const char* const kIds[] = {"OcTree", "ColorOcTree", "OcTreeStamped", "CountingOcTree"};
  ByteReader in(data, size);
  octomap_msgs::Octomap map;
  map.header.frame_id = "/map";
  map.binary = binary;
  map.id = kIds[in.U8() % 4];
  const std::uint8_t out_resolution = in.U8();
  const std::uint8_t band = in.U8();
  const std::uint8_t statistic = in.U8();
  map.resolution = in.F64();
  const float z_min = in.F32();
  const float z_max = in.F32();
  const std::vector<std::uint8_t> stream = in.Bytes(in.remaining());
  map.data.assign(stream.begin(), stream.end());

  tsa::OctomapGridOptions options;
  options.max_nodes = std::size_t{1} << 16;
  options.max_cells = std::size_t{1} << 20;
  options.statistic = static_cast<tsa::CellStatistic>((statistic & 3) % 3);
  options.fill_holes_max_cells = (statistic >> 2) & 3;
  if (out_resolution != 0 && std::isfinite(map.resolution) && map.resolution > 0.0) {
    options.resolution_m = map.resolution * (1.0 + out_resolution / 32.0);
    if (!std::isfinite(options.resolution_m)) options.resolution_m = 0.0;
  }
  if (band != 0 && std::isfinite(z_min) && std::isfinite(z_max) && z_min < z_max) {
    options.z_min_m = z_min;
    options.z_max_m = z_max;
  }
  CheckHeightGridResult(tsa::OctomapToHeightGrid(map, options));
  return 0;
}

}  // namespace tsa_fuzz
