// Frame ids as they arrive in message headers, made usable with tf2.
#pragma once

#include <string>

namespace tsa {

/// Strips leading '/' characters from a frame id (tf2 rejects them; ROS 1 producers still send them).
/// Returns an empty string for an id made only of slashes.
std::string NormalizeFrameId(const std::string& frame_id);

}  // namespace tsa
