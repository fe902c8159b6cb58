// The node's per-decision pipeline without transport (target: map message in -> speed_limits out
// <= 50 ms at 10 Hz with a 200 m x 200 m grid at 0.1 m and verification on), stage by stage on
// bench/large_terrain.h: GridMap message -> HeightGrid (the whole map, and the preview corridor the node
// converts) -> track extraction along the path (already in the map frame: no tf) -> tsa::Arbiter over
// every mode, with verification off, on within the node's time budget, and on without a budget (the
// differences are the verification's share) -> the total. Options are the node's defaults (NodeOptions,
// config/arbiter.yaml) with verification on, on the steady clock the node uses. The vehicle stands at
// x = 10 m: its 30 m preview runs from class B road into the class E stretch (x >= 20 m).
#include <benchmark/benchmark.h>

#include <memory>
#include <string>

#include "large_terrain.h"
#include "terrain_speed_arbiter/adapters/grid_map_height_grid.h"
#include "terrain_speed_arbiter/core/arbiter.h"
#include "terrain_speed_arbiter/ros/params.h"

namespace {

struct Fixture {
  tsa::NodeOptions node;  // the node's defaults
  grid_map_msgs::GridMap map = tsa_bench::MakeLargeGridMap();
  std::vector<Eigen::Vector2d> path = tsa_bench::MakePathXy();
  Eigen::Vector2d vehicle{10.0, tsa_bench::PathY(10.0)};

  // The arbiter as the node loads it, with verification on or off.
  static std::unique_ptr<tsa::Arbiter> Load(tsa::ArbiterOptions options) {
    tsa::ArbiterFiles files;
    files.vehicle_file = std::string(TSA_SOURCE_DIR) + "/config/vehicle_666.yaml";
    files.database_file = std::string(TSA_SOURCE_DIR) + "/config/accel_db_vehicle_666.yaml";
    files.modes_file = std::string(TSA_SOURCE_DIR) + "/config/modes.yaml";
    return std::move(tsa::Arbiter::Load(files, options).arbiter);
  }
  tsa::ArbiterOptions Options(bool verify) const {
    tsa::ArbiterOptions options = node.arbiter;
    options.decision.verify = verify;
    return options;
  }
  std::unique_ptr<tsa::Arbiter> arbiter = Load(Options(true));

  tsa::GridMapOptions Corridor() const {
    tsa::GridMapOptions options;
    options.layer = node.map_layer;
    const tsa::TrackCorridorResult corridor = arbiter->Corridor(path, vehicle);
    options.region_min_x_m = corridor.bounds.min_x_m;
    options.region_max_x_m = corridor.bounds.max_x_m;
    options.region_min_y_m = corridor.bounds.min_y_m;
    options.region_max_y_m = corridor.bounds.max_y_m;
    return options;
  }
  tsa::TrackProfiles Preview() const {
    const tsa::HeightGrid grid = tsa::GridMapToHeightGrid(map, Corridor()).grid;
    return tsa::ExtractTrackProfiles(grid, path, arbiter->options().tracks, &vehicle).profiles;
  }
};

Fixture& Shared() {
  static Fixture fixture;
  return fixture;
}

bool Ready(benchmark::State& state, const Fixture& f) {
  if (!f.arbiter) state.SkipWithError("config/accel_db_vehicle_666.yaml missing or unusable");
  return static_cast<bool>(f.arbiter);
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
  if (!Ready(state, f)) return;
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
  if (!Ready(state, f)) return;
  const tsa::HeightGrid grid = tsa::GridMapToHeightGrid(f.map, f.Corridor()).grid;
  const tsa::TrackExtractionOptions options = f.arbiter->options().tracks;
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
  tsa::ArbiterOptions options = f.Options(state.range(0) != 0);
  if (state.range(0) == 2) options.decision.decision_budget_s = 10.0;
  const std::unique_ptr<tsa::Arbiter> arbiter = Fixture::Load(options);
  const tsa::TrackProfiles preview = f.Preview();
  tsa::DecisionWorkspace workspace(tsa::DecisionClock::Steady());  // the node's
  int verified = 0, simulations = 0;
  for (auto _ : state) {
    workspace.runs.Clear();  // a new map every decision
    const tsa::SpeedDecisions decisions = arbiter->DecideProfiles(preview, &workspace);
    verified = 0;
    simulations = decisions.simulations.runs;
    for (const tsa::ModeDecision& mode : decisions.modes) verified += mode.verified ? 1 : 0;
    benchmark::DoNotOptimize(decisions.modes.front().max_speed_mps);
  }
  state.counters["verified_modes"] = verified;
  state.counters["simulations"] = simulations;
}
BENCHMARK(BM_DecideAllModes)->ArgName("verify")->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

// The whole per-decision pipeline with verification on, as the node's worker runs it.
void BM_PipelineTotal(benchmark::State& state) {
  Fixture& f = Shared();
  if (!Ready(state, f)) return;
  tsa::DecisionWorkspace workspace(tsa::DecisionClock::Steady());
  for (auto _ : state) {
    workspace.runs.Clear();
    const tsa::HeightGridResult grid = tsa::GridMapToHeightGrid(f.map, f.Corridor());
    const tsa::ArbiterDecision decision = f.arbiter->Decide(grid.grid, f.path, f.vehicle, &workspace);
    benchmark::DoNotOptimize(decision.decisions.modes.front().max_speed_mps);
  }
}
BENCHMARK(BM_PipelineTotal)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
