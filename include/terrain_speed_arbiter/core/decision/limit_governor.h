// Fail-safe timing of the commanded speed limit (doc/design.md, Fail safe): the limit falls at once
// and rises only after a hold time, at most at a rise rate. Time is injected (seconds on any monotonic
// clock, e.g. ROS time), so the behaviour is tested without roscore.
#pragma once

#include <limits>
#include <string>

namespace tsa {

/// Options of the governor.
struct LimitGovernorOptions {
  double hold_time_s = 1.0;     ///< after the limit last fell, it stays down at least this long [s], >= 0
  double rise_rate_mps2 = 1.0;  ///< the limit rises at most this fast [m/s per s], > 0
  double initial_limit_mps = 0.0;  ///< commanded before the first update [m/s], >= 0 (the fallback speed)

  bool IsValid(std::string* why) const;
};

/// Shapes decided targets into the commanded limit.
class LimitGovernor {
 public:
  /// Throws std::invalid_argument on invalid options.
  explicit LimitGovernor(const LimitGovernorOptions& options);

  /// Feeds the target limit decided at `now_s` and returns the commanded limit [m/s]. A lower target
  /// is commanded at once; a higher one only hold_time_s after the last fall, ramped at rise_rate.
  /// A NaN or negative target counts as 0 (stop). Time running backward (a bag loop, a sim-time reset)
  /// restarts the hold without raising the limit.
  double Update(double target_mps, double now_s);

  /// New hold time and rise rate (valid as LimitGovernorOptions' are, else std::invalid_argument), from
  /// the next update on; the commanded limit and the time of the last fall stay.
  void SetTiming(double hold_time_s, double rise_rate_mps2);

  /// The last commanded limit [m/s].
  double commanded_mps() const { return commanded_mps_; }

 private:
  LimitGovernorOptions options_;
  double commanded_mps_ = 0.0;
  double last_update_s_ = std::numeric_limits<double>::quiet_NaN();
  double last_fall_s_ = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace tsa
