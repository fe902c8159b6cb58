// Guarded<M>: subscribe to a topic of message type M (same md5sum, datatype and definition, so any
// publisher of M connects) but deserialize only after the wire check of M (wire_check.h) has passed.
// A message whose length prefixes ask for more than its bytes arrives as `wire` failed with the
// reason and no `message`, at the cost of reading its length prefixes, instead of a multi-gigabyte
// allocation inside roscpp before the callback runs.
#pragma once

#include <cstdint>

#include <boost/make_shared.hpp>
#include <boost/shared_ptr.hpp>
#include <grid_map_msgs/GridMap.h>
#include <nav_msgs/Path.h>
#include <octomap_msgs/Octomap.h>
#include <ros/message_traits.h>
#include <ros/serialization.h>
#include <sensor_msgs/PointCloud2.h>

#include "terrain_speed_arbiter/core/common/status.h"
#include "terrain_speed_arbiter/ros/wire_check.h"

namespace tsa {

/// The check of M's serialized form (specialized for the message types the node subscribes to).
template <class M>
struct WireCheck;
template <>
struct WireCheck<grid_map_msgs::GridMap> {
  static Status Check(const std::uint8_t* data, std::size_t size) { return CheckGridMapWire(data, size); }
};
template <>
struct WireCheck<sensor_msgs::PointCloud2> {
  static Status Check(const std::uint8_t* data, std::size_t size) { return CheckPointCloud2Wire(data, size); }
};
template <>
struct WireCheck<octomap_msgs::Octomap> {
  static Status Check(const std::uint8_t* data, std::size_t size) { return CheckOctomapWire(data, size); }
};
template <>
struct WireCheck<nav_msgs::Path> {
  static Status Check(const std::uint8_t* data, std::size_t size) { return CheckPathWire(data, size); }
};

/// A message of type M received through the wire check.
template <class M>
struct Guarded {
  Status wire;                      ///< failed with the reason when the bytes were refused
  boost::shared_ptr<M> message;     ///< the deserialized message when wire.ok, else null
};

}  // namespace tsa

namespace ros {
namespace message_traits {
template <class M>
struct MD5Sum<tsa::Guarded<M>> {
  static const char* value() { return MD5Sum<M>::value(); }
  static const char* value(const tsa::Guarded<M>&) { return value(); }
};
template <class M>
struct DataType<tsa::Guarded<M>> {
  static const char* value() { return DataType<M>::value(); }
  static const char* value(const tsa::Guarded<M>&) { return value(); }
};
template <class M>
struct Definition<tsa::Guarded<M>> {
  static const char* value() { return Definition<M>::value(); }
  static const char* value(const tsa::Guarded<M>&) { return value(); }
};
}  // namespace message_traits

namespace serialization {
template <class M>
struct Serializer<tsa::Guarded<M>> {
  template <typename Stream>
  static void read(Stream& stream, tsa::Guarded<M>& guarded) {
    guarded.wire = tsa::WireCheck<M>::Check(stream.getData(), stream.getLength());
    if (!guarded.wire.ok) return;
    guarded.message = boost::make_shared<M>();
    ros::serialization::deserialize(stream, *guarded.message);
  }
  template <typename Stream>
  static void write(Stream& stream, const tsa::Guarded<M>& guarded) {
    ros::serialization::serialize(stream, *guarded.message);
  }
  static std::uint32_t serializedLength(const tsa::Guarded<M>& guarded) {
    return ros::serialization::serializationLength(*guarded.message);
  }
};
}  // namespace serialization
}  // namespace ros
