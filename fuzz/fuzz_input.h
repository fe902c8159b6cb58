// Reads a structured prefix from the fuzzer's bytes, front to back, little-endian. Past the end every
// read gives zero, so any input is a valid (if degenerate) case; seed files are written in the same
// order by make_seeds.cpp (ByteWriter).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace tsa_fuzz {

class ByteReader {
 public:
  ByteReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  std::uint8_t U8() { return static_cast<std::uint8_t>(Raw(1)); }
  std::uint16_t U16() { return static_cast<std::uint16_t>(Raw(2)); }
  std::uint32_t U32() { return static_cast<std::uint32_t>(Raw(4)); }
  double F64() {
    const std::uint64_t bits = Raw(8);
    double value;
    std::memcpy(&value, &bits, sizeof value);
    return value;
  }
  float F32() {
    const std::uint32_t bits = U32();
    float value;
    std::memcpy(&value, &bits, sizeof value);
    return value;
  }
  /// Up to max_bytes of what is left (all of it when max_bytes is larger).
  std::vector<std::uint8_t> Bytes(std::size_t max_bytes) {
    const std::size_t n = std::min(max_bytes, size_ - pos_);
    std::vector<std::uint8_t> out(data_ + pos_, data_ + pos_ + n);
    pos_ += n;
    return out;
  }
  std::size_t remaining() const { return size_ - pos_; }

 private:
  std::uint64_t Raw(std::size_t bytes) {
    std::uint64_t value = 0;
    for (std::size_t i = 0; i < bytes && pos_ < size_; ++i) value |= std::uint64_t{data_[pos_++]} << (8 * i);
    return value;
  }

  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

/// The writer for seeds, mirror of ByteReader.
class ByteWriter {
 public:
  void U8(std::uint8_t v) { Raw(v, 1); }
  void U16(std::uint16_t v) { Raw(v, 2); }
  void U32(std::uint32_t v) { Raw(v, 4); }
  void F64(double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    Raw(bits, 8);
  }
  void F32(float v) {
    std::uint32_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    Raw(bits, 4);
  }
  void Bytes(const void* data, std::size_t size) {
    const auto* p = static_cast<const std::uint8_t*>(data);
    bytes_.insert(bytes_.end(), p, p + size);
  }
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }

 private:
  void Raw(std::uint64_t v, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) bytes_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  std::vector<std::uint8_t> bytes_;
};

/// Aborts (a libFuzzer crash with the input saved) when a property the callers rely on fails.
[[noreturn]] inline void PropertyFailed(const char* what, const std::string& detail) {
  std::fprintf(stderr, "property violated: %s: %s\n", what, detail.c_str());
  std::abort();
}

}  // namespace tsa_fuzz
