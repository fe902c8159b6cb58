// tsa build-db, tsa db-query and tsa db-merge: the acceleration database (Cho et al. 2009, Fig. 6).
#include <chrono>
#include <cmath>
#include <ctime>
#include <iostream>
#include <sstream>
#include <thread>

#include "commands.h"
#include "terrain_speed_arbiter/core/common/check.h"
#include "terrain_speed_arbiter/core/common/sha256.h"
#include "terrain_speed_arbiter/core/database/accel_database.h"
#include "terrain_speed_arbiter/core/database/database_builder.h"
#include "terrain_speed_arbiter/core/database/standard_build.h"
#include "terrain_speed_arbiter/core/dynamics/simulator.h"
#include "terrain_speed_arbiter/core/dynamics/vehicle_params.h"
#include "terrain_speed_arbiter/core/roughness/road_generator.h"
#include "terrain_speed_arbiter/core/roughness/road_psd.h"

namespace tsa {
namespace cli {

namespace {

std::vector<double> ParseNumberList(const std::string& option, const std::string& text) {
  std::vector<double> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    char* end = nullptr;
    const double value = std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size() || !std::isfinite(value)) {
      throw std::invalid_argument("--" + option + ": expected comma-separated numbers, got '" + text + "'");
    }
    values.push_back(value);
  }
  return values;
}

// Default levels: every paper class A-H in its six detail levels (includes the paper's six F levels).
std::vector<double> LevelsOfClasses(const std::string& classes) {
  std::vector<double> levels;
  for (const char road_class : classes) {
    if (road_class == ',') continue;
    if (road_class < 'A' || road_class > 'H') {
      throw std::invalid_argument(std::string("--classes: expected letters A..H, got '") + road_class + "'");
    }
    for (const double s0 : PaperSubLevelValues(road_class)) levels.push_back(s0);
  }
  return levels;
}

// The build's date: now, or SOURCE_DATE_EPOCH (seconds since 1970, UTC) when set, so that two builds of one
// recipe give identical files (the reproducible-builds convention).
std::string BuildDateUtc() {
  std::time_t when = std::time(nullptr);
  if (const char* epoch = std::getenv("SOURCE_DATE_EPOCH")) {
    char* end = nullptr;
    const long long seconds = std::strtoll(epoch, &end, 10);
    if (*epoch == '\0' || *end != '\0' || seconds < 0) {
      throw std::invalid_argument(std::string("SOURCE_DATE_EPOCH: expected whole seconds since 1970, got '") + epoch + "'");
    }
    when = static_cast<std::time_t>(seconds);
  }
  char text[32];
  std::tm utc{};
  gmtime_r(&when, &utc);
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

}  // namespace

int RunBuildDb(const CommandLine& args) {
  args.RejectUnknown({"vehicle", "out", "jobs", "shard", "classes", "levels", "speeds", "roads", "length", "ds", "seed",
                      "dt", "coherence", "fade", "plan"});
  const std::string vehicle_path = args.String("vehicle");
  const bool plan = args.Has("plan");
  const std::string out = plan ? std::string() : args.String("out");
  DatabaseGridOptions grid;
  grid.levels_s0_micro_m3 = args.Has("levels") ? ParseNumberList("levels", args.String("levels"))
                                      : LevelsOfClasses(args.String("classes", "ABCDEFGH"));
  if (args.Has("speeds")) grid.speeds_mps = ParseNumberList("speeds", args.String("speeds"));
  grid.roads_per_level = static_cast<int>(args.Integer("roads", 10));
  grid.base_seed = static_cast<std::uint64_t>(args.Integer("seed", 20090101));
  grid.jobs = static_cast<int>(args.Integer("jobs", std::max(1u, std::thread::hardware_concurrency())));
  if (args.Has("shard") && !ParseShardName(args.String("shard"), &grid.shard_index, &grid.shard_count)) {
    throw std::invalid_argument("--shard: expected i/N with 0 <= i < N, got '" + args.String("shard") + "'");
  }
  RequireValid(grid, "build-db");

  const VehicleParams params = VehicleFromFile(vehicle_path);
  for (const double v : grid.speeds_mps) {
    Require(v <= params.speed_limit_mps, "--speeds", "speeds up to the vehicle's speed limit " + DescribeValue(params.speed_limit_mps), v);
  }
  StandardBuildSettings settings;
  settings.simulator.newmark.time_step_s = args.Number("dt", settings.simulator.newmark.time_step_s);
  settings.road.length_m = args.Number("length", 100.0);
  settings.road.ds_m = args.Number("ds", 0.05);
  settings.road.track_width_m = VehicleTrackWidthM(params);
  settings.fade_in_m = args.Number("fade", settings.fade_in_m);
  const std::string coherence = args.String("coherence", "ammon");
  if (coherence == "ammon") {
    settings.road.coherence = CoherenceModel::kAmmon;
  } else if (coherence == "isotropic") {
    settings.road.coherence = CoherenceModel::kIsotropic;
  } else {
    throw std::invalid_argument("--coherence: expected ammon or isotropic, got '" + coherence + "'");
  }
  RequireValid(settings, "build-db");
  const VehicleModel model(params);
  const Simulator simulator(model, settings.simulator);
  const std::size_t level_count = grid.levels_s0_micro_m3.size();
  if (grid.shard_count > static_cast<int>(level_count)) {
    throw std::invalid_argument("--shard: " + std::to_string(grid.shard_count) + " slices but the recipe has " +
                                std::to_string(level_count) + " levels (a slice builds whole levels: at most " +
                                std::to_string(level_count) + " slices)");
  }
  if (plan) {
    // What the build would do, so that a scheduler's job array can be sized before anything runs.
    double per_level_simulated_s = 0.0;
    for (const double v : grid.speeds_mps) per_level_simulated_s += grid.roads_per_level * simulator.CourseLengthM(settings.road.length_m) / v;
    const std::size_t levels_in_shard = ShardLevels(level_count, grid.shard_index, grid.shard_count).size();
    JsonWriter json(std::cout);
    json.BeginObject()
        .Field("levels", static_cast<long long>(level_count))
        .Field("speeds", static_cast<long long>(grid.speeds_mps.size()))
        .Field("roads_per_level", static_cast<long long>(grid.roads_per_level))
        .Field("cells", static_cast<long long>(level_count * grid.speeds_mps.size()))
        .Field("runs", static_cast<long long>(level_count * grid.speeds_mps.size() * grid.roads_per_level))
        .Field("max_shards", static_cast<long long>(level_count))
        .Field("simulated_s", per_level_simulated_s * level_count)
        .Field("shard", std::to_string(grid.shard_index) + "/" + std::to_string(grid.shard_count))
        .Field("shard_levels", static_cast<long long>(levels_in_shard))
        .Field("shard_simulated_s", per_level_simulated_s * levels_in_shard)
        .EndObject();
    std::cout << "\n";
    return 0;
  }

  AccelDatabaseProvenance provenance;
  provenance.vehicle_name = params.name;
  provenance.vehicle_sha256 = CanonicalYamlSha256(YAML::LoadFile(vehicle_path));
  provenance.tool_version = TSA_VERSION;
  provenance.build_date_utc = BuildDateUtc();
  provenance.generator = settings.GeneratorYaml();
  provenance.simulator = settings.SimulatorYaml();
  const RoadForSeed generator = StandardRoadForSeed(settings);
  const RoadRunnerFactory runners = SimulatorRunnerFactory(simulator);
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  DatabaseBuildStats stats;
  const AccelDatabase database = BuildAccelDatabase(grid, provenance, generator, runners, &stats);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double cpu_seconds = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  SaveAccelDatabase(out, database);
  std::cout << "built " << database.levels_s0_micro_m3().size() << " levels x " << database.speeds_mps().size() << " speeds x "
            << grid.roads_per_level << " roads (" << stats.failed_runs << " failed runs) in " << seconds << " s with " << grid.jobs
            << " jobs -> " << out << "\n";
  std::cout << "simulated " << stats.simulated_s << " s of vehicle time in " << cpu_seconds << " s of CPU: "
            << (stats.simulated_s > 0.0 ? 1000.0 * cpu_seconds / stats.simulated_s : 0.0) << " ms of CPU per simulated second\n";
  for (const std::string& violation : database.MonotonicityViolations()) std::cout << "not monotone: " << violation << "\n";
  return 0;
}

int RunDbQuery(const CommandLine& args) {
  args.RejectUnknown({"db", "s0", "speed", "stat", "k-sigma", "quantile", "criterion", "limit"});
  AccelLookupOptions options;
  const std::string stat_name = args.String("stat", "mean");
  if (!ParseAccelStatistic(stat_name, &options.statistic)) {
    throw std::invalid_argument("--stat: expected mean, mean+ksigma, p90, max or quantile, got '" + stat_name + "'");
  }
  options.k_sigma = args.Number("k-sigma", 1.0);
  options.quantile = args.Number("quantile", options.quantile);
  const std::string criterion = args.String("criterion", CriterionKey(RideCriterion::kPeak));
  if (!ParseCriterionKey(criterion, &options.criterion)) {
    throw std::invalid_argument("--criterion: expected a_max_mps2, a_rms_mps2, a_wk_rms_mps2, vdv_mps175, absorbed_power_w or "
                                "crest_factor, got '" + criterion + "'");
  }
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(why);
  const double s0 = args.Number("s0");
  const auto loaded = LoadAccelDatabase(args.String("db"));
  JsonWriter json(std::cout);
  if (!loaded.status.ok) {
    json.BeginObject().Field("status", "failed").Field("reason", loaded.status.reason).EndObject();
    return 1;
  }
  json.BeginObject().Field("s0", s0).Field("stat", ToString(options.statistic)).Field("criterion", criterion);
  bool ok = true;
  if (args.Has("speed")) {
    const double speed = args.Number("speed");
    const AccelLookupResult found = loaded.database.Lookup(speed, s0, options);
    json.Field("speed_mps", speed).Field("status", found.status.ok ? "ok" : "out_of_range");
    if (found.status.ok) {
      json.Field("a_mps2", found.a_mps2);
    } else {
      json.Key("a_mps2").Null().Field("reason", found.status.reason);
    }
    ok = ok && found.status.ok;
  }
  if (args.Has("limit")) {
    const SpeedForLimitResult within = loaded.database.MaxSpeedWithin(args.Number("limit"), s0, options);
    json.Field("limit", args.Number("limit"));
    json.Field("max_speed_status", within.status.ok ? "ok" : "out_of_range");
    if (within.status.ok) {
      json.Field("max_speed_mps", within.speed_mps).Field("at_grid_top", within.at_grid_top);
    } else {
      json.Key("max_speed_mps").Null().Field("max_speed_reason", within.status.reason);
    }
    ok = ok && within.status.ok;
  }
  if (!args.Has("speed") && !args.Has("limit")) throw std::invalid_argument("give --speed V and/or --limit A");
  json.EndObject();
  return ok ? 0 : 1;
}

int RunDbMerge(const CommandLine& args) {
  args.RejectUnknown({"out"});
  const std::string out = args.String("out");
  if (args.positional().empty()) throw std::invalid_argument("expected the shard files after the options");
  std::vector<AccelDatabase> shards;
  for (const std::string& path : args.positional()) {
    const auto loaded = LoadAccelDatabase(path);
    if (!loaded.status.ok) {
      std::cerr << "tsa db-merge: " << loaded.status.reason << "\n";
      return 1;
    }
    shards.push_back(loaded.database);
  }
  AccelDatabase merged;
  try {
    merged = MergeAccelDatabases(shards, args.positional());
  } catch (const std::invalid_argument& error) {
    std::cerr << "tsa db-merge: cannot merge: " << error.what() << "\n";
    return 1;
  }
  SaveAccelDatabase(out, merged);
  std::cout << "merged " << shards.size() << " shards: " << merged.levels_s0_micro_m3().size() << " levels x "
            << merged.speeds_mps().size() << " speeds -> " << out << "\n";
  return 0;
}

}  // namespace cli
}  // namespace tsa
