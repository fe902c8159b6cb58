// Wheel-track height profiles along a planned path (doc/design.md, Data flow: path + HeightGrid ->
// TrackProfiles). The path and the grid are in one frame; tf2 brings them there in the ROS layer.
//
// The path is resampled by arc length at ds over a preview length starting from the point of the path
// nearest the vehicle (on the path's lattice of ds: TrackExtractionOptions::align_to_path). The left and right tracks lie at +-track_width/2 along the path's lateral normal
// (left = +90 deg from the heading, z up, REP-103). The heading comes from the path geometry only
// (pose orientations are ignored: planners send them missing or non-unit): it is the direction of the
// chord between the path points at s - h and s + h, which is exactly the tangent on a circular arc and
// smooths the corners of a coarse polyline.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "terrain_speed_arbiter/core/common/status.h"
#include "terrain_speed_arbiter/core/terrain/height_grid.h"
#include "terrain_speed_arbiter/core/terrain/track_profile.h"

namespace tsa {

/// How a track sample's height is read from the grid.
enum class TrackSampling {
  kBilinear,      ///< bilinear interpolation at the track point (the default)
  kFootprintMax,  ///< highest known cell under the wheel footprint (conservative on rough ground)
};

/// Options of ExtractTrackProfiles.
struct TrackExtractionOptions {
  double track_width_m = 1.6;        ///< lateral distance between the left and right wheel tracks [m], > 0
  double ds_m = 0.0;                 ///< sample spacing [m]; 0 = max(0.5 * grid resolution, min_auto_ds_m)
  double min_auto_ds_m = 0.02;       ///< lower bound of the automatic spacing [m], > 0
  double preview_length_m = 30.0;    ///< length of path ahead of the vehicle to sample [m], > 0
  /// And behind it, the ground under the vehicle [m], >= 0: sampled back to this far (the path continued
  /// straight back from its start where it begins at the vehicle) as long as the map knows both tracks
  /// there; the profile's behind_vehicle_m says how far it reaches. The Arbiter sets it to the vehicle's
  /// rear wheels' reach.
  double behind_vehicle_m = 0.0;
  double max_gap_m = 0.5;            ///< unknown stretches up to this length are filled linearly [m], >= 0
  double heading_half_window_m = 0.5;  ///< h of the heading chord s-h .. s+h [m], > 0
  double duplicate_tolerance_m = 1e-6;  ///< consecutive path points closer than this are merged [m], >= 0
  /// Samples on multiples of ds along the path's arc length, the first at or after the vehicle (at most
  /// ds ahead of it): while the path stays the same, a stretch of the map gives the same samples tick after
  /// tick as the vehicle moves, so its simulations are reused. false: the first sample at the vehicle.
  bool align_to_path = true;
  TrackSampling sampling = TrackSampling::kBilinear;  ///< how heights are read from the grid
  double footprint_half_length_m = 0.15;  ///< kFootprintMax: half the contact patch along the heading [m]
  double footprint_half_width_m = 0.15;   ///< kFootprintMax: half the contact patch across [m]

  bool IsValid(std::string* why) const;
};

/// Which wheel track a stretch belongs to.
enum class Track { kLeft, kRight };

/// A stretch of samples that stayed unknown (longer than max_gap, or at an end of the profile).
struct UnknownStretch {
  Track track = Track::kLeft;  ///< the track it is on
  double s_begin_m = 0.0;      ///< arc length of its first unknown sample [m] (from the path start)
  double s_end_m = 0.0;        ///< arc length of its last unknown sample [m]
  std::size_t samples = 0;     ///< number of unknown samples in it
};

/// Result of ExtractTrackProfiles.
struct TrackExtractionResult {
  /// Failure with the reason on an unusable path or when no sample is known (saying whether the track
  /// points lie outside the map's bounds, inside them over unknown cells, or how many of each); ok
  /// otherwise, with a note when poses were merged or the path ends before the preview length.
  Status status;
  /// s from the path start; NaN where unknown after gap filling. map_cell_m is the grid's resolution;
  /// noise_var_left_m2 / noise_var_right_m2 hold each sample's stated variance when the grid has a
  /// variance layer (HeightSample::variance_m2, or the highest cell's with kFootprintMax; NaN for
  /// samples filled across gaps and unknown ones), and are empty otherwise.
  TrackProfiles profiles;
  std::vector<Eigen::Vector2d> left_xy_m;   ///< dim n: where each left-track sample lies in the grid frame [m]
  std::vector<Eigen::Vector2d> right_xy_m;  ///< dim n: where each right-track sample lies [m]
  double valid_fraction = 0.0;  ///< fraction of samples known on both tracks after gap filling, [0, 1]
  std::vector<UnknownStretch> unknown_stretches;  ///< every stretch left unknown, left track first
  std::size_t filled_samples = 0;     ///< samples filled by linear interpolation across short gaps (both tracks)
  /// Samples (both tracks) whose height used a cell filled by FillHoles: a corner of their bilinear
  /// stencil, or with kFootprintMax the footprint's highest cell.
  std::size_t hole_filled_samples = 0;
  std::size_t merged_duplicates = 0;  ///< path points dropped as duplicates of their predecessor
  double s_vehicle_m = 0.0;           ///< arc length of the path point nearest the vehicle [m]
  double path_length_m = 0.0;         ///< total arc length of the path [m]
};

/// Extracts the left and right wheel-track profiles from `grid` along `path_xy_m` (dim n: positions
/// in the grid's frame [m], any spacing). With `vehicle_xy_m` the profile starts at the path point
/// nearest the vehicle, otherwise at the path start. Throws std::invalid_argument on invalid options;
/// every problem with the path or the map comes back in the status.
TrackExtractionResult ExtractTrackProfiles(const HeightGrid& grid, const std::vector<Eigen::Vector2d>& path_xy_m,
                                           const TrackExtractionOptions& options,
                                           const Eigen::Vector2d* vehicle_xy_m = nullptr);

/// Axis-aligned box in the grid's frame [m].
struct Bounds2d {
  double min_x_m = 0.0;
  double max_x_m = 0.0;
  double min_y_m = 0.0;
  double max_y_m = 0.0;
};

/// Result of TrackCorridorBounds.
struct TrackCorridorResult {
  Status status;    ///< failure (the reason ExtractTrackProfiles would give) on an unusable path or vehicle
  Bounds2d bounds;  ///< valid only when status.ok
};

/// The box holding every point ExtractTrackProfiles reads the grid at for this path, options and
/// vehicle (the track points of the preview, and with kFootprintMax their footprints), whatever the
/// grid. A map producer that converts only the cells in this box, plus a border of two cells for the
/// bilinear neighbours, gives the extraction exactly the heights of the whole map: the ROS node
/// converts a 2000 x 2000 cell grid_map this way for a 30 m preview (doc/node.md, Timing).
TrackCorridorResult TrackCorridorBounds(const std::vector<Eigen::Vector2d>& path_xy_m,
                                        const TrackExtractionOptions& options,
                                        const Eigen::Vector2d* vehicle_xy_m = nullptr);

/// Result of reading a path file.
struct PathReadResult {
  Status status;                       ///< failure with the line and reason on malformed content
  std::vector<Eigen::Vector2d> path_xy_m;  ///< the points [m], valid only when status.ok
};

/// Parses path CSV text: header `x,y` (further columns ignored), then finite x, y [m] per line;
/// blank lines and lines starting with '#' are skipped.
PathReadResult ParsePathCsv(const std::string& text);
/// Reads a path CSV file (ParsePathCsv on its content).
PathReadResult ReadPathCsv(const std::string& path);

}  // namespace tsa
