#include "terrain_speed_arbiter/core/roughness/road_psd.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "fft.h"
#include "terrain_speed_arbiter/core/common/check.h"

namespace tsa {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr char kClassLetters[] = "ABCDEFGH";
constexpr int kClassCount = 8;
// Midpoint-rule points per Welch bin when integrating a model shape against a bin's response.
constexpr std::size_t kResponsePointsPerBin = 16;

int ClassIndex(char road_class, const char* what) {
  for (int i = 0; i < kClassCount; ++i) {
    if (kClassLetters[i] == road_class) return i;
  }
  throw std::invalid_argument(std::string(what) + ": expected a class letter A..H, got '" +
                              std::string(1, road_class) + "'");
}

// Class i spans [first_lower 4^i, first_lower 4^(i+1)): exact in floating point (powers of two).
RoughnessClassRange ClassRange(int index, double first_lower) {
  RoughnessClassRange range;
  range.road_class = kClassLetters[index];
  range.lower_micro_m3 = first_lower * std::ldexp(1.0, 2 * index);
  range.upper_micro_m3 = 4.0 * range.lower_micro_m3;
  range.average_micro_m3 = 2.0 * range.lower_micro_m3;
  return range;
}

int ClassifyIndex(double value, double first_lower, const char* what) {
  Require(std::isfinite(value) && value >= 0.0, what, "a finite value >= 0 [1e-6 m^3]", value);
  int index = 0;
  while (index + 1 < kClassCount && value >= ClassRange(index + 1, first_lower).lower_micro_m3) ++index;
  return index;
}

constexpr double kPaperFirstLower_micro_m3 = 2.0;  // nominal lower bound of paper class A
constexpr double kIsoFirstLower_micro_m3 = 8.0;    // nominal lower bound of ISO class A

// Regularised lower incomplete gamma function P(a, x): series below a + 1, continued fraction above
// (the classical split: each converges fast on its side).
double RegularizedGammaP(double a, double x) {
  if (x <= 0.0) return 0.0;
  const double log_prefix = a * std::log(x) - x - std::lgamma(a);
  if (x < a + 1.0) {
    double term = 1.0 / a;
    double sum = term;
    for (int n = 1; n < 1000; ++n) {
      term *= x / (a + n);
      sum += term;
      if (std::fabs(term) < std::fabs(sum) * 1e-16) break;
    }
    return std::min(1.0, sum * std::exp(log_prefix));
  }
  constexpr double kTiny = 1e-300;
  double b = x + 1.0 - a;
  double c = 1.0 / kTiny;
  double d = 1.0 / b;
  double h = d;
  for (int i = 1; i < 1000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::fabs(delta - 1.0) < 1e-16) break;
  }
  return std::max(0.0, 1.0 - std::exp(log_prefix) * h);
}

// Starting point only: Abramowitz & Stegun 26.2.23 (absolute error < 4.5e-4).
double ApproximateNormalQuantile(double p) {
  const double q = std::min(p, 1.0 - p);
  const double t = std::sqrt(-2.0 * std::log(q));
  const double z = t - (2.515517 + 0.802853 * t + 0.010328 * t * t) /
                           (1.0 + 1.432788 * t + 0.189269 * t * t + 0.001308 * t * t * t);
  return p < 0.5 ? -z : z;
}

// Least-squares linear detrend of v[0..n) (residual written to out), using t = i - (n - 1) / 2.
void Detrend(const double* v, std::size_t n, double* out) {
  const double centre = 0.5 * static_cast<double>(n - 1);
  double mean = 0.0;
  for (std::size_t i = 0; i < n; ++i) mean += v[i];
  mean /= static_cast<double>(n);
  double stv = 0.0;
  for (std::size_t i = 0; i < n; ++i) stv += (static_cast<double>(i) - centre) * (v[i] - mean);
  const double nn = static_cast<double>(n);
  const double stt = nn * (nn * nn - 1.0) / 12.0;
  const double slope = stv / stt;
  for (std::size_t i = 0; i < n; ++i) out[i] = v[i] - mean - slope * (static_cast<double>(i) - centre);
}

}  // namespace

double PaperPsdShape(double n_cpm) {
  RequirePositive(n_cpm, "PaperPsdShape n_cpm");
  const double ratio = n_cpm / kPaperOmega0_cpm;
  return n_cpm <= kPaperOmega0_cpm ? std::pow(ratio, -kPaperN1) : std::pow(ratio, -kPaperN2);
}

double Iso8608PsdShape(double n_cpm, double waviness) {
  RequirePositive(n_cpm, "Iso8608PsdShape n_cpm");
  return std::pow(n_cpm / kIso8608N0_cpm, -waviness);
}

RoughnessClassRange PaperClass(char road_class) {
  return ClassRange(ClassIndex(road_class, "PaperClass"), kPaperFirstLower_micro_m3);
}

RoughnessClassRange Iso8608Class(char road_class) {
  return ClassRange(ClassIndex(road_class, "Iso8608Class"), kIsoFirstLower_micro_m3);
}

std::array<double, kSubLevelsPerClass + 1> PaperSubLevelBounds(char road_class) {
  const RoughnessClassRange range = PaperClass(road_class);
  std::array<double, kSubLevelsPerClass + 1> bounds{};
  for (int i = 0; i <= kSubLevelsPerClass; ++i) {
    bounds[i] = range.lower_micro_m3 * std::pow(4.0, static_cast<double>(i) / kSubLevelsPerClass);
  }
  bounds[0] = range.lower_micro_m3;
  bounds[kSubLevelsPerClass] = range.upper_micro_m3;
  return bounds;
}

double PaperSubLevelS0(char road_class, int sub_level) {
  Require(sub_level >= 1 && sub_level <= kSubLevelsPerClass, "PaperSubLevelS0 sub_level",
          "an integer in [1, " + std::to_string(kSubLevelsPerClass) + "]", sub_level);
  const RoughnessClassRange range = PaperClass(road_class);
  return range.lower_micro_m3 * std::pow(4.0, (sub_level - 0.5) / kSubLevelsPerClass);
}

std::array<double, kSubLevelsPerClass> PaperSubLevelValues(char road_class) {
  std::array<double, kSubLevelsPerClass> values{};
  for (int i = 0; i < kSubLevelsPerClass; ++i) values[i] = PaperSubLevelS0(road_class, i + 1);
  return values;
}

RoughnessLevel ClassifyPaperS0(double s0_micro_m3) {
  const int index = ClassifyIndex(s0_micro_m3, kPaperFirstLower_micro_m3, "ClassifyPaperS0 s0_micro_m3");
  RoughnessLevel level;
  level.road_class = kClassLetters[index];
  const auto bounds = PaperSubLevelBounds(level.road_class);
  level.sub_level = 1;
  while (level.sub_level < kSubLevelsPerClass && s0_micro_m3 >= bounds[level.sub_level]) ++level.sub_level;
  return level;
}

char ClassifyIso8608(double gd_n0_micro_m3) {
  return kClassLetters[ClassifyIndex(gd_n0_micro_m3, kIsoFirstLower_micro_m3, "ClassifyIso8608 gd_n0_micro_m3")];
}

double ChiSquareQuantile(double probability, double dof) {
  Require(std::isfinite(probability) && probability > 0.0 && probability < 1.0, "ChiSquareQuantile probability",
          "a value in (0, 1)", probability);
  RequirePositive(dof, "ChiSquareQuantile dof");
  const double a = 0.5 * dof;
  // Wilson-Hilferty start, then Newton steps on P(a, x/2) = probability kept inside a bracket.
  const double z = ApproximateNormalQuantile(probability);
  const double h = 2.0 / (9.0 * dof);
  double x = dof * std::pow(std::max(1e-3, 1.0 - h + z * std::sqrt(h)), 3.0);
  double low = 0.0;
  double high = std::numeric_limits<double>::infinity();
  for (int iteration = 0; iteration < 200; ++iteration) {
    const double f = RegularizedGammaP(a, 0.5 * x) - probability;
    if (f < 0.0) {
      low = x;
    } else {
      high = x;
    }
    const double log_pdf = (a - 1.0) * std::log(0.5 * x) - 0.5 * x - std::lgamma(a) - std::log(2.0);
    const double pdf = std::exp(log_pdf);
    double next = pdf > 0.0 ? x - f / pdf : kNaN;
    if (!(next > low && next < high)) next = std::isfinite(high) ? 0.5 * (low + high) : 2.0 * x + 1.0;
    if (std::fabs(next - x) <= 1e-13 * x) return next;
    x = next;
  }
  return x;
}

bool RoadPsdOptions::IsValid(std::string* why) const {
  if (!(std::isfinite(segment_length_m) && segment_length_m > 0.0)) {
    return Invalid(why, "segment_length_m: expected a finite value > 0 [m], got " + DescribeValue(segment_length_m));
  }
  if (!(std::isfinite(overlap_fraction) && overlap_fraction >= 0.0 && overlap_fraction <= 0.75)) {
    return Invalid(why, "overlap_fraction: expected a value in [0, 0.75], got " + DescribeValue(overlap_fraction));
  }
  if (!(std::isfinite(max_frequency_cpm) && max_frequency_cpm > 0.0)) {
    return Invalid(why, "max_frequency_cpm: expected a finite value > 0 [cycle/m], got " +
                            DescribeValue(max_frequency_cpm));
  }
  if (!(std::isfinite(coherence_low_max_cpm) && coherence_low_max_cpm > 0.0)) {
    return Invalid(why, "coherence_low_max_cpm: expected a finite value > 0 [cycle/m], got " +
                            DescribeValue(coherence_low_max_cpm));
  }
  if (!(std::isfinite(coherence_high_min_cpm) && coherence_high_min_cpm > 0.0)) {
    return Invalid(why, "coherence_high_min_cpm: expected a finite value > 0 [cycle/m], got " +
                            DescribeValue(coherence_high_min_cpm));
  }
  return true;
}

RoadPsdEstimator::RoadPsdEstimator(const RoadPsdOptions& options, double ds_m) : options_(options), ds_m_(ds_m) {
  RequireValid(options, "RoadPsdOptions");
  RequirePositive(ds_m, "RoadPsdEstimator ds_m");
  const double exponent = std::round(std::log2(options.segment_length_m / ds_m));
  Require(exponent <= 16.0, "RoadPsdOptions segment_length_m / ds_m", "at most 65536 samples per segment",
          options.segment_length_m / ds_m);
  n_ = std::size_t{1} << static_cast<int>(std::max(4.0, exponent));
  const double df_cpm = 1.0 / (static_cast<double>(n_) * ds_m);
  const double top_cpm = std::min(options.max_frequency_cpm, 0.25 / ds_m);
  k_first_ = 2;
  k_last_ = static_cast<std::size_t>(std::floor(top_cpm / df_cpm + 1e-9));
  Require(k_last_ >= k_first_, "RoadPsdOptions band",
          "max_frequency_cpm and half the Nyquist frequency at or above bin 2 (" + DescribeValue(2.0 * df_cpm) +
              " cycle/m for a " + DescribeValue(static_cast<double>(n_) * ds_m) + " m segment)",
          top_cpm);

  window_.resize(n_);
  window_power_ = 0.0;
  for (std::size_t i = 0; i < n_; ++i) {
    window_[i] = 0.5 * (1.0 - std::cos(2.0 * kPi * static_cast<double>(i) / static_cast<double>(n_)));
    window_power_ += window_[i] * window_[i];
  }
  fft_ = std::make_shared<const internal::Fft>(n_);
  buffer_.assign(n_, {0.0, 0.0});
  const std::size_t bins = n_ / 2 + 1;
  power_left_.assign(bins, 0.0);
  power_right_.assign(bins, 0.0);
  cross_re_.assign(bins, 0.0);
  cross_im_.assign(bins, 0.0);
  pair_factor_.assign(kMaxDk + 1, 0.0);

  // Expected Welch value of each fitted bin for unit S(Omega0) / Gd(n0): the model shape integrated
  // against the bin's response to a random-phase sinusoid of frequency f after detrend and window.
  const std::size_t fit_bins = k_last_ - k_first_ + 1;
  m_paper_.assign(fit_bins, 0.0);
  m_iso_.assign(fit_bins, 0.0);
  const double nyquist_cpm = 0.5 / ds_m;
  const std::size_t points = (n_ / 2) * kResponsePointsPerBin;
  const double step_cpm = nyquist_cpm / static_cast<double>(points);
  std::vector<double> cos_part(n_), sin_part(n_), cos_detrended(n_), sin_detrended(n_);
  for (std::size_t j = 0; j < points; ++j) {
    const double f_cpm = (static_cast<double>(j) + 0.5) * step_cpm;
    const double angle = 2.0 * kPi * f_cpm * ds_m;
    const std::complex<double> rotation(std::cos(angle), std::sin(angle));
    std::complex<double> phasor(1.0, 0.0);
    for (std::size_t i = 0; i < n_; ++i) {
      if (i % 32 == 0) phasor = {std::cos(angle * static_cast<double>(i)), std::sin(angle * static_cast<double>(i))};
      cos_part[i] = phasor.real();
      sin_part[i] = phasor.imag();
      phasor = {phasor.real() * rotation.real() - phasor.imag() * rotation.imag(),
                phasor.real() * rotation.imag() + phasor.imag() * rotation.real()};
    }
    Detrend(cos_part.data(), n_, cos_detrended.data());
    Detrend(sin_part.data(), n_, sin_detrended.data());
    for (std::size_t i = 0; i < n_; ++i) buffer_[i] = {window_[i] * cos_detrended[i], window_[i] * sin_detrended[i]};
    fft_->Transform(buffer_.data(), false);
    const double paper = PaperPsdShape(f_cpm) * step_cpm;
    const double iso = Iso8608PsdShape(f_cpm) * step_cpm;
    for (std::size_t k = k_first_; k <= k_last_; ++k) {
      const std::complex<double> zk = buffer_[k];
      const std::complex<double> zm = std::conj(buffer_[n_ - k]);
      const double response = 2.0 * ds_m * 0.25 * (std::norm(zk + zm) + std::norm(zk - zm)) / window_power_;
      m_paper_[k - k_first_] += paper * response;
      m_iso_[k - k_first_] += iso * response;
    }
  }

  // Correlation of periodogram terms of two segments `shift` samples apart, `dk` bins apart
  // (Gaussian, locally flat spectrum): |sum_i w_i w_(i+shift) e^(-2 pi i dk i / n)|^2 / (sum w^2)^2.
  rho2_.assign(n_ * (kMaxDk + 1), 0.0);
  for (std::size_t shift = 0; shift < n_; ++shift) {
    for (std::size_t dk = 0; dk <= kMaxDk; ++dk) {
      double re = 0.0;
      double im = 0.0;
      for (std::size_t i = 0; i + shift < n_; ++i) {
        const double product = window_[i] * window_[i + shift];
        const double phase = -2.0 * kPi * static_cast<double>(dk * i) / static_cast<double>(n_);
        re += product * std::cos(phase);
        im += product * std::sin(phase);
      }
      rho2_[shift * (kMaxDk + 1) + dk] = (re * re + im * im) / (window_power_ * window_power_);
    }
  }
}

void RoadPsdEstimator::Estimate(const TrackProfiles& profiles, RoadPsdEstimate* result) {
  Require(result != nullptr, "RoadPsdEstimator::Estimate result", "a non-null pointer", "nullptr");
  const std::string inconsistency = profiles.Inconsistency();
  if (!inconsistency.empty()) throw std::invalid_argument("RoadPsdEstimator::Estimate profiles: " + inconsistency);
  const std::size_t n = profiles.size();
  if (n > 0) {
    Require(std::fabs(profiles.ds_m - ds_m_) <= 1e-6 * ds_m_, "RoadPsdEstimator::Estimate profiles.ds_m",
            "the estimator's ds " + DescribeValue(ds_m_) + " m", profiles.ds_m);
  }
  RoadPsdEstimate& r = *result;
  {
    // Reset every scalar, keep the vectors' storage.
    std::vector<double> frequency = std::move(r.frequency_cpm);
    std::vector<double> psd = std::move(r.psd_m3);
    std::vector<double> coherence = std::move(r.coherence);
    r = RoadPsdEstimate{};
    r.frequency_cpm = std::move(frequency);
    r.psd_m3 = std::move(psd);
    r.coherence = std::move(coherence);
    r.frequency_cpm.clear();
    r.psd_m3.clear();
    r.coherence.clear();
  }
  const bool two_tracks = !profiles.single_track;
  r.two_tracks = two_tracks;
  r.ds_m = profiles.ds_m;
  r.length_m = profiles.length_m();
  r.valid_fraction = profiles.valid_fraction();
  r.segment_samples = static_cast<int>(n_);
  const double* zl = profiles.z_left_m.data();
  const double* zr = two_tracks ? profiles.z_right_m.data() : profiles.z_left_m.data();

  // Known stretches and the segments they hold, spread evenly with at least the requested overlap.
  segment_start_.clear();
  segment_piece_.clear();
  std::size_t known_samples = 0;
  std::size_t longest = 0;
  std::size_t piece = 0;
  std::size_t usable = 0;
  const double step = static_cast<double>(n_) * (1.0 - options_.overlap_fraction);
  ForEachKnownStretch(zl, zr, n, [&](std::size_t i, std::size_t end) {
    const std::size_t length = end - i;
    known_samples += length;
    longest = std::max(longest, length);
    if (length >= n_) {
      const std::size_t extra = length - n_;
      const std::size_t count = extra == 0 ? 1 : static_cast<std::size_t>(std::ceil(extra / step - 1e-9)) + 1;
      for (std::size_t j = 0; j < count; ++j) {
        const std::size_t offset =
            count == 1 ? 0 : static_cast<std::size_t>(std::llround(static_cast<double>(j * extra) / (count - 1)));
        segment_start_.push_back(i + offset);
        segment_piece_.push_back(piece);
      }
      r.used_length_m += static_cast<double>(length - 1) * profiles.ds_m;
      usable += length;
      ++piece;
    }
  });
  const std::size_t segments = segment_start_.size();
  if (usable < 2 * n_) {
    r.used_length_m = 0.0;
    r.status = Status::Failure(
        "insufficient data: " + std::to_string(known_samples) + " of " + std::to_string(n) +
        " samples known, longest known stretch " + std::to_string(longest) +
        " samples; the stretches of at least one segment must hold two Welch segments of " +
        std::to_string(n_) + " samples (" + DescribeValue(static_cast<double>(n_) * ds_m_) + " m)");
    return;
  }

  // Welch averages: left in the real part, right in the imaginary part of one complex FFT.
  const std::size_t bins = n_ / 2 + 1;
  std::fill(power_left_.begin(), power_left_.end(), 0.0);
  std::fill(power_right_.begin(), power_right_.end(), 0.0);
  std::fill(cross_re_.begin(), cross_re_.end(), 0.0);
  std::fill(cross_im_.begin(), cross_im_.end(), 0.0);
  const double centre = 0.5 * static_cast<double>(n_ - 1);
  const double nn = static_cast<double>(n_);
  const double stt = nn * (nn * nn - 1.0) / 12.0;
  for (std::size_t s = 0; s < segments; ++s) {
    const double* left = zl + segment_start_[s];
    const double* right = zr + segment_start_[s];
    double mean_left = 0.0;
    double mean_right = 0.0;
    for (std::size_t i = 0; i < n_; ++i) {
      mean_left += left[i];
      mean_right += right[i];
    }
    mean_left /= nn;
    mean_right /= nn;
    double slope_left = 0.0;
    double slope_right = 0.0;
    for (std::size_t i = 0; i < n_; ++i) {
      const double t = static_cast<double>(i) - centre;
      slope_left += t * (left[i] - mean_left);
      slope_right += t * (right[i] - mean_right);
    }
    slope_left /= stt;
    slope_right /= stt;
    for (std::size_t i = 0; i < n_; ++i) {
      const double t = static_cast<double>(i) - centre;
      const double im = two_tracks ? window_[i] * (right[i] - mean_right - slope_right * t) : 0.0;
      buffer_[i] = {window_[i] * (left[i] - mean_left - slope_left * t), im};
    }
    fft_->Transform(buffer_.data(), false);
    for (std::size_t k = 0; k < bins; ++k) {
      const std::complex<double> zk = buffer_[k];
      const std::complex<double> zm = std::conj(buffer_[(n_ - k) % n_]);
      // X_left = (Z_k + conj Z_(n-k)) / 2, X_right = (Z_k - conj Z_(n-k)) / (2 i).
      const double lr = 0.5 * (zk.real() + zm.real());
      const double li = 0.5 * (zk.imag() + zm.imag());
      const double rr = 0.5 * (zk.imag() - zm.imag());
      const double ri = -0.5 * (zk.real() - zm.real());
      power_left_[k] += lr * lr + li * li;
      power_right_[k] += rr * rr + ri * ri;
      cross_re_[k] += lr * rr + li * ri;
      cross_im_[k] += li * rr - lr * ri;
    }
  }
  r.frequency_cpm.resize(bins);
  r.psd_m3.resize(bins);
  r.coherence.resize(bins);
  for (std::size_t k = 0; k < bins; ++k) {
    const double one_sided = (k == 0 || k == n_ / 2) ? 1.0 : 2.0;
    const double scale = one_sided * ds_m_ / (window_power_ * static_cast<double>(segments));
    const double pl = power_left_[k] * scale;
    const double pr = power_right_[k] * scale;
    r.frequency_cpm[k] = static_cast<double>(k) / (nn * ds_m_);
    r.psd_m3[k] = two_tracks ? 0.5 * (pl + pr) : pl;
    if (two_tracks && pl > 0.0 && pr > 0.0) {
      const double cre = cross_re_[k] * scale;
      const double cim = cross_im_[k] * scale;
      r.coherence[k] = std::min(1.0, (cre * cre + cim * cim) / (pl * pr));
    } else {
      r.coherence[k] = kNaN;
    }
  }

  // Ratio-of-means fit of both shapes over the band.
  const std::size_t fit_bins = k_last_ - k_first_ + 1;
  double s0_m3 = 0.0;
  double gd_m3 = 0.0;
  for (std::size_t k = k_first_; k <= k_last_; ++k) {
    s0_m3 += r.psd_m3[k] / m_paper_[k - k_first_];
    gd_m3 += r.psd_m3[k] / m_iso_[k - k_first_];
  }
  s0_m3 /= static_cast<double>(fit_bins);
  gd_m3 /= static_cast<double>(fit_bins);

  // Effective number of independent averages. Segment pairs correlate through their overlap (only
  // within one stretch), bins through the window, the two tracks through their coherence.
  double segment_pair_sum = 0.0;
  for (std::size_t a = 0; a < segments; ++a) {
    for (std::size_t b = 0; b < segments; ++b) {
      if (segment_piece_[a] != segment_piece_[b]) continue;
      const std::size_t shift =
          segment_start_[a] > segment_start_[b] ? segment_start_[a] - segment_start_[b] : segment_start_[b] - segment_start_[a];
      if (shift < n_) segment_pair_sum += Rho2(shift, 0);
    }
  }
  const double effective_segments = static_cast<double>(segments * segments) / segment_pair_sum;
  auto corrected_coherence = [&](std::size_t k) {
    const double g = r.coherence[k];
    if (!two_tracks) return 1.0;
    if (!std::isfinite(g) || effective_segments <= 1.0 + 1e-9) return 1.0;
    return std::clamp((effective_segments * g - 1.0) / (effective_segments - 1.0), 0.0, 1.0);
  };
  std::fill(pair_factor_.begin(), pair_factor_.end(), 0.0);
  for (std::size_t k = k_first_; k <= k_last_; ++k) {
    for (std::size_t k2 = k_first_; k2 <= k_last_; ++k2) {
      const std::size_t dk = k > k2 ? k - k2 : k2 - k;
      if (dk > kMaxDk) continue;
      pair_factor_[dk] +=
          two_tracks ? 2.0 + 2.0 * std::sqrt(corrected_coherence(k) * corrected_coherence(k2)) : 1.0;
    }
  }
  double correlation_sum = 0.0;
  for (std::size_t a = 0; a < segments; ++a) {
    for (std::size_t b = 0; b < segments; ++b) {
      if (segment_piece_[a] != segment_piece_[b]) continue;
      const std::size_t shift =
          segment_start_[a] > segment_start_[b] ? segment_start_[a] - segment_start_[b] : segment_start_[b] - segment_start_[a];
      if (shift >= n_) continue;
      for (std::size_t dk = 0; dk <= kMaxDk; ++dk) correlation_sum += Rho2(shift, dk) * pair_factor_[dk];
    }
  }
  const double terms = static_cast<double>((two_tracks ? 2 : 1) * segments * fit_bins);
  r.independent_averages = terms * terms / correlation_sum;
  r.degrees_of_freedom = 2.0 * r.independent_averages;
  const double nu = r.degrees_of_freedom;
  const double low_factor = nu / ChiSquareQuantile(0.975, nu);
  const double high_factor = nu / ChiSquareQuantile(0.025, nu);

  r.s0_micro_m3 = s0_m3 / kMicroCubicMetre_m3;
  r.s0_ci95_low_micro_m3 = r.s0_micro_m3 * low_factor;
  r.s0_ci95_high_micro_m3 = r.s0_micro_m3 * high_factor;
  r.level = ClassifyPaperS0(r.s0_micro_m3);
  r.iso8608_gd_n0_micro_m3 = gd_m3 / kMicroCubicMetre_m3;
  r.iso8608_gd_n0_ci95_low_micro_m3 = r.iso8608_gd_n0_micro_m3 * low_factor;
  r.iso8608_gd_n0_ci95_high_micro_m3 = r.iso8608_gd_n0_micro_m3 * high_factor;
  r.iso8608_class = ClassifyIso8608(r.iso8608_gd_n0_micro_m3);
  r.segments = static_cast<int>(segments);
  r.fit_bins = static_cast<int>(fit_bins);
  r.fit_min_cpm = r.frequency_cpm[k_first_];
  r.fit_max_cpm = r.frequency_cpm[k_last_];

  double low_sum = 0.0;
  double high_sum = 0.0;
  int low_count = 0;
  int high_count = 0;
  for (std::size_t k = k_first_; k <= k_last_; ++k) {
    if (!std::isfinite(r.coherence[k])) continue;
    if (r.frequency_cpm[k] <= options_.coherence_low_max_cpm) {
      low_sum += r.coherence[k];
      ++low_count;
    }
    if (r.frequency_cpm[k] >= options_.coherence_high_min_cpm) {
      high_sum += r.coherence[k];
      ++high_count;
    }
  }
  r.coherence_low = low_count > 0 ? low_sum / low_count : kNaN;
  r.coherence_high = high_count > 0 ? high_sum / high_count : kNaN;

  // Grade of the centre line over every known sample (least squares), the part the detrend removed.
  const auto known = [&](std::size_t i) { return std::isfinite(zl[i]) && std::isfinite(zr[i]); };
  double count = 0.0, sum_s = 0.0, sum_z = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!known(i)) continue;
    count += 1.0;
    sum_s += static_cast<double>(i);
    sum_z += 0.5 * (zl[i] + zr[i]);
  }
  const double mean_i = sum_s / count;
  const double mean_z = sum_z / count;
  double sii = 0.0, siz = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!known(i)) continue;
    const double di = static_cast<double>(i) - mean_i;
    sii += di * di;
    siz += di * (0.5 * (zl[i] + zr[i]) - mean_z);
  }
  r.mean_grade_rad = sii > 0.0 ? std::atan(siz / sii / profiles.ds_m) : 0.0;
  r.status = Status::Ok();
}

RoadPsdEstimate EstimateRoadPsd(const TrackProfiles& profiles, const RoadPsdOptions& options) {
  const std::string inconsistency = profiles.Inconsistency();
  if (!inconsistency.empty()) throw std::invalid_argument("EstimateRoadPsd profiles: " + inconsistency);
  RoadPsdEstimate result;
  if (profiles.size() < 2) {
    result.status = Status::Failure("insufficient data: " + std::to_string(profiles.size()) +
                                    " samples; need two Welch segments");
    result.length_m = profiles.length_m();
    result.ds_m = profiles.ds_m;
    return result;
  }
  RoadPsdEstimator estimator(options, profiles.ds_m);
  estimator.Estimate(profiles, &result);
  return result;
}

}  // namespace tsa
