// The model check: how far the ride the vehicle measures is from the ride the arbiter predicted for the
// same stretch of ground at the speed actually driven. Each driven stretch gives one ratio measured /
// predicted of a ride criterion; the estimator keeps a robust running estimate of that ratio with its
// interval, warns when the measured ride exceeds the prediction by a margin on several stretches in a row,
// and keeps a bounded scale that the limits may apply to their predictions (doc/model_check.md).
//
// Estimator: over the last `window_stretches` accepted stretches, the Huber M-estimate of the mean of
// x_i = ln(measured_i / predicted_i) (spread: 1.4826 x the median absolute deviation, at least
// `min_log_spread`), shrunk towards the prior ln 1 = 0 as if `prior_weight` stretches had read exactly the
// prediction: mu = sum(w_i x_i) / (sum(w_i) + prior_weight). Interval: mu +- t_{n-1, (1+c)/2} s / sqrt(n +
// prior_weight) (n the stretches in the window, s the spread), exponentiated. The scale in force follows the
// estimate: up at once, down by at most `max_fall_per_stretch` per stretch, within [min_scale, max_scale].
#pragma once

#include <cstddef>
#include <deque>
#include <string>

#include "terrain_speed_arbiter/core/common/status.h"

namespace tsa {

/// How the model check summarises the ratios and bounds the scale.
struct ModelCheckOptions {
  int window_stretches = 20;           ///< the running estimate's stretches (the latest accepted), >= 2
  double prior_weight = 4.0;           ///< the prior ratio 1 counts as this many stretches, >= 0
  double huber_k = 1.345;              ///< Huber's threshold in units of the spread, > 0
  double min_log_spread = 0.02;        ///< floor of the spread of ln(ratio), > 0
  double confidence = 0.9;             ///< of the interval, in (0, 1)
  double warn_excess = 0.25;           ///< warn when measured > (1 + this) x predicted ..., >= 0
  int warn_stretches = 3;              ///< ... on this many stretches in a row, >= 1
  double min_scale = 1.0;              ///< the scale never falls below this, in (0, max_scale]
  double max_scale = 2.0;              ///< nor rises above this, >= 1
  double max_fall_per_stretch = 0.01;  ///< the scale falls by at most this per accepted stretch, >= 0

  bool IsValid(std::string* why) const;
};

/// One driven stretch: where, how fast, the criterion predicted there at that speed and the one measured.
struct ModelCheckSample {
  double s_start_m = 0.0, s_end_m = 0.0;  ///< along the driven path [m], s_end > s_start
  double speed_mps = 0.0;                 ///< mean speed over it [m/s], > 0
  double predicted = 0.0;                 ///< the criterion predicted, > 0 (its unit, e.g. m/s^2)
  double measured = 0.0;                  ///< the criterion measured, >= 0 (same unit)
};

/// Where the estimate stands.
struct ModelCheckEstimate {
  int stretches = 0;   ///< accepted stretches in the window
  long accepted = 0;   ///< accepted in all
  long refused = 0;    ///< refused in all (a bad sample)
  std::string last_refusal;  ///< why the latest refused one was
  double ratio = 1.0;  ///< running estimate of measured / predicted (1 before any stretch)
  double lower = 1.0;  ///< its interval at the confidence
  double upper = 1.0;
  double latest_ratio = 1.0;  ///< of the latest accepted stretch
  double scale = 1.0;  ///< the scale in force on predictions (within [min_scale, max_scale])
  int exceeding_in_a_row = 0;  ///< latest accepted stretches with measured > (1 + warn_excess) x predicted
  bool warn = false;   ///< exceeding_in_a_row >= warn_stretches
};

/// The running model check of one criterion. Deterministic: the same samples give the same estimate.
class ModelCheckEstimator {
 public:
  /// Throws std::invalid_argument on invalid options.
  explicit ModelCheckEstimator(const ModelCheckOptions& options = {});

  /// Adds a driven stretch. A sample with a non-finite field, predicted <= 0, measured < 0, speed <= 0 or
  /// s_end <= s_start is refused: the status says why, the refusal is counted, nothing else changes (the
  /// scale in particular).
  Status Add(const ModelCheckSample& sample);

  const ModelCheckEstimate& estimate() const { return estimate_; }
  const ModelCheckOptions& options() const { return options_; }

 private:
  void Update();

  ModelCheckOptions options_;
  std::deque<double> log_ratios_;  // the window, oldest first
  ModelCheckEstimate estimate_;
};

}  // namespace tsa
