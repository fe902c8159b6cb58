// Discrete features of the previewed tracks that the random-road statistics do not capture: steps,
// bumps and potholes (decided by simulating the actual profile, not by the random-road database),
// the largest grade along the path and the largest cross slope.
//
// Definitions (all over a window of one wheel diameter D, per track, on the known stretches):
//  - bump:    white top-hat, z - opening(z) with a flat element of length D: the height above the
//             ground a wheel-sized window sees around it. A bump shorter than D reads its full height;
//             any monotone profile (grade, step, ramp) reads 0. The element may hang over the ends
//             of a known stretch, so an obstacle cut by an end reads as a level change there.
//  - pothole: black top-hat, closing(z) - z: depth below that ground.
//  - step:    a level change. At each sample a line is fitted to the D-long stretch behind it and
//             another to the D-long stretch ahead of it (each ending step_gap_m away from the sample)
//             and both are evaluated at the sample: the step is ahead minus behind. A uniform grade
//             reads 0, a vertical step its height. It counts only where both sides are lines (RMS
//             residual <= step_fit_tolerance x step), and candidates within D of a larger bump or
//             pothole are that obstacle's flanks: neither is listed.
//  - grade:   least-squares slope of the centre line (left + right) / 2 over slope_window_m centred
//             at each sample (the fit is the smoothing); max_grade_rad = largest |atan(slope)|.
//  - cross slope: atan(mean of (z_left - z_right) over the same window / track width).
//
// Against measurement noise of standard deviation sigma per sample (the roughness estimate's
// noise_sigma_m): bumps and potholes are read on the tracks smoothed over noise_smoothing_m (a tyre
// envelopes the ground over its contact patch); the line test of a step discounts only the part of its
// residual that is surely noise (rough ground under noise must not pass for a line), so under noise a
// level change counts as a step from about 8.5 sigma (17 cm at 20 mm, 8.5 cm at 10 mm); every detector
// value below min_feature_height_m plus the noise margin noise_margin_sigmas x sigma (x sqrt(cell / ds)
// for a map, whose neighbouring samples share a cell's error) cannot be told from noise: it is not
// listed and counts 0, also in the max_* figures. Without noise (sigma = 0) nothing changes.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "terrain_speed_arbiter/core/common/status.h"
#include "terrain_speed_arbiter/core/terrain/track_profile.h"

namespace tsa {

/// Settings of the feature detectors. Defaults are the reference vehicle's (config/vehicle_666.yaml).
struct RoadFeatureOptions {
  double wheel_diameter_m = 0.8;      ///< window of the step, bump and pothole detectors [m], > 0
  double track_width_m = 1.6;         ///< lateral distance of the two tracks [m], > 0
  double slope_window_m = 2.2;        ///< grade and cross-slope window [m] (front-to-rear axle distance), > 0
  double step_gap_m = 0.1;            ///< span left out on each side of a step candidate [m], >= 0
  /// A step counts only where both side fits are lines: their RMS residual at most this fraction of
  /// the step, > 0.
  double step_fit_tolerance = 0.1;
  double min_feature_height_m = 0.05;  ///< features of at least this height are listed [m], > 0
  /// With measurement noise: length of the moving average the bump and pothole detectors read [m], >= 0.
  double noise_smoothing_m = 0.15;
  /// With measurement noise: detector values below this many noise standard deviations are noise, > 0.
  double noise_margin_sigmas = 3.0;

  bool IsValid(std::string* why) const;
};

/// Kind of a discrete feature.
enum class RoadFeatureKind { kStepUp, kStepDown, kBump, kPothole };

/// "step_up", "step_down", "bump", "pothole".
const char* RoadFeatureKindName(RoadFeatureKind kind);

/// One listed feature: a local maximum of its detector, at least min_feature_height_m.
struct RoadFeature {
  RoadFeatureKind kind = RoadFeatureKind::kBump;
  int track = 0;          ///< 0 left, 1 right
  double s_m = 0.0;       ///< arc length of the detector's maximum [m]
  double height_m = 0.0;  ///< step height, bump height or pothole depth [m], > 0
};

/// Result of the feature extraction. status.ok is false ("insufficient data: ...") when no known
/// stretch (both tracks finite) is two wheel diameters long; the numbers then stay 0.
struct RoadFeatures {
  Status status;
  double max_step_m = 0.0;    ///< largest step, bump or pothole on either track [m] (what msg max_step_height reports)
  double max_step_s_m = 0.0;  ///< where [m]
  double max_level_step_m = 0.0;  ///< largest |step| alone [m]
  double max_bump_m = 0.0;        ///< largest bump alone [m]
  double max_pothole_m = 0.0;     ///< largest pothole depth alone [m]
  double max_grade_rad = 0.0;     ///< largest |grade| along the path [rad], >= 0
  double max_grade_s_m = 0.0;     ///< where [m]
  double max_cross_slope_rad = 0.0;  ///< largest |cross slope| [rad], >= 0 (0 for a single track)
  double max_cross_slope_s_m = 0.0;  ///< where [m]
  double noise_sigma_m = 0.0;   ///< measurement noise the detectors allowed for [m]
  double noise_margin_m = 0.0;  ///< the noise margin added to min_feature_height_m [m]; 0 without noise
  std::vector<RoadFeature> features;  ///< listed features, by increasing s_m
  /// dim profile samples: grade of the centre line at each sample (positive uphill along s) [rad], NaN on
  /// unknown samples and known stretches too short for the detectors. Near the ends of a stretch the
  /// value of the nearest window centre.
  std::vector<double> grade_rad;
  /// dim profile samples: cross slope atan((z_left - z_right) / track width) at each sample, as grade_rad
  /// (positive: left side high; 0 for a single track) [rad].
  std::vector<double> cross_slope_rad;
};

/// Feature extractor with reusable scratch space: Extract() allocates nothing once its buffers have
/// grown to the profile length. Not thread-safe; one per thread.
class RoadFeatureExtractor {
 public:
  /// Throws std::invalid_argument on invalid options.
  explicit RoadFeatureExtractor(const RoadFeatureOptions& options);

  /// Features of `profiles` with measurement noise of noise_sigma_m per sample [m] (finite, >= 0; 0 =
  /// exact heights). Throws std::invalid_argument when the profiles are inconsistent
  /// (TrackProfiles::Inconsistency) or noise_sigma_m is not finite and >= 0.
  void Extract(const TrackProfiles& profiles, RoadFeatures* result, double noise_sigma_m = 0.0);

 private:
  void ProcessStretch(const TrackProfiles& profiles, std::size_t begin, std::size_t end, RoadFeatures* result);
  void TrackFeatures(const double* z, std::size_t n, std::size_t begin, int track, const TrackProfiles& profiles,
                     RoadFeatures* result);

  RoadFeatureOptions options_;
  double noise_sigma_m_ = 0.0;   // of the current extraction
  double noise_margin_m_ = 0.0;  // of the current extraction
  std::vector<double> work_a_, work_b_, padded_, tophat_, blackhat_, step_, prefix_z_, prefix_iz_, prefix_zz_,
      smoothed_;
  std::vector<std::size_t> deque_;
};

/// Convenience: one extraction with a temporary extractor.
RoadFeatures ExtractRoadFeatures(const TrackProfiles& profiles, const RoadFeatureOptions& options = {},
                                 double noise_sigma_m = 0.0);

}  // namespace tsa
