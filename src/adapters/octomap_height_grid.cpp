#include "terrain_speed_arbiter/adapters/octomap_height_grid.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <istream>
#include <streambuf>
#include <vector>

#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>
#include <octomap/OcTreeStamped.h>

#include "terrain_speed_arbiter/adapters/frame_id.h"
#include "terrain_speed_arbiter/core/common/check.h"

namespace tsa {
namespace {

constexpr int kTreeDepth = 16;  // liboctomap's fixed depth: leaves at depth 16
constexpr std::size_t kMaxHeaderBytes = 64 * 1024;
constexpr const char* kBinaryFileHeader = "# Octomap OcTree binary file";
constexpr const char* kFullFileHeader = "# Octomap OcTree file";

HeightGridResult Fail(const std::string& why) {
  HeightGridResult result;
  result.status = Status::Failure("Octomap: " + why);
  return result;
}

// Bytes per node in the full stream of each tree type liboctomap ships (value first, then extras);
// 0 for an unknown id.
std::size_t FullPayloadBytes(const std::string& id) {
  if (id == "OcTree" || id == "OcTreeStamped") return sizeof(float);  // OcTreeNodeStamped writes only its value
  if (id == "ColorOcTree") return sizeof(float) + 3;                   // value + r, g, b
  return 0;
}

// An istream over bytes already in memory (no copy).
class MemoryBuffer : public std::streambuf {
 public:
  MemoryBuffer(const std::uint8_t* data, std::size_t size) {
    char* begin = reinterpret_cast<char*>(const_cast<std::uint8_t*>(data));
    setg(begin, begin, begin + size);
  }
};

// Child i of a binary-stream node: bits 2i, 2i+1 of byte i / 4 (low bit first, as std::bitset reads).
// 10 = free leaf, 01 = occupied leaf, 11 = inner node, 00 = no child.
Status ReadBinaryNode(const std::uint8_t* data, std::size_t size, std::size_t* pos, int depth, std::size_t max_nodes,
                      std::size_t* nodes, std::uint8_t* inner_mask) {
  if (size - *pos < 2) {
    return Status::Failure("the binary stream is truncated at byte " + std::to_string(*pos) + " of " + std::to_string(size));
  }
  const std::uint8_t bytes[2] = {data[*pos], data[*pos + 1]};
  std::uint8_t mask = 0;
  int children = 0;
  for (int i = 0; i < 8; ++i) {
    const int shift = 2 * (i % 4);
    const bool first = ((bytes[i / 4] >> shift) & 1) != 0;
    const bool second = ((bytes[i / 4] >> (shift + 1)) & 1) != 0;
    if (first || second) ++children;
    if (first && second) mask = static_cast<std::uint8_t>(mask | (1u << i));
  }
  if (children == 0) {
    return Status::Failure(depth == 0 ? std::string("the tree holds no voxel below its root")
                                      : "an inner node at depth " + std::to_string(depth) + " (byte " +
                                            std::to_string(*pos) + ") has no children");
  }
  if (mask != 0 && depth + 1 >= kTreeDepth) {
    return Status::Failure("the tree is deeper than " + std::to_string(kTreeDepth) + " levels (byte " + std::to_string(*pos) + ")");
  }
  *nodes += static_cast<std::size_t>(children);
  if (*nodes > max_nodes) return Status::Failure("the tree has more than max_nodes = " + std::to_string(max_nodes) + " nodes");
  *pos += 2;
  *inner_mask = mask;
  return Status::Ok();
}

Status ReadFullNode(const std::uint8_t* data, std::size_t size, std::size_t* pos, int depth, std::size_t payload_bytes,
                    std::size_t max_nodes, std::size_t* nodes, std::uint8_t* child_mask) {
  if (size - *pos < payload_bytes + 1) {
    return Status::Failure("the full stream is truncated at byte " + std::to_string(*pos) + " of " + std::to_string(size));
  }
  float log_odds = 0.0f;
  std::memcpy(&log_odds, data + *pos, sizeof(float));
  if (!std::isfinite(log_odds)) {
    return Status::Failure("the node at byte " + std::to_string(*pos) + " has a non-finite occupancy value");
  }
  const std::uint8_t mask = data[*pos + payload_bytes];
  if (mask != 0 && depth >= kTreeDepth) {
    return Status::Failure("the tree is deeper than " + std::to_string(kTreeDepth) + " levels (byte " + std::to_string(*pos) + ")");
  }
  *nodes += static_cast<std::size_t>(__builtin_popcount(mask));
  if (*nodes > max_nodes) return Status::Failure("the tree has more than max_nodes = " + std::to_string(max_nodes) + " nodes");
  *pos += payload_bytes + 1;
  *child_mask = mask;
  return Status::Ok();
}

// Column tops of the occupied voxels in the band, then the grid at the output resolution.
template <class Tree>
HeightGridResult TreeToGrid(const Tree& tree, const OctomapGridOptions& options, const std::string& frame_id) {
  const double r = tree.getResolution();
  const double out_res = options.resolution_m > 0.0 ? options.resolution_m : r;
  if (out_res < r * (1.0 - 1e-9)) {
    return Fail("resolution_m " + DescribeValue(out_res) + " m is finer than the octree's voxels (" + DescribeValue(r) + " m)");
  }
  const auto in_band = [&options](double z) { return z >= options.z_min_m && z <= options.z_max_m; };
  // Column index range of a leaf: its footprint covers columns k0 .. k1 of the voxel lattice.
  const auto columns = [r](double centre, double half, long long* k0, long long* k1) {
    *k0 = std::llround((centre - half) / r);
    *k1 = std::llround((centre + half) / r) - 1;
  };
  HeightGridResult result;
  long long kx_min = LLONG_MAX, kx_max = LLONG_MIN, ky_min = LLONG_MAX, ky_max = LLONG_MIN;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    if (!in_band(it.getZ())) {
      ++result.skipped;
      if (it.getZ() > options.z_max_m) ++result.above_band;
      continue;
    }
    ++result.used;
    const double half = 0.5 * it.getSize();
    long long x0, x1, y0, y1;
    columns(it.getX(), half, &x0, &x1);
    columns(it.getY(), half, &y0, &y1);
    kx_min = std::min(kx_min, x0);
    kx_max = std::max(kx_max, x1);
    ky_min = std::min(ky_min, y0);
    ky_max = std::max(ky_max, y1);
  }
  if (result.used == 0) {
    return Fail("no occupied voxel has its centre in the z band [" + DescribeValue(options.z_min_m) + ", " +
                DescribeValue(options.z_max_m) + "] m (" + std::to_string(result.skipped) + " occupied outside it)");
  }
  const double nx_d = static_cast<double>(kx_max - kx_min + 1);
  const double ny_d = static_cast<double>(ky_max - ky_min + 1);
  if (nx_d * ny_d > static_cast<double>(options.max_cells) || nx_d > INT_MAX || ny_d > INT_MAX) {
    return Fail("the occupied voxels span " + DescribeValue(nx_d) + " x " + DescribeValue(ny_d) +
                " voxel columns, more than max_cells " + std::to_string(options.max_cells));
  }
  const std::size_t nx = static_cast<std::size_t>(nx_d);
  const std::size_t ny = static_cast<std::size_t>(ny_d);
  std::vector<float> tops(nx * ny, -std::numeric_limits<float>::infinity());
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it) || !in_band(it.getZ())) continue;
    const double half = 0.5 * it.getSize();
    const float top = static_cast<float>(it.getZ() + half);
    long long x0, x1, y0, y1;
    columns(it.getX(), half, &x0, &x1);
    columns(it.getY(), half, &y0, &y1);
    for (long long ky = y0; ky <= y1; ++ky) {
      float* row = tops.data() + static_cast<std::size_t>(ky - ky_min) * nx;
      for (long long kx = x0; kx <= x1; ++kx) {
        float& cell = row[kx - kx_min];
        cell = std::max(cell, top);
      }
    }
  }
  // A column top is quantized to its voxel: uniform over the voxel's side, variance r^2 / 12.
  const double quantization_m2 = r * r / 12.0;
  if (std::abs(out_res / r - 1.0) < 1e-9) {
    result.grid = HeightGrid(frame_id, kx_min * r, ky_min * r, r, static_cast<int>(nx), static_cast<int>(ny),
                             options.max_cells);
    if (options.cell_variance) result.grid.AddVarianceLayer();
    std::vector<float>& heights = result.grid.mutable_heights_m();
    std::vector<float>& variances = result.grid.mutable_variances_m2();
    for (std::size_t k = 0; k < tops.size(); ++k) {
      if (!std::isfinite(tops[k])) continue;
      heights[k] = tops[k];
      if (options.cell_variance) variances[k] = static_cast<float>(quantization_m2);
    }
  } else {
    const GridGeometry geometry = AlignedGeometry((kx_min + 0.5) * r, (kx_max + 0.5) * r, (ky_min + 0.5) * r,
                                                  (ky_max + 0.5) * r, out_res);
    if (geometry.CellCount() > static_cast<double>(options.max_cells)) {
      return Fail(DescribeValue(geometry.CellCount()) + " cells at " + DescribeValue(out_res) +
                  " m, more than max_cells " + std::to_string(options.max_cells));
    }
    float low = std::numeric_limits<float>::infinity();
    float high = -low;
    for (const float top : tops) {
      if (!std::isfinite(top)) continue;
      low = std::min(low, top);
      high = std::max(high, top);
    }
    HeightAccumulator accumulator(geometry, options.statistic, options.max_cells, 0.5 * (double(low) + double(high)),
                                  options.cell_variance ? CellVariance::kPointVariance : CellVariance::kNone,
                                  quantization_m2);
    for (std::size_t ky = 0; ky < ny; ++ky) {
      for (std::size_t kx = 0; kx < nx; ++kx) {
        const float top = tops[ky * nx + kx];
        if (std::isfinite(top)) {
          accumulator.Add((kx_min + static_cast<long long>(kx) + 0.5) * r, (ky_min + static_cast<long long>(ky) + 0.5) * r, top);
        }
      }
    }
    result.grid = accumulator.Finish(frame_id);
  }
  result.filled_cells = FillHoles(&result.grid, options.fill_holes_max_cells);
  result.status = Status::Ok();
  return result;
}

template <class Tree>
HeightGridResult ReadAndConvert(const std::uint8_t* data, std::size_t size, bool binary, double resolution,
                                std::size_t nodes, const OctomapGridOptions& options, const std::string& frame_id) {
  Tree tree(resolution);
  MemoryBuffer buffer(data, size);
  std::istream in(&buffer);
  if (binary) {
    tree.readBinaryData(in);
  } else {
    tree.readData(in);
  }
  if (tree.size() != nodes) {
    return Fail("liboctomap read " + std::to_string(tree.size()) + " nodes, the stream holds " + std::to_string(nodes));
  }
  return TreeToGrid(tree, options, frame_id);
}

// Checks the metadata and the stream, then reads it with liboctomap. expected_nodes: from a file header,
// or SIZE_MAX when there is none.
HeightGridResult ConvertStream(const std::uint8_t* data, std::size_t size, bool binary, const std::string& id,
                               double resolution, std::size_t expected_nodes, const OctomapGridOptions& options,
                               const std::string& frame_id) {
  if (!(std::isfinite(resolution) && resolution > 0.0)) {
    return Fail("resolution must be finite and > 0, got " + DescribeValue(resolution));
  }
  if (resolution < kMinOctreeResolution_m || resolution > kMaxOctreeResolution_m) {
    return Fail("resolution " + DescribeValue(resolution) + " m is outside [" + DescribeValue(kMinOctreeResolution_m) +
                ", " + DescribeValue(kMaxOctreeResolution_m) + "] m");
  }
  const std::size_t payload = FullPayloadBytes(id);
  if (payload == 0) return Fail("unknown octree id '" + id + "' (expected OcTree, ColorOcTree or OcTreeStamped)");
  if (size == 0) return Fail("the " + std::string(binary ? "binary" : "full") + " stream is empty");
  std::size_t nodes = 0;
  const Status valid = ValidateOctreeStream(data, size, binary, payload, options.max_nodes, &nodes);
  if (!valid.ok) {
    return Fail(valid.reason + (binary ? " (is the stream really binary?)" : " (is the stream really a full one?)"));
  }
  if (expected_nodes != SIZE_MAX && expected_nodes != nodes) {
    return Fail("the header announces " + std::to_string(expected_nodes) + " nodes, the stream holds " + std::to_string(nodes));
  }
  // A binary stream carries occupancy only, whatever the tree type; it is read into an OcTree.
  if (binary || id == "OcTree") return ReadAndConvert<octomap::OcTree>(data, size, binary, resolution, nodes, options, frame_id);
  if (id == "ColorOcTree") return ReadAndConvert<octomap::ColorOcTree>(data, size, false, resolution, nodes, options, frame_id);
  return ReadAndConvert<octomap::OcTreeStamped>(data, size, false, resolution, nodes, options, frame_id);
}

}  // namespace

bool OctomapGridOptions::IsValid(std::string* why) const {
  if (!(std::isfinite(resolution_m) && resolution_m >= 0.0)) {
    return Invalid(why, "resolution_m must be finite and >= 0 (0 = the octree's), got " + DescribeValue(resolution_m));
  }
  if (std::isnan(z_min_m) || std::isnan(z_max_m) || !(z_min_m < z_max_m)) {
    return Invalid(why, "the z band needs z_min_m < z_max_m, got " + DescribeValue(z_min_m) + " .. " + DescribeValue(z_max_m));
  }
  if (max_nodes == 0) return Invalid(why, "max_nodes must be >= 1");
  if (max_cells == 0) return Invalid(why, "max_cells must be >= 1");
  if (fill_holes_max_cells < 0 || fill_holes_max_cells > kMaxFillHolesCells) {
    return Invalid(why, "fill_holes_max_cells must be in [0, " + std::to_string(kMaxFillHolesCells) + "] cells, got " +
                            std::to_string(fill_holes_max_cells));
  }
  return true;
}

Status ValidateOctreeStream(const std::uint8_t* data, std::size_t size, bool binary, std::size_t payload_bytes,
                            std::size_t max_nodes, std::size_t* node_count) {
  if (data == nullptr || size == 0) return Status::Failure("the stream is empty");
  if (!binary && payload_bytes < sizeof(float)) {
    return Status::Failure("a full stream needs at least " + std::to_string(sizeof(float)) + " payload bytes per node");
  }
  // Depth-first, pre-order like liboctomap's readers, with an explicit stack bounded by the tree depth.
  struct Frame {
    int depth;
    std::uint8_t pending;  // children still to read
  };
  Frame stack[kTreeDepth + 2];
  int top = 0;
  std::size_t pos = 0;
  std::size_t nodes = 1;  // the root
  const auto read = [&](int depth, std::uint8_t* mask) {
    return binary ? ReadBinaryNode(data, size, &pos, depth, max_nodes, &nodes, mask)
                  : ReadFullNode(data, size, &pos, depth, payload_bytes, max_nodes, &nodes, mask);
  };
  std::uint8_t mask = 0;
  Status status = read(0, &mask);
  if (!status.ok) return status;
  stack[top++] = {0, mask};
  while (top > 0) {
    Frame& frame = stack[top - 1];
    if (frame.pending == 0) {
      --top;
      continue;
    }
    frame.pending = static_cast<std::uint8_t>(frame.pending & (frame.pending - 1));  // children in index order
    const int depth = frame.depth + 1;
    status = read(depth, &mask);
    if (!status.ok) return status;
    stack[top++] = {depth, mask};
  }
  if (pos != size) {
    return Status::Failure(std::to_string(size - pos) + " bytes follow the end of the tree at byte " + std::to_string(pos));
  }
  if (node_count != nullptr) *node_count = nodes;
  return Status::Ok();
}

HeightGridResult OctomapToHeightGrid(const octomap_msgs::Octomap& map, const OctomapGridOptions& options) {
  RequireValid(options, "OctomapGridOptions");
  return ConvertStream(reinterpret_cast<const std::uint8_t*>(map.data.data()), map.data.size(), map.binary, map.id,
                       map.resolution, SIZE_MAX, options, NormalizeFrameId(map.header.frame_id));
}

HeightGridResult LoadOctomapFile(const std::string& path, const OctomapGridOptions& options, const std::string& frame_id) {
  RequireValid(options, "OctomapGridOptions");
  std::ifstream file(path, std::ios::binary | std::ios::ate);
  if (!file) return Fail("cannot open '" + path + "'");
  const std::streamoff file_size = file.tellg();
  // A node takes at least a quarter byte in a binary stream and at most 8 bytes in a full one.
  const double size_limit = 8.0 * static_cast<double>(options.max_nodes) + kMaxHeaderBytes;
  if (file_size < 0 || static_cast<double>(file_size) > size_limit) {
    return Fail("'" + path + "' has " + std::to_string(file_size) + " bytes, more than a tree of max_nodes = " +
                std::to_string(options.max_nodes) + " nodes can take");
  }
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(file_size));
  file.seekg(0);
  if (!bytes.empty() && !file.read(reinterpret_cast<char*>(bytes.data()), file_size)) return Fail("cannot read '" + path + "'");

  // Header: a first line naming the format, then `#` comments and `key value` lines up to `data`.
  std::size_t pos = 0;
  const auto next_line = [&bytes, &pos](std::string* line) {
    const std::size_t limit = std::min(bytes.size(), kMaxHeaderBytes);
    if (pos >= limit) return false;
    const auto begin = bytes.begin() + static_cast<std::ptrdiff_t>(pos);
    const auto newline = std::find(begin, bytes.begin() + static_cast<std::ptrdiff_t>(limit), '\n');
    if (newline == bytes.begin() + static_cast<std::ptrdiff_t>(limit)) return false;
    line->assign(begin, newline);
    if (!line->empty() && line->back() == '\r') line->pop_back();
    pos = static_cast<std::size_t>(newline - bytes.begin()) + 1;
    return true;
  };
  std::string line;
  if (!next_line(&line)) return Fail("'" + path + "' is not an OctoMap file (no header line)");
  bool binary = false;
  if (line.rfind(kBinaryFileHeader, 0) == 0) {
    binary = true;
  } else if (line.rfind(kFullFileHeader, 0) != 0) {
    return Fail("'" + path + "' is not an OctoMap file: its first line is not '" + kBinaryFileHeader + "' or '" +
                kFullFileHeader + "'");
  }
  std::string id;
  double resolution = std::numeric_limits<double>::quiet_NaN();
  std::size_t announced = SIZE_MAX;
  bool data_found = false;
  while (next_line(&line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto space = line.find(' ');
    const std::string key = line.substr(0, space);
    const std::string value = space == std::string::npos ? std::string() : line.substr(space + 1);
    if (key == "data") {
      data_found = true;
      break;
    }
    char* end = nullptr;
    if (key == "id") {
      id = value;
    } else if (key == "res") {
      resolution = std::strtod(value.c_str(), &end);
      if (value.empty() || *end != '\0') return Fail("'" + path + "': header res is not a number: '" + value + "'");
    } else if (key == "size") {
      const unsigned long long parsed = std::strtoull(value.c_str(), &end, 10);
      if (value.empty() || *end != '\0' || value[0] == '-') return Fail("'" + path + "': header size is not a count: '" + value + "'");
      announced = static_cast<std::size_t>(parsed);
    }
  }
  if (!data_found) return Fail("'" + path + "': no 'data' line within the first " + std::to_string(kMaxHeaderBytes) + " bytes");
  if (announced == SIZE_MAX) return Fail("'" + path + "': the header has no 'size' line");
  HeightGridResult result = ConvertStream(bytes.data() + pos, bytes.size() - pos, binary, id, resolution, announced,
                                          options, NormalizeFrameId(frame_id));
  if (!result.status.ok) result.status.reason = path + ": " + result.status.reason;
  return result;
}

}  // namespace tsa
