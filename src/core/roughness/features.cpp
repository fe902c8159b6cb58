#include "terrain_speed_arbiter/core/roughness/features.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "terrain_speed_arbiter/core/common/check.h"

namespace tsa {
namespace {

// out[i] = max (or min) of in[j] for j in [i - h, i + h] clipped to [0, n): monotone deque, O(n).
template <bool kMaximum>
void SlidingExtremeT(const double* in, std::size_t n, std::size_t h, double* out, std::size_t* dq) {
  std::size_t head = 0;
  std::size_t tail = 0;
  for (std::size_t j = 0; j < n + h; ++j) {
    if (j < n) {
      const double v = in[j];
      while (tail > head && (kMaximum ? v >= in[dq[tail - 1]] : v <= in[dq[tail - 1]])) --tail;
      dq[tail++] = j;
    }
    if (j >= h) {
      const std::size_t i = j - h;
      while (dq[head] + h < i) ++head;
      out[i] = in[dq[head]];
    }
  }
}

void SlidingExtreme(const double* in, std::size_t n, std::size_t h, bool maximum, double* out,
                    std::vector<std::size_t>* deque_storage) {
  if (maximum) {
    SlidingExtremeT<true>(in, n, h, out, deque_storage->data());
  } else {
    SlidingExtremeT<false>(in, n, h, out, deque_storage->data());
  }
}

// Prefix sums of z - reference, of t (z - reference) and (optionally) of (z - reference)^2, t the
// index in the stretch.
void PrefixSums(const double* z, std::size_t n, double reference, double* p, double* q, double* r = nullptr) {
  p[0] = 0.0;
  q[0] = 0.0;
  if (r != nullptr) r[0] = 0.0;
  for (std::size_t t = 0; t < n; ++t) {
    const double v = z[t] - reference;
    p[t + 1] = p[t] + v;
    q[t + 1] = q[t] + static_cast<double>(t) * v;
    if (r != nullptr) r[t + 1] = r[t] + v * v;
  }
}

struct Line {
  double mean_t = 0.0;
  double mean_z = 0.0;  // relative to the prefix reference
  double slope = 0.0;   // per sample
  double At(double t) const { return mean_z + slope * (t - mean_t); }
};

// Least-squares line through samples [first, last] (inclusive) from the prefix sums.
Line FitLine(const double* p, const double* q, std::size_t first, std::size_t last) {
  const double m = static_cast<double>(last - first + 1);
  Line line;
  line.mean_t = 0.5 * static_cast<double>(first + last);
  const double sum_z = p[last + 1] - p[first];
  const double sum_tz = q[last + 1] - q[first];
  line.mean_z = sum_z / m;
  const double stt = m * (m * m - 1.0) / 12.0;  // sum of (t - mean_t)^2
  const double stz = sum_tz - line.mean_t * sum_z;
  line.slope = stt > 0.0 ? stz / stt : 0.0;
  return line;
}

// True when value[i] > 0 is the first largest value within +-w (clipped to [0, n)).
bool IsLocalMaximum(const double* value, std::size_t n, std::size_t i, std::size_t w) {
  const double v = value[i];
  if (v <= 0.0) return false;
  const std::size_t a = i > w ? i - w : 0;
  const std::size_t b = std::min(n - 1, i + w);
  for (std::size_t j = a; j < i; ++j) {
    if (value[j] >= v) return false;
  }
  for (std::size_t j = i + 1; j <= b; ++j) {
    if (value[j] > v) return false;
  }
  return true;
}

}  // namespace

const char* RoadFeatureKindName(RoadFeatureKind kind) {
  switch (kind) {
    case RoadFeatureKind::kStepUp:
      return "step_up";
    case RoadFeatureKind::kStepDown:
      return "step_down";
    case RoadFeatureKind::kBump:
      return "bump";
    case RoadFeatureKind::kPothole:
      return "pothole";
  }
  return "unknown";
}

bool RoadFeatureOptions::IsValid(std::string* why) const {
  auto positive = [&](double value, const char* name, const char* unit) {
    if (std::isfinite(value) && value > 0.0) return true;
    return Invalid(why, std::string(name) + ": expected a finite value > 0 [" + unit + "], got " + DescribeValue(value));
  };
  if (!positive(wheel_diameter_m, "wheel_diameter_m", "m")) return false;
  if (!positive(track_width_m, "track_width_m", "m")) return false;
  if (!positive(slope_window_m, "slope_window_m", "m")) return false;
  if (!positive(min_feature_height_m, "min_feature_height_m", "m")) return false;
  if (!(std::isfinite(step_fit_tolerance) && step_fit_tolerance > 0.0)) {
    return Invalid(why, "step_fit_tolerance: expected a finite value > 0, got " + DescribeValue(step_fit_tolerance));
  }
  if (!(std::isfinite(noise_smoothing_m) && noise_smoothing_m >= 0.0)) {
    return Invalid(why, "noise_smoothing_m: expected a finite value >= 0 [m], got " + DescribeValue(noise_smoothing_m));
  }
  if (!positive(noise_margin_sigmas, "noise_margin_sigmas", "standard deviations")) return false;
  if (!(std::isfinite(step_gap_m) && step_gap_m >= 0.0)) {
    return Invalid(why, "step_gap_m: expected a finite value >= 0 [m], got " + DescribeValue(step_gap_m));
  }
  return true;
}

RoadFeatureExtractor::RoadFeatureExtractor(const RoadFeatureOptions& options) : options_(options) {
  RequireValid(options, "RoadFeatureOptions");
}

void RoadFeatureExtractor::Extract(const TrackProfiles& profiles, RoadFeatures* result, double noise_sigma_m) {
  Require(result != nullptr, "RoadFeatureExtractor::Extract result", "a non-null pointer", "nullptr");
  Require(std::isfinite(noise_sigma_m) && noise_sigma_m >= 0.0, "RoadFeatureExtractor::Extract noise_sigma_m",
          "a finite value >= 0 [m]", noise_sigma_m);
  const std::string inconsistency = profiles.Inconsistency();
  if (!inconsistency.empty()) throw std::invalid_argument("RoadFeatureExtractor::Extract profiles: " + inconsistency);
  noise_sigma_m_ = noise_sigma_m;
  // Neighbouring samples of a map share their cells' errors: fewer independent values, larger excursions.
  const double shared = profiles.ds_m > 0.0 ? std::sqrt(std::max(1.0, profiles.map_cell_m / profiles.ds_m)) : 1.0;
  noise_margin_m_ = options_.noise_margin_sigmas * noise_sigma_m * shared;
  std::vector<RoadFeature> features = std::move(result->features);
  std::vector<double> grade = std::move(result->grade_rad), cross_slope = std::move(result->cross_slope_rad);
  *result = RoadFeatures{};
  features.clear();
  result->features = std::move(features);
  const std::size_t n = profiles.size();
  grade.assign(n, std::numeric_limits<double>::quiet_NaN());
  cross_slope.assign(n, std::numeric_limits<double>::quiet_NaN());
  result->grade_rad = std::move(grade);
  result->cross_slope_rad = std::move(cross_slope);
  result->noise_sigma_m = noise_sigma_m_;
  result->noise_margin_m = noise_margin_m_;

  const double ds = profiles.ds_m;
  const std::size_t needed =
      n == 0 ? 1 : 2 * static_cast<std::size_t>(std::llround(options_.wheel_diameter_m / ds)) + 1;
  const double* zl = profiles.z_left_m.data();
  const double* zr = profiles.z_right_m.data();
  const std::size_t pad = n == 0 ? 1 : 2 * static_cast<std::size_t>(std::llround(options_.wheel_diameter_m / ds)) + 2;
  if (work_a_.size() < n + pad) {
    for (auto* v : {&work_a_, &work_b_, &padded_, &tophat_, &blackhat_, &step_, &prefix_z_, &prefix_iz_, &prefix_zz_,
                    &smoothed_}) {
      v->resize(n + pad);
    }
    deque_.resize(n + pad);
  }
  std::size_t longest = 0;
  bool any = false;
  ForEachKnownStretch(zl, zr, n, [&](std::size_t begin, std::size_t end) {
    longest = std::max(longest, end - begin);
    if (end - begin >= needed) {
      ProcessStretch(profiles, begin, end, result);
      any = true;
    }
  });
  if (!any) {
    result->features.clear();
    std::vector<double> grade = std::move(result->grade_rad), cross_slope = std::move(result->cross_slope_rad);
    *result = RoadFeatures{};
    result->grade_rad = std::move(grade);
    result->cross_slope_rad = std::move(cross_slope);
    result->noise_sigma_m = noise_sigma_m_;
    result->noise_margin_m = noise_margin_m_;
    result->status = Status::Failure("insufficient data: longest known stretch " + std::to_string(longest) +
                                     " samples; the feature detectors need " + std::to_string(needed) +
                                     " (two wheel diameters)");
    return;
  }
  std::sort(result->features.begin(), result->features.end(),
            [](const RoadFeature& a, const RoadFeature& b) { return a.s_m < b.s_m; });
  result->status = Status::Ok();
}

void RoadFeatureExtractor::ProcessStretch(const TrackProfiles& profiles, std::size_t begin, std::size_t end,
                                          RoadFeatures* result) {
  const std::size_t n = end - begin;
  const double ds = profiles.ds_m;
  TrackFeatures(profiles.z_left_m.data() + begin, n, begin, 0, profiles, result);
  if (!profiles.single_track) TrackFeatures(profiles.z_right_m.data() + begin, n, begin, 1, profiles, result);

  // Grade of the centre line and cross slope over slope_window_m (whole stretch when shorter).
  const double* zl = profiles.z_left_m.data() + begin;
  const double* zr = profiles.z_right_m.data() + begin;
  for (std::size_t i = 0; i < n; ++i) work_a_[i] = 0.5 * (zl[i] + zr[i]);
  PrefixSums(work_a_.data(), n, work_a_[0], prefix_z_.data(), prefix_iz_.data());
  const std::size_t half = static_cast<std::size_t>(std::llround(0.5 * options_.slope_window_m / ds));
  const bool whole = n < 2 * half + 1;
  const std::size_t first_centre = whole ? n / 2 : half;
  const std::size_t last_centre = whole ? n / 2 : n - 1 - half;
  // Each sample's grade and cross slope (grade_rad, cross_slope_rad) for the passability check; samples
  // before the first and after the last window centre take that centre's value.
  const auto spread = [&](std::vector<double>* out, std::size_t i, double value) {
    const std::size_t from = i == first_centre ? 0 : i, to = i == last_centre ? n - 1 : i;
    for (std::size_t k = from; k <= to; ++k) (*out)[begin + k] = value;
  };
  double max_slope = std::tan(result->max_grade_rad);
  for (std::size_t i = first_centre; i <= last_centre; ++i) {
    const std::size_t a = whole ? 0 : i - half;
    const std::size_t b = whole ? n - 1 : i + half;
    const double signed_slope = FitLine(prefix_z_.data(), prefix_iz_.data(), a, b).slope / ds;
    spread(&result->grade_rad, i, std::atan(signed_slope));
    const double slope = std::fabs(signed_slope);
    if (slope > max_slope) {
      max_slope = slope;
      result->max_grade_s_m = profiles.s_m(begin + i);
    }
  }
  result->max_grade_rad = std::atan(max_slope);
  if (profiles.single_track) {
    for (std::size_t k = 0; k < n; ++k) result->cross_slope_rad[begin + k] = 0.0;
    return;
  }
  for (std::size_t i = 0; i < n; ++i) work_a_[i] = zl[i] - zr[i];
  PrefixSums(work_a_.data(), n, 0.0, prefix_z_.data(), prefix_iz_.data());
  double max_difference = std::tan(result->max_cross_slope_rad) * options_.track_width_m;
  for (std::size_t i = first_centre; i <= last_centre; ++i) {
    const std::size_t a = whole ? 0 : i - half;
    const std::size_t b = whole ? n - 1 : i + half;
    const double signed_difference = (prefix_z_[b + 1] - prefix_z_[a]) / static_cast<double>(b - a + 1);
    spread(&result->cross_slope_rad, i, std::atan(signed_difference / options_.track_width_m));
    const double difference = std::fabs(signed_difference);
    if (difference > max_difference) {
      max_difference = difference;
      result->max_cross_slope_s_m = profiles.s_m(begin + i);
    }
  }
  result->max_cross_slope_rad = std::atan(max_difference / options_.track_width_m);
}

void RoadFeatureExtractor::TrackFeatures(const double* z, std::size_t n, std::size_t begin, int track,
                                         const TrackProfiles& profiles, RoadFeatures* result) {
  const double ds = profiles.ds_m;
  const std::size_t w = static_cast<std::size_t>(std::llround(options_.wheel_diameter_m / ds));
  const std::size_t h = std::max<std::size_t>(1, w / 2);
  const std::size_t gap = static_cast<std::size_t>(std::llround(options_.step_gap_m / ds));
  const double threshold = options_.min_feature_height_m + noise_margin_m_;
  // Under noise a detector value is known to be terrain only above the listing threshold; below it the
  // value counts 0 (also in the max_* figures). Without noise every value counts.
  const double margin = noise_margin_m_ > 0.0 ? threshold : 0.0;
  auto add = [&](RoadFeatureKind kind, std::size_t i, double height) {
    if (height >= threshold) result->features.push_back({kind, track, profiles.s_m(begin + i), height});
  };
  auto note_max = [&](double height, std::size_t i) {
    if (height > result->max_step_m) {
      result->max_step_m = height;
      result->max_step_s_m = profiles.s_m(begin + i);
    }
  };

  // Bumps: z - opening(z); potholes: closing(z) - z. Flat element of 2h + 1 samples (one diameter).
  // The element may hang over the ends of the stretch (what lies beyond is unknown), so a monotone
  // profile reads 0 up to its ends and an obstacle cut by an end reads as a level change.
  // With noise they read the tracks smoothed over noise_smoothing_m (a centred moving average,
  // shortened at the ends of the stretch).
  const double* zb = z;
  if (noise_sigma_m_ > 0.0) {
    const std::size_t half = static_cast<std::size_t>(std::llround(0.5 * options_.noise_smoothing_m / ds));
    if (half > 0) {
      double sum = 0.0;
      std::size_t lo = 0, hi = 0;  // window [lo, hi)
      for (std::size_t i = 0; i < n; ++i) {
        const std::size_t want_lo = i > half ? i - half : 0;
        const std::size_t want_hi = std::min(n, i + half + 1);
        while (hi < want_hi) sum += z[hi++];
        while (lo < want_lo) sum -= z[lo++];
        smoothed_[i] = sum / static_cast<double>(hi - lo);
      }
      zb = smoothed_.data();
    }
  }
  const std::size_t padded = n + 2 * h;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (int pass = 0; pass < 2; ++pass) {
    const bool bump = pass == 0;
    for (std::size_t j = 0; j < padded; ++j) padded_[j] = (j >= h && j < n + h) ? zb[j - h] : (bump ? kInf : -kInf);
    SlidingExtreme(padded_.data(), padded, h, !bump, work_a_.data(), &deque_);
    SlidingExtreme(work_a_.data(), padded, h, bump, work_b_.data(), &deque_);
    double* out = bump ? tophat_.data() : blackhat_.data();
    for (std::size_t i = 0; i < n; ++i) {
      const double value = std::max(0.0, bump ? zb[i] - work_b_[i + h] : work_b_[i + h] - zb[i]);
      out[i] = value >= margin ? value : 0.0;  // below: noise
    }
  }

  // Features are local maxima within +-w, checked only where a value could be listed (rare).
  for (int pass = 0; pass < 2; ++pass) {
    const double* value = pass == 0 ? tophat_.data() : blackhat_.data();
    double& largest = pass == 0 ? result->max_bump_m : result->max_pothole_m;
    for (std::size_t i = 0; i < n; ++i) {
      const double v = value[i];
      if (v > largest) largest = v;
      note_max(v, i);
      if (v >= threshold && IsLocalMaximum(value, n, i, w)) add(pass == 0 ? RoadFeatureKind::kBump : RoadFeatureKind::kPothole, i, v);
    }
  }

  // Steps: line ahead minus line behind, both evaluated at the sample.
  if (n < 2 * (gap + w) + 1) return;
  PrefixSums(z, n, z[0], prefix_z_.data(), prefix_iz_.data(), prefix_zz_.data());
  std::fill(work_a_.begin(), work_a_.begin() + static_cast<std::ptrdiff_t>(n), 0.0);
  std::fill(step_.begin(), step_.begin() + static_cast<std::ptrdiff_t>(n), 0.0);
  // Both side windows hold w + 1 samples: the least-squares constants are the same everywhere.
  const double m = static_cast<double>(w + 1);
  const double inv_m = 1.0 / m;
  const double inv_stt = 12.0 / (m * (m * m - 1.0));
  const double* p = prefix_z_.data();
  const double* q = prefix_iz_.data();
  const double* r = prefix_zz_.data();
  const double tolerance2 = options_.step_fit_tolerance * options_.step_fit_tolerance;
  // The residual of a line fitted to noisy samples holds the noise's own variance (m - 2 of m degrees),
  // give or take sqrt(2 / (m - 2)) of it. Only the part that is surely noise (two of those standard
  // deviations below its expectation) is discounted: rough ground under noise must not pass for a line.
  const double noise_ms = std::max(0.0, 1.0 - 2.0 * std::sqrt(2.0 / (m - 2.0))) * noise_sigma_m_ * noise_sigma_m_ *
                          (m - 2.0) / m;
  auto side = [&](std::size_t first, double t, double* value, double* mean_square) {
    const std::size_t last = first + w;
    const double mean_t = 0.5 * static_cast<double>(first + last);
    const double sum_z = p[last + 1] - p[first];
    const double mean_z = sum_z * inv_m;
    const double stz = (q[last + 1] - q[first]) - mean_t * sum_z;
    const double slope = stz * inv_stt;
    *value = mean_z + slope * (t - mean_t);
    *mean_square = ((r[last + 1] - r[first]) - sum_z * mean_z - slope * stz) * inv_m;
  };
  for (std::size_t i = gap + w; i + gap + w < n; ++i) {
    const double t = static_cast<double>(i);
    double behind = 0.0, behind_ms = 0.0, ahead = 0.0, ahead_ms = 0.0;
    side(i - gap - w, t, &behind, &behind_ms);
    side(i + gap, t, &ahead, &ahead_ms);
    const double step = ahead - behind;
    // A level change needs a level on each side: sides that are not lines (a bump inside a window,
    // rough ground) make the extrapolation meaningless.
    if (std::max(behind_ms, ahead_ms) - noise_ms <= tolerance2 * step * step && std::fabs(step) >= margin) {
      step_[i] = step;
      work_a_[i] = std::fabs(step);
    }
  }
  const double* magnitude = work_a_.data();
  for (std::size_t i = 0; i < n; ++i) {
    const double m = magnitude[i];
    if (m <= 0.0 || (m < threshold && m <= result->max_level_step_m)) continue;
    // The flank of a bump or pothole is not a step: compare with the largest of either nearby.
    const std::size_t a = i > w + gap ? i - w - gap : 0;
    const std::size_t b = std::min(n - 1, i + w + gap);
    bool flank = false;
    for (std::size_t j = a; j <= b && !flank; ++j) flank = tophat_[j] >= m || blackhat_[j] >= m;
    if (flank) continue;
    result->max_level_step_m = std::max(result->max_level_step_m, m);
    note_max(m, i);
    if (m >= threshold && IsLocalMaximum(magnitude, n, i, w)) {
      add(step_[i] > 0.0 ? RoadFeatureKind::kStepUp : RoadFeatureKind::kStepDown, i, m);
    }
  }
}

RoadFeatures ExtractRoadFeatures(const TrackProfiles& profiles, const RoadFeatureOptions& options,
                                 double noise_sigma_m) {
  RoadFeatureExtractor extractor(options);
  RoadFeatures result;
  extractor.Extract(profiles, &result, noise_sigma_m);
  return result;
}

}  // namespace tsa
