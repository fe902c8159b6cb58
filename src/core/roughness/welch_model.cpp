#include "welch_model.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <string>

#include "terrain_speed_arbiter/core/common/check.h"
#include "terrain_speed_arbiter/core/common/units.h"

namespace tsa {
namespace internal {
namespace {

// Midpoint-rule points per Welch bin when integrating a model shape against a bin's response.
constexpr std::size_t kResponsePointsPerBin = 16;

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

double Sinc(double x) { return std::fabs(x) < 1e-8 ? 1.0 : std::sin(x) / x; }

// Autocorrelation, lags 0.. (normalised to lag 0), of independent unit cell errors linearly
// interpolated between cell centres h apart and sampled every ds, the first sample `phase` cells from
// a centre: averaged over the samples of a long run.
std::vector<double> InterpolatedNoiseCorrelation(double ds_m, double map_cell_m, double phase) {
  const double step = ds_m / map_cell_m;  // cells per sample
  const std::size_t lags = static_cast<std::size_t>(std::ceil(2.0 / step)) + 1;
  const std::size_t samples = 512;
  std::vector<double> r(lags, 0.0);
  const auto weight = [](double u, long cell) {  // weight of cell `cell` at position u [cells]
    const double d = std::fabs(u - static_cast<double>(cell));
    return d < 1.0 ? 1.0 - d : 0.0;
  };
  for (std::size_t i = 0; i < samples; ++i) {
    const double u = phase + static_cast<double>(i) * step;
    for (std::size_t lag = 0; lag < lags; ++lag) {
      const double v = u + static_cast<double>(lag) * step;
      const long first = static_cast<long>(std::floor(u));
      double sum = 0.0;
      for (long cell = first; cell <= first + 1; ++cell) sum += weight(u, cell) * weight(v, cell);
      r[lag] += sum;
    }
  }
  const double r0 = r[0];
  for (double& value : r) value /= r0;
  return r;
}

// Power of the road's height after linear interpolation between cell centres h apart (sinc^4).
double InterpolationTransfer(double f_cpm, double map_cell_m) {
  if (map_cell_m <= 0.0) return 1.0;
  const double s = Sinc(kPi * f_cpm * map_cell_m);
  return s * s * s * s;
}

}  // namespace

std::unique_ptr<WelchModel> BuildWelchModel(std::size_t n, double ds_m, double map_cell_m,
                                            const RoadPsdOptions& options) {
  auto model = std::make_unique<WelchModel>();
  WelchModel& w = *model;
  w.n = n;
  w.map_cell_m = map_cell_m;
  const double df_cpm = 1.0 / (static_cast<double>(n) * ds_m);
  const double nyquist_cpm = 0.5 / ds_m;
  const double top_cpm = std::min(options.max_frequency_cpm, 0.5 * nyquist_cpm);
  w.k_first = 2;
  w.k_last = static_cast<std::size_t>(std::floor(top_cpm / df_cpm + 1e-9));
  Require(w.k_last >= w.k_first, "RoadPsdOptions band",
          "max_frequency_cpm and half the Nyquist frequency at or above bin 2 (" + DescribeValue(2.0 * df_cpm) +
              " cycle/m for a " + DescribeValue(static_cast<double>(n) * ds_m) + " m segment)",
          top_cpm);
  const std::size_t noise_top =
      static_cast<std::size_t>(std::floor(options.noise_band_top_fraction * nyquist_cpm / df_cpm + 1e-9));
  w.k_noise_last = std::min(std::max(noise_top, w.k_last), n / 2 - 1);

  w.window.resize(n);
  w.window_power = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    w.window[i] = 0.5 * (1.0 - std::cos(2.0 * kPi * static_cast<double>(i) / static_cast<double>(n)));
    w.window_power += w.window[i] * w.window[i];
  }
  w.fft = std::make_shared<const Fft>(n);

  // Expected Welch value of each fitted bin: the shape integrated against the bin's response to a
  // random-phase sinusoid of frequency f after detrend and window.
  const std::size_t bins = n / 2 + 1;
  w.m_paper.assign(bins, 0.0);
  w.m_iso.assign(bins, 0.0);
  // The noise shapes as autocorrelations: one-sided PSD 2 ds (r_0 + 2 sum_j r_j cos(2 pi j f ds)).
  std::vector<std::vector<double>> correlations;
  if (map_cell_m < 0.25 * ds_m) {
    correlations.push_back({1.0});
  } else {
    correlations.push_back(InterpolatedNoiseCorrelation(ds_m, map_cell_m, 0.0));
    correlations.push_back(InterpolatedNoiseCorrelation(ds_m, map_cell_m, 0.25));
  }
  w.q_basis.assign(correlations.size(), std::vector<double>(bins, 0.0));
  const std::size_t points = (n / 2) * kResponsePointsPerBin;
  const double step_cpm = nyquist_cpm / static_cast<double>(points);
  std::vector<double> cos_part(n), sin_part(n), cos_detrended(n), sin_detrended(n);
  std::vector<std::complex<double>> buffer(n);
  for (std::size_t j = 0; j < points; ++j) {
    const double f_cpm = (static_cast<double>(j) + 0.5) * step_cpm;
    const double angle = 2.0 * kPi * f_cpm * ds_m;
    const std::complex<double> rotation(std::cos(angle), std::sin(angle));
    std::complex<double> phasor(1.0, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      if (i % 32 == 0) phasor = {std::cos(angle * static_cast<double>(i)), std::sin(angle * static_cast<double>(i))};
      cos_part[i] = phasor.real();
      sin_part[i] = phasor.imag();
      phasor = {phasor.real() * rotation.real() - phasor.imag() * rotation.imag(),
                phasor.real() * rotation.imag() + phasor.imag() * rotation.real()};
    }
    Detrend(cos_part.data(), n, cos_detrended.data());
    Detrend(sin_part.data(), n, sin_detrended.data());
    for (std::size_t i = 0; i < n; ++i) buffer[i] = {w.window[i] * cos_detrended[i], w.window[i] * sin_detrended[i]};
    w.fft->Transform(buffer.data(), false);
    const double transfer = InterpolationTransfer(f_cpm, map_cell_m) * step_cpm;
    const double paper = PaperPsdShape(f_cpm) * transfer;
    const double iso = Iso8608PsdShape(f_cpm) * transfer;

    for (std::size_t k = w.k_first; k <= w.k_noise_last; ++k) {
      const std::complex<double> zk = buffer[k];
      const std::complex<double> zm = std::conj(buffer[n - k]);
      const double response = 2.0 * ds_m * 0.25 * (std::norm(zk + zm) + std::norm(zk - zm)) / w.window_power;
      w.m_paper[k] += paper * response;
      w.m_iso[k] += iso * response;
      for (std::size_t b = 0; b < correlations.size(); ++b) {
        double shape = 0.0;
        for (std::size_t j = 0; j < correlations[b].size(); ++j) {
          shape += (j == 0 ? 1.0 : 2.0) * correlations[b][j] * std::cos(2.0 * kPi * static_cast<double>(j) * f_cpm * ds_m);
        }
        w.q_basis[b][k] += 2.0 * ds_m * shape * step_cpm * response;
      }
    }
  }

  w.q_single.assign(1, std::vector<double>(bins, 0.0));
  for (std::size_t k = 0; k < bins; ++k) {
    for (const auto& shape : w.q_basis) w.q_single[0][k] += shape[k] / static_cast<double>(w.q_basis.size());
  }

  // Correlation of periodogram terms of two segments `shift` samples apart, `dk` bins apart
  // (Gaussian, locally flat spectrum): |sum_i w_i w_(i+shift) e^(-2 pi i dk i / n)|^2 / (sum w^2)^2.
  w.rho2.assign(n * (WelchModel::kMaxDk + 1), 0.0);
  for (std::size_t shift = 0; shift < n; ++shift) {
    for (std::size_t dk = 0; dk <= WelchModel::kMaxDk; ++dk) {
      double re = 0.0;
      double im = 0.0;
      for (std::size_t i = 0; i + shift < n; ++i) {
        const double product = w.window[i] * w.window[i + shift];
        const double phase = -2.0 * kPi * static_cast<double>(dk * i) / static_cast<double>(n);
        re += product * std::cos(phase);
        im += product * std::sin(phase);
      }
      w.rho2[shift * (WelchModel::kMaxDk + 1) + dk] = (re * re + im * im) / (w.window_power * w.window_power);
    }
  }
  return model;
}

}  // namespace internal
}  // namespace tsa
