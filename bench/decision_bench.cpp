// Speed decision: database-only decision of one mode (target <= 50 us) and a verified decision over a
// 30 m preview (target <= 30 ms), on the reference vehicle. Uses the committed default database.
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

}  // namespace

BENCHMARK_MAIN();
