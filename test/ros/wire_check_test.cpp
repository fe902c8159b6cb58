// The wire checks (wire_check.h) and Guarded<M> (guarded_message.h): every valid message of each
// type passes and deserializes to itself; a length prefix asking for more than the bytes, a byte count
// that would wrap in 32 bits, a cut-off message and trailing bytes are refused with the field named.
#include "terrain_speed_arbiter/ros/guarded_message.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "../support/map_messages.h"

namespace tsa {
namespace {

using tsa_test::Patch;
using tsa_test::Serialize;

template <class M>
Guarded<M> Receive(std::vector<std::uint8_t> bytes) {
  Guarded<M> guarded;
  ros::serialization::IStream stream(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
  ros::serialization::deserialize(stream, guarded);
  return guarded;
}

grid_map_msgs::GridMap SmallGridMap() {
  grid_map_msgs::GridMap m;
  m.info.header.frame_id = "map";
  m.info.resolution = 0.1;
  m.info.length_x = 0.4;
  m.info.length_y = 0.3;
  m.info.pose.orientation.w = 1.0;
  m.layers = {"elevation", "variance"};
  m.basic_layers = {"elevation"};
  for (int layer = 0; layer < 2; ++layer) {
    std_msgs::Float32MultiArray a;
    a.layout.dim.resize(2);
    a.layout.dim[0].label = "column_index";
    a.layout.dim[0].size = 3;
    a.layout.dim[0].stride = 12;
    a.layout.dim[1].label = "row_index";
    a.layout.dim[1].size = 4;
    a.layout.dim[1].stride = 4;
    a.data.assign(12, 0.5f + layer);
    m.data.push_back(a);
  }
  return m;
}

sensor_msgs::PointCloud2 SmallCloud() {
  sensor_msgs::PointCloud2 c;
  c.header.frame_id = "map";
  c.height = 1;
  c.width = 3;
  for (const char* name : {"x", "y", "z"}) {
    sensor_msgs::PointField f;
    f.name = name;
    f.offset = static_cast<std::uint32_t>(4 * c.fields.size());
    f.datatype = sensor_msgs::PointField::FLOAT32;
    f.count = 1;
    c.fields.push_back(f);
  }
  c.point_step = 12;
  c.row_step = 36;
  c.data.assign(36, 1);
  return c;
}

nav_msgs::Path SmallPath() {
  nav_msgs::Path p;
  p.header.frame_id = "map";
  for (int i = 0; i < 3; ++i) {
    geometry_msgs::PoseStamped pose;
    pose.header.frame_id = "map";
    pose.pose.position.x = i;
    p.poses.push_back(pose);
  }
  return p;
}

octomap_msgs::Octomap SmallOctomap() {
  octomap_msgs::Octomap o;
  o.header.frame_id = "map";
  o.binary = true;
  o.id = "OcTree";
  o.resolution = 0.1;
  o.data.assign(40, 3);
  return o;
}

// Every prefix of a valid message and the message with a byte appended are refused.
template <class M>
void ExpectValidAndItsCutsRefused(const M& message) {
  const auto bytes = Serialize(message);
  const Guarded<M> whole = Receive<M>(bytes);
  ASSERT_TRUE(whole.wire.ok) << whole.wire.reason;
  ASSERT_TRUE(whole.message);
  EXPECT_EQ(Serialize(*whole.message), bytes);
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    const Guarded<M> cut = Receive<M>(std::vector<std::uint8_t>(bytes.begin(), bytes.begin() + static_cast<long>(n)));
    EXPECT_FALSE(cut.wire.ok) << n << " of " << bytes.size() << " bytes";
    EXPECT_FALSE(cut.message);
  }
  auto longer = bytes;
  longer.push_back(0);
  EXPECT_NE(Receive<M>(longer).wire.reason.find("1 bytes after the end"), std::string::npos);
}

TEST(WireCheck, ValidMessagesPassAndEveryCutIsRefused) {
  ExpectValidAndItsCutsRefused(SmallGridMap());
  ExpectValidAndItsCutsRefused(SmallCloud());
  ExpectValidAndItsCutsRefused(SmallPath());
  ExpectValidAndItsCutsRefused(SmallOctomap());
}

TEST(WireCheck, GigabyteLengthPrefixesAreRefusedNamingTheField) {
  const grid_map_msgs::GridMap m = SmallGridMap();
  const std::size_t layers_at = ros::serialization::serializationLength(m.info);
  const std::size_t first_data_at = layers_at + ros::serialization::serializationLength(m.layers) +
                                    ros::serialization::serializationLength(m.basic_layers) + 4 +
                                    ros::serialization::serializationLength(m.data[0].layout);
  struct Case {
    std::size_t offset;
    std::uint32_t value;
    const char* field;
  };
  const Case grid_cases[] = {
      {layers_at, 0xFFFFFFFFu, "layers: length prefix 4294967295"},
      {first_data_at, 0x3FFFFFF0u, "data[].data: length prefix 1073741808"},
      {first_data_at, 0x40000001u, "data[].data: length prefix 1073741825 needs at least 4294967300 bytes"},  // wraps to 4 in 32 bits
      // Two floats more than there are in the last layer (one more would eat the two uint16 indices).
      {ros::serialization::serializationLength(m) - 4 - 4 * m.data[1].data.size() - 4, 14u, "data[].data: length prefix 14"},
  };
  for (const Case& c : grid_cases) {
    auto bytes = Serialize(m);
    Patch(&bytes, c.offset, c.value);
    const auto g = Receive<grid_map_msgs::GridMap>(bytes);
    EXPECT_FALSE(g.wire.ok);
    EXPECT_FALSE(g.message);
    EXPECT_NE(g.wire.reason.find(c.field), std::string::npos) << g.wire.reason;
  }
  const sensor_msgs::PointCloud2 cloud = SmallCloud();
  auto cloud_bytes = Serialize(cloud);
  Patch(&cloud_bytes, cloud_bytes.size() - 1 - cloud.data.size() - 4, 0xFFFFFFF0u);
  EXPECT_NE(Receive<sensor_msgs::PointCloud2>(cloud_bytes).wire.reason.find("PointCloud2 on the wire: data: length prefix 4294967280"),
            std::string::npos);
  const nav_msgs::Path path = SmallPath();
  auto path_bytes = Serialize(path);
  Patch(&path_bytes, ros::serialization::serializationLength(path.header), 0x7FFFFFFFu);
  EXPECT_NE(Receive<nav_msgs::Path>(path_bytes).wire.reason.find("poses: length prefix"), std::string::npos);
  const octomap_msgs::Octomap octomap = SmallOctomap();
  auto octomap_bytes = Serialize(octomap);
  Patch(&octomap_bytes, octomap_bytes.size() - octomap.data.size() - 4, 0xFFFFFFFFu);
  EXPECT_NE(Receive<octomap_msgs::Octomap>(octomap_bytes).wire.reason.find("data: length prefix"), std::string::npos);
}

// Random corruptions of a valid message: whatever the check accepts, roscpp's deserializer reads
// without an exception (the check is never looser than the deserializer's own bounds).
TEST(WireCheck, WhatTheCheckAcceptsDeserializes) {
  std::mt19937_64 rng(9);
  const auto bytes = Serialize(SmallGridMap());
  int accepted = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    auto spoiled = bytes;
    const int flips = 1 + static_cast<int>(rng() % 4);
    for (int f = 0; f < flips; ++f) spoiled[rng() % spoiled.size()] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
    const auto g = Receive<grid_map_msgs::GridMap>(spoiled);
    if (g.wire.ok) {
      ++accepted;
      EXPECT_TRUE(g.message);
    }
  }
  EXPECT_GT(accepted, 0);  // flips of values, not of lengths, still pass
}

}  // namespace
}  // namespace tsa
