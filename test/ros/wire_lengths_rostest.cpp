// Map messages whose wire length fields ask for gigabytes (doc/reliability.md, fault matrix). roscpp deserializes
// a message before our callback sees it, and ros::serialization resizes a vector to its length prefix
// before it checks that the bytes are there: a few kilobytes on the wire can ask for 4 GB (or, when
// sizeof(T) * length overflows 32 bits, get a 4 GB vector that passes the check). The test publishes
// such crafted bytes (a valid message serialized, one length prefix patched) under the real message
// type and md5sum on each node's map topic, with path and tf fresh and no valid map: each node must
// stay up, keep publishing at its rate (no gap over two periods), never raise its limit, be fail-safe
// with the fallback, and recover when valid maps return.
#include "rostest_support.h"

#include <cstring>
#include <map>

namespace {

using terrain_speed_arbiter::SpeedLimits;
using tsa_test::Feeder;
using tsa_test::IsFailsafe;
using tsa_test::IsOk;
using tsa_test::Recorder;

constexpr double kFallback = 0.5;  // fallback_speed of arbiter_test.yaml [m/s]
constexpr double kPeriodS = 0.1;   // rate 10 Hz

// Serialized bytes published as message type M (its md5sum, datatype and definition), verbatim.
template <class M>
struct Raw {
  std::vector<std::uint8_t> bytes;
};

}  // namespace

namespace ros {
namespace message_traits {
template <class M>
struct MD5Sum<Raw<M>> {
  static const char* value() { return MD5Sum<M>::value(); }
  static const char* value(const Raw<M>&) { return value(); }
};
template <class M>
struct DataType<Raw<M>> {
  static const char* value() { return DataType<M>::value(); }
  static const char* value(const Raw<M>&) { return value(); }
};
template <class M>
struct Definition<Raw<M>> {
  static const char* value() { return Definition<M>::value(); }
  static const char* value(const Raw<M>&) { return value(); }
};
}  // namespace message_traits
namespace serialization {
template <class M>
struct Serializer<Raw<M>> {
  template <typename Stream>
  static void write(Stream& stream, const Raw<M>& m) {
    std::memcpy(stream.advance(static_cast<std::uint32_t>(m.bytes.size())), m.bytes.data(), m.bytes.size());
  }
  template <typename Stream>
  static void read(Stream& stream, Raw<M>& m) {
    m.bytes.assign(stream.getData(), stream.getData() + stream.getLength());
  }
  static std::uint32_t serializedLength(const Raw<M>& m) { return static_cast<std::uint32_t>(m.bytes.size()); }
};
}  // namespace serialization
}  // namespace ros

namespace {

using tsa_test::Patch;
using tsa_test::Serialize;

// One crafted message: `send(stamp)` publishes it.
struct Attack {
  const char* name;
  const char* type;  // node
  std::function<void(const ros::Time&)> send;
};

Feeder* feeder = nullptr;
std::map<std::string, Recorder*> nodes;
grid_map_msgs::GridMap* valid_grid_map = nullptr;
sensor_msgs::PointCloud2* valid_cloud = nullptr;

void RunAttack(const Attack& attack, double hold_s = 4.0) {
  Recorder& node = *nodes[attack.type];
  SpeedLimits decided;
  ASSERT_TRUE(node.WaitFor([](const SpeedLimits& x) { return IsOk(x) && x.commanded_speed > kFallback; }, 40.0, &decided))
      << attack.name << ": no decided limit before the attack";
  const double before = decided.commanded_speed;
  feeder->publish_map = false;
  const double t0 = ros::WallTime::now().toSec();
  while (ros::WallTime::now().toSec() < t0 + hold_s) {
    attack.send(ros::Time::now());
    ros::WallDuration(0.5).sleep();
  }
  const double t1 = ros::WallTime::now().toSec();
  feeder->publish_map = true;
  const auto received = node.Since(t0);
  double last = t0, largest_gap = 0.0, gap_at = 0.0;
  bool failsafe = false;
  for (const auto& r : received) {
    if (r.wall_s > t1) break;
    if (r.wall_s - last > largest_gap) {
      largest_gap = r.wall_s - last;
      gap_at = last - t0;
    }
    last = r.wall_s;
    EXPECT_LE(r.msg.commanded_speed, before + 1e-9) << attack.name << ": the limit rose";
    if (IsFailsafe(r.msg) && r.wall_s > t0 + 1.0) failsafe = true;
  }
  largest_gap = std::max(largest_gap, t1 - last);
  std::cout << attack.name << ": " << received.size() << " messages, largest gap " << largest_gap / kPeriodS << " periods at t0 + "
            << gap_at << " s" << std::endl;
  EXPECT_LE(largest_gap, 2.0 * kPeriodS + 0.05) << attack.name << ": publishing gap";
  EXPECT_TRUE(failsafe) << attack.name << ": not fail-safe without a valid map";
  EXPECT_EQ(node.last_speed_limit(), kFallback) << attack.name;
  SpeedLimits recovered;
  EXPECT_TRUE(node.WaitFor([](const SpeedLimits& x) { return IsOk(x) && x.commanded_speed > kFallback; }, 40.0, &recovered))
      << attack.name << ": the node did not recover (is it still running?)";
}

// Offsets in the serialized messages, from the sizes of their parts.
std::size_t GridMapLayersOffset(const grid_map_msgs::GridMap& m) { return ros::serialization::serializationLength(m.info); }
std::size_t GridMapFirstDataOffset(const grid_map_msgs::GridMap& m) {
  // info, layers, basic_layers, data[] count, then data[0]: layout, then its float32[] length prefix.
  return ros::serialization::serializationLength(m.info) + ros::serialization::serializationLength(m.layers) +
         ros::serialization::serializationLength(m.basic_layers) + 4 +
         ros::serialization::serializationLength(m.data[0].layout);
}
std::size_t CloudDataOffset(const sensor_msgs::PointCloud2& c) {
  return ros::serialization::serializationLength(c) - 1 - c.data.size() - 4;  // ... data[] is_dense
}

ros::Publisher* grid_map_raw = nullptr;
ros::Publisher* cloud_raw = nullptr;

void SendGridMap(const ros::Time& stamp, std::size_t (*offset)(const grid_map_msgs::GridMap&), std::uint32_t length) {
  grid_map_msgs::GridMap m = *valid_grid_map;
  m.info.header.stamp = stamp;
  Raw<grid_map_msgs::GridMap> raw{Serialize(m)};
  Patch(&raw.bytes, offset(m), length);
  grid_map_raw->publish(raw);
}

void SendCloud(const ros::Time& stamp, std::size_t (*offset)(const sensor_msgs::PointCloud2&), std::uint32_t length) {
  sensor_msgs::PointCloud2 c = *valid_cloud;
  c.header.stamp = stamp;
  Raw<sensor_msgs::PointCloud2> raw{Serialize(c)};
  Patch(&raw.bytes, offset(c), length);
  cloud_raw->publish(raw);
}

TEST(WireLengths, SerializationHelpersFindTheLengthPrefixes) {
  // The patched offsets hold the lengths they are meant to (so each attack changes what it says).
  grid_map_msgs::GridMap m = *valid_grid_map;
  const auto g = Serialize(m);
  std::uint32_t value = 0;
  std::memcpy(&value, g.data() + GridMapLayersOffset(m), 4);
  EXPECT_EQ(value, m.layers.size());
  std::memcpy(&value, g.data() + GridMapFirstDataOffset(m), 4);
  EXPECT_EQ(value, m.data[0].data.size());
  const auto c = Serialize(*valid_cloud);
  std::memcpy(&value, c.data() + CloudDataOffset(*valid_cloud), 4);
  EXPECT_EQ(value, valid_cloud->data.size());
}

TEST(WireLengths, GridMapFloatArrayOfFourGigabytes) {
  // 0x3FFFFFF0 floats: resized to 4 GB, then the bytes are missing (StreamOverrunException).
  RunAttack({"grid_map float32[] length 0x3FFFFFF0", "grid_map",
             [](const ros::Time& t) { SendGridMap(t, GridMapFirstDataOffset, 0x3FFFFFF0u); }});
}

TEST(WireLengths, GridMapFloatArrayWhoseByteCountOverflows) {
  // 0x40000001 floats: 4 * length wraps to 4 bytes, so the check passes with a 4 GB vector.
  RunAttack({"grid_map float32[] length 0x40000001", "grid_map",
             [](const ros::Time& t) { SendGridMap(t, GridMapFirstDataOffset, 0x40000001u); }});
}

TEST(WireLengths, GridMapLayerListOfFourGigaStrings) {
  RunAttack({"grid_map layers[] length 0xFFFFFFFF", "grid_map",
             [](const ros::Time& t) { SendGridMap(t, GridMapLayersOffset, 0xFFFFFFFFu); }});
}

TEST(WireLengths, CloudDataOfFourGigabytes) {
  RunAttack({"cloud uint8[] length 0xFFFFFFF0", "cloud",
             [](const ros::Time& t) { SendCloud(t, CloudDataOffset, 0xFFFFFFF0u); }});
}

}  // namespace

int main(int argc, char** argv) {
  return tsa_test::RostestMain(argc, argv, "wire_lengths_rostest", [](ros::NodeHandle& nh) {
    tsa_test::Terrain terrain(1024.0, 83);
    grid_map_msgs::GridMap grid_map_message = tsa_test::MakeGridMap(terrain);
    sensor_msgs::PointCloud2 cloud_message = tsa_test::MakeCloud(terrain);
    valid_grid_map = &grid_map_message;
    valid_cloud = &cloud_message;
    Feeder feeder_instance(nh);
    feeder_instance.AddGridMap("/grid_map/elevation_map", grid_map_message);
    feeder_instance.AddCloud("/cloud/terrain_cloud", cloud_message);
    // The crafted bytes go out on the same topics, from publishers of the same type.
    ros::Publisher grid_map_publisher = nh.advertise<Raw<grid_map_msgs::GridMap>>("/grid_map/elevation_map", 1);
    ros::Publisher cloud_publisher = nh.advertise<Raw<sensor_msgs::PointCloud2>>("/cloud/terrain_cloud", 1);
    grid_map_raw = &grid_map_publisher;
    cloud_raw = &cloud_publisher;
    Recorder grid_map(nh, "/grid_map"), cloud(nh, "/cloud");
    nodes = {{"grid_map", &grid_map}, {"cloud", &cloud}};
    feeder = &feeder_instance;
    feeder_instance.Start();
    return RUN_ALL_TESTS();
  });
}
