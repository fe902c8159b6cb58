// Run-time outcome carried by every result struct (doc/design.md, Errors; after Ceres' Summary):
// it starts as a failure that says nothing was computed, and only the code that finished the work
// marks it ok. A caller that forgets to check still reads "failed".
#pragma once

#include <string>
#include <utility>

namespace tsa {

/// Outcome of a run-time computation: ok or failed, with a reason a person can read.
struct Status {
  bool ok = false;                     ///< true only when the result fields are valid
  std::string reason = "not computed";  ///< why it failed, or a note when ok (may be empty)

  /// A success with an optional note.
  static Status Ok(std::string note = {}) { return Status{true, std::move(note)}; }
  /// A failure with its reason.
  static Status Failure(std::string why) { return Status{false, std::move(why)}; }
};

}  // namespace tsa
