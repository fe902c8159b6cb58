// Builders of the map messages that the adapter tests, the rostests, the benchmarks and the fuzz seeds
// feed to the package: grid_map_msgs/GridMap as grid_map_ros writes one, sensor_msgs/PointCloud2 of
// float32 x, y, z, octomap_msgs/Octomap of an octree (and solid ground as an octree), and the
// serialized bytes of any message as roscpp puts them on the wire. Header-only.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include <grid_map_msgs/GridMap.h>
#include <octomap/OcTree.h>
#include <octomap_msgs/Octomap.h>
#include <ros/serialization.h>
#include <sensor_msgs/PointCloud2.h>

namespace tsa_test {

/// Where a grid map lies: rows along x, columns along y, the centre of the grid, the circular buffer's start.
struct GridMapGeometry {
  int rows = 0;
  int cols = 0;
  double resolution_m = 0.1;
  double center_x_m = 0.0;
  double center_y_m = 0.0;
  int outer_start_index = 0;
  int inner_start_index = 0;
  std::string frame_id = "map";
};

/// A GridMap of that geometry (identity orientation) with no layer yet: AddGridMapLayer adds them.
inline grid_map_msgs::GridMap GridMapWithoutLayers(const GridMapGeometry& g) {
  grid_map_msgs::GridMap map;
  map.info.header.frame_id = g.frame_id;
  map.info.resolution = g.resolution_m;
  map.info.length_x = g.rows * g.resolution_m;
  map.info.length_y = g.cols * g.resolution_m;
  map.info.pose.position.x = g.center_x_m;
  map.info.pose.position.y = g.center_y_m;
  map.info.pose.orientation.w = 1.0;
  map.outer_start_index = static_cast<std::uint16_t>(g.outer_start_index);
  map.inner_start_index = static_cast<std::uint16_t>(g.inner_start_index);
  return map;
}

/// Appends layer `name` the way grid_map_ros' GridMapRosConverter::toMessage writes it: column-major,
/// the value of the cell at unwrapped index (r, c) (centre at position + 0.5 * length - (0.5 + (r, c)) *
/// resolution) stored at buffer index ((r + outer_start) mod rows, (c + inner_start) mod cols).
/// `value(r, c)` gives that cell's float.
template <class Value>
void AddGridMapLayer(grid_map_msgs::GridMap* map, const GridMapGeometry& g, const std::string& name, Value value) {
  std_msgs::Float32MultiArray array;
  array.layout.dim.resize(2);
  array.layout.dim[0].label = "column_index";
  array.layout.dim[0].size = static_cast<std::uint32_t>(g.cols);
  array.layout.dim[0].stride = static_cast<std::uint32_t>(g.rows * g.cols);
  array.layout.dim[1].label = "row_index";
  array.layout.dim[1].size = static_cast<std::uint32_t>(g.rows);
  array.layout.dim[1].stride = static_cast<std::uint32_t>(g.rows);
  array.data.resize(static_cast<std::size_t>(g.rows) * g.cols);
  for (int c = 0; c < g.cols; ++c) {
    const std::size_t column = static_cast<std::size_t>((c + g.inner_start_index) % g.cols) * g.rows;
    for (int r = 0; r < g.rows; ++r) array.data[column + (r + g.outer_start_index) % g.rows] = value(r, c);
  }
  map->layers.push_back(name);
  map->data.push_back(std::move(array));
}

/// A PointCloud2 of `points` points in one row: float32 x, y, z at offsets 0, 4 and 8, `point_step`
/// bytes a point (at least 12), data zeroed; SetCloudPoint writes a point.
inline sensor_msgs::PointCloud2 XyzCloud(std::size_t points, std::uint32_t point_step, const std::string& frame_id = "map") {
  sensor_msgs::PointCloud2 cloud;
  cloud.header.frame_id = frame_id;
  cloud.fields.resize(3);
  const char* names[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    cloud.fields[i].name = names[i];
    cloud.fields[i].offset = 4 * i;
    cloud.fields[i].datatype = sensor_msgs::PointField::FLOAT32;
    cloud.fields[i].count = 1;
  }
  cloud.point_step = point_step;
  cloud.width = static_cast<std::uint32_t>(points);
  cloud.height = 1;
  cloud.row_step = cloud.width * cloud.point_step;
  cloud.data.resize(cloud.row_step);
  return cloud;
}

/// Writes point `index` of an XyzCloud.
inline void SetCloudPoint(sensor_msgs::PointCloud2* cloud, std::size_t index, float x, float y, float z) {
  const float xyz[3] = {x, y, z};
  std::memcpy(cloud->data.data() + index * cloud->point_step, xyz, sizeof(xyz));
}

/// The message of `tree` as octomap_server publishes it: binary (writeBinaryData) or full (writeData).
template <class Tree>
octomap_msgs::Octomap OctomapMessage(const Tree& tree, bool binary = true, const std::string& frame_id = "map") {
  std::stringstream stream;
  if (binary) {
    tree.writeBinaryData(stream);
  } else {
    tree.writeData(stream);
  }
  const std::string bytes = stream.str();
  octomap_msgs::Octomap message;
  message.header.frame_id = frame_id;
  message.binary = binary;
  message.id = tree.getTreeType();
  message.resolution = tree.getResolution();
  message.data.assign(bytes.begin(), bytes.end());
  return message;
}

/// Solid ground under z = height(x, y) over [min_x, max_x) x [min_y, max_y) in `tree`'s voxels: in each
/// column (at the voxel centres x, y) the voxel holding the surface (a voxel is occupied when its centre
/// lies below the surface, so the top of the column is the surface rounded to a voxel boundary) and
/// the one under it are occupied (the rest of the ground is never read), and, when `ceiling_z` is not
/// NaN, the voxel at that height too. Inner occupancy is updated at the end.
template <class Height>
void AddSolidGround(octomap::OcTree* tree, double min_x, double max_x, double min_y, double max_y, Height height,
                    double ceiling_z = NAN) {
  const double voxel = tree->getResolution();
  const long long kx0 = std::llround(min_x / voxel), kx1 = std::llround(max_x / voxel);
  const long long ky0 = std::llround(min_y / voxel), ky1 = std::llround(max_y / voxel);
  for (long long kx = kx0; kx < kx1; ++kx) {
    for (long long ky = ky0; ky < ky1; ++ky) {
      const double x = (kx + 0.5) * voxel;
      const double y = (ky + 0.5) * voxel;
      const long long top = static_cast<long long>(std::ceil(height(x, y) / voxel - 0.5)) - 1;
      for (long long kz = top - 1; kz <= top; ++kz) {
        tree->updateNode(octomap::point3d(static_cast<float>(x), static_cast<float>(y), static_cast<float>((kz + 0.5) * voxel)),
                         true, true);
      }
      if (!std::isnan(ceiling_z)) {
        tree->updateNode(octomap::point3d(static_cast<float>(x), static_cast<float>(y), static_cast<float>(ceiling_z)), true, true);
      }
    }
  }
  tree->updateInnerOccupancy();
}

/// `message` serialized as roscpp sends it.
template <class M>
std::vector<std::uint8_t> Serialize(const M& message) {
  std::vector<std::uint8_t> bytes(ros::serialization::serializationLength(message));
  ros::serialization::OStream stream(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
  ros::serialization::serialize(stream, message);
  return bytes;
}

/// Overwrites the 32-bit little-endian word at `offset` (a length prefix, say) with `value`.
inline void Patch(std::vector<std::uint8_t>* bytes, std::size_t offset, std::uint32_t value) {
  std::memcpy(bytes->data() + offset, &value, 4);
}

}  // namespace tsa_test
