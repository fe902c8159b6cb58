// Test and database roads: random left/right track pairs from a PSD, and single-obstacle roads.
//
// Random roads are Gaussian, made by spectral synthesis: every frequency k / (N ds) of an N-point
// grid (N a power of two covering the road and the longest wavelength asked for) gets a complex
// Fourier coefficient with independent normal real and imaginary parts of variance G(f) df (so the
// amplitude is Rayleigh, the phase uniform: a true Gaussian process, not fixed-amplitude harmonics),
// and one complex inverse FFT gives both tracks. The right track's coefficient is
// rho(f) * left + sqrt(1 - rho(f)^2) * independent, so each track has PSD G and the pair has
// coherency rho(f) (magnitude-squared coherence rho^2) from the chosen coherence model.
//
// Deterministic for a seed on every machine: std::mt19937_64 (its sequence is fixed by the C++
// standard) with this file's own uniform and normal transforms (std::normal_distribution differs
// between standard libraries). The transforms use only sqrt and log, so heights agree to rounding.
#pragma once

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "terrain_speed_arbiter/core/roughness/road_psd.h"
#include "terrain_speed_arbiter/core/terrain/track_profile.h"

namespace tsa {

/// Uniform double in (0, 1) from the top 53 bits of one draw (never 0 or 1).
double UniformOpen01(std::mt19937_64& engine);

/// Standard normal variates by Marsaglia's polar method (pairs; the second is kept for the next call).
class NormalSampler {
 public:
  explicit NormalSampler(std::uint64_t seed) : engine_(seed) {}
  double Next();
  std::mt19937_64& engine() { return engine_; }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

/// A one-sided height PSD G(n) [m^2/(cycle/m)] of spatial frequency n [cycle/m].
struct RoadPsdModel {
  enum class Kind { kPaper, kIso8608, kTabulated };
  Kind kind = Kind::kPaper;
  double s0_micro_m3 = 4096.0;   ///< kPaper: S(Omega0) [1e-6 m^3] (two slopes, N1 = 2, N2 = 1.5)
  double gd_n0_micro_m3 = 0.0;   ///< kIso8608: Gd(n0) at n0 = 0.1 cycle/m [1e-6 m^3]
  double waviness = kIso8608Waviness;  ///< kIso8608: exponent w (ISO classes use 2)
  std::vector<double> table_n_cpm;     ///< kTabulated: frequencies [cycle/m], > 0, increasing, dim >= 2
  std::vector<double> table_psd_m3;    ///< kTabulated: G at those frequencies [m^3], > 0, same dim;
                                       ///< log-log interpolation inside, 0 outside the table

  /// The paper's two-slope PSD of S(Omega0) [1e-6 m^3].
  static RoadPsdModel Paper(double s0_micro_m3);
  /// The paper's class average (A 4 ... G 16384, H 65536) [1e-6 m^3].
  static RoadPsdModel PaperClassAverage(char road_class);
  /// ISO 8608:2016 of Gd(n0) [1e-6 m^3] and exponent w.
  static RoadPsdModel Iso8608(double gd_n0_micro_m3, double waviness = kIso8608Waviness);
  /// Tabulated PSD.
  static RoadPsdModel Tabulated(std::vector<double> n_cpm, std::vector<double> psd_m3);

  /// G(n) [m^3] for n > 0 [cycle/m].
  double Evaluate(double n_cpm) const;
  bool IsValid(std::string* why) const;
};

/// Left/right coherency model rho(n) in [0, 1] (real: a statistically symmetric road has no phase
/// between its tracks).
enum class CoherenceModel {
  /// Ammon's parametric coherence, rho = [1 + (omega b^a / omega_p)^w]^-p with omega = 2 pi n [rad/m],
  /// b the track width [m] (D. Ammon, "Problems in road surface modelling", Vehicle System Dynamics
  /// 20 (sup1), 1992; the form Project Chrono's RandomSurfaceTerrain uses, with its per-class parameters).
  kAmmon,
  /// Isotropic surface of ISO slope w = 2 (Dodds & Robson, "The description of road surface roughness",
  /// J. Sound Vib. 31(2), 1973): rho = x K1(x), x = 2 pi n b, K1 the modified Bessel function.
  kIsotropic,
  kIndependent,  ///< rho = 0: the two tracks are independent
  kIdentical,    ///< rho = 1: both tracks the same profile
};

/// The coherency rho(n) of `model` for track width b [m] and Ammon's parameters.
double TrackCoherency(CoherenceModel model, double n_cpm, double track_width_m, double ammon_omega_p_radpm,
                      double ammon_p, double ammon_a, double ammon_w);

/// Settings of a random road pair.
struct RoadGeneratorOptions {
  double length_m = 100.0;          ///< road length [m], > 0; samples at 0, ds, ..., length
  double ds_m = 0.05;               ///< sample spacing [m], > 0
  double s_start_m = 0.0;           ///< arc length of the first sample [m]
  double min_frequency_cpm = 0.01;  ///< no content below this [cycle/m] (longest wavelength, 100 m), > 0
  double max_frequency_cpm = 0.0;   ///< no content above this [cycle/m]; 0 = up to Nyquist 1/(2 ds)
  double track_width_m = 1.6;       ///< lateral distance of the two tracks [m] (reference vehicle: 1.6)
  CoherenceModel coherence = CoherenceModel::kAmmon;
  /// Ammon parameters; defaults are Chrono's values for its roughest correlated class (ISO E):
  /// omega_p [rad/m] > 0, p >= 0, a >= 0, w > 0.
  double ammon_omega_p_radpm = 0.8;
  double ammon_p = 0.5;
  double ammon_a = 1.0;
  double ammon_w = 2.0;

  bool IsValid(std::string* why) const;
};

/// Generator for one PSD and one set of options: the amplitude and coherency of every frequency and
/// the FFT plan are computed once; Generate() costs the normal draws and one complex FFT.
/// Not thread-safe (its FFT buffer is scratch); copy it per thread.
class RoadGenerator {
 public:
  /// Throws std::invalid_argument on an invalid model or options.
  RoadGenerator(const RoadPsdModel& model, const RoadGeneratorOptions& options);

  /// A road pair for `seed`; the same seed gives the same road.
  TrackProfiles Generate(std::uint64_t seed);
  /// The same into `out` (reuses its storage).
  void Generate(std::uint64_t seed, TrackProfiles* out);

  /// Size of the synthesis grid (power of two, >= the number of samples).
  std::size_t fft_size() const { return fft_size_; }
  std::size_t samples() const { return samples_; }

 private:
  RoadGeneratorOptions options_;
  std::size_t samples_ = 0;
  std::size_t fft_size_ = 0;
  std::vector<double> sigma_m_;    // per frequency bin: sqrt(G df) [m]
  std::vector<double> rho_;        // per bin: coherency
  std::vector<double> rho_perp_;   // per bin: sqrt(1 - rho^2)
  std::shared_ptr<const internal::Fft> fft_;
  std::vector<std::complex<double>> buffer_;
};

/// Convenience: one road pair.
TrackProfiles GenerateRandomRoad(const RoadPsdModel& model, const RoadGeneratorOptions& options, std::uint64_t seed);

/// Obstacle shapes. Cosine and half-round bumps return to the ground after `length`; step and
/// ramp change the level: the road stays at `height` after them through the run-out.
enum class BumpShape {
  kCosine,     ///< z = h (1 - cos(2 pi x / L)) / 2 for x in [0, L]
  kHalfRound,  ///< half ellipse over the chord L: z = h sqrt(1 - (2 x / L - 1)^2) (a half-round for L = 2 h)
  kStep,       ///< z = h from x = 0 on (a vertical step at the obstacle start)
  kRamp,       ///< z = h x / L for x in [0, L], then h
};

/// Which tracks carry the obstacle.
enum class BumpTracks { kBoth, kLeft, kRight };

/// Parses "cosine", "halfround", "step", "ramp"; throws std::invalid_argument otherwise.
BumpShape ParseBumpShape(const std::string& name);
/// Parses "both", "left", "right"; throws std::invalid_argument otherwise.
BumpTracks ParseBumpTracks(const std::string& name);

/// Settings of a single-obstacle road: flat run-in, the obstacle, flat run-out.
struct BumpRoadOptions {
  BumpShape shape = BumpShape::kCosine;
  BumpTracks tracks = BumpTracks::kBoth;
  double height_m = 0.2;    ///< obstacle height [m], finite, > 0 (a pothole is not a shape here)
  double length_m = 0.5;    ///< obstacle length along the path [m], > 0 (for a step: the span held
                            ///< at height before the run-out)
  double run_in_m = 10.0;   ///< flat before the obstacle [m], >= 0
  double run_out_m = 10.0;  ///< after the obstacle [m], >= 0
  double ds_m = 0.05;       ///< sample spacing [m], > 0

  bool IsValid(std::string* why) const;
};

/// The obstacle road; the obstacle starts at s = run_in_m. Throws std::invalid_argument on invalid options.
TrackProfiles GenerateBumpRoad(const BumpRoadOptions& options);

}  // namespace tsa
