// Speed profile along the previewed path: the preview is split into overlapping windows, each window
// gets its own decided speed, and a braking envelope makes the vehicle slow enough before it reaches a
// slower window: v(s) = min over windows j ahead of sqrt(v_j^2 + 2 a_brake (s_j - s)).
#pragma once

#include <string>
#include <vector>

#include "terrain_speed_arbiter/core/terrain/track_profile.h"

namespace tsa {

/// How the preview is cut into windows.
struct SpeedWindowOptions {
  double window_length_m = 10.0;  ///< length of each window [m], > 0
  double window_step_m = 5.0;     ///< distance between window starts [m], 0 < step <= length (overlap = length - step)

  bool IsValid(std::string* why) const;
};

/// One window of the preview: samples [first, first + count) of the profiles.
struct SpeedWindow {
  std::size_t first_sample = 0;
  std::size_t sample_count = 0;
  double s_start_m = 0.0;  ///< arc length of its first sample [m]
  double s_end_m = 0.0;    ///< arc length of its last sample [m]
  bool on_path = false;    ///< made by SplitIntoPathWindows (the fields below are set)
  long path_index = 0;     ///< SplitIntoPathWindows: j of the window [j step, j step + length] along the path
  bool clipped_start = false;  ///< SplitIntoPathWindows: the preview starts inside the window
  bool clipped_end = false;    ///< SplitIntoPathWindows: the preview ends inside the window
};

/// Windows covering the profiles from their first sample; the last window ends at the last sample
/// (it may be shorter than window_length_m but never shorter than half of it, merged otherwise).
/// Empty when the profiles hold fewer than two samples. Throws std::invalid_argument on invalid options.
std::vector<SpeedWindow> SplitIntoWindows(const TrackProfiles& profiles, const SpeedWindowOptions& options);

/// Windows fixed along the path: window j covers [j step, j step + length] of arc length, cut by the
/// profiles' ends, for every j whose window holds at least two samples of them; by increasing s. As the
/// vehicle moves along the same path a window keeps its place, so its roughness stays that of the same
/// ground. Empty when the profiles hold fewer than two samples. Throws std::invalid_argument on invalid
/// options.
std::vector<SpeedWindow> SplitIntoPathWindows(const TrackProfiles& profiles, const SpeedWindowOptions& options);

/// A windowed speed limit: window j allows speed_mps[j] on [s_start_m[j], s_end_m[j]].
struct WindowSpeeds {
  std::vector<double> s_start_m;  ///< dim windows [m]
  std::vector<double> s_end_m;    ///< dim windows [m]
  std::vector<double> speed_mps;  ///< dim windows [m/s], >= 0
};

/// The speed profile: speed_mps[i] allowed at s_m[i].
struct SpeedProfile {
  std::vector<double> s_m;        ///< dim samples, increasing [m]
  std::vector<double> speed_mps;  ///< dim samples [m/s]
};

/// Samples the braking envelope every `ds_m` from the first window's start to the last window's end:
/// at s, the minimum over windows j with s_end_j >= s of v_j (when s is inside window j) or
/// sqrt(v_j^2 + 2 a_brake (s_start_j - s)) (when window j lies ahead). Throws std::invalid_argument on
/// mismatched sizes, a negative or non-finite speed, a_brake <= 0 or ds <= 0.
SpeedProfile BrakingEnvelope(const WindowSpeeds& windows, double a_brake_mps2, double ds_m);

/// Speed allowed at arc length s (linear between samples; the first sample before the start, the last after).
double SpeedAt(const SpeedProfile& profile, double s_m);

}  // namespace tsa
