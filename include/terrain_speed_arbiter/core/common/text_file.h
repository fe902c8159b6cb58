// Reading a whole text file into a parser that returns a result struct with a Status.
#pragma once

#include <fstream>
#include <sstream>
#include <string>

#include "terrain_speed_arbiter/core/common/status.h"

namespace tsa {

/// Reads `path` whole and returns `parse(text)`. A file that cannot be opened gives a Result whose status
/// is "cannot open <what> file '<path>'"; a parse failure's reason gets the path in front.
template <typename Result, typename Parse>
Result ParseTextFile(const std::string& path, const std::string& what, Parse parse) {
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    Result result;
    result.status = Status::Failure("cannot open " + what + " file '" + path + "'");
    return result;
  }
  std::ostringstream text;
  text << file.rdbuf();
  Result result = parse(text.str());
  if (!result.status.ok) result.status.reason = path + ": " + result.status.reason;
  return result;
}

}  // namespace tsa
