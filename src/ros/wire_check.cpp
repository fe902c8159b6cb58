#include "terrain_speed_arbiter/ros/wire_check.h"

#include <cstring>
#include <string>

namespace tsa {
namespace {

// Serialized sizes of the fixed parts (ROS 1 wire format, no padding).
constexpr std::size_t kPoseBytes = 7 * 8;              // geometry_msgs/Pose: 3 + 4 float64
constexpr std::size_t kMinHeaderBytes = 4 + 8 + 4;     // seq, stamp, empty frame_id
constexpr std::size_t kMinStringBytes = 4;             // length prefix of an empty string

class WireWalk {
 public:
  WireWalk(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  bool Skip(std::size_t bytes, const char* what) {
    if (size_ - pos_ < bytes) return Fail(std::string(what) + ": " + std::to_string(bytes) + " bytes needed, " +
                                          std::to_string(size_ - pos_) + " left");
    pos_ += bytes;
    return true;
  }
  // A length prefix of elements of at least `element_min_bytes` each: they must fit in what is left.
  bool Count(std::size_t element_min_bytes, const char* what, std::uint32_t* count) {
    if (size_ - pos_ < 4) return Fail(std::string(what) + ": length prefix cut off");
    std::memcpy(count, data_ + pos_, 4);
    pos_ += 4;
    const std::uint64_t needed = std::uint64_t{*count} * element_min_bytes;
    if (needed > size_ - pos_) {
      return Fail(std::string(what) + ": length prefix " + std::to_string(*count) + " needs at least " +
                  std::to_string(needed) + " bytes, the message has " + std::to_string(size_ - pos_) + " left");
    }
    return true;
  }
  bool String(const char* what) {
    std::uint32_t n = 0;
    return Count(1, what, &n) && Skip(n, what);
  }
  bool FixedArray(std::size_t element_bytes, const char* what) {
    std::uint32_t n = 0;
    return Count(element_bytes, what, &n) && Skip(std::size_t{n} * element_bytes, what);
  }
  bool StringArray(const char* what) {
    std::uint32_t n = 0;
    if (!Count(kMinStringBytes, what, &n)) return false;
    for (std::uint32_t i = 0; i < n; ++i) {
      if (!String(what)) return false;
    }
    return true;
  }
  bool Header(const char* what) { return Skip(4 + 8, what) && String(what); }
  Status End(const char* type) {
    if (!failure_.empty()) return Status::Failure(std::string(type) + " on the wire: " + failure_);
    if (pos_ != size_) {
      return Status::Failure(std::string(type) + " on the wire: " + std::to_string(size_ - pos_) +
                             " bytes after the end of the message");
    }
    return Status::Ok();
  }
  bool Fail(const std::string& why) {
    if (failure_.empty()) failure_ = why;
    return false;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
  std::string failure_;
};

}  // namespace

Status CheckGridMapWire(const std::uint8_t* data, std::size_t size) {
  WireWalk w(data, size);
  bool ok = w.Header("info.header") && w.Skip(3 * 8 + kPoseBytes, "info") && w.StringArray("layers") &&
            w.StringArray("basic_layers");
  std::uint32_t arrays = 0;
  // Float32MultiArray: dim count, data_offset, data count at least.
  ok = ok && w.Count(4 + 4 + 4, "data", &arrays);
  for (std::uint32_t a = 0; ok && a < arrays; ++a) {
    std::uint32_t dims = 0;
    ok = w.Count(kMinStringBytes + 4 + 4, "data[].layout.dim", &dims);  // label, size, stride
    for (std::uint32_t d = 0; ok && d < dims; ++d) ok = w.String("data[].layout.dim[].label") && w.Skip(8, "data[].layout.dim[]");
    ok = ok && w.Skip(4, "data[].layout.data_offset") && w.FixedArray(4, "data[].data");
  }
  ok = ok && w.Skip(2 + 2, "outer_start_index, inner_start_index");
  return w.End("GridMap");
}

Status CheckPointCloud2Wire(const std::uint8_t* data, std::size_t size) {
  WireWalk w(data, size);
  bool ok = w.Header("header") && w.Skip(4 + 4, "height, width");
  std::uint32_t fields = 0;
  ok = ok && w.Count(kMinStringBytes + 4 + 1 + 4, "fields", &fields);  // name, offset, datatype, count
  for (std::uint32_t f = 0; ok && f < fields; ++f) ok = w.String("fields[].name") && w.Skip(4 + 1 + 4, "fields[]");
  ok = ok && w.Skip(1 + 4 + 4, "is_bigendian, point_step, row_step") && w.FixedArray(1, "data") && w.Skip(1, "is_dense");
  return w.End("PointCloud2");
}

Status CheckOctomapWire(const std::uint8_t* data, std::size_t size) {
  WireWalk w(data, size);
  const bool ok = w.Header("header") && w.Skip(1, "binary") && w.String("id") && w.Skip(8, "resolution") &&
                  w.FixedArray(1, "data");
  (void)ok;
  return w.End("Octomap");
}

Status CheckPathWire(const std::uint8_t* data, std::size_t size) {
  WireWalk w(data, size);
  bool ok = w.Header("header");
  std::uint32_t poses = 0;
  ok = ok && w.Count(kMinHeaderBytes + kPoseBytes, "poses", &poses);
  for (std::uint32_t p = 0; ok && p < poses; ++p) ok = w.Header("poses[].header") && w.Skip(kPoseBytes, "poses[].pose");
  return w.End("Path");
}

}  // namespace tsa
