#include "terrain_speed_arbiter/core/decision/model_check.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "terrain_speed_arbiter/core/common/check.h"
#include "terrain_speed_arbiter/core/common/distributions.h"

namespace tsa {

bool ModelCheckOptions::IsValid(std::string* why) const {
  const auto finite = [](double v) { return std::isfinite(v); };
  if (window_stretches < 2) return Invalid(why, "window_stretches must be >= 2");
  if (!(finite(prior_weight) && prior_weight >= 0.0)) return Invalid(why, "prior_weight must be finite and >= 0");
  if (!(finite(huber_k) && huber_k > 0.0)) return Invalid(why, "huber_k must be finite and > 0");
  if (!(finite(min_log_spread) && min_log_spread > 0.0)) return Invalid(why, "min_log_spread must be finite and > 0");
  if (!(confidence > 0.0 && confidence < 1.0)) return Invalid(why, "confidence must be in (0, 1)");
  if (!(finite(warn_excess) && warn_excess >= 0.0)) return Invalid(why, "warn_excess must be finite and >= 0");
  if (warn_stretches < 1) return Invalid(why, "warn_stretches must be >= 1");
  if (!(finite(max_scale) && max_scale >= 1.0)) return Invalid(why, "max_scale must be finite and >= 1");
  if (!(finite(min_scale) && min_scale > 0.0 && min_scale <= max_scale)) return Invalid(why, "min_scale must be in (0, max_scale]");
  if (!(finite(max_fall_per_stretch) && max_fall_per_stretch >= 0.0)) {
    return Invalid(why, "max_fall_per_stretch must be finite and >= 0");
  }
  return true;
}

ModelCheckEstimator::ModelCheckEstimator(const ModelCheckOptions& options) : options_(options) {
  RequireValid(options_, "ModelCheckEstimator options");
  estimate_.scale = std::clamp(1.0, options_.min_scale, options_.max_scale);
}

Status ModelCheckEstimator::Add(const ModelCheckSample& sample) {
  std::string why;
  if (!(std::isfinite(sample.s_start_m) && std::isfinite(sample.s_end_m) && sample.s_end_m > sample.s_start_m)) {
    why = "stretch ends not finite or not increasing";
  } else if (!(std::isfinite(sample.speed_mps) && sample.speed_mps > 0.0)) {
    why = "speed not finite and > 0";
  } else if (!(std::isfinite(sample.predicted) && sample.predicted > 0.0)) {
    why = "prediction not finite and > 0";
  } else if (!(std::isfinite(sample.measured) && sample.measured >= 0.0)) {
    why = "measurement not finite and >= 0";
  }
  if (!why.empty()) {
    ++estimate_.refused;
    estimate_.last_refusal = why;
    return Status::Failure(why);
  }
  // A stretch measured at 0 (a vehicle at rest on smooth ground) reads as the smallest ratio the spread floor
  // allows to matter, not as minus infinity.
  const double ratio = std::max(sample.measured / sample.predicted, std::exp(-10.0));
  log_ratios_.push_back(std::log(ratio));
  while (log_ratios_.size() > static_cast<std::size_t>(options_.window_stretches)) log_ratios_.pop_front();
  ++estimate_.accepted;
  estimate_.latest_ratio = ratio;
  estimate_.exceeding_in_a_row = ratio > 1.0 + options_.warn_excess ? estimate_.exceeding_in_a_row + 1 : 0;
  estimate_.warn = estimate_.exceeding_in_a_row >= options_.warn_stretches;
  Update();
  return Status::Ok();
}

void ModelCheckEstimator::Update() {
  const std::vector<double> x(log_ratios_.begin(), log_ratios_.end());
  const std::size_t n = x.size();
  const auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t m = v.size() / 2;
    return v.size() % 2 == 1 ? v[m] : 0.5 * (v[m - 1] + v[m]);
  };
  const double centre = median(x);
  std::vector<double> deviations(n);
  for (std::size_t i = 0; i < n; ++i) deviations[i] = std::abs(x[i] - centre);
  const double spread = std::max(1.4826 * median(deviations), options_.min_log_spread);
  // Huber's M-estimate of the location, with the prior as observations at 0 that fade as the window fills,
  // by iteratively reweighted means from the median (a fixed number of steps: the same answer every time).
  const double prior = options_.prior_weight * (1.0 - static_cast<double>(n) / options_.window_stretches);
  const double k = options_.huber_k;
  double mu = centre;
  for (int step = 0; step < 20; ++step) {
    double weighted = 0.0, weights = prior;
    for (const double xi : x) {
      const double r = std::abs(xi - mu) / spread;
      const double w = r <= k ? 1.0 : k / r;
      weighted += w * xi;
      weights += w;
    }
    mu = weighted / weights;
  }
  // Its standard error by the M-estimator's sandwich, sqrt(mean psi^2) / mean psi' x spread / sqrt(n).
  double psi2 = 0.0, dpsi = 0.0;
  for (const double xi : x) {
    const double r = (xi - mu) / spread;
    psi2 += std::min(r * r, k * k);
    dpsi += std::abs(r) <= k ? 1.0 : 0.0;
  }
  // When the prior pulls the estimate so far that no stretch lies within k spreads of it, count one: the
  // interval is then wide (the data disagree with the estimate) instead of infinite.
  dpsi = std::max(dpsi, 1.0);
  const double se = n >= 2 ? spread * std::sqrt(psi2 / n) / (dpsi / n) / std::sqrt(static_cast<double>(n) + prior)
                                         : std::numeric_limits<double>::infinity();
  const double half = n >= 2 ? StudentTQuantile(0.5 * (1.0 + options_.confidence), static_cast<double>(n - 1)) * se : se;
  estimate_.stretches = static_cast<int>(n);
  estimate_.ratio = std::exp(mu);
  estimate_.lower = std::exp(mu - half);
  estimate_.upper = std::exp(mu + half);
  // The scale: up at once to the estimate, down slowly, within its bounds.
  const double target = std::clamp(estimate_.ratio, options_.min_scale, options_.max_scale);
  estimate_.scale = target >= estimate_.scale ? target : std::max(target, estimate_.scale - options_.max_fall_per_stretch);
}

}  // namespace tsa
