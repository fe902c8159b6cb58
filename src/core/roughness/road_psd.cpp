#include "terrain_speed_arbiter/core/roughness/road_psd.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Dense>

#include "welch_model.h"
#include "terrain_speed_arbiter/core/common/check.h"

namespace tsa {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::size_t SegmentSamples(double length_m, double ds_m) {
  const double exponent = std::round(std::log2(length_m / ds_m));
  Require(exponent <= 16.0, "RoadPsdOptions segment length / ds_m", "at most 65536 samples per segment",
          length_m / ds_m);
  return std::size_t{1} << static_cast<int>(std::max(4.0, exponent));
}

}  // namespace

RoadPsdEstimator::RoadPsdEstimator(const RoadPsdOptions& options, double ds_m) : options_(options), ds_m_(ds_m) {
  RequireValid(options, "RoadPsdOptions");
  RequirePositive(ds_m, "RoadPsdEstimator ds_m");
  n_min_ = SegmentSamples(options.segment_length_m, ds_m);
  n_max_ = std::max(n_min_, SegmentSamples(options.max_segment_length_m, ds_m));
  // The shortest segment's band must exist at this ds (checked, and its model kept for direct samples).
  Model(n_min_, 0.0);
  // The gappy segment where it is shorter at this ds and its band exists (else no fallback).
  const std::size_t gappy = options.gappy_segment_length_m > 0.0 ? SegmentSamples(options.gappy_segment_length_m, ds_m) : 0;
  try {
    if (gappy > 0 && gappy < n_min_) Model(gappy, 0.0);
    n_gappy_ = gappy < n_min_ ? gappy : 0;
  } catch (const std::invalid_argument&) {
    n_gappy_ = 0;
  }
}

RoadPsdEstimator::~RoadPsdEstimator() = default;

const internal::WelchModel& RoadPsdEstimator::Model(std::size_t n, double map_cell_m) {
  for (const auto& model : models_) {
    if (model->n == n && model->map_cell_m == map_cell_m) return *model;
  }
  // A handful of (segment, cell) pairs occur in practice; bound the cache anyway.
  if (models_.size() >= 16) models_.erase(models_.begin() + 1);
  models_.push_back(internal::BuildWelchModel(n, ds_m_, map_cell_m, options_));
  return *models_.back();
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
    std::vector<double> noise_psd = std::move(r.noise_psd_m3);
    std::vector<double> coherence = std::move(r.coherence);
    r = RoadPsdEstimate{};
    r.frequency_cpm = std::move(frequency);
    r.psd_m3 = std::move(psd);
    r.noise_psd_m3 = std::move(noise_psd);
    r.coherence = std::move(coherence);
    r.frequency_cpm.clear();
    r.psd_m3.clear();
    r.noise_psd_m3.clear();
    r.coherence.clear();
  }
  const bool two_tracks = !profiles.single_track;
  r.two_tracks = two_tracks;
  r.ds_m = profiles.ds_m;
  r.length_m = profiles.length_m();
  r.valid_fraction = profiles.valid_fraction();
  const double* zl = profiles.z_left_m.data();
  const double* zr = two_tracks ? profiles.z_right_m.data() : profiles.z_left_m.data();

  // The segment: doubled from the shortest while the usable data holds four of the doubled ones.
  std::size_t known_samples = 0;
  std::size_t longest = 0;
  ForEachKnownStretch(zl, zr, n, [&](std::size_t i, std::size_t end) {
    known_samples += end - i;
    longest = std::max(longest, end - i);
  });
  const auto usable_for = [&](std::size_t segment) {
    std::size_t usable = 0;
    ForEachKnownStretch(zl, zr, n, [&](std::size_t i, std::size_t end) {
      if (end - i >= segment) usable += end - i;
    });
    return usable;
  };
  std::size_t n_seg = n_min_;
  while (2 * n_seg <= n_max_ && usable_for(2 * n_seg) >= 6 * n_seg) n_seg *= 2;
  std::size_t usable = usable_for(n_seg);
  if (usable < 2 * n_seg && n_gappy_ > 0 && usable_for(n_gappy_) >= 2 * n_gappy_) {
    n_seg = n_gappy_;  // a gappy profile: its shorter stretches in shorter segments
    usable = usable_for(n_seg);
  }
  r.segment_samples = static_cast<int>(n_seg);
  if (usable < 2 * n_seg) {
    r.status = Status::Failure(
        "insufficient data: " + std::to_string(known_samples) + " of " + std::to_string(n) +
        " samples known, longest known stretch " + std::to_string(longest) +
        " samples; the stretches of at least one segment must hold two Welch segments of " +
        std::to_string(n_seg) + " samples (" + DescribeValue(static_cast<double>(n_seg) * ds_m_) + " m)" +
        (n_gappy_ > 0 ? ", or those of at least " + std::to_string(n_gappy_) + " two of " + std::to_string(n_gappy_) : std::string()));
    return;
  }
  const double map_cell_m = profiles.map_cell_m;
  const internal::WelchModel& model = Model(n_seg, map_cell_m);

  // Segments spread evenly over each stretch with at least the requested overlap.
  segment_start_.clear();
  segment_piece_.clear();
  std::size_t piece = 0;
  const double step = static_cast<double>(n_seg) * (1.0 - options_.overlap_fraction);
  ForEachKnownStretch(zl, zr, n, [&](std::size_t i, std::size_t end) {
    const std::size_t length = end - i;
    if (length < n_seg) return;
    const std::size_t extra = length - n_seg;
    const std::size_t count = extra == 0 ? 1 : static_cast<std::size_t>(std::ceil(extra / step - 1e-9)) + 1;
    for (std::size_t j = 0; j < count; ++j) {
      const std::size_t offset =
          count == 1 ? 0 : static_cast<std::size_t>(std::llround(static_cast<double>(j * extra) / (count - 1)));
      segment_start_.push_back(i + offset);
      segment_piece_.push_back(piece);
    }
    r.used_length_m += static_cast<double>(length - 1) * profiles.ds_m;
    ++piece;
  });
  const std::size_t segments = segment_start_.size();

  // Welch averages: left in the real part, right in the imaginary part of one complex FFT.
  const std::size_t bins = n_seg / 2 + 1;
  buffer_.resize(n_seg);
  power_left_.assign(bins, 0.0);
  power_right_.assign(bins, 0.0);
  cross_re_.assign(bins, 0.0);
  cross_im_.assign(bins, 0.0);
  const double centre = 0.5 * static_cast<double>(n_seg - 1);
  const double nn = static_cast<double>(n_seg);
  const double stt = nn * (nn * nn - 1.0) / 12.0;
  const std::vector<double>& window = model.window;
  double stated_sum_m2 = 0.0;
  std::size_t stated_count = 0;
  std::size_t segment_samples_total = 0;
  for (std::size_t s = 0; s < segments; ++s) {
    const double* left = zl + segment_start_[s];
    const double* right = zr + segment_start_[s];
    if (profiles.has_stated_noise()) {
      for (std::size_t i = 0; i < n_seg; ++i) {
        const std::size_t at = segment_start_[s] + i;
        const double vl = profiles.noise_var_left_m2[at];
        const double vr = two_tracks ? profiles.noise_var_right_m2[at] : vl;
        if (std::isfinite(vl) && std::isfinite(vr) && vl >= 0.0 && vr >= 0.0) {
          stated_sum_m2 += 0.5 * (vl + vr);
          ++stated_count;
        }
      }
    }
    segment_samples_total += n_seg;
    double mean_left = 0.0;
    double mean_right = 0.0;
    for (std::size_t i = 0; i < n_seg; ++i) {
      mean_left += left[i];
      mean_right += right[i];
    }
    mean_left /= nn;
    mean_right /= nn;
    double slope_left = 0.0;
    double slope_right = 0.0;
    for (std::size_t i = 0; i < n_seg; ++i) {
      const double t = static_cast<double>(i) - centre;
      slope_left += t * (left[i] - mean_left);
      slope_right += t * (right[i] - mean_right);
    }
    slope_left /= stt;
    slope_right /= stt;
    for (std::size_t i = 0; i < n_seg; ++i) {
      const double t = static_cast<double>(i) - centre;
      const double im = two_tracks ? window[i] * (right[i] - mean_right - slope_right * t) : 0.0;
      buffer_[i] = {window[i] * (left[i] - mean_left - slope_left * t), im};
    }
    model.fft->Transform(buffer_.data(), false);
    for (std::size_t k = 0; k < bins; ++k) {
      const std::complex<double> zk = buffer_[k];
      const std::complex<double> zm = std::conj(buffer_[(n_seg - k) % n_seg]);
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
  r.noise_psd_m3.assign(bins, 0.0);
  r.coherence.resize(bins);
  for (std::size_t k = 0; k < bins; ++k) {
    const double one_sided = (k == 0 || k == n_seg / 2) ? 1.0 : 2.0;
    const double scale = one_sided * ds_m_ / (model.window_power * static_cast<double>(segments));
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

  // Correlation of the averaged terms. Segment pairs correlate through their overlap (only within one
  // stretch), bins through the window, the two tracks through their coherence.
  constexpr std::size_t kMaxDk = internal::WelchModel::kMaxDk;
  double pair_rho2[kMaxDk + 1] = {0.0, 0.0, 0.0, 0.0, 0.0};
  for (std::size_t a = 0; a < segments; ++a) {
    for (std::size_t b = 0; b < segments; ++b) {
      if (segment_piece_[a] != segment_piece_[b]) continue;
      const std::size_t shift =
          segment_start_[a] > segment_start_[b] ? segment_start_[a] - segment_start_[b] : segment_start_[b] - segment_start_[a];
      if (shift >= n_seg) continue;
      for (std::size_t dk = 0; dk <= kMaxDk; ++dk) pair_rho2[dk] += model.Rho2(shift, dk);
    }
  }
  const double segments2 = static_cast<double>(segments) * static_cast<double>(segments);
  for (double& value : pair_rho2) value /= segments2;  // Cov(P_k, P_k+dk) / (E_k E_k+dk) for one track
  const double effective_segments = 1.0 / pair_rho2[0];
  gamma_.assign(bins, 1.0);
  if (two_tracks) {
    for (std::size_t k = 0; k < bins; ++k) {
      const double g = r.coherence[k];
      gamma_[k] = (!std::isfinite(g) || effective_segments <= 1.0 + 1e-9)
                      ? 1.0
                      : std::clamp((effective_segments * g - 1.0) / (effective_segments - 1.0), 0.0, 1.0);
    }
  }
  root_gamma_.resize(bins);
  for (std::size_t k = 0; k < bins; ++k) root_gamma_[k] = std::sqrt(gamma_[k]);
  // sum over bins k, k2 in [lo, hi] of a_k a_k2 x_k y_k2 Cov(P_k, P_k2) / (E_k E_k2): with x = y = E it is
  // Var(sum_k a_k P_k).
  const auto bilinear_variance = [&](const std::vector<double>& a, const std::vector<double>& x,
                                     const std::vector<double>& y, std::size_t lo, std::size_t hi) {
    double sum = 0.0;
    for (std::size_t k = lo; k <= hi; ++k) {
      if (a[k] == 0.0) continue;
      const std::size_t k2_lo = k >= lo + kMaxDk ? k - kMaxDk : lo;
      const std::size_t k2_hi = std::min(hi, k + kMaxDk);
      for (std::size_t k2 = k2_lo; k2 <= k2_hi; ++k2) {
        const std::size_t dk = k > k2 ? k - k2 : k2 - k;
        const double tracks = two_tracks ? 0.5 * (1.0 + root_gamma_[k] * root_gamma_[k2]) : 1.0;
        sum += a[k] * a[k2] * x[k] * y[k2] * tracks * pair_rho2[dk];
      }
    }
    return sum;
  };
  const auto linear_variance = [&](const std::vector<double>& a, const std::vector<double>& expected, std::size_t lo,
                                   std::size_t hi) { return bilinear_variance(a, expected, expected, lo, hi); };

  // The fit: E[P_k] = S m_k + N_k with N_k = sum_j c_j Q_jk, the noise spectrum a cosine polynomial of
  // degree J in the sample frequency (noise correlated over at most J neighbouring samples: the map's
  // interpolation; white, J = 0, for direct samples); c_0 is the noise variance per sample. c comes
  // from the noise band (with the map's statement as a prior on c_0), S from the road band with the
  // noise subtracted, iterated with weights 1/Var(P_k).
  const std::size_t k0 = model.k_first;
  const std::size_t k1 = model.k_last;
  const std::size_t k2 = model.k_noise_last;
  // The noise shapes in use: the model's, or its single mean shape when a combination would need a
  // negative weight (no noise spectrum is that; a steep road spectrum must not pass for noise).
  const std::vector<std::vector<double>>* basis = &model.q_basis;
  std::size_t J = basis->size();
  const std::vector<double>& P = r.psd_m3;
  double peak_psd = 0.0;
  for (std::size_t k = k0; k <= k2; ++k) peak_psd = std::max(peak_psd, P[k]);
  // Expectations are floored (an exact constant profile has none) so that every weight stays finite.
  const double floor_m3 = std::max(1e-30, 1e-12 * peak_psd);
  const bool stated = stated_count > 0 && 2 * stated_count >= segment_samples_total;
  const double stated_var = stated ? stated_sum_m2 / static_cast<double>(stated_count) : 0.0;
  const double stated_var_var =
      stated ? std::pow(options_.stated_noise_relative_sigma * std::max(stated_var, floor_m3 / (2.0 * ds_m_)), 2.0) : 0.0;
  // The noise band must hold several bins per coefficient.
  const bool noise_band = k2 >= k1 + 8;
  const auto track_factor = [&](std::size_t k) { return two_tracks ? 0.5 * (1.0 + gamma_[k]) : 1.0; };
  std::vector<double> expected(bins, 0.0);
  noise_psd_.assign(bins, 0.0);
  weights_.assign(bins, 0.0);
  noise_functional_.assign(bins, 0.0);

  // At most two shapes: fixed capacity, no allocation.
  using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 2, 1>;
  using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 2, 2>;
  Eigen::Index size = static_cast<Eigen::Index>(J);
  Vector c = Vector::Zero(size);
  Matrix normal_inverse = Matrix::Zero(size, size);
  // Fits c on the noise band with the road's leakage (S m_k) removed; with_prior adds the statement.
  const auto fit_noise = [&](double road_m3, const std::vector<double>& m, bool with_prior) {
    Matrix normal = Matrix::Zero(size, size);
    Vector rhs = Vector::Zero(size);
    Vector x(size);
    for (std::size_t k = k1 + 1; k <= k2; ++k) {
      expected[k] = std::max(floor_m3, road_m3 * m[k] + noise_psd_[k]);
      const double w = 1.0 / (expected[k] * expected[k] * pair_rho2[0] * track_factor(k));
      for (std::size_t j = 0; j < J; ++j) x(static_cast<Eigen::Index>(j)) = (*basis)[j][k];
      normal.noalias() += w * x * x.transpose();
      rhs.noalias() += w * (P[k] - road_m3 * m[k]) * x;
    }
    if (with_prior) {
      // Every shape has unit variance per sample: the statement is on the sum of the coefficients.
      normal.array() += 1.0 / stated_var_var;
      rhs.array() += stated_var / stated_var_var;
    }
    normal_inverse = normal.ldlt().solve(Matrix::Identity(size, size));
    Vector fitted = normal_inverse * rhs;
    if (!(normal_inverse.allFinite() && fitted.allFinite())) {
      // No noise resolved (an exact profile: the noise band holds nothing to fit).
      fitted.setZero();
      normal_inverse.setZero();
    }
    // A negative estimate is kept: clamping it at 0 would bias the noise up and the road down on exact
    // profiles; subtracting it as it is keeps S unbiased (and errs towards the rougher road).
    return fitted;
  };
  const auto set_noise_psd = [&]() {
    for (std::size_t k = k0; k <= k2; ++k) {
      double value = 0.0;
      for (std::size_t j = 0; j < J; ++j) value += c(static_cast<Eigen::Index>(j)) * (*basis)[j][k];
      noise_psd_[k] = value;
    }
  };
  // Variance of the noise term the road fit (weights in weights_) subtracts: through the noise band's
  // data and the statement.
  double noise_part_var = 0.0;
  const auto noise_part_variance = [&](bool with_prior) {
    Vector u = Vector::Zero(size);
    for (std::size_t k = k0; k <= k1; ++k) {
      for (std::size_t j = 0; j < J; ++j) u(static_cast<Eigen::Index>(j)) += weights_[k] * (*basis)[j][k];
    }
    const Vector g = normal_inverse * u;  // d(share)/d(rhs)
    Vector x(size);
    for (std::size_t k = k1 + 1; k <= k2; ++k) {
      const double w = 1.0 / (expected[k] * expected[k] * pair_rho2[0] * track_factor(k));
      for (std::size_t j = 0; j < J; ++j) x(static_cast<Eigen::Index>(j)) = (*basis)[j][k];
      noise_functional_[k] = w * g.dot(x);
    }
    double variance = linear_variance(noise_functional_, expected, k1 + 1, k2);
    if (with_prior) variance += std::pow(g.sum() / stated_var_var, 2.0) * stated_var_var;
    return variance;
  };
  // Fits the amplitude of shape m over the road band with the noise subtracted; weights_ keeps the
  // linear weights of the result.
  const auto fit_road = [&](const std::vector<double>& m, double weight_amplitude_m3) {
    double sum_wgg = 0.0;
    for (std::size_t k = k0; k <= k1; ++k) {
      expected[k] = std::max(floor_m3, weight_amplitude_m3 * m[k] + noise_psd_[k]);
      const double w = 1.0 / (expected[k] * expected[k] * track_factor(k));
      weights_[k] = w * m[k];
      sum_wgg += w * m[k] * m[k];
    }
    double value = 0.0;
    for (std::size_t k = k0; k <= k1; ++k) {
      weights_[k] /= sum_wgg;
      value += weights_[k] * (P[k] - noise_psd_[k]);
    }
    return value;
  };
  // The variance of the road fit (weights in weights_) if the true amplitude were S is quadratic in S:
  // variance_s2 S^2 + variance_s1 S + variance_s0 (the expectations are S m_k + N_k).
  double variance_s2 = 0.0, variance_s1 = 0.0, variance_s0 = 0.0;
  const auto road_variance_coefficients = [&](const std::vector<double>& m) {
    variance_s2 = bilinear_variance(weights_, m, m, k0, k1);
    variance_s1 = 2.0 * bilinear_variance(weights_, m, noise_psd_, k0, k1);
    variance_s0 = bilinear_variance(weights_, noise_psd_, noise_psd_, k0, k1) + noise_part_var;
  };
  double profile_var = 0.0;
  const auto use_basis = [&](const std::vector<std::vector<double>>* shapes) {
    basis = shapes;
    J = shapes->size();
    size = static_cast<Eigen::Index>(J);
    c = Vector::Zero(size);
    normal_inverse = Matrix::Zero(size, size);
  };
  const auto solve = [&](const std::vector<double>& m, double* amplitude_m3, double* amplitude_var) {
    double a = 0.0;
    for (std::size_t k = k0; k <= k1; ++k) a += P[k] / m[k];
    a /= static_cast<double>(k1 - k0 + 1);
    use_basis(&model.q_basis);
    if (!noise_band) use_basis(&model.q_single);
    if (stated) c.setConstant(stated_var / static_cast<double>(J));
    std::fill(noise_psd_.begin(), noise_psd_.end(), 0.0);
    for (int iteration = 0; iteration < 6; ++iteration) {
      if (noise_band) {
        c = fit_noise(std::max(a, 0.0), m, stated);
        if (J > 1 && (c.array() < 0.0).any()) {
          use_basis(&model.q_single);
          c = fit_noise(std::max(a, 0.0), m, stated);
        }
      }
      set_noise_psd();
      const double weight_amplitude = std::max(a, 1e-6 * noise_psd_[k1] / std::max(m[k1], 1e-300));
      a = fit_road(m, weight_amplitude);
    }
    noise_part_var = noise_band ? noise_part_variance(stated) : 0.0;
    if (!noise_band && stated) {
      // Only the statement: its uncertainty enters through the white shape it is subtracted with.
      double share = 0.0;
      for (std::size_t k = k0; k <= k1; ++k) share += weights_[k] * model.q_single[0][k];
      noise_part_var = share * share * stated_var_var;
    }
    for (std::size_t k = k0; k <= k1; ++k) expected[k] = std::max(floor_m3, a * m[k] + noise_psd_[k]);
    *amplitude_var = linear_variance(weights_, expected, k0, k1) + noise_part_var;
    *amplitude_m3 = a;
  };
  // The 95% interval by test inversion: the bounds are the amplitudes at which the estimate would lie
  // 1.96 of its standard deviations (under that amplitude) away. When the lower bound reaches 0 the
  // road is not resolved above the noise: the answer is the upper bound.
  constexpr double kZ95 = 1.959963984540054;
  constexpr int kBisections = 30;  // the bracket to 1e-9 of its width
  struct Bounded {
    double value = 0.0, low = 0.0, high = 0.0;
    bool limited = false;
  };
  const auto bound = [&](const std::vector<double>& m, double estimate_m3) {
    Bounded b;
    road_variance_coefficients(m);
    const auto sd_at = [&](double amplitude) {
      return std::sqrt(std::max(0.0, (variance_s2 * amplitude + variance_s1) * amplitude + variance_s0));
    };
    const double positive = std::max(estimate_m3, 0.0);
    // Upper: S - z sd(S) = estimate, S in [positive, ...): grow the bracket, then bisect.
    double lo = positive;
    double hi = positive + kZ95 * sd_at(positive) + 1e-300;
    for (int i = 0; i < 60 && hi - kZ95 * sd_at(hi) < estimate_m3; ++i) hi = 2.0 * hi + 1e-300;
    for (int i = 0; i < kBisections; ++i) {
      const double mid = 0.5 * (lo + hi);
      (mid - kZ95 * sd_at(mid) < estimate_m3 ? lo : hi) = mid;
    }
    b.high = hi;
    // Lower: S + z sd(S) = estimate, S in [0, positive].
    if (positive <= 0.0 || kZ95 * sd_at(0.0) >= estimate_m3) {
      b.limited = true;
      b.low = 0.0;
      b.value = b.high;
      return b;
    }
    lo = 0.0;
    hi = positive;
    for (int i = 0; i < kBisections; ++i) {
      const double mid = 0.5 * (lo + hi);
      (mid + kZ95 * sd_at(mid) < estimate_m3 ? lo : hi) = mid;
    }
    b.low = lo;
    b.value = estimate_m3;
    return b;
  };
  double s_m3 = 0.0, s_var = 0.0;
  solve(model.m_paper, &s_m3, &s_var);
  const Bounded s_bounds = bound(model.m_paper, s_m3);
  const double noise_var = c.sum();
  for (std::size_t k = k0; k <= k2; ++k) r.noise_psd_m3[k] = noise_psd_[k];
  if (noise_band && stated) {
    // The profile's own estimate, reported beside the combined one.
    profile_var = fit_noise(std::max(s_m3, 0.0), model.m_paper, false).sum();
  } else if (noise_band) {
    profile_var = noise_var;
  }
  double gd_m3 = 0.0, gd_var = 0.0;
  solve(model.m_iso, &gd_m3, &gd_var);
  const Bounded gd_bounds = bound(model.m_iso, gd_m3);

  r.noise_sigma_m = std::sqrt(std::max(noise_var, 0.0));
  r.stated_noise_sigma_m = std::sqrt(stated_var);
  r.profile_noise_sigma_m = noise_band ? std::sqrt(std::max(profile_var, 0.0)) : 0.0;
  r.noise_source = stated ? NoiseSource::kStated : (noise_band ? NoiseSource::kProfile : NoiseSource::kNone);

  r.noise_limited = s_bounds.limited || gd_bounds.limited;
  r.degrees_of_freedom = s_var > 0.0 ? 2.0 * s_m3 * s_m3 / s_var : std::numeric_limits<double>::infinity();
  r.independent_averages = 0.5 * r.degrees_of_freedom;
  r.s0_micro_m3 = s_bounds.value / kMicroCubicMetre_m3;
  r.s0_ci95_low_micro_m3 = s_bounds.low / kMicroCubicMetre_m3;
  r.s0_ci95_high_micro_m3 = s_bounds.high / kMicroCubicMetre_m3;
  r.level = ClassifyPaperS0(r.s0_micro_m3);
  r.iso8608_gd_n0_micro_m3 = gd_bounds.value / kMicroCubicMetre_m3;
  r.iso8608_gd_n0_ci95_low_micro_m3 = gd_bounds.low / kMicroCubicMetre_m3;
  r.iso8608_gd_n0_ci95_high_micro_m3 = gd_bounds.high / kMicroCubicMetre_m3;
  r.iso8608_class = ClassifyIso8608(r.iso8608_gd_n0_micro_m3);
  r.segments = static_cast<int>(segments);
  r.fit_bins = static_cast<int>(k1 - k0 + 1);
  r.fit_min_cpm = r.frequency_cpm[k0];
  r.fit_max_cpm = r.frequency_cpm[k1];
  r.noise_band_max_cpm = r.frequency_cpm[k2];

  double low_sum = 0.0;
  double high_sum = 0.0;
  int low_count = 0;
  int high_count = 0;
  for (std::size_t k = k0; k <= k1; ++k) {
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
