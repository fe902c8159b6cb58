// tsa decide and tsa paper-tables: the speed decision per operation mode.
#include <cstdio>
#include <iostream>

#include "commands.h"
#include "terrain_speed_arbiter/core/common/check.h"
#include "terrain_speed_arbiter/core/arbiter.h"
#include "terrain_speed_arbiter/core/decision/paper_reproduction.h"
#include "terrain_speed_arbiter/core/dynamics/vehicle_params.h"

namespace tsa {
namespace cli {
namespace {

// --vehicle, --db, --modes (by default the package's config files) and --allow-other-vehicle.
ArbiterFiles FilesOf(const CommandLine& args) {
  ArbiterFiles files;
  files.vehicle_file = args.String("vehicle", DefaultConfigFile("vehicle_666.yaml"));
  files.database_file = args.String("db", DefaultConfigFile("accel_db_vehicle_666.yaml"));
  files.modes_file = args.String("modes", DefaultConfigFile("modes.yaml"));
  files.allow_other_vehicle = args.Has("allow-other-vehicle");
  return files;
}

}  // namespace

int RunDecide(const CommandLine& args) {
  args.RejectUnknown({"vehicle", "db", "profile", "mode", "modes", "verify", "json", "budget", "threads", "fuzzy", "confidence",
                      "allow-other-vehicle"});
  const ArbiterFiles files = FilesOf(args);
  ArbiterOptions options;
  options.decision.verify = args.Has("verify");
  options.decision.decision_budget_s = args.Number("budget", options.decision.decision_budget_s);
  options.decision.confidence = args.Number("confidence", options.decision.confidence);
  // The modelled clock counts the runs on threads + 1 lanes: fixed, so the answer is the machine's own nowhere.
  options.decision.simulation_threads = static_cast<int>(args.Number("threads", 1));
  if (args.Has("fuzzy")) options.decision.first_guess = FirstGuess::kFuzzy;
  const ArbiterLoadResult loaded = Arbiter::Load(files, options);
  if (!loaded.status.ok || !loaded.database.ok) {
    std::cerr << "tsa decide: " << (loaded.status.ok ? loaded.database.reason : loaded.status.reason) << "\n";
    return 1;
  }
  const Arbiter& arbiter = *loaded.arbiter;
  const std::string mode_name = args.String("mode");
  const OperationMode* mode = FindMode(arbiter.modes(), mode_name);
  if (mode == nullptr) throw std::invalid_argument("--mode: '" + mode_name + "' is not one of " + ModeNames(arbiter.modes()));
  const ProfileReadResult profile = ReadProfileCsv(args.String("profile"));
  if (!profile.status.ok) {
    std::cerr << "tsa decide: " << profile.status.reason << "\n";
    return 1;
  }
  // The budget on the modelled clock: the same answer on a busy machine as on an idle one.
  DecisionWorkspace workspace(DecisionClock::Modelled());
  const RoadAssessment road = arbiter.decider().Assess(profile.profiles, &workspace);
  SimulationCounts counts;
  const ModeDecision decision = arbiter.decider().DecideMode(*mode, profile.profiles, road, &workspace, &counts);
  const SpeedSearchResult& s = decision.search;
  if (args.Has("json")) {
    JsonWriter json(std::cout);
    json.BeginObject()
        .Field("mode", decision.mode)
        .Field("max_speed_mps", decision.max_speed_mps)
        .Field("v1", s.v1_mps)
        .Field("a1", s.a1_mps2)
        .Field("v2", s.v2_mps)
        .Field("a2", s.a2_mps2)
        .Field("v_det", s.v_det_mps)
        .Field("a_max", s.a_max_mps2)
        .Field("a_lim", decision.accel_limit_mps2)
        .Field("limits", DescribeLimits(decision.limits))
        .Field("binding_criterion", decision.binding_criterion)
        .Field("confidence", decision.confidence)
        .Field("speed_at_point_estimate_mps", decision.speed_at_point_estimate_mps)
        .Field("predicted_accel_mps2", decision.predicted_accel_mps2)
        .Field("verified", decision.verified)
        .Field("source", LimitSourceName(decision.source))
        .Field("degraded", decision.degraded)
        .Field("iterations", s.evaluations)
        .Field("solve_time_ms", 1e3 * decision.solve_time_s)
        .Field("reason", decision.reason)
        .Field("simulations_run", counts.runs)
        .Field("simulations_reused", counts.reused)
        .Field("simulations_skipped", counts.skipped)
        .Key("road")
        .BeginObject()
        .Field("status", road.status.ok ? "ok" : road.status.reason)
        .Field("s0", road.s0_micro_m3)
        .Field("s0_bound", road.s0_bound_micro_m3)
        .Field("class", std::string(road.road_class == '\0' ? "" : std::string(1, road.road_class)))
        .Field("sub_level", road.sub_level)
        .Field("max_step_m", road.max_step_height_m)
        .Field("discrete_stretches", static_cast<int>(road.discrete_stretches.size()))
        .EndObject()
        .Key("profile_s_m")
        .NumberArray(decision.profile.s_m)
        .Key("profile_speed_mps")
        .NumberArray(decision.profile.speed_mps)
        .EndObject();
  } else {
    std::printf("mode %s: max speed %.3f m/s (%s%s) at confidence %.3f (%.3f m/s at the point estimate), limits %s, "
                "binding %s, predicted a_max %.3f m/s^2\n",
                decision.mode.c_str(), decision.max_speed_mps, LimitSourceName(decision.source), decision.verified ? ", verified" : "",
                decision.confidence, decision.speed_at_point_estimate_mps, DescribeLimits(decision.limits).c_str(),
                decision.binding_criterion.empty() ? "none" : decision.binding_criterion.c_str(), decision.predicted_accel_mps2);
    std::printf("search: V1 %.3f a1 %.3f V2 %.3f a2 %.3f Vdet %.3f amax %.3f, %d evaluations, %.2f ms\n", s.v1_mps,
                s.a1_mps2, s.v2_mps, s.a2_mps2, s.v_det_mps, s.a_max_mps2, s.evaluations, 1e3 * decision.solve_time_s);
    std::printf("simulations: %d run, %d reused, %d left out by the budget\n", counts.runs, counts.reused, counts.skipped);
    if (!decision.reason.empty()) std::printf("note: %s\n", decision.reason.c_str());
  }
  return 0;
}

int RunModeSpeeds(const CommandLine& args) {
  args.RejectUnknown({"vehicle", "db", "modes", "confidence", "dof", "allow-other-vehicle"});
  const ArbiterFiles files = FilesOf(args);
  ArbiterOptions options;
  options.decision.confidence = args.Number("confidence", options.decision.confidence);
  options.decision.simulation_threads = 0;
  const double dof = args.Number("dof", 55.0);
  if (!(dof > 0.0 && std::isfinite(dof))) throw std::invalid_argument("--dof: expected a finite value > 0, got " + DescribeValue(dof));
  const ArbiterLoadResult loaded = Arbiter::Load(files, options);
  if (!loaded.status.ok || !loaded.database.ok) {
    std::cerr << "tsa mode-speeds: " << (loaded.status.ok ? loaded.database.reason : loaded.status.reason) << "\n";
    return 1;
  }
  const SpeedDecider& decider = loaded.arbiter->decider();
  const std::vector<double>& levels = decider.database().levels_s0_micro_m3();
  JsonWriter json(std::cout);
  json.BeginObject().Field("confidence", options.decision.confidence).Field("dof", dof).Key("levels_s0").NumberArray(levels);
  json.Key("modes").BeginArray();
  for (const OperationMode& mode : decider.modes()) {
    std::vector<double> at_confidence, at_point;
    for (const double s0 : levels) {
      // An estimate of S(Omega0) = s0 with `dof` degrees of freedom, bounded as the decision bounds it.
      RoadPsdEstimate estimate;
      estimate.status = Status::Ok();
      estimate.s0_micro_m3 = s0;
      estimate.degrees_of_freedom = dof;
      const RoughnessBound roughness{s0, RoughnessUpperBound(estimate, std::sqrt(options.decision.confidence)),
                                     RoughnessPosteriorDof(estimate)};
      const SpeedForLimitResult sure = decider.DatabaseSpeed(mode, roughness, false);
      const SpeedForLimitResult point = decider.DatabaseSpeed(mode, roughness, true);
      at_confidence.push_back(sure.status.ok ? sure.speed_mps : 0.0);
      at_point.push_back(point.status.ok ? point.speed_mps : 0.0);
    }
    json.BeginObject().Field("name", mode.name).Field("limits", DescribeLimits(ModeLimits(mode)));
    json.Key("speed_mps").NumberArray(at_confidence).Key("speed_at_point_estimate_mps").NumberArray(at_point).EndObject();
  }
  json.EndArray().EndObject();
  std::cout << "\n";
  return 0;
}

int RunPaperTables(const CommandLine& args) {
  args.RejectUnknown({"vehicle", "modes", "length", "seed"});
  const VehicleParams params = VehicleFromFile(args.String("vehicle", DefaultConfigFile("vehicle_666.yaml")));
  const VehicleModel model(params);
  const Simulator simulator(model, SimulatorOptions{});
  const OperationModesResult modes = LoadOperationModes(args.String("modes", DefaultConfigFile("modes.yaml")));
  if (!modes.status.ok) {
    std::cerr << "tsa paper-tables: " << modes.status.reason << "\n";
    return 1;
  }
  PaperReproductionOptions options;
  options.random_road_length_m = args.Number("length", options.random_road_length_m);
  options.seed = static_cast<unsigned long long>(args.Integer("seed", static_cast<long long>(options.seed)));
  const PaperTables tables = RunPaperTables(simulator, modes.modes, options);
  std::printf("Table 2: a_lim = 2 g = %.3f m/s^2, limit velocity 9 m/s (paper | ours on %s)\n\n", 2.0 * 9.80665, params.name.c_str());
  std::printf("| road | V1 m/s | a1 m/s^2 | V2 m/s | a2 m/s^2 | Vdet m/s | amax m/s^2 | solving time ms |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (std::size_t i = 0; i < tables.table2.size(); ++i) {
    const PaperTable2Row& p = tables.paper_table2[i];
    const SpeedSearchResult& s = tables.table2[i].search;
    if (!s.status.ok) {
      std::printf("| %s | failed: %s |\n", tables.table2[i].road.c_str(), s.status.reason.c_str());
      continue;
    }
    std::printf("| %s | %.3g \\| %.3f | %.3f \\| %.3f | %.3g \\| %.3f | %.3f \\| %.3f | %.3f \\| %.3f | %.3f \\| %.3f | %.0f \\| %.0f |\n",
                tables.table2[i].road.c_str(), p.v1_mps, s.v1_mps, p.a1_mps2, s.a1_mps2, p.v2_mps, s.v2_mps, p.a2_mps2,
                s.a2_mps2, p.v_det_mps, s.v_det_mps, p.a_max_mps2, s.a_max_mps2, p.solve_time_ms, tables.table2[i].solve_time_ms);
  }
  std::printf("\nTable 4: decided speed per mode [m/s] (paper: retreat most, patrol cannot traverse road 4)\n\n");
  std::printf("| mode | a_lim m/s^2 |");
  for (const PaperRoad& road : tables.roads) {
    if (!road.is_bump) std::printf(" %s: Vdet / amax |", road.name.c_str());
  }
  std::printf("\n|---|---|---|---|\n");
  for (std::size_t i = 0; i + 1 < tables.table4.size(); i += 2) {
    std::printf("| %s | %.3f |", tables.table4[i].mode.c_str(), tables.table4[i].a_lim_mps2);
    for (std::size_t k = i; k < i + 2; ++k) {
      const SpeedSearchResult& s = tables.table4[k].search;
      if (s.status.ok) {
        std::printf(" %.3f / %.3f |", s.v_det_mps, s.a_max_mps2);
      } else {
        std::printf(" failed: %s |", s.status.reason.c_str());
      }
    }
    std::printf("\n");
  }
  return 0;
}

}  // namespace cli
}  // namespace tsa
