// `tsa profile`: wheel-track height profiles of a path over a static map file (.pcd, .bt, .ot).
#include <iostream>
#include <stdexcept>
#include <string>

#include "commands.h"
#include "terrain_speed_arbiter/adapters/octomap_height_grid.h"
#include "terrain_speed_arbiter/adapters/pcl_height_grid.h"
#include "terrain_speed_arbiter/core/common/check.h"
#include "terrain_speed_arbiter/core/terrain/track_extraction.h"

namespace tsa {
namespace cli {
namespace {

std::string Extension(const std::string& path) {
  const auto dot = path.rfind('.');
  return dot == std::string::npos ? std::string() : path.substr(dot);
}

}  // namespace

int RunProfile(const CommandLine& args) {
  args.RejectUnknown({"map", "path", "out", "track-width", "resolution", "ds", "preview", "max-gap", "statistic", "z-min",
                      "z-max", "fill-holes"});
  const std::string map_path = args.String("map");
  const std::string path_file = args.String("path");
  const std::string out_path = args.String("out");
  const std::string extension = Extension(map_path);
  if (extension != ".pcd" && extension != ".bt" && extension != ".ot") {
    throw std::invalid_argument("--map: expected a .pcd, .bt or .ot file, got '" + map_path + "'");
  }
  const double resolution_m = args.Number("resolution", 0.1);
  const CellStatistic statistic = ParseCellStatistic(args.String("statistic", "mean"));
  const long long fill_holes = args.Integer("fill-holes", 2);
  if (fill_holes > kMaxFillHolesCells) {
    throw std::invalid_argument("--fill-holes: expected 0 .. " + std::to_string(kMaxFillHolesCells) + " cells, got " +
                                std::to_string(fill_holes));
  }

  HeightGridResult map;
  if (extension == ".pcd") {
    CloudGridOptions options;
    options.resolution_m = resolution_m;
    options.statistic = statistic;
    options.fill_holes_max_cells = static_cast<int>(fill_holes);
    RequireValid(options, "--resolution");
    map = LoadPcdHeightGrid(map_path, options);
  } else {
    OctomapGridOptions options;
    options.resolution_m = resolution_m;
    options.statistic = statistic;
    options.z_min_m = args.Number("z-min", options.z_min_m);
    options.z_max_m = args.Number("z-max", options.z_max_m);
    options.fill_holes_max_cells = static_cast<int>(fill_holes);
    RequireValid(options, "octree options");
    map = LoadOctomapFile(map_path, options, "map");
  }
  if (!map.status.ok) {
    std::cerr << "tsa profile: " << map.status.reason << "\n";
    return 1;
  }

  const PathReadResult path = ReadPathCsv(path_file);
  if (!path.status.ok) {
    std::cerr << "tsa profile: " << path.status.reason << "\n";
    return 1;
  }
  TrackExtractionOptions options;
  options.track_width_m = args.Number("track-width", options.track_width_m);
  options.ds_m = args.Number("ds", options.ds_m);
  options.preview_length_m = args.Number("preview", options.preview_length_m);
  options.max_gap_m = args.Number("max-gap", options.max_gap_m);
  RequireValid(options, "track options");
  const TrackExtractionResult result = ExtractTrackProfiles(map.grid, path.path_xy_m, options);
  if (!result.status.ok) {
    std::cerr << "tsa profile: " << result.status.reason << "\n";
    return 1;
  }
  WriteProfileCsv(out_path, result.profiles);

  JsonWriter json(std::cout);
  json.BeginObject();
  json.Field("out", out_path);
  json.Key("grid").BeginObject();
  json.Field("size_x", map.grid.size_x()).Field("size_y", map.grid.size_y());
  json.Field("resolution_m", map.grid.resolution_m()).Field("origin_x_m", map.grid.origin_x_m());
  json.Field("origin_y_m", map.grid.origin_y_m()).Field("known_fraction", map.grid.KnownFraction());
  json.Field("inputs_used", map.used).Field("inputs_skipped", map.skipped);
  json.Field("filled_cells", map.filled_cells).Field("stated_variance", map.grid.has_variance());
  json.EndObject();
  json.Field("samples", result.profiles.size()).Field("ds_m", result.profiles.ds_m);
  json.Field("length_m", result.profiles.length_m()).Field("path_length_m", result.path_length_m);
  json.Field("valid_fraction", result.valid_fraction).Field("filled_samples", result.filled_samples);
  json.Field("hole_filled_samples", result.hole_filled_samples);
  json.Key("unknown_stretches").BeginArray();
  for (const UnknownStretch& stretch : result.unknown_stretches) {
    json.BeginObject();
    json.Field("track", stretch.track == Track::kLeft ? "left" : "right");
    json.Field("s_begin_m", stretch.s_begin_m).Field("s_end_m", stretch.s_end_m).Field("samples", stretch.samples);
    json.EndObject();
  }
  json.EndArray();
  json.Field("note", result.status.reason);
  json.EndObject();
  std::cout << "\n";
  return 0;
}

}  // namespace cli
}  // namespace tsa
