// What every adapter promises about its result, checked on each fuzz input (a violated promise is a
// finding like a crash: the node would act on a grid that looks valid but is not).
#pragma once

#include <cmath>
#include <string>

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
  if (!grid.frame_id().empty() && grid.frame_id()[0] == '/') PropertyFailed("ok grid", "frame id keeps a leading '/'");
}

}  // namespace tsa_fuzz
