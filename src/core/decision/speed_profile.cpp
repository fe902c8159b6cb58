#include "terrain_speed_arbiter/core/decision/speed_profile.h"

#include <algorithm>
#include <cmath>

#include "terrain_speed_arbiter/core/common/check.h"

namespace tsa {

bool SpeedWindowOptions::IsValid(std::string* why) const {
  if (!(std::isfinite(window_length_m) && window_length_m > 0.0)) return Invalid(why, "window_length_m must be finite and > 0");
  if (!(std::isfinite(window_step_m) && window_step_m > 0.0 && window_step_m <= window_length_m)) {
    return Invalid(why, "window_step_m must be > 0 and <= window_length_m");
  }
  return true;
}

std::vector<SpeedWindow> SplitIntoWindows(const TrackProfiles& profiles, const SpeedWindowOptions& options) {
  RequireValid(options, "SplitIntoWindows options");
  const std::string problem = profiles.Inconsistency();
  Require(problem.empty(), "SplitIntoWindows profiles", "consistent profiles", problem);
  std::vector<SpeedWindow> windows;
  const std::size_t n = profiles.size();
  if (n < 2) return windows;
  const auto samples_for = [&](double length_m) {
    return static_cast<std::size_t>(std::llround(length_m / profiles.ds_m));
  };
  const std::size_t window_span = std::max<std::size_t>(1, samples_for(options.window_length_m));
  const std::size_t step = std::max<std::size_t>(1, samples_for(options.window_step_m));
  for (std::size_t first = 0; first + 1 < n; first += step) {
    std::size_t last = std::min(n - 1, first + window_span);
    // A short remainder joins the window before it instead of standing alone.
    if (n - 1 - last < window_span / 2) last = n - 1;
    SpeedWindow window;
    window.first_sample = first;
    window.sample_count = last - first + 1;
    window.s_start_m = profiles.s_m(first);
    window.s_end_m = profiles.s_m(last);
    windows.push_back(window);
    if (last == n - 1) break;
  }
  return windows;
}

std::vector<SpeedWindow> SplitIntoPathWindows(const TrackProfiles& profiles, const SpeedWindowOptions& options) {
  RequireValid(options, "SplitIntoPathWindows options");
  const std::string problem = profiles.Inconsistency();
  Require(problem.empty(), "SplitIntoPathWindows profiles", "consistent profiles", problem);
  std::vector<SpeedWindow> windows;
  const std::size_t n = profiles.size();
  if (n < 2) return windows;
  const double ds = profiles.ds_m, s_first = profiles.s_start_m, s_last = profiles.s_m(n - 1);
  const double step = options.window_step_m, length = options.window_length_m;
  const auto first_index = static_cast<long>(std::floor((s_first - length) / step + 1e-9));
  for (long j = first_index; j * step <= s_last + 1e-9; ++j) {
    const double begin_s = j * step, end_s = begin_s + length;
    const double from = std::max(begin_s, s_first), to = std::min(end_s, s_last);
    const auto first = static_cast<std::size_t>(std::clamp(std::ceil((from - s_first) / ds - 1e-6), 0.0, double(n - 1)));
    const auto last = static_cast<std::size_t>(std::clamp(std::floor((to - s_first) / ds + 1e-6), 0.0, double(n - 1)));
    if (last <= first || profiles.s_m(last) <= s_first + 1e-9 * ds) continue;
    SpeedWindow window;
    window.first_sample = first;
    window.sample_count = last - first + 1;
    window.s_start_m = profiles.s_m(first);
    window.s_end_m = profiles.s_m(last);
    window.on_path = true;
    window.path_index = j;
    window.clipped_start = begin_s < s_first - 1e-6 * ds;
    window.clipped_end = end_s > s_last + 1e-6 * ds;
    windows.push_back(window);
  }
  return windows;
}

SpeedProfile BrakingEnvelope(const WindowSpeeds& windows, double a_brake_mps2, double ds_m) {
  const std::size_t count = windows.speed_mps.size();
  Require(windows.s_start_m.size() == count && windows.s_end_m.size() == count, "BrakingEnvelope windows",
          "equal sizes of s_start_m, s_end_m and speed_mps", std::to_string(windows.s_start_m.size()) + ", " +
              std::to_string(windows.s_end_m.size()) + ", " + std::to_string(count));
  Require(count > 0, "BrakingEnvelope windows", "at least one window", 0);
  RequirePositive(a_brake_mps2, "BrakingEnvelope a_brake_mps2");
  RequirePositive(ds_m, "BrakingEnvelope ds_m");
  double s_first = windows.s_start_m[0], s_last = windows.s_end_m[0];
  for (std::size_t j = 0; j < count; ++j) {
    Require(std::isfinite(windows.speed_mps[j]) && windows.speed_mps[j] >= 0.0, "BrakingEnvelope speed_mps[" + std::to_string(j) + "]",
            "a finite speed >= 0", windows.speed_mps[j]);
    Require(std::isfinite(windows.s_start_m[j]) && std::isfinite(windows.s_end_m[j]) && windows.s_end_m[j] >= windows.s_start_m[j],
            "BrakingEnvelope window " + std::to_string(j), "finite s_start <= s_end", windows.s_start_m[j]);
    s_first = std::min(s_first, windows.s_start_m[j]);
    s_last = std::max(s_last, windows.s_end_m[j]);
  }
  SpeedProfile profile;
  const std::size_t samples = static_cast<std::size_t>(std::ceil((s_last - s_first) / ds_m - 1e-9)) + 1;
  for (std::size_t i = 0; i < samples; ++i) {
    const double s = std::min(s_first + static_cast<double>(i) * ds_m, s_last);
    double v = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < count; ++j) {
      if (windows.s_end_m[j] < s) continue;  // behind: no longer constrains
      const double vj = windows.speed_mps[j];
      const double ahead_m = windows.s_start_m[j] - s;
      v = std::min(v, ahead_m <= 0.0 ? vj : std::sqrt(vj * vj + 2.0 * a_brake_mps2 * ahead_m));
    }
    profile.s_m.push_back(s);
    profile.speed_mps.push_back(v);
  }
  return profile;
}

double SpeedAt(const SpeedProfile& profile, double s_m) {
  Require(!profile.s_m.empty() && profile.s_m.size() == profile.speed_mps.size(), "SpeedAt profile",
          "a non-empty profile", profile.s_m.size());
  if (!(s_m > profile.s_m.front())) return profile.speed_mps.front();
  if (s_m >= profile.s_m.back()) return profile.speed_mps.back();
  const auto upper = std::upper_bound(profile.s_m.begin(), profile.s_m.end(), s_m);
  const std::size_t i = static_cast<std::size_t>(upper - profile.s_m.begin());
  const double w = (s_m - profile.s_m[i - 1]) / (profile.s_m[i] - profile.s_m[i - 1]);
  return profile.speed_mps[i - 1] + w * (profile.speed_mps[i] - profile.speed_mps[i - 1]);
}

}  // namespace tsa
