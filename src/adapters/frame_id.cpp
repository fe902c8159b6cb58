#include "terrain_speed_arbiter/adapters/frame_id.h"

namespace tsa {

std::string NormalizeFrameId(const std::string& frame_id) {
  const auto first = frame_id.find_first_not_of('/');
  return first == std::string::npos ? std::string() : frame_id.substr(first);
}

}  // namespace tsa
