// tsa db-query and tsa db-merge (the acceleration database; tsa build-db fills it by simulation).
#include <iostream>

#include "commands.h"
#include "terrain_speed_arbiter/core/database/accel_database.h"
#include "terrain_speed_arbiter/core/database/database_builder.h"

namespace tsa {
namespace cli {

int RunDbQuery(const CommandLine& args) {
  args.RejectUnknown({"db", "s0", "speed", "stat", "k-sigma", "limit"});
  AccelLookupOptions options;
  const std::string stat_name = args.String("stat", "mean");
  if (!ParseAccelStatistic(stat_name, &options.statistic)) {
    throw std::invalid_argument("--stat: expected mean, mean+ksigma, p90 or max, got '" + stat_name + "'");
  }
  options.k_sigma = args.Number("k-sigma", 1.0);
  const double s0 = args.Number("s0");
  const auto loaded = LoadAccelDatabase(args.String("db"));
  JsonWriter json(std::cout);
  if (!loaded.status.ok) {
    json.BeginObject().Field("status", "failed").Field("reason", loaded.status.reason).EndObject();
    return 1;
  }
  json.BeginObject().Field("s0", s0).Field("stat", ToString(options.statistic));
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
    json.Field("accel_limit_mps2", args.Number("limit"));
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
    merged = MergeAccelDatabases(shards);
  } catch (const std::invalid_argument& error) {
    std::cerr << "tsa db-merge: cannot merge: " << error.what() << "\n";
    return 1;
  }
  SaveAccelDatabase(out, merged);
  std::cout << "merged " << shards.size() << " shards: " << merged.levels_s0().size() << " levels x "
            << merged.speeds_mps().size() << " speeds -> " << out << "\n";
  return 0;
}

}  // namespace cli
}  // namespace tsa
