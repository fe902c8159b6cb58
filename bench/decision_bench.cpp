// Speed decision: database-only decision of one mode (target <= 50 us), a verified decision over a 30 m
// preview, and every mode over a 0.25 m bump cold (target <= 60 ms wall on two cores) and warm (the tick
// after: <= 10 ms), on the reference vehicle. Uses the committed default database.
#include <benchmark/benchmark.h>

#include <cmath>

#include "terrain_speed_arbiter/core/common/sha256.h"
#include "terrain_speed_arbiter/core/decision/speed_decision.h"
#include "terrain_speed_arbiter/core/dynamics/vehicle_params.h"
#include "terrain_speed_arbiter/core/roughness/road_generator.h"

namespace {

struct Fixture {
  tsa::VehicleParams params = tsa::LoadVehicleParams(std::string(TSA_SOURCE_DIR) + "/config/vehicle_666.yaml").params;
  tsa::VehicleModel model{params};
  tsa::Simulator simulator{model, tsa::SimulatorOptions{}};
  tsa::AccelDatabase database = tsa::LoadAccelDatabase(std::string(TSA_SOURCE_DIR) + "/config/accel_db_vehicle_666.yaml").database;
  std::vector<tsa::OperationMode> modes = tsa::LoadOperationModes(std::string(TSA_SOURCE_DIR) + "/config/modes.yaml").modes;
  tsa::TrackProfiles preview = [] {
    tsa::RoadGeneratorOptions options;
    options.length_m = 30.0;
    options.ds_m = 0.05;
    return tsa::GenerateRandomRoad(tsa::RoadPsdModel::Paper(1024.0), options, 42);  // class E
  }();
};

Fixture& Shared() {
  static Fixture fixture;
  return fixture;
}

void BM_DatabaseDecisionOneMode(benchmark::State& state) {
  Fixture& f = Shared();
  if (f.database.empty()) {
    state.SkipWithError("config/accel_db_vehicle_666.yaml missing");
    return;
  }
  tsa::SpeedDecider decider(f.simulator, f.database, f.modes, tsa::SpeedDecisionOptions{});
  tsa::DecisionWorkspace workspace(tsa::DecisionClock::Steady());
  const tsa::RoadAssessment road = decider.Assess(f.preview, &workspace);
  const tsa::OperationMode& mode = f.modes[1];
  for (auto _ : state) benchmark::DoNotOptimize(decider.DecideMode(mode, f.preview, road, &workspace).max_speed_mps);
}
BENCHMARK(BM_DatabaseDecisionOneMode)->Unit(benchmark::kMicrosecond);

void BM_AssessPreview(benchmark::State& state) {
  Fixture& f = Shared();
  if (f.database.empty()) {
    state.SkipWithError("config/accel_db_vehicle_666.yaml missing");
    return;
  }
  tsa::SpeedDecider decider(f.simulator, f.database, f.modes, tsa::SpeedDecisionOptions{});
  tsa::DecisionWorkspace workspace(tsa::DecisionClock::Steady());
  for (auto _ : state) benchmark::DoNotOptimize(decider.Assess(f.preview, &workspace).s0_micro_m3);
}
BENCHMARK(BM_AssessPreview)->Unit(benchmark::kMicrosecond);

void BM_VerifiedDecisionOneMode(benchmark::State& state) {
  Fixture& f = Shared();
  if (f.database.empty()) {
    state.SkipWithError("config/accel_db_vehicle_666.yaml missing");
    return;
  }
  tsa::SpeedDecisionOptions options;
  options.verify = true;
  options.decision_budget_s = 10.0;  // measure the full verification, not the deadline
  tsa::SpeedDecider decider(f.simulator, f.database, f.modes, options);
  const tsa::OperationMode& mode = f.modes[1];
  tsa::DecisionWorkspace workspace(tsa::DecisionClock::Steady());
  int runs = 0;
  for (auto _ : state) {
    workspace.runs.Clear();  // every iteration simulates
    tsa::SimulationCounts counts;
    const tsa::RoadAssessment road = decider.Assess(f.preview, &workspace);
    const tsa::ModeDecision decision = decider.DecideMode(mode, f.preview, road, &workspace, &counts);
    runs = counts.runs;
    benchmark::DoNotOptimize(decision.max_speed_mps);
  }
  state.counters["simulations"] = runs;
}
BENCHMARK(BM_VerifiedDecisionOneMode)->Unit(benchmark::kMillisecond);

// Every mode over a 30 m preview with a 0.25 m cosine bump 20 m ahead (the features decided by
// simulation), as the node decides: cold (nothing cached), then warm (the tick after, the preview moved
// 0.5 m along the same path over the same map). Counters: simulations run and reused per decision.
struct BumpPreviews {
  tsa::TrackProfiles now, next;
};

BumpPreviews MakeBumpPreviews() {
  tsa::BumpRoadOptions bump;
  bump.height_m = 0.25;
  bump.length_m = 1.0;
  bump.run_in_m = 20.0;
  bump.run_out_m = 10.5;
  const tsa::TrackProfiles road = tsa::GenerateBumpRoad(bump);
  BumpPreviews previews;
  const auto cut = [&road](double s_from_m, tsa::TrackProfiles* out) {
    const std::size_t first = static_cast<std::size_t>(std::lround(s_from_m / road.ds_m));
    const std::size_t count = static_cast<std::size_t>(std::lround(30.0 / road.ds_m)) + 1;
    *out = road;
    out->s_start_m = road.s_m(first);
    out->z_left_m.assign(road.z_left_m.begin() + first, road.z_left_m.begin() + first + count);
    out->z_right_m.assign(road.z_right_m.begin() + first, road.z_right_m.begin() + first + count);
  };
  cut(0.0, &previews.now);
  cut(0.5, &previews.next);
  return previews;
}

void BM_AllModesOverABump(benchmark::State& state) {
  Fixture& f = Shared();
  if (f.database.empty()) {
    state.SkipWithError("config/accel_db_vehicle_666.yaml missing");
    return;
  }
  const bool warm = state.range(0) != 0;
  tsa::SpeedDecider decider(f.simulator, f.database, f.modes, tsa::SpeedDecisionOptions{});  // the node's budget
  tsa::DecisionWorkspace workspace(tsa::DecisionClock::Steady());
  const BumpPreviews previews = MakeBumpPreviews();
  tsa::SimulationCounts counts;
  int verified = 0;
  for (auto _ : state) {
    state.PauseTiming();
    workspace.runs.Clear();
    if (warm) decider.Decide(previews.now, &workspace);
    state.ResumeTiming();
    const tsa::SpeedDecisions decisions = decider.Decide(warm ? previews.next : previews.now, &workspace);
    counts = decisions.simulations;
    verified = 0;
    for (const tsa::ModeDecision& mode : decisions.modes) verified += mode.verified ? 1 : 0;
    benchmark::DoNotOptimize(decisions.modes.front().max_speed_mps);
  }
  state.counters["simulations_run"] = counts.runs;
  state.counters["simulations_reused"] = counts.reused;
  state.counters["simulations_left_out"] = counts.skipped;
  state.counters["simulated_s"] = counts.simulated_s;
  state.counters["verified_modes"] = verified;
}
// Fixed iterations: the warm case pauses the clock over a cold decision, which the automatic count ignores.
BENCHMARK(BM_AllModesOverABump)->ArgName("warm")->Arg(0)->Arg(1)->Iterations(20)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
