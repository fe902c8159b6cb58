// The node's per-decision pipeline without transport (issue 8, Performance: map message in ->
// speed_limits out <= 50 ms at 10 Hz with a 200 m x 200 m grid at 0.1 m and verification on), stage by
// stage on bench/large_terrain.h: GridMap message -> HeightGrid (the whole map, as the node did before,
// and the preview corridor, as it does now) -> track extraction along the path (already in the map
// frame: no tf) -> SpeedDecider over every mode, with verification off, on within the node's time
// budget, and on without a budget (the differences are the verification's share) -> the total. Options are the node's defaults (ros/params.h NodeOptions,
// config/arbiter.yaml) with verification on. The vehicle stands at x = 10 m: its 30 m preview runs from
// class B road into the class E stretch (x >= 20 m).
#include <benchmark/benchmark.h>

#include <string>

#include "large_terrain.h"
#include "terrain_speed_arbiter/adapters/grid_map_height_grid.h"
#include "terrain_speed_arbiter/core/decision/speed_decision.h"
#include "terrain_speed_arbiter/core/dynamics/vehicle_params.h"
#include "terrain_speed_arbiter/core/terrain/track_extraction.h"
#include "terrain_speed_arbiter/ros/params.h"

namespace {

struct Fixture {
  tsa::NodeOptions node;  // the node's defaults
  grid_map_msgs::GridMap map = tsa_bench::MakeLargeGridMap();
  std::vector<Eigen::Vector2d> path = tsa_bench::MakePathXy();
  Eigen::Vector2d vehicle{10.0, tsa_bench::PathY(10.0)};
  tsa::VehicleParams params = tsa::LoadVehicleParams(std::string(TSA_SOURCE_DIR) + "/config/vehicle_666.yaml");
  tsa::VehicleModel model{params};
  tsa::Simulator simulator{model, tsa::SimulatorOptions{}};
  tsa::AccelDatabase database =
      tsa::LoadAccelDatabase(std::string(TSA_SOURCE_DIR) + "/config/accel_db_vehicle_666.yaml").database;
  std::vector<tsa::OperationMode> modes =
      tsa::LoadOperationModes(std::string(TSA_SOURCE_DIR) + "/config/modes.yaml").modes;

  // As SpeedArbiterNode's constructor maps NodeOptions.
  tsa::TrackExtractionOptions Extraction() const {
    tsa::TrackExtractionOptions options;
    options.track_width_m = node.track_width_m;
    options.preview_length_m = node.preview_length_m;
    options.ds_m = node.profile_ds_m;
    options.max_gap_m = node.max_gap_m;
    return options;
  }
  tsa::SpeedDecisionOptions Decision(bool verify) const {
    tsa::SpeedDecisionOptions options;
    options.verify = verify;
    options.decision_budget_s = node.time_budget_s;
    options.unknown_terrain_speed_mps = node.unknown_terrain_speed_mps;
    options.a_brake_mps2 = node.a_brake_mps2;
    options.features.track_width_m = node.track_width_m;
    return options;
  }
  tsa::GridMapOptions Corridor() const {
    tsa::GridMapOptions options;
    options.layer = node.map_layer;
    const tsa::TrackCorridorResult corridor = tsa::TrackCorridorBounds(path, Extraction(), &vehicle);
    options.region_min_x_m = corridor.bounds.min_x_m;
    options.region_max_x_m = corridor.bounds.max_x_m;
    options.region_min_y_m = corridor.bounds.min_y_m;
    options.region_max_y_m = corridor.bounds.max_y_m;
    return options;
  }
  tsa::TrackProfiles Preview() const {
    return tsa::ExtractTrackProfiles(tsa::GridMapToHeightGrid(map, Corridor()).grid, path, Extraction(), &vehicle).profiles;
  }
};

Fixture& Shared() {
  static Fixture fixture;
  return fixture;
}

bool Ready(benchmark::State& state, const Fixture& f) {
  if (f.database.empty()) state.SkipWithError("config/accel_db_vehicle_666.yaml missing");
  return !f.database.empty();
}

void BM_GridMapWholeMap(benchmark::State& state) {
  Fixture& f = Shared();
  tsa::GridMapOptions options;
  options.layer = f.node.map_layer;
  for (auto _ : state) benchmark::DoNotOptimize(tsa::GridMapToHeightGrid(f.map, options).used);
  state.counters["cells"] = static_cast<double>(f.map.data[0].data.size());
}
BENCHMARK(BM_GridMapWholeMap)->Unit(benchmark::kMillisecond);

void BM_GridMapCorridor(benchmark::State& state) {
  Fixture& f = Shared();
  std::size_t cells = 0;
  for (auto _ : state) {
    const tsa::HeightGridResult grid = tsa::GridMapToHeightGrid(f.map, f.Corridor());
    cells = grid.grid.cell_count();
    benchmark::DoNotOptimize(grid.used);
  }
  state.counters["cells"] = static_cast<double>(cells);
}
BENCHMARK(BM_GridMapCorridor)->Unit(benchmark::kMillisecond);

void BM_TrackExtraction(benchmark::State& state) {
  Fixture& f = Shared();
  const tsa::HeightGrid grid = tsa::GridMapToHeightGrid(f.map, f.Corridor()).grid;
  const tsa::TrackExtractionOptions options = f.Extraction();
  std::size_t samples = 0;
  for (auto _ : state) {
    const tsa::TrackExtractionResult tracks = tsa::ExtractTrackProfiles(grid, f.path, options, &f.vehicle);
    samples = tracks.profiles.size();
    benchmark::DoNotOptimize(tracks.valid_fraction);
  }
  state.counters["samples"] = static_cast<double>(samples);
}
BENCHMARK(BM_TrackExtraction)->Unit(benchmark::kMillisecond);

// Every mode, as the node decides each cycle. range(0): 0 = verification off, 1 = on with the node's
// time budget per mode (a mode whose simulation is predicted not to fit is decided unverified: see
// verified_modes), 2 = on with no budget (every mode verified: the full cost of verification).
void BM_DecideAllModes(benchmark::State& state) {
  Fixture& f = Shared();
  if (!Ready(state, f)) return;
  tsa::SpeedDecisionOptions options = f.Decision(state.range(0) != 0);
  if (state.range(0) == 2) options.decision_budget_s = 10.0;
  tsa::SpeedDecider decider(f.simulator, f.database, f.modes, options);
  const tsa::TrackProfiles preview = f.Preview();
  int verified = 0, simulations = 0;
  for (auto _ : state) {
    const tsa::SpeedDecisions decisions = decider.Decide(preview);
    verified = simulations = 0;
    for (const tsa::ModeDecision& mode : decisions.modes) {
      verified += mode.verified ? 1 : 0;
      simulations += mode.search.evaluations;
    }
    benchmark::DoNotOptimize(decisions.modes.front().max_speed_mps);
  }
  state.counters["verified_modes"] = verified;
  state.counters["evaluations"] = simulations;
}
BENCHMARK(BM_DecideAllModes)->ArgName("verify")->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

// The whole per-decision pipeline with verification on, as the node's worker runs it.
void BM_PipelineTotal(benchmark::State& state) {
  Fixture& f = Shared();
  if (!Ready(state, f)) return;
  tsa::SpeedDecider decider(f.simulator, f.database, f.modes, f.Decision(true));
  const tsa::TrackExtractionOptions extraction = f.Extraction();
  for (auto _ : state) {
    const tsa::TrackCorridorResult corridor = tsa::TrackCorridorBounds(f.path, extraction, &f.vehicle);
    tsa::GridMapOptions options;
    options.layer = f.node.map_layer;
    options.region_min_x_m = corridor.bounds.min_x_m;
    options.region_max_x_m = corridor.bounds.max_x_m;
    options.region_min_y_m = corridor.bounds.min_y_m;
    options.region_max_y_m = corridor.bounds.max_y_m;
    const tsa::HeightGridResult grid = tsa::GridMapToHeightGrid(f.map, options);
    const tsa::TrackExtractionResult tracks = tsa::ExtractTrackProfiles(grid.grid, f.path, extraction, &f.vehicle);
    benchmark::DoNotOptimize(decider.Decide(tracks.profiles).modes.front().max_speed_mps);
  }
}
BENCHMARK(BM_PipelineTotal)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
