// Freshness of one input stream (map, path, tf): stale, absent, zero-stamped, future-stamped or
// backward-jumping data never counts as valid (doc/design.md, Fail safe). Time is injected.
#pragma once

#include <limits>
#include <string>

#include "terrain_speed_arbiter/core/common/status.h"

namespace tsa {

/// Options of an input monitor.
struct InputMonitorOptions {
  std::string name = "input";       ///< for reasons: "map", "path", "tf"
  double timeout_s = 1.0;           ///< older than this (by receive time or by header stamp) is stale [s], > 0
  double future_tolerance_s = 0.1;  ///< a stamp further than this ahead of the clock is invalid [s], >= 0

  bool IsValid(std::string* why) const;
};

/// Tracks the last valid arrival of one input.
class InputMonitor {
 public:
  /// Throws std::invalid_argument on invalid options.
  explicit InputMonitor(const InputMonitorOptions& options);

  /// Records an arrival with its header stamp at clock time now_s. Returns the failure (and keeps the
  /// previous arrival) for a zero or non-finite stamp, a stamp in the future, or a stamp older than the
  /// last accepted one while the clock moved forward. When the clock itself runs backward (bag loop,
  /// sim-time reset) the history is cleared first, so the new data can be accepted.
  Status Record(double header_stamp_s, double now_s);

  /// Ok when a valid arrival is no older than the timeout by receive time and by stamp; else why not,
  /// and when the arrivals since the last accepted one were rejected, why the last of them was (a
  /// future-stamped map says so, not only that the last good one is old).
  Status Check(double now_s) const;

  /// Why the last arrival was rejected ("header stamp ... is in the future ..."), without the name;
  /// empty when the last arrival was accepted or none was rejected since the last Reset.
  const std::string& last_rejection() const { return last_rejection_; }

  /// Age of the last accepted arrival by receive time [s]; +inf when none.
  double AgeS(double now_s) const;

  /// Forgets every arrival (e.g. when the input's frame changes), rejected ones too.
  void Reset();

 private:
  Status Reject(std::string why);

  InputMonitorOptions options_;
  double last_receive_s_ = std::numeric_limits<double>::quiet_NaN();
  double last_stamp_s_ = std::numeric_limits<double>::quiet_NaN();
  double last_clock_s_ = std::numeric_limits<double>::quiet_NaN();
  std::string last_rejection_;
};

}  // namespace tsa
