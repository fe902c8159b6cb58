// Serialized messages as roscpp hands them over -> the wire checks (wire_check.h) through Guarded<M>
// (guarded_message.h), the node's way in for GridMap, PointCloud2, Octomap and Path.
//
// The input is the message bytes, given to every check in turn. The property the node relies on: when a
// check accepts, roscpp's deserializer reads the bytes without an exception, the message ends where the
// bytes end, and serializing it again gives the same bytes (the check and the deserializer agree on every
// field's place). A refusal must carry a reason and no message. The checks bound every length prefix by
// the bytes there, so no input makes them, or the deserializer after them, allocate more than a small
// multiple of the input (the run's -malloc_limit_mb catches one that does).
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>
#include <vector>

#include <ros/serialization.h>

#include "../test/support/map_messages.h"
#include "fuzz_input.h"
#include "terrain_speed_arbiter/ros/guarded_message.h"

namespace {

template <class M>
void Receive(const char* type, const std::uint8_t* data, std::size_t size) {
  std::vector<std::uint8_t> bytes(data, data + size);  // roscpp's buffer is writable; the fuzzer's is not
  tsa::Guarded<M> guarded;
  ros::serialization::IStream stream(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
  try {
    ros::serialization::deserialize(stream, guarded);
  } catch (const std::exception& e) {
    tsa_fuzz::PropertyFailed(type, std::string("accepted by the wire check, then deserializing threw: ") + e.what());
  }
  if (!guarded.wire.ok) {
    if (guarded.message) tsa_fuzz::PropertyFailed(type, "refused with a message");
    if (guarded.wire.reason.empty()) tsa_fuzz::PropertyFailed(type, "refused without a reason");
    return;
  }
  if (!guarded.message) tsa_fuzz::PropertyFailed(type, "accepted without a message");
  if (stream.getLength() != 0) {
    tsa_fuzz::PropertyFailed(type, "accepted, but the message ends " + std::to_string(stream.getLength()) +
                                       " bytes before the bytes do");
  }
  if (tsa_test::Serialize(*guarded.message) != bytes) {
    tsa_fuzz::PropertyFailed(type, "accepted, but the message serializes to other bytes");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > UINT32_MAX) return -1;  // roscpp's streams count in 32 bits
  Receive<grid_map_msgs::GridMap>("GridMap", data, size);
  Receive<sensor_msgs::PointCloud2>("PointCloud2", data, size);
  Receive<octomap_msgs::Octomap>("Octomap", data, size);
  Receive<nav_msgs::Path>("Path", data, size);
  return 0;
}
