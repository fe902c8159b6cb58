// Path CSV text -> ParsePathCsv -> ExtractTrackProfiles on a small fixed grid.
//
// The whole input is the text. A parsed path is sampled four ways (bilinear and footprint-max, from
// the path start and from a vehicle position: the first point shifted by (0.3, -0.2) m) over a 20 m x
// 20 m grid at 0.2 m with an unknown block, a variance layer and single cells filled by FillHoles; the
// track heights must stay within the grid's heights, their stated variances within the cells'.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_input.h"
#include "terrain_speed_arbiter/core/terrain/track_extraction.h"

namespace {

tsa::HeightGrid MakeGrid() {
  tsa::HeightGrid grid("map", -5.0, -10.0, 0.2, 100, 100);
  for (int iy = 0; iy < grid.size_y(); ++iy) {
    for (int ix = 0; ix < grid.size_x(); ++ix) {
      const bool unknown = ix >= 40 && ix < 45 && iy >= 30 && iy < 70;
      grid.set_height(ix, iy, unknown ? NAN : static_cast<float>(0.3 * std::sin(0.7 * ix) + 0.02 * iy));
      grid.set_variance_m2(ix, iy, static_cast<float>(1e-4 * (1 + ix % 3)));
      if ((ix * 7 + iy * 3) % 17 == 0) grid.set_height(ix, iy, NAN);  // single holes, filled below
    }
  }
  tsa::FillHoles(&grid, 2);
  return grid;
}

constexpr double kMaxCellVariance_m2 = 3e-4;

void Check(const tsa::TrackExtractionResult& result, const tsa::HeightGrid& grid, float low, float high) {
  using tsa_fuzz::PropertyFailed;
  if (!result.status.ok) {
    if (result.status.reason.empty()) PropertyFailed("failed extraction", "no reason given");
    return;
  }
  const tsa::TrackProfiles& p = result.profiles;
  const std::string problem = p.Inconsistency();
  if (!problem.empty()) PropertyFailed("ok profiles", problem);
  if (p.size() < 2) PropertyFailed("ok profiles", "fewer than 2 samples");
  if (result.left_xy_m.size() != p.size() || result.right_xy_m.size() != p.size()) {
    PropertyFailed("ok profiles", "sample positions differ in count from the samples");
  }
  if (!(result.valid_fraction >= 0.0 && result.valid_fraction <= 1.0)) PropertyFailed("ok profiles", "valid_fraction");
  if (!p.has_stated_noise()) PropertyFailed("ok profiles", "the grid states variances, the profile none");
  if (p.map_cell_m != grid.resolution_m()) PropertyFailed("ok profiles", "map_cell_m is not the grid's resolution");
  if (result.hole_filled_samples > 2 * p.size()) PropertyFailed("ok profiles", "more hole-filled samples than samples");
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (const double v : {p.noise_var_left_m2[i], p.noise_var_right_m2[i]}) {
      if (!std::isnan(v) && !(v >= 0.0 && v <= kMaxCellVariance_m2 * (1.0 + 1e-6))) {
        PropertyFailed("ok profiles", "stated variance " + std::to_string(v) + " outside the cells' range at sample " +
                                          std::to_string(i));
      }
    }
    for (const double z : {p.z_left_m[i], p.z_right_m[i]}) {
      if (std::isnan(z)) continue;
      if (!(z >= low - 1e-6 && z <= high + 1e-6)) {
        PropertyFailed("ok profiles", "height " + std::to_string(z) + " outside the grid's range at sample " +
                                          std::to_string(i));
      }
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const tsa::HeightGrid grid = MakeGrid();
  static const auto range = [] {
    float low = INFINITY, high = -INFINITY;
    for (const float h : grid.heights_m()) {
      if (std::isnan(h)) continue;
      low = std::min(low, h);
      high = std::max(high, h);
    }
    return std::make_pair(low, high);
  }();
  const auto parsed = tsa::ParsePathCsv(std::string(reinterpret_cast<const char*>(data), size));
  if (!parsed.status.ok) {
    if (parsed.status.reason.empty()) tsa_fuzz::PropertyFailed("failed parse", "no reason given");
    return 0;
  }
  if (parsed.path_xy_m.empty()) tsa_fuzz::PropertyFailed("ok parse", "no points");
  const Eigen::Vector2d vehicle = parsed.path_xy_m.front() + Eigen::Vector2d(0.3, -0.2);
  for (const auto sampling : {tsa::TrackSampling::kBilinear, tsa::TrackSampling::kFootprintMax}) {
    tsa::TrackExtractionOptions options;
    options.sampling = sampling;
    Check(tsa::ExtractTrackProfiles(grid, parsed.path_xy_m, options), grid, range.first, range.second);
    Check(tsa::ExtractTrackProfiles(grid, parsed.path_xy_m, options, &vehicle), grid, range.first, range.second);
  }
  return 0;
}
