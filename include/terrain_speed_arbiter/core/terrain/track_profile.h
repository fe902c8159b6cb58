// Left and right wheel-track height profiles sampled uniformly in arc length, and their CSV form
// (doc/design.md, Conventions: header, first column `s` [m] increasing with a uniform step, then
// `z` or `z_left,z_right` [m]).
#pragma once

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "terrain_speed_arbiter/core/common/status.h"

namespace tsa {

/// Height profiles of the two wheel tracks, sample i at arc length s_start_m + i * ds_m.
/// Heights are in the map frame's z [m]; NaN marks an unknown sample.
struct TrackProfiles {
  double s_start_m = 0.0;          ///< arc length of sample 0 [m]
  double ds_m = 0.0;               ///< sample spacing [m], > 0 when non-empty
  std::vector<double> z_left_m;    ///< dim n: left track heights [m], NaN = unknown
  std::vector<double> z_right_m;   ///< dim n: right track heights [m], NaN = unknown
  bool single_track = false;       ///< true when read from an `s,z` file: z_right_m == z_left_m
  /// Side of the cells of the map the heights were interpolated from [m]: the roughness estimator
  /// models the map's cell averaging and interpolation at this scale. 0 = the samples are direct
  /// measurements (profile files, generated roads).
  double map_cell_m = 0.0;
  /// Variance of each sample's height error as the map states it [m^2], dim n (NaN where the map
  /// states none), or empty when the map states no noise (the estimator then estimates it).
  std::vector<double> noise_var_left_m2;
  std::vector<double> noise_var_right_m2;  ///< as noise_var_left_m2, for the right track
  /// The samples begin this far behind the vehicle's reference point [m], >= 0: the ground under the
  /// vehicle its middle and rear wheels have still to cross. The vehicle is at s_start_m +
  /// behind_vehicle_m; 0: at the first sample (profile files, generated roads).
  double behind_vehicle_m = 0.0;

  /// Number of samples n.
  std::size_t size() const { return z_left_m.size(); }
  /// Arc length of sample i [m].
  double s_m(std::size_t i) const { return s_start_m + static_cast<double>(i) * ds_m; }
  /// Length covered by the samples, (n - 1) * ds [m]; 0 when fewer than two samples.
  double length_m() const { return size() < 2 ? 0.0 : static_cast<double>(size() - 1) * ds_m; }
  /// Fraction of samples known on both tracks, in [0, 1]; 0 when empty.
  double valid_fraction() const;
  /// True when the map states a noise variance (noise_var_* non-empty).
  bool has_stated_noise() const { return !noise_var_left_m2.empty(); }
  /// Empty string when the struct is consistent (equal sizes, noise vectors empty or of the same size,
  /// ds > 0, finite s_start, map_cell_m finite >= 0), else why not.
  std::string Inconsistency() const;
};

/// Samples [first, last] (inclusive, last < from.size()) of `from` into `out` as profiles of their own: the
/// same s, spacing, single_track and map_cell_m, the heights only (no stated noise). Reuses out's storage.
void CopySamples(const TrackProfiles& from, std::size_t first, std::size_t last, TrackProfiles* out);

/// Calls visit(begin, end) for every maximal stretch [begin, end) of the n samples whose heights are
/// finite on both tracks (z_right may be z_left for a single track), in order of s.
template <typename Visit>
void ForEachKnownStretch(const double* z_left, const double* z_right, std::size_t n, Visit visit) {
  const auto known = [&](std::size_t i) { return std::isfinite(z_left[i]) && std::isfinite(z_right[i]); };
  for (std::size_t i = 0; i < n;) {
    if (!known(i)) {
      ++i;
      continue;
    }
    std::size_t end = i;
    while (end < n && known(end)) ++end;
    visit(i, end);
    i = end;
  }
}

/// Result of reading a profile file.
struct ProfileReadResult {
  Status status;           ///< failure with the reason (line number, column) on any malformed input
  TrackProfiles profiles;  ///< valid only when status.ok
};

/// Reads a profile CSV: header `s,z` or `s,z_left,z_right`; s increasing with a uniform step
/// (relative tolerance 1e-4 of ds, so printed values round-trip); heights finite or `nan` (unknown).
/// Never throws on malformed content: the status says what is wrong and where.
ProfileReadResult ReadProfileCsv(const std::string& path);

/// Parses CSV text in the same format (the file reader uses it; tests and fuzzers call it directly).
ProfileReadResult ParseProfileCsv(const std::string& text);

/// Writes `s,z_left,z_right` (or `s,z` when single_track) with 9 significant digits.
/// Throws std::invalid_argument on an inconsistent struct, std::runtime_error when the file cannot be written.
void WriteProfileCsv(const std::string& path, const TrackProfiles& profiles);

}  // namespace tsa
