// Checks of serialized messages before roscpp's deserializer sees them. ros::serialization resizes a
// vector to its 32-bit length prefix before it checks that the bytes are there (and computes the
// byte count of a fixed-size element array in 32 bits, which can wrap): a message of a few kilobytes
// can make it allocate and zero-fill gigabytes, stalling the node's callback thread for seconds and
// freezing the published limit (test/ros/wire_lengths_rostest.cpp). These walks read only the length
// prefixes and verify, in 64-bit arithmetic, that every array and string fits in the bytes that are
// there and that the message ends where its bytes end.
#pragma once

#include <cstddef>
#include <cstdint>

#include "terrain_speed_arbiter/core/common/status.h"

namespace tsa {

/// grid_map_msgs/GridMap.
Status CheckGridMapWire(const std::uint8_t* data, std::size_t size);
/// sensor_msgs/PointCloud2.
Status CheckPointCloud2Wire(const std::uint8_t* data, std::size_t size);
/// octomap_msgs/Octomap.
Status CheckOctomapWire(const std::uint8_t* data, std::size_t size);
/// nav_msgs/Path.
Status CheckPathWire(const std::uint8_t* data, std::size_t size);

}  // namespace tsa
