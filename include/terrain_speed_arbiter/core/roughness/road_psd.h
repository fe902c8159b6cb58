// Roughness of the previewed wheel tracks: Welch PSD, the paper's S(Omega0) with its class and
// sub-level, ISO 8608:2016 Gd(n0) beside it, a 95% confidence interval, and left/right coherence.
//
// Two conventions, named apart everywhere and never mixed (Cho et al. 2009, section 3.1; ISO 8608:2016; doc/roughness.md):
//  - paper: PSD(n) = S(Omega0) (n/Omega0)^-N1 for n <= Omega0, S(Omega0) (n/Omega0)^-N2 above,
//    n in cycle/m, Omega0 = 1/(2 pi) cycle/m, N1 = 2, N2 = 1.5; classes A-H of S(Omega0).
//  - ISO 8608:2016: Gd(n) = Gd(n0) (n/n0)^-w, n0 = 0.1 cycle/m, w = 2; classes A-H of Gd(n0).
// Both are one-sided PSDs of height in m^2 per cycle/m (m^3); reported in units of 1e-6 m^3
// (fields named *_micro_m3, see kMicroCubicMetre_m3).
#pragma once

#include <array>
#include <complex>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "terrain_speed_arbiter/core/common/status.h"
#include "terrain_speed_arbiter/core/common/units.h"
#include "terrain_speed_arbiter/core/terrain/track_profile.h"

namespace tsa {
namespace internal {
class Fft;
}  // namespace internal

/// Paper's reference spatial frequency Omega0 = 1/(2 pi) cycle/m.
constexpr double kPaperOmega0_cpm = 1.0 / (2.0 * kPi);
/// Paper's PSD exponent below Omega0.
constexpr double kPaperN1 = 2.0;
/// Paper's PSD exponent above Omega0.
constexpr double kPaperN2 = 1.5;
/// ISO 8608:2016 reference spatial frequency n0 [cycle/m].
constexpr double kIso8608N0_cpm = 0.1;
/// ISO 8608:2016 exponent (waviness) w used for its classes.
constexpr double kIso8608Waviness = 2.0;
/// Number of detail levels inside every class (the paper splits class F into six).
constexpr int kSubLevelsPerClass = 6;

/// The paper's two-slope PSD for S(Omega0) = 1: (n/Omega0)^-N1 for n <= Omega0, (n/Omega0)^-N2 above.
/// n_cpm > 0 [cycle/m].
double PaperPsdShape(double n_cpm);

/// ISO 8608:2016 single-slope PSD for Gd(n0) = 1: (n/n0)^-w, n_cpm > 0 [cycle/m].
double Iso8608PsdShape(double n_cpm, double waviness = kIso8608Waviness);

/// One roughness class of either convention: nominal bounds and average, in 1e-6 m^3.
/// Classes are a factor 4 wide. The open ends get nominal bounds a factor 4 away (paper A: [2, 8),
/// paper H: [32768, 131072); ISO A: [8, 32), ISO H: [131072, 524288)) so every class has the same
/// six log-spaced sub-levels; values outside the nominal bounds still classify as A or H.
struct RoughnessClassRange {
  char road_class = '\0';       ///< 'A'..'H'
  double lower_micro_m3 = 0.0;  ///< nominal lower bound (inclusive) [1e-6 m^3]
  double upper_micro_m3 = 0.0;  ///< nominal upper bound (exclusive) [1e-6 m^3]
  double average_micro_m3 = 0.0;  ///< geometric centre sqrt(lower * upper): the paper's "average" (A 4 ... G 16384)
};

/// A class and a detail level inside it.
struct RoughnessLevel {
  char road_class = '\0';  ///< 'A'..'H'; '\0' when not classified
  int sub_level = 0;       ///< 1 (smoothest) .. kSubLevelsPerClass; 0 when not classified
};

/// The paper's class of that letter ('A'..'H'); throws std::invalid_argument for any other.
RoughnessClassRange PaperClass(char road_class);

/// Paper class and sub-level of S(Omega0) [1e-6 m^3] (finite, >= 0; throws otherwise).
/// Class k covers [lower, 4 lower); sub-level i in 1..6 covers [lower 4^((i-1)/6), lower 4^(i/6)):
/// log-spaced, each a factor 4^(1/6) = 1.26 wide. Below 2 is A level 1, from 131072 up H level 6.
RoughnessLevel ClassifyPaperS0(double s0_micro_m3);

/// Bounds of the six sub-levels of a paper class, dim 7 ascending [1e-6 m^3]: level i spans
/// [bounds[i-1], bounds[i]). For F: 2048, 2580, 3251, 4096, 5161, 6502, 8192.
std::array<double, kSubLevelsPerClass + 1> PaperSubLevelBounds(char road_class);

/// Representative S(Omega0) [1e-6 m^3] of a sub-level (1..6): the geometric centre of its bounds,
/// lower 4^((i-0.5)/6). For F: 2299, 2896, 3649, 4598, 5793, 7298. Throws on a bad class or level.
/// This is the value the acceleration database generates its roads with.
double PaperSubLevelS0(char road_class, int sub_level);

/// The six representative values of a paper class, dim 6 ascending [1e-6 m^3].
std::array<double, kSubLevelsPerClass> PaperSubLevelValues(char road_class);

/// ISO 8608:2016 class of that letter: A [8, 32) (below 32 in the standard), each next class a
/// factor 4 higher. Throws std::invalid_argument for any other letter.
RoughnessClassRange Iso8608Class(char road_class);

/// ISO 8608:2016 class of Gd(n0) [1e-6 m^3] (finite, >= 0; throws otherwise).
char ClassifyIso8608(double gd_n0_micro_m3);

/// Quantile of the chi-square distribution: x with P(X <= x) = probability, X ~ chi2(dof).
/// probability in (0, 1), dof > 0 (need not be an integer). Throws std::invalid_argument otherwise.
double ChiSquareQuantile(double probability, double dof);

/// Settings of the Welch estimate and the fit.
struct RoadPsdOptions {
  /// Shortest Welch segment [m]; the number of samples is the power of two nearest to
  /// segment_length_m / ds (at least 16). Default 6.4 m = 128 samples at ds = 0.05 m.
  double segment_length_m = 6.4;
  /// Longest Welch segment [m], >= segment_length_m. The segment is doubled from segment_length_m while
  /// the usable data holds at least four of the doubled segments and it stays within this length:
  /// longer segments reach longer wavelengths, where a smooth road stands above the measurement noise.
  /// Default 25.6 m (a 30 m preview keeps 6.4 m segments; a 200 m profile uses 25.6 m).
  double max_segment_length_m = 51.2;
  /// Shortest segment where the known stretches do not hold two of segment_length_m [m], >= 0; 0, or no
  /// fewer samples than segment_length_m gives: none. A lidar's map keeps gaps (shadows behind crests, thinning far
  /// rings) and on rough road few stretches between them are 6.4 m long; shorter segments fit the same PSD
  /// shape over fewer low-frequency bins, and the estimate's degrees of freedom carry the cost.
  double gappy_segment_length_m = 3.2;
  /// Least overlap of successive segments, fraction of a segment in [0, 0.75]. Segments are spread
  /// evenly over each known stretch so that every sample is used; the actual overlaps enter the CI.
  double overlap_fraction = 0.5;
  /// Upper end of the road band [cycle/m], > 0. The band starts at bin 2 (1/(segment length)
  /// is mostly removed by the linear detrend) and is also capped at half the Nyquist frequency.
  double max_frequency_cpm = 2.0;
  /// Upper end of the noise band, as a fraction of the Nyquist frequency 1/(2 ds), in (0, 1]. The
  /// noise band runs from the road band's top to here; the road is weak there, so the measurement
  /// noise is estimated from it.
  double noise_band_top_fraction = 0.8;
  /// Relative standard deviation given to a noise variance the map states (a variance layer, the
  /// spread of a cloud's points) when it is combined with the profile's own estimate, > 0.
  double stated_noise_relative_sigma = 0.5;
  /// coherence_low averages the coherence over the fitted bins at or below this frequency [cycle/m].
  double coherence_low_max_cpm = 0.5;
  /// coherence_high averages the coherence over the fitted bins at or above this frequency [cycle/m].
  double coherence_high_min_cpm = 1.0;

  bool IsValid(std::string* why) const;
};

/// Where the measurement-noise level of an estimate came from.
enum class NoiseSource {
  kNone,     ///< no noise band and no stated noise: no noise removed
  kProfile,  ///< estimated from the profile's own spectrum (its high-frequency floor)
  kStated,   ///< the variances the map states (or the user gives), combined with the profile's estimate where it has one
};
/// "none", "profile", "stated".
const char* NoiseSourceName(NoiseSource source);

/// Result of one estimate. status.ok is false with the reason ("insufficient data: ...") when the
/// known stretches at least one segment long hold fewer samples than two segments (2 x 128 samples,
/// 12.8 m, at the defaults and ds = 0.05 m), nor those at least a gappy segment long two of those (2 x 64,
/// 6.4 m); every number is then left at its default.
struct RoadPsdEstimate {
  Status status;

  // Paper convention, measurement noise removed.
  double s0_micro_m3 = 0.0;           ///< S(Omega0) [1e-6 m^3]; the upper bound when noise_limited
  double s0_ci95_low_micro_m3 = 0.0;  ///< 95% confidence interval of S(Omega0), lower end [1e-6 m^3] (0 when noise_limited)
  double s0_ci95_high_micro_m3 = 0.0;  ///< upper end [1e-6 m^3]
  RoughnessLevel level;               ///< paper class 'A'..'H' and sub-level 1..6 of s0_micro_m3

  // ISO 8608:2016 convention (fitted with its own single-slope shape, not converted from s0).
  double iso8608_gd_n0_micro_m3 = 0.0;           ///< Gd(n0) at n0 = 0.1 cycle/m, w = 2 [1e-6 m^3]
  double iso8608_gd_n0_ci95_low_micro_m3 = 0.0;   ///< 95% interval, lower end [1e-6 m^3]
  double iso8608_gd_n0_ci95_high_micro_m3 = 0.0;  ///< upper end [1e-6 m^3]
  char iso8608_class = '\0';                      ///< ISO class 'A'..'H' of iso8608_gd_n0_micro_m3

  // Measurement noise.
  double noise_sigma_m = 0.0;  ///< standard deviation of a sample's height error the fit removed [m]
  NoiseSource noise_source = NoiseSource::kNone;  ///< where noise_sigma_m came from
  double stated_noise_sigma_m = 0.0;   ///< the map's stated noise (RMS over the used samples) [m]; 0 when none
  double profile_noise_sigma_m = 0.0;  ///< the noise band's own estimate [m]; 0 when there is no noise band
  /// True when the noise swamps the road (the 95% interval of S(Omega0) or Gd(n0) reaches 0): then
  /// s0_micro_m3 and Gd(n0) are their upper bounds, the intervals run from 0 to them and the classes
  /// are the bounds'.
  bool noise_limited = false;

  // Statistics of the estimate.
  double independent_averages = 0.0;  ///< K_eff = degrees_of_freedom / 2
  double degrees_of_freedom = 0.0;    ///< nu = 2 S^2 / Var(S): the chi-square equivalent of the estimate's spread
  int segments = 0;                   ///< Welch segments used (over all known stretches)
  int segment_samples = 0;            ///< samples per segment (a power of two)
  int fit_bins = 0;                   ///< number of frequency bins in the road band
  double fit_min_cpm = 0.0;           ///< lowest fitted frequency [cycle/m]
  double fit_max_cpm = 0.0;           ///< highest frequency of the road band [cycle/m]
  double noise_band_max_cpm = 0.0;    ///< highest frequency of the noise band [cycle/m]; fit_max_cpm when none
  bool two_tracks = false;            ///< false for a single-track profile (coherence not defined)

  // The profile.
  double length_m = 0.0;        ///< preview length (n - 1) ds [m]
  double used_length_m = 0.0;   ///< summed length of the known stretches that held a segment [m]
  double ds_m = 0.0;            ///< sample spacing [m]
  double valid_fraction = 0.0;  ///< fraction of samples known on both tracks, [0, 1]
  double mean_grade_rad = 0.0;  ///< grade removed by the detrend: least-squares slope of the centre line [rad]

  // Left/right coherence (magnitude squared, [0, 1]; NaN for a single track). Estimated from the
  // segment averages, so with K segments it reads about 1/K too high where the tracks are independent.
  double coherence_low = 0.0;   ///< mean over fitted bins <= coherence_low_max_cpm
  double coherence_high = 0.0;  ///< mean over fitted bins >= coherence_high_min_cpm

  // Spectra, dim segment_samples / 2 + 1, bin k at k / (segment_samples ds) cycle/m.
  std::vector<double> frequency_cpm;  ///< [cycle/m]
  std::vector<double> psd_m3;         ///< one-sided Welch PSD as measured (noise included), mean of the two tracks [m^2/(cycle/m)]
  std::vector<double> noise_psd_m3;   ///< the fitted noise part of psd_m3 [m^2/(cycle/m)]
  std::vector<double> coherence;      ///< magnitude-squared coherence per bin (NaN for one track)
};

/// Upper bound of S(Omega0) at one-sided probability `probability` in (0, 1): the estimate's spread as a
/// chi-square of degrees_of_freedom nu, S_up = nu S / chi2_nu(1 - probability) [1e-6 m^3]. With noise_limited
/// s0_micro_m3 is itself the upper end of the 95 % interval (one-sided 0.975): the bound is s0 up to 0.975,
/// s0 chi2_nu(0.025) / chi2_nu(1 - probability) above. An infinite nu gives S. Throws
/// std::invalid_argument for a probability outside (0, 1) or an estimate without status.ok.
double RoughnessUpperBound(const RoadPsdEstimate& estimate, double probability);

namespace internal {
struct WelchModel;
}  // namespace internal

/// The Welch estimator for one sample spacing. Built once; the responses of each segment length and
/// map cell size are computed on first use and kept, so repeated estimates allocate nothing once the
/// result's vectors have their size. Not thread-safe: one estimator per thread.
///
/// Method (doc/roughness.md): the known samples (both tracks finite) are split into stretches; each
/// stretch holds segments, each linearly detrended, multiplied by a periodic Hann window and
/// transformed; periodograms (one-sided, m^2 per cycle/m) and the cross spectrum are averaged over
/// segments. The expected Welch value of bin k is modelled as S m_k + N_k: m_k the paper's shape
/// integrated against the bin's exact response (window leakage and detrend included) after the map's
/// transfer function (linear interpolation between cells of map_cell_m: sinc^4), N_k the same for the
/// measurement noise: white for direct samples; for a map, interpolated cell errors, a non-negative
/// combination of the spectra of the two extreme offsets of the track to the cells (on the centres, a
/// quarter cell off) or their mean: measured spectrum = road spectrum times the map's
/// transfer function plus the noise spectrum, the additive-noise model of spectral estimation
/// (Bendat & Piersol, Random Data, 4th ed., Wiley 2010), with the averaging of Welch (1967, IEEE
/// Trans. Audio Electroacoust. 15(2), 70-73).
/// The noise coefficients are fitted on the noise band (above max_frequency_cpm), the map's stated
/// variance a prior on their sum (the variance per sample) when there is one; S is fitted on the road band by iterated weighted least squares with weights
/// 1/E[P_k]^2 (Whittle's approximation to the likelihood of averaged periodograms), the noise
/// term subtracted. Without noise this is the ratio of means mean_k(P_k / m_k). Var(S) comes from
/// the correlation of the terms (adjacent bins and overlapping segments through the window, left and
/// right tracks through their coherence) plus the uncertainty of N. The 95% interval inverts the test
/// S_hat = S +- 1.96 sd(S), with sd evaluated under each candidate S (it grows with S and with N); when
/// its lower end reaches 0 the noise swamps the road and the answer is the upper end.
class RoadPsdEstimator {
 public:
  /// Throws std::invalid_argument on invalid options, ds_m not finite and > 0, or a band that holds
  /// no bin at this ds (segment too short for max_frequency_cpm).
  RoadPsdEstimator(const RoadPsdOptions& options, double ds_m);
  ~RoadPsdEstimator();
  RoadPsdEstimator(const RoadPsdEstimator&) = delete;
  RoadPsdEstimator& operator=(const RoadPsdEstimator&) = delete;

  /// Estimates the roughness of `profiles` into `result` (every field overwritten).
  /// Throws std::invalid_argument when the profiles are inconsistent (TrackProfiles::Inconsistency)
  /// or their ds differs from this estimator's by more than 1e-6 relative. Unknown samples (NaN or
  /// infinite on either track) split the profile into stretches; too little known data gives a
  /// failed status "insufficient data: ...".
  void Estimate(const TrackProfiles& profiles, RoadPsdEstimate* result);

  double ds_m() const { return ds_m_; }
  /// Samples of the shortest segment (segment_length_m).
  int segment_samples() const { return static_cast<int>(n_min_); }

 private:
  const internal::WelchModel& Model(std::size_t n, double map_cell_m);

  RoadPsdOptions options_;
  double ds_m_ = 0.0;
  std::size_t n_min_ = 0;  // shortest segment
  std::size_t n_max_ = 0;  // longest segment
  std::size_t n_gappy_ = 0;  // segment where the stretches hold too few of n_min_ (0: none)
  std::vector<std::unique_ptr<internal::WelchModel>> models_;
  // Scratch, grown on first use.
  std::vector<std::complex<double>> buffer_;
  std::vector<double> power_left_, power_right_, cross_re_, cross_im_, weights_, gamma_, root_gamma_, noise_psd_,
      noise_functional_;
  std::vector<std::size_t> segment_start_, segment_piece_;
};

/// Convenience: builds a RoadPsdEstimator for the profiles' ds and runs it (the precomputation costs
/// about a millisecond; keep an estimator when estimating repeatedly). Throws like the two of them.
RoadPsdEstimate EstimateRoadPsd(const TrackProfiles& profiles, const RoadPsdOptions& options = {});

}  // namespace tsa
