// What every adapter promises about its result, checked on each fuzz input (a violated promise is a
// finding like a crash: the node would act on a grid that looks valid but is not).
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_input.h"
#include "terrain_speed_arbiter/adapters/height_grid_result.h"

namespace tsa_fuzz {

inline void CheckHeightGridResult(const tsa::HeightGridResult& result) {
  if (!result.status.ok) {
    if (result.status.reason.empty()) PropertyFailed("failed status", "no reason given");
    return;
  }
  const tsa::HeightGrid& grid = result.grid;
  if (grid.empty() || grid.size_x() <= 0 || grid.size_y() <= 0) PropertyFailed("ok grid", "is empty");
  if (grid.cell_count() != static_cast<std::size_t>(grid.size_x()) * static_cast<std::size_t>(grid.size_y())) {
    PropertyFailed("ok grid", "cell count differs from size_x * size_y");
  }
  if (!(std::isfinite(grid.resolution_m()) && grid.resolution_m() > 0.0)) {
    PropertyFailed("ok grid", "resolution not finite and > 0: " + std::to_string(grid.resolution_m()));
  }
  if (!std::isfinite(grid.origin_x_m()) || !std::isfinite(grid.origin_y_m())) PropertyFailed("ok grid", "origin not finite");
  std::size_t known = 0;
  for (const float h : grid.heights_m()) {
    if (std::isinf(h)) PropertyFailed("ok grid", "a cell height is infinite");
    if (std::isfinite(h)) ++known;
  }
  if (known == 0) PropertyFailed("ok grid", "no known cell");
  // A variance layer: one per cell, each unknown (NaN) or finite and >= 0.
  if (grid.has_variance()) {
    if (grid.variances_m2().size() != grid.cell_count()) PropertyFailed("ok grid", "variance layer of another size");
    for (const float v : grid.variances_m2()) {
      if (!std::isnan(v) && !(std::isfinite(v) && v >= 0.0f)) {
        PropertyFailed("ok grid", "a stated variance is negative or infinite: " + std::to_string(v));
      }
    }
  }
  // Filled cells: known, counted, with no stated variance.
  const std::vector<std::uint8_t>& filled = grid.filled_flags();
  if (!filled.empty() && filled.size() != grid.cell_count()) PropertyFailed("ok grid", "filled flags of another size");
  std::size_t filled_cells = 0;
  for (std::size_t k = 0; k < filled.size(); ++k) {
    if (filled[k] == 0) continue;
    ++filled_cells;
    if (!std::isfinite(grid.heights_m()[k])) PropertyFailed("ok grid", "a filled cell is unknown");
    if (grid.has_variance() && !std::isnan(grid.variances_m2()[k])) PropertyFailed("ok grid", "a filled cell states a variance");
  }
  if (filled_cells != result.filled_cells) {
    PropertyFailed("ok grid", "filled_cells " + std::to_string(result.filled_cells) + " but " +
                                  std::to_string(filled_cells) + " cells flagged");
  }
  if (!grid.frame_id().empty() && grid.frame_id()[0] == '/') PropertyFailed("ok grid", "frame id keeps a leading '/'");
}

}  // namespace tsa_fuzz
