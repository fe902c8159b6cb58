// octomap_msgs/Octomap with a binary stream -> OctomapToHeightGrid (input layout: octomap_fuzz.h).
#include "octomap_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return tsa_fuzz::FuzzOctomap(data, size, /*binary=*/true);
}
