#include "terrain_speed_arbiter/core/common/sha256.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <utility>
#include <vector>

namespace tsa {
namespace {

constexpr std::array<std::uint32_t, 64> kRoundConstants = {
    0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4, 0xab1c5ed5,
    0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe, 0x9bdc06a7, 0xc19bf174,
    0xe49b69c1, 0xefbe4786, 0x0fc19dc6, 0x240ca1cc, 0x2de92c6f, 0x4a7484aa, 0x5cb0a9dc, 0x76f988da,
    0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7, 0xc6e00bf3, 0xd5a79147, 0x06ca6351, 0x14292967,
    0x27b70a85, 0x2e1b2138, 0x4d2c6dfc, 0x53380d13, 0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85,
    0xa2bfe8a1, 0xa81a664b, 0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070,
    0x19a4c116, 0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a, 0x5b9cca4f, 0x682e6ff3,
    0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208, 0x90befffa, 0xa4506ceb, 0xbef9a3f7, 0xc67178f2};

std::uint32_t RotateRight(std::uint32_t x, int n) { return (x >> n) | (x << (32 - n)); }

void CompressBlock(const unsigned char* block, std::array<std::uint32_t, 8>* state) {
  std::uint32_t w[64];
  for (int i = 0; i < 16; ++i) {
    w[i] = (std::uint32_t(block[4 * i]) << 24) | (std::uint32_t(block[4 * i + 1]) << 16) |
           (std::uint32_t(block[4 * i + 2]) << 8) | std::uint32_t(block[4 * i + 3]);
  }
  for (int i = 16; i < 64; ++i) {
    const std::uint32_t s0 = RotateRight(w[i - 15], 7) ^ RotateRight(w[i - 15], 18) ^ (w[i - 15] >> 3);
    const std::uint32_t s1 = RotateRight(w[i - 2], 17) ^ RotateRight(w[i - 2], 19) ^ (w[i - 2] >> 10);
    w[i] = w[i - 16] + s0 + w[i - 7] + s1;
  }
  std::uint32_t a = (*state)[0], b = (*state)[1], c = (*state)[2], d = (*state)[3];
  std::uint32_t e = (*state)[4], f = (*state)[5], g = (*state)[6], h = (*state)[7];
  for (int i = 0; i < 64; ++i) {
    const std::uint32_t sum1 = RotateRight(e, 6) ^ RotateRight(e, 11) ^ RotateRight(e, 25);
    const std::uint32_t choose = (e & f) ^ (~e & g);
    const std::uint32_t t1 = h + sum1 + choose + kRoundConstants[i] + w[i];
    const std::uint32_t sum0 = RotateRight(a, 2) ^ RotateRight(a, 13) ^ RotateRight(a, 22);
    const std::uint32_t majority = (a & b) ^ (a & c) ^ (b & c);
    const std::uint32_t t2 = sum0 + majority;
    h = g;
    g = f;
    f = e;
    e = d + t1;
    d = c;
    c = b;
    b = a;
    a = t1 + t2;
  }
  (*state)[0] += a;
  (*state)[1] += b;
  (*state)[2] += c;
  (*state)[3] += d;
  (*state)[4] += e;
  (*state)[5] += f;
  (*state)[6] += g;
  (*state)[7] += h;
}

bool ParseNumber(const std::string& text, double* value) {
  if (text.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const double parsed = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(parsed)) return false;
  *value = parsed;
  return true;
}

void AppendCanonical(const YAML::Node& node, std::string* out) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
      *out += "~";
      return;
    case YAML::NodeType::Scalar: {
      double number = 0.0;
      if (ParseNumber(node.Scalar(), &number)) {
        char buffer[40];
        std::snprintf(buffer, sizeof buffer, "%.17g", number);
        *out += buffer;
      } else {
        *out += "\"" + node.Scalar() + "\"";
      }
      return;
    }
    case YAML::NodeType::Sequence: {
      *out += "[";
      bool first = true;
      for (const auto& item : node) {
        if (!first) *out += ",";
        first = false;
        AppendCanonical(item, out);
      }
      *out += "]";
      return;
    }
    case YAML::NodeType::Map: {
      // YAML::Node's assignment writes through to the referenced node, so never sort nodes
      // themselves: sort (key, index) pairs and keep the nodes in insertion order.
      std::vector<YAML::Node> values;
      std::vector<std::pair<std::string, std::size_t>> keys;
      for (const auto& item : node) {
        keys.emplace_back(item.first.as<std::string>(), values.size());
        values.push_back(item.second);
      }
      std::sort(keys.begin(), keys.end());
      *out += "{";
      bool first = true;
      for (const auto& key : keys) {
        if (!first) *out += ",";
        first = false;
        *out += "\"" + key.first + "\":";
        AppendCanonical(values[key.second], out);
      }
      *out += "}";
      return;
    }
    case YAML::NodeType::Undefined:
      break;
  }
  throw std::invalid_argument("CanonicalYaml: expected a defined YAML node, got an undefined one");
}

}  // namespace

std::string Sha256Hex(const std::string& bytes) {
  std::array<std::uint32_t, 8> state = {0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a,
                                        0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};
  const std::uint64_t bit_length = static_cast<std::uint64_t>(bytes.size()) * 8u;
  std::size_t offset = 0;
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  for (; offset + 64 <= bytes.size(); offset += 64) CompressBlock(data + offset, &state);
  // Padding: 0x80, zeros, then the 64-bit big-endian length, in one or two final blocks.
  unsigned char tail[128] = {};
  const std::size_t remaining = bytes.size() - offset;
  for (std::size_t i = 0; i < remaining; ++i) tail[i] = data[offset + i];
  tail[remaining] = 0x80;
  const std::size_t tail_size = remaining + 1 + 8 <= 64 ? 64 : 128;
  for (int i = 0; i < 8; ++i) tail[tail_size - 1 - i] = static_cast<unsigned char>(bit_length >> (8 * i));
  for (std::size_t block = 0; block < tail_size; block += 64) CompressBlock(tail + block, &state);

  char hex[65];
  for (int i = 0; i < 8; ++i) std::snprintf(hex + 8 * i, 9, "%08x", state[i]);
  return std::string(hex, 64);
}

std::string CanonicalYaml(const YAML::Node& node) {
  std::string out;
  AppendCanonical(node, &out);
  return out;
}

std::string CanonicalYamlSha256(const YAML::Node& node) { return Sha256Hex(CanonicalYaml(node)); }

}  // namespace tsa
