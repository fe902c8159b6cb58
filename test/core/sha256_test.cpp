#include "terrain_speed_arbiter/core/common/sha256.h"

#include <gtest/gtest.h>

#include <string>

namespace tsa {
namespace {

// FIPS 180-4 / NIST example vectors.
TEST(Sha256Hex, MatchesPublishedVectors) {
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(Sha256Hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256Hex, PaddingBoundariesDiffer) {
  // Lengths 55, 56 and 64 bytes take the one-block and two-block padding paths.
  EXPECT_NE(Sha256Hex(std::string(55, 'x')), Sha256Hex(std::string(56, 'x')));
  EXPECT_EQ(Sha256Hex(std::string(64, 'a')), "ffe054fe7ae0cb6dc65c3af9b61d5209f439851db43d0ba5997337df154668eb");
}

TEST(CanonicalYaml, IgnoresKeyOrderCommentsAndNumberSpelling) {
  const YAML::Node a = YAML::Load("mass: 1200\ninertia: {ixx: 450.0, iyy: 1.25e3}  # comment\nname: v\n");
  const YAML::Node b = YAML::Load("name: v\ninertia:\n  iyy: 1250\n  ixx: 450\nmass: 1200.0\n");
  EXPECT_EQ(CanonicalYaml(a), CanonicalYaml(b));
  EXPECT_EQ(CanonicalYamlSha256(a), CanonicalYamlSha256(b));
}

TEST(CanonicalYaml, AnyValueChangeChangesTheDigest) {
  const YAML::Node a = YAML::Load("chassis: {mass: 1200.0}\npivots: [[1.1, 0.8], [0.0, 0.8]]\n");
  const YAML::Node b = YAML::Load("chassis: {mass: 1200.0000001}\npivots: [[1.1, 0.8], [0.0, 0.8]]\n");
  const YAML::Node c = YAML::Load("chassis: {mass: 1200.0}\npivots: [[0.0, 0.8], [1.1, 0.8]]\n");
  EXPECT_NE(CanonicalYamlSha256(a), CanonicalYamlSha256(b));
  EXPECT_NE(CanonicalYamlSha256(a), CanonicalYamlSha256(c));
}

}  // namespace
}  // namespace tsa
