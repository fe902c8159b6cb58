#include "terrain_speed_arbiter/core/roughness/road_generator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "fft.h"
#include "terrain_speed_arbiter/core/common/check.h"

namespace tsa {

double UniformOpen01(std::mt19937_64& engine) {
  // (k + 0.5) / 2^53 for the top 53 bits k: exactly representable, strictly inside (0, 1).
  const std::uint64_t bits = engine() >> 11;
  return (static_cast<double>(bits) + 0.5) * (1.0 / 9007199254740992.0);
}

double NormalSampler::Next() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  for (;;) {
    const double u = 2.0 * UniformOpen01(engine_) - 1.0;
    const double v = 2.0 * UniformOpen01(engine_) - 1.0;
    const double r2 = u * u + v * v;
    if (r2 >= 1.0 || r2 == 0.0) continue;
    const double factor = std::sqrt(-2.0 * std::log(r2) / r2);
    spare_ = v * factor;
    has_spare_ = true;
    return u * factor;
  }
}

RoadPsdModel RoadPsdModel::Paper(double s0_micro_m3) {
  RoadPsdModel model;
  model.kind = Kind::kPaper;
  model.s0_micro_m3 = s0_micro_m3;
  return model;
}

RoadPsdModel RoadPsdModel::PaperClassAverage(char road_class) { return Paper(PaperClass(road_class).average_micro_m3); }

RoadPsdModel RoadPsdModel::Iso8608(double gd_n0_micro_m3, double waviness) {
  RoadPsdModel model;
  model.kind = Kind::kIso8608;
  model.gd_n0_micro_m3 = gd_n0_micro_m3;
  model.waviness = waviness;
  return model;
}

RoadPsdModel RoadPsdModel::Tabulated(std::vector<double> n_cpm, std::vector<double> psd_m3) {
  RoadPsdModel model;
  model.kind = Kind::kTabulated;
  model.table_n_cpm = std::move(n_cpm);
  model.table_psd_m3 = std::move(psd_m3);
  return model;
}

bool RoadPsdModel::IsValid(std::string* why) const {
  switch (kind) {
    case Kind::kPaper:
      if (!(std::isfinite(s0_micro_m3) && s0_micro_m3 >= 0.0)) {
        return Invalid(why, "s0_micro_m3: expected a finite value >= 0 [1e-6 m^3], got " + DescribeValue(s0_micro_m3));
      }
      return true;
    case Kind::kIso8608:
      if (!(std::isfinite(gd_n0_micro_m3) && gd_n0_micro_m3 >= 0.0)) {
        return Invalid(why, "gd_n0_micro_m3: expected a finite value >= 0 [1e-6 m^3], got " +
                                DescribeValue(gd_n0_micro_m3));
      }
      if (!(std::isfinite(waviness) && waviness > 0.0 && waviness < 10.0)) {
        return Invalid(why, "waviness: expected a value in (0, 10), got " + DescribeValue(waviness));
      }
      return true;
    case Kind::kTabulated:
      if (table_n_cpm.size() < 2 || table_n_cpm.size() != table_psd_m3.size()) {
        return Invalid(why, "table: expected at least two (frequency, PSD) pairs of equal count, got " +
                                std::to_string(table_n_cpm.size()) + " frequencies and " +
                                std::to_string(table_psd_m3.size()) + " values");
      }
      for (std::size_t i = 0; i < table_n_cpm.size(); ++i) {
        if (!(std::isfinite(table_n_cpm[i]) && table_n_cpm[i] > 0.0) || (i > 0 && table_n_cpm[i] <= table_n_cpm[i - 1])) {
          return Invalid(why, "table_n_cpm: expected finite frequencies > 0, strictly increasing; entry " +
                                  std::to_string(i) + " is " + DescribeValue(table_n_cpm[i]));
        }
        if (!(std::isfinite(table_psd_m3[i]) && table_psd_m3[i] > 0.0)) {
          return Invalid(why, "table_psd_m3: expected finite values > 0; entry " + std::to_string(i) + " is " +
                                  DescribeValue(table_psd_m3[i]));
        }
      }
      return true;
  }
  return Invalid(why, "kind: unknown");
}

double RoadPsdModel::Evaluate(double n_cpm) const {
  RequirePositive(n_cpm, "RoadPsdModel::Evaluate n_cpm");
  switch (kind) {
    case Kind::kPaper:
      return s0_micro_m3 * kMicroCubicMetre_m3 * PaperPsdShape(n_cpm);
    case Kind::kIso8608:
      return gd_n0_micro_m3 * kMicroCubicMetre_m3 * Iso8608PsdShape(n_cpm, waviness);
    case Kind::kTabulated: {
      if (n_cpm < table_n_cpm.front() || n_cpm > table_n_cpm.back()) return 0.0;
      const auto upper = std::upper_bound(table_n_cpm.begin(), table_n_cpm.end(), n_cpm);
      const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(upper - table_n_cpm.begin()),
                                                  table_n_cpm.size() - 1);
      const std::size_t j = i - 1;
      const double t = std::log(n_cpm / table_n_cpm[j]) / std::log(table_n_cpm[i] / table_n_cpm[j]);
      return std::exp((1.0 - t) * std::log(table_psd_m3[j]) + t * std::log(table_psd_m3[i]));
    }
  }
  return 0.0;
}

double TrackCoherency(CoherenceModel model, double n_cpm, double track_width_m, double ammon_omega_p_radpm,
                      double ammon_p, double ammon_a, double ammon_w) {
  switch (model) {
    case CoherenceModel::kAmmon: {
      const double omega_radpm = 2.0 * kPi * n_cpm;
      return std::pow(1.0 + std::pow(omega_radpm * std::pow(track_width_m, ammon_a) / ammon_omega_p_radpm, ammon_w),
                      -ammon_p);
    }
    case CoherenceModel::kIsotropic: {
      const double x = 2.0 * kPi * n_cpm * track_width_m;
      if (x <= 0.0) return 1.0;
      if (x > 600.0) return 0.0;  // x K1(x) ~ sqrt(pi x / 2) e^-x: zero in double precision
      return std::clamp(x * std::cyl_bessel_k(1.0, x), 0.0, 1.0);
    }
    case CoherenceModel::kIndependent:
      return 0.0;
    case CoherenceModel::kIdentical:
      return 1.0;
  }
  return 0.0;
}

bool RoadGeneratorOptions::IsValid(std::string* why) const {
  if (!(std::isfinite(length_m) && length_m > 0.0)) {
    return Invalid(why, "length_m: expected a finite value > 0 [m], got " + DescribeValue(length_m));
  }
  if (!(std::isfinite(ds_m) && ds_m > 0.0)) {
    return Invalid(why, "ds_m: expected a finite value > 0 [m], got " + DescribeValue(ds_m));
  }
  if (length_m / ds_m > 1e7) {
    return Invalid(why, "length_m / ds_m: expected at most 1e7 samples, got " + DescribeValue(length_m / ds_m));
  }
  if (!std::isfinite(s_start_m)) return Invalid(why, "s_start_m: expected a finite value [m], got " + DescribeValue(s_start_m));
  if (!(std::isfinite(min_frequency_cpm) && min_frequency_cpm > 0.0)) {
    return Invalid(why, "min_frequency_cpm: expected a finite value > 0 [cycle/m], got " +
                            DescribeValue(min_frequency_cpm));
  }
  if (!(std::isfinite(max_frequency_cpm) && max_frequency_cpm >= 0.0)) {
    return Invalid(why, "max_frequency_cpm: expected a finite value >= 0 [cycle/m] (0 = Nyquist), got " +
                            DescribeValue(max_frequency_cpm));
  }
  if (max_frequency_cpm > 0.0 && max_frequency_cpm <= min_frequency_cpm) {
    return Invalid(why, "max_frequency_cpm: expected 0 or a value above min_frequency_cpm " +
                            DescribeValue(min_frequency_cpm) + ", got " + DescribeValue(max_frequency_cpm));
  }
  if (1.0 / (min_frequency_cpm * ds_m) > 1e7) {
    return Invalid(why, "min_frequency_cpm: expected 1 / (min_frequency_cpm ds_m) <= 1e7 samples, got " +
                            DescribeValue(1.0 / (min_frequency_cpm * ds_m)));
  }
  if (!(std::isfinite(track_width_m) && track_width_m > 0.0)) {
    return Invalid(why, "track_width_m: expected a finite value > 0 [m], got " + DescribeValue(track_width_m));
  }
  if (!(std::isfinite(ammon_omega_p_radpm) && ammon_omega_p_radpm > 0.0)) {
    return Invalid(why, "ammon_omega_p_radpm: expected a finite value > 0 [rad/m], got " +
                            DescribeValue(ammon_omega_p_radpm));
  }
  if (!(std::isfinite(ammon_p) && ammon_p >= 0.0)) {
    return Invalid(why, "ammon_p: expected a finite value >= 0, got " + DescribeValue(ammon_p));
  }
  if (!(std::isfinite(ammon_a) && ammon_a >= 0.0)) {
    return Invalid(why, "ammon_a: expected a finite value >= 0, got " + DescribeValue(ammon_a));
  }
  if (!(std::isfinite(ammon_w) && ammon_w > 0.0)) {
    return Invalid(why, "ammon_w: expected a finite value > 0, got " + DescribeValue(ammon_w));
  }
  return true;
}

RoadGenerator::RoadGenerator(const RoadPsdModel& model, const RoadGeneratorOptions& options) : options_(options) {
  RequireValid(model, "RoadPsdModel");
  RequireValid(options, "RoadGeneratorOptions");
  samples_ = static_cast<std::size_t>(std::floor(options.length_m / options.ds_m + 1e-9)) + 1;
  const std::size_t longest =
      static_cast<std::size_t>(std::ceil(1.0 / (options.min_frequency_cpm * options.ds_m) - 1e-9));
  fft_size_ = internal::NextPowerOfTwo(std::max<std::size_t>({samples_, longest, 16}));
  const double df_cpm = 1.0 / (static_cast<double>(fft_size_) * options.ds_m);
  const double top_cpm = options.max_frequency_cpm > 0.0 ? options.max_frequency_cpm : 0.5 / options.ds_m;
  const std::size_t bins = fft_size_ / 2;  // k = 0 .. N/2 - 1 (no DC content: k = 0 stays 0)
  sigma_m_.assign(bins, 0.0);
  rho_.assign(bins, 0.0);
  rho_perp_.assign(bins, 0.0);
  for (std::size_t k = 1; k < bins; ++k) {
    const double f_cpm = static_cast<double>(k) * df_cpm;
    if (f_cpm < options.min_frequency_cpm * (1.0 - 1e-9) || f_cpm > top_cpm * (1.0 + 1e-9)) continue;
    sigma_m_[k] = std::sqrt(model.Evaluate(f_cpm) * df_cpm);
    rho_[k] = std::clamp(TrackCoherency(options.coherence, f_cpm, options.track_width_m, options.ammon_omega_p_radpm,
                                        options.ammon_p, options.ammon_a, options.ammon_w),
                         0.0, 1.0);
    rho_perp_[k] = std::sqrt(std::max(0.0, 1.0 - rho_[k] * rho_[k]));
  }
  fft_ = std::make_shared<const internal::Fft>(fft_size_);
  buffer_.assign(fft_size_, {0.0, 0.0});
}

TrackProfiles RoadGenerator::Generate(std::uint64_t seed) {
  TrackProfiles out;
  Generate(seed, &out);
  return out;
}

void RoadGenerator::Generate(std::uint64_t seed, TrackProfiles* out) {
  Require(out != nullptr, "RoadGenerator::Generate out", "a non-null pointer", "nullptr");
  NormalSampler normal(seed);
  // z(s_j) = sum_k a_k cos(2 pi k j / N) + b_k sin(2 pi k j / N) with a_k, b_k ~ N(0, G df):
  // the Hermitian spectrum X_k = (a_k - i b_k) / 2, X_(N-k) = conj(X_k). Left goes in the real part
  // and right in the imaginary part of one inverse transform: W = X_left + i X_right.
  const std::size_t n = fft_size_;
  std::fill(buffer_.begin(), buffer_.end(), std::complex<double>(0.0, 0.0));
  for (std::size_t k = 1; k < n / 2; ++k) {
    // Always four draws per bin, so a bin's numbers do not depend on which bins are empty.
    const double u1 = normal.Next();
    const double u2 = normal.Next();
    const double v1 = normal.Next();
    const double v2 = normal.Next();
    const double sigma = sigma_m_[k];
    if (sigma == 0.0) continue;
    const double al = sigma * u1;
    const double bl = sigma * u2;
    const double ar = sigma * (rho_[k] * u1 + rho_perp_[k] * v1);
    const double br = sigma * (rho_[k] * u2 + rho_perp_[k] * v2);
    // X_left = (al - i bl)/2, X_right = (ar - i br)/2.
    // W_k = X_left + i X_right; W_(N-k) = conj(X_left) + i conj(X_right).
    buffer_[k] = {0.5 * (al + br), 0.5 * (ar - bl)};
    buffer_[n - k] = {0.5 * (al - br), 0.5 * (ar + bl)};
  }
  fft_->Transform(buffer_.data(), true);
  out->s_start_m = options_.s_start_m;
  out->ds_m = options_.ds_m;
  out->single_track = false;
  out->z_left_m.resize(samples_);
  out->z_right_m.resize(samples_);
  for (std::size_t j = 0; j < samples_; ++j) {
    out->z_left_m[j] = buffer_[j].real();
    out->z_right_m[j] = buffer_[j].imag();
  }
}

TrackProfiles GenerateRandomRoad(const RoadPsdModel& model, const RoadGeneratorOptions& options, std::uint64_t seed) {
  RoadGenerator generator(model, options);
  return generator.Generate(seed);
}

BumpShape ParseBumpShape(const std::string& name) {
  if (name == "cosine") return BumpShape::kCosine;
  if (name == "halfround") return BumpShape::kHalfRound;
  if (name == "step") return BumpShape::kStep;
  if (name == "ramp") return BumpShape::kRamp;
  throw std::invalid_argument("bump shape: expected cosine, halfround, step or ramp, got '" + name + "'");
}

BumpTracks ParseBumpTracks(const std::string& name) {
  if (name == "both") return BumpTracks::kBoth;
  if (name == "left") return BumpTracks::kLeft;
  if (name == "right") return BumpTracks::kRight;
  throw std::invalid_argument("bump tracks: expected both, left or right, got '" + name + "'");
}

bool BumpRoadOptions::IsValid(std::string* why) const {
  if (!(std::isfinite(height_m) && height_m > 0.0)) {
    return Invalid(why, "height_m: expected a finite value > 0 [m], got " + DescribeValue(height_m));
  }
  if (!(std::isfinite(length_m) && length_m > 0.0)) {
    return Invalid(why, "length_m: expected a finite value > 0 [m], got " + DescribeValue(length_m));
  }
  if (!(std::isfinite(run_in_m) && run_in_m >= 0.0)) {
    return Invalid(why, "run_in_m: expected a finite value >= 0 [m], got " + DescribeValue(run_in_m));
  }
  if (!(std::isfinite(run_out_m) && run_out_m >= 0.0)) {
    return Invalid(why, "run_out_m: expected a finite value >= 0 [m], got " + DescribeValue(run_out_m));
  }
  if (!(std::isfinite(ds_m) && ds_m > 0.0)) {
    return Invalid(why, "ds_m: expected a finite value > 0 [m], got " + DescribeValue(ds_m));
  }
  if ((run_in_m + length_m + run_out_m) / ds_m > 1e7) {
    return Invalid(why, "total length / ds_m: expected at most 1e7 samples, got " +
                            DescribeValue((run_in_m + length_m + run_out_m) / ds_m));
  }
  return true;
}

TrackProfiles GenerateBumpRoad(const BumpRoadOptions& options) {
  RequireValid(options, "BumpRoadOptions");
  const double total_m = options.run_in_m + options.length_m + options.run_out_m;
  const std::size_t samples = static_cast<std::size_t>(std::floor(total_m / options.ds_m + 1e-9)) + 1;
  TrackProfiles profiles;
  profiles.ds_m = options.ds_m;
  profiles.z_left_m.assign(samples, 0.0);
  profiles.z_right_m.assign(samples, 0.0);
  const double h = options.height_m;
  const double l = options.length_m;
  for (std::size_t i = 0; i < samples; ++i) {
    const double x = static_cast<double>(i) * options.ds_m - options.run_in_m;
    double z = 0.0;
    switch (options.shape) {
      case BumpShape::kCosine:
        if (x >= 0.0 && x <= l) z = 0.5 * h * (1.0 - std::cos(2.0 * kPi * x / l));
        break;
      case BumpShape::kHalfRound:
        if (x >= 0.0 && x <= l) {
          const double u = 2.0 * x / l - 1.0;
          z = h * std::sqrt(std::max(0.0, 1.0 - u * u));
        }
        break;
      case BumpShape::kStep:
        if (x >= 0.0) z = h;
        break;
      case BumpShape::kRamp:
        if (x >= 0.0) z = x >= l ? h : h * x / l;
        break;
    }
    if (options.tracks != BumpTracks::kRight) profiles.z_left_m[i] = z;
    if (options.tracks != BumpTracks::kLeft) profiles.z_right_m[i] = z;
  }
  return profiles;
}

}  // namespace tsa
