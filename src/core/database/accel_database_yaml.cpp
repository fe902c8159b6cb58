// The database's file form: YAML, every number with 17 significant digits.
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "accel_database_internal.h"
#include "terrain_speed_arbiter/core/common/check.h"
#include "terrain_speed_arbiter/core/common/text_file.h"
#include "terrain_speed_arbiter/core/common/yaml_fields.h"
#include "terrain_speed_arbiter/core/database/accel_database.h"

namespace tsa {
namespace {

using accel_database_internal::NearlyEqual;
using accel_database_internal::StrictlyIncreasingPositive;

constexpr const char* kFormatName = "terrain_speed_arbiter/accel_database";
constexpr int kFormatVersion = 2;

void EmitDoubles(YAML::Emitter& out, const std::vector<double>& values) {
  out << YAML::Flow << YAML::BeginSeq;
  for (const double v : values) out << v;
  out << YAML::EndSeq;
}

}  // namespace

bool ParseShardName(const std::string& text, int* index, int* count) {
  const auto slash = text.find('/');
  if (slash == std::string::npos || slash == 0 || slash + 1 == text.size()) return false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (i != slash && !std::isdigit(static_cast<unsigned char>(text[i]))) return false;
  }
  try {
    *index = std::stoi(text.substr(0, slash));
    *count = std::stoi(text.substr(slash + 1));
  } catch (const std::exception&) {
    return false;  // out of int range
  }
  return *count >= 1 && *index >= 0 && *index < *count;
}

std::vector<std::size_t> ShardLevels(std::size_t level_count, int shard_index, int shard_count) {
  std::vector<std::size_t> levels;
  for (std::size_t l = static_cast<std::size_t>(shard_index); l < level_count; l += static_cast<std::size_t>(shard_count)) {
    levels.push_back(l);
  }
  return levels;
}

std::string AccelDatabaseToYaml(const AccelDatabase& database) {
  const AccelDatabaseProvenance& p = database.provenance();
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::Comment(
      "Acceleration database of terrain_speed_arbiter: max vertical chassis acceleration a_max [m/s^2]\n"
      "(gravity excluded) and the other ride criteria (per_road, units in their names) over random road\n"
      "pairs, per roughness level S(Omega0) [1e-6 m^3] (paper's two-slope PSD, Omega0 = 1/(2 pi) cycle/m)\n"
      "and speed [m/s]. Built by `tsa build-db`; see README.");
  out << YAML::BeginMap;
  out << YAML::Key << "format" << YAML::Value << kFormatName;
  out << YAML::Key << "format_version" << YAML::Value << kFormatVersion;
  out << YAML::Key << "vehicle" << YAML::Value << YAML::BeginMap << YAML::Key << "name" << YAML::Value << p.vehicle_name
      << YAML::Key << "sha256" << YAML::Value << p.vehicle_sha256 << YAML::EndMap;
  out << YAML::Key << "tool_version" << YAML::Value << p.tool_version;
  out << YAML::Key << "build_date_utc" << YAML::Value << p.build_date_utc;
  out << YAML::Key << "base_seed" << YAML::Value << p.base_seed;
  out << YAML::Key << "roads_per_level" << YAML::Value << p.roads_per_level;
  out << YAML::Key << "shard" << YAML::Value << p.shard;
  if (p.shard != "all") {
    out << YAML::Key << "recipe_levels_s0" << YAML::Value;
    EmitDoubles(out, p.recipe_levels_s0_micro_m3);
  }
  out << YAML::Key << "generator" << YAML::Value << (p.generator ? p.generator : YAML::Node(YAML::NodeType::Map));
  out << YAML::Key << "simulator" << YAML::Value << (p.simulator ? p.simulator : YAML::Node(YAML::NodeType::Map));
  out << YAML::Key << "levels_s0" << YAML::Value;
  EmitDoubles(out, database.levels_s0_micro_m3());
  out << YAML::Key << "speeds_mps" << YAML::Value;
  EmitDoubles(out, database.speeds_mps());
  out << YAML::Key << "criteria" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const RideCriterion c : AllRideCriteria()) {
    if (database.HasCriterion(c)) out << CriterionKey(c);
  }
  out << YAML::EndSeq;
  out << YAML::Key << "levels" << YAML::Value << YAML::BeginSeq;
  for (std::size_t level = 0; level < database.levels_s0_micro_m3().size(); ++level) {
    const LevelFit& fit = database.level_fit(level);
    out << YAML::BeginMap;
    out << YAML::Key << "s0" << YAML::Value << database.levels_s0_micro_m3()[level];
    out << YAML::Key << "fit" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "intercept_mps2" << YAML::Value
        << fit.intercept_mps2 << YAML::Key << "slope_mps2_per_mps" << YAML::Value << fit.slope_mps2_per_mps
        << YAML::Key << "max_abs_residual_mps2" << YAML::Value << fit.max_abs_residual_mps2 << YAML::EndMap;
    out << YAML::Key << "cells" << YAML::Value << YAML::BeginSeq;
    for (std::size_t s = 0; s < database.speeds_mps().size(); ++s) {
      const AccelCell& cell = database.cell(level, s);
      out << YAML::BeginMap;
      out << YAML::Key << "speed_mps" << YAML::Value << database.speeds_mps()[s];
      out << YAML::Key << "mean_mps2" << YAML::Value << cell.mean_mps2;
      out << YAML::Key << "stddev_mps2" << YAML::Value << cell.stddev_mps2;
      out << YAML::Key << "p90_mps2" << YAML::Value << cell.p90_mps2;
      out << YAML::Key << "max_mps2" << YAML::Value << cell.max_mps2;
      out << YAML::Key << "failed_runs" << YAML::Value << cell.failed_runs;
      out << YAML::Key << "a_max_per_road_mps2" << YAML::Value;
      EmitDoubles(out, cell.a_max_per_road_mps2);
      if (database.CriterionNames() != CriterionKey(RideCriterion::kPeak)) {
        out << YAML::Key << "per_road" << YAML::Value << YAML::BeginMap;
        for (const RideCriterion c : AllRideCriteria()) {
          if (c == RideCriterion::kPeak || !database.HasCriterion(c)) continue;
          out << YAML::Key << CriterionKey(c) << YAML::Value;
          EmitDoubles(out, cell.PerRoad(c));
        }
        out << YAML::EndMap;
      }
      if (!cell.failure_reasons.empty()) {
        out << YAML::Key << "failure_reasons" << YAML::Value << YAML::BeginSeq;
        for (const auto& reason : cell.failure_reasons) out << reason;
        out << YAML::EndSeq;
      }
      out << YAML::EndMap;
    }
    out << YAML::EndSeq << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

void SaveAccelDatabase(const std::string& path, const AccelDatabase& database) {
  const std::string text = AccelDatabaseToYaml(database);
  // Written beside the target, then renamed over it: a writer killed part-way leaves no file that looks
  // like a database (a job array's merge then names the missing slice).
  const std::string partial = path + ".partial-" + std::to_string(::getpid());
  {
    std::ofstream file(partial, std::ios::binary | std::ios::trunc);
    if (!file) throw std::runtime_error("cannot write database file '" + path + "' (cannot create '" + partial + "')");
    file << text;
    file.close();
    if (!file) {
      std::remove(partial.c_str());
      throw std::runtime_error("error while writing database file '" + path + "'");
    }
  }
  if (std::rename(partial.c_str(), path.c_str()) != 0) {
    std::remove(partial.c_str());
    throw std::runtime_error("cannot write database file '" + path + "' (cannot replace it)");
  }
}

AccelDatabaseLoadResult ParseAccelDatabase(const std::string& yaml_text, const AccelDatabaseLoadOptions& options) {
  AccelDatabaseLoadResult result;
  std::string why;
  if (!options.IsValid(&why)) {
    result.status = Status::Failure("invalid load options: " + why);
    return result;
  }
  try {
    const YAML::Node root = YAML::Load(yaml_text);
    if (!root.IsMap()) throw YamlFieldError("database: expected a YAML map at the top");
    if (YamlString(YamlField(root, "format", "database"), "database.format") != kFormatName) {
      throw YamlFieldError(std::string("database.format: expected '") + kFormatName + "'");
    }
    AccelDatabaseProvenance p;
    p.format_version = static_cast<int>(YamlInteger(YamlField(root, "format_version", "database"), "database.format_version"));
    if (p.format_version != 1 && p.format_version != kFormatVersion) {
      throw YamlFieldError("database.format_version: expected 1 or " + std::to_string(kFormatVersion) + ", got " +
                       std::to_string(p.format_version));
    }
    const YAML::Node vehicle = YamlField(root, "vehicle", "database");
    p.vehicle_name = YamlString(YamlField(vehicle, "name", "database.vehicle"), "database.vehicle.name");
    p.vehicle_sha256 = YamlString(YamlField(vehicle, "sha256", "database.vehicle"), "database.vehicle.sha256");
    p.tool_version = YamlString(YamlField(root, "tool_version", "database"), "database.tool_version");
    p.build_date_utc = YamlString(YamlField(root, "build_date_utc", "database"), "database.build_date_utc");
    const long long seed = YamlInteger(YamlField(root, "base_seed", "database"), "database.base_seed");
    if (seed < 0) throw YamlFieldError("database.base_seed: expected >= 0");
    p.base_seed = static_cast<std::uint64_t>(seed);
    p.roads_per_level = static_cast<int>(YamlInteger(YamlField(root, "roads_per_level", "database"), "database.roads_per_level"));
    if (p.roads_per_level <= 0) throw YamlFieldError("database.roads_per_level: expected > 0");
    p.shard = YamlString(YamlField(root, "shard", "database"), "database.shard");
    int shard_index = 0, shard_count = 1;
    if (p.shard != "all") {
      if (!ParseShardName(p.shard, &shard_index, &shard_count)) {
        throw YamlFieldError("database.shard: expected 'all' or i/N with 0 <= i < N, got '" + p.shard + "'");
      }
      p.recipe_levels_s0_micro_m3 = YamlNumbers(YamlField(root, "recipe_levels_s0", "database (a slice " + p.shard + ")"),
                                                "database.recipe_levels_s0");
      if (!StrictlyIncreasingPositive(p.recipe_levels_s0_micro_m3)) {
        throw YamlFieldError("database.recipe_levels_s0: expected strictly increasing values > 0");
      }
    }
    p.generator = YAML::Clone(YamlField(root, "generator", "database"));
    p.simulator = YAML::Clone(YamlField(root, "simulator", "database"));

    const std::vector<double> levels = YamlNumbers(YamlField(root, "levels_s0", "database"), "database.levels_s0");
    const std::vector<double> speeds = YamlNumbers(YamlField(root, "speeds_mps", "database"), "database.speeds_mps");
    if (!StrictlyIncreasingPositive(levels)) throw YamlFieldError("database.levels_s0: expected strictly increasing values > 0");
    if (!StrictlyIncreasingPositive(speeds)) throw YamlFieldError("database.speeds_mps: expected strictly increasing values > 0");
    if (p.shard != "all") {
      // Slice i of N holds the recipe's levels i, i + N, i + 2N, ...
      std::vector<double> expected;
      for (const std::size_t l : ShardLevels(p.recipe_levels_s0_micro_m3.size(), shard_index, shard_count)) {
        expected.push_back(p.recipe_levels_s0_micro_m3[l]);
      }
      if (levels != expected) {
        throw YamlFieldError("database.levels_s0: slice " + p.shard + " must hold levels " + std::to_string(shard_index) + ", " +
                             std::to_string(shard_index) + " + " + std::to_string(shard_count) +
                             ", ... of recipe_levels_s0 and no others");
      }
    }
    // Format 1 holds the peak only; format 2 lists its criteria, each cell their per-road values.
    std::vector<RideCriterion> others;
    if (p.format_version >= 2) {
      const YAML::Node criteria = YamlField(root, "criteria", "database");
      if (!criteria.IsSequence()) throw YamlFieldError("database.criteria: expected a list of criterion names");
      bool peak = false;
      for (std::size_t i = 0; i < criteria.size(); ++i) {
        const std::string key = YamlString(criteria[i], "database.criteria");
        RideCriterion criterion;
        if (!ParseCriterionKey(key, &criterion)) throw YamlFieldError("database.criteria: unknown criterion '" + key + "'");
        if (criterion == RideCriterion::kPeak) {
          peak = true;
        } else if (std::find(others.begin(), others.end(), criterion) == others.end()) {
          others.push_back(criterion);
        } else {
          throw YamlFieldError("database.criteria: '" + key + "' listed twice");
        }
      }
      if (!peak) throw YamlFieldError("database.criteria: expected a_max_mps2 among them");
    }
    const YAML::Node level_nodes = YamlField(root, "levels", "database");
    if (!level_nodes.IsSequence() || level_nodes.size() != levels.size()) {
      throw YamlFieldError("database.levels: expected " + std::to_string(levels.size()) + " entries (one per levels_s0)");
    }
    std::vector<AccelCell> cells;
    for (std::size_t l = 0; l < levels.size(); ++l) {
      const std::string where = "database.levels[" + std::to_string(l) + "]";
      const YAML::Node level = level_nodes[l];
      if (!NearlyEqual(YamlNumber(YamlField(level, "s0", where), where + ".s0"), levels[l])) {
        throw YamlFieldError(where + ".s0: does not match levels_s0[" + std::to_string(l) + "]");
      }
      const YAML::Node cell_nodes = YamlField(level, "cells", where);
      if (!cell_nodes.IsSequence() || cell_nodes.size() != speeds.size()) {
        throw YamlFieldError(where + ".cells: expected " + std::to_string(speeds.size()) + " entries (one per speed)");
      }
      for (std::size_t s = 0; s < speeds.size(); ++s) {
        const std::string cell_where = where + ".cells[" + std::to_string(s) + "]";
        const YAML::Node node = cell_nodes[s];
        if (!NearlyEqual(YamlNumber(YamlField(node, "speed_mps", cell_where), cell_where + ".speed_mps"), speeds[s])) {
          throw YamlFieldError(cell_where + ".speed_mps: does not match speeds_mps[" + std::to_string(s) + "]");
        }
        AccelCell cell;
        cell.a_max_per_road_mps2 =
            YamlNumbers(YamlField(node, "a_max_per_road_mps2", cell_where), cell_where + ".a_max_per_road_mps2", NonFinite::kAllowNan);
        if (!others.empty()) {
          const YAML::Node per_road = YamlField(node, "per_road", cell_where);
          if (!per_road.IsMap() || per_road.size() != others.size()) {
            throw YamlFieldError(cell_where + ".per_road: expected the " + std::to_string(others.size()) +
                                 " criteria of database.criteria other than a_max_mps2");
          }
          for (const RideCriterion criterion : others) {
            const std::string key = CriterionKey(criterion);
            cell.PerRoad(criterion) = YamlNumbers(YamlField(per_road, key, cell_where + ".per_road"),
                                                  cell_where + ".per_road." + key, NonFinite::kAllowNan);
          }
        }
        if (node["failure_reasons"]) {
          const YAML::Node reasons = node["failure_reasons"];
          if (!reasons.IsSequence()) throw YamlFieldError(cell_where + ".failure_reasons: expected a list");
          for (std::size_t r = 0; r < reasons.size(); ++r) {
            cell.failure_reasons.push_back(YamlString(reasons[r], cell_where + ".failure_reasons"));
          }
        }
        AccelCell recomputed = cell;
        recomputed.ComputeStatistics();
        const std::pair<const char*, double> stated[] = {{"mean_mps2", recomputed.mean_mps2},
                                                         {"stddev_mps2", recomputed.stddev_mps2},
                                                         {"p90_mps2", recomputed.p90_mps2},
                                                         {"max_mps2", recomputed.max_mps2}};
        for (const auto& entry : stated) {
          const double value = YamlNumber(YamlField(node, entry.first, cell_where), cell_where + "." + entry.first, NonFinite::kAllowNan);
          if (!NearlyEqual(value, entry.second)) {
            throw YamlFieldError(cell_where + "." + entry.first + ": " + DescribeValue(value) +
                             " does not match the per-road values (" + DescribeValue(entry.second) + ")");
          }
        }
        const long long failed = YamlInteger(YamlField(node, "failed_runs", cell_where), cell_where + ".failed_runs");
        if (failed != recomputed.failed_runs) {
          throw YamlFieldError(cell_where + ".failed_runs: " + std::to_string(failed) + " does not match the " +
                           std::to_string(recomputed.failed_runs) + " failed per-road values");
        }
        cells.push_back(std::move(cell));
      }
    }
    AccelDatabase database(std::move(p), levels, speeds, std::move(cells));
    const std::string& sha = database.provenance().vehicle_sha256;
    std::string note;
    if (database.provenance().format_version == 1) {
      note = "database format 1: it holds the peak acceleration (a_max_mps2) only; rebuild it (tsa build-db) for the other criteria";
    }
    if (!options.expected_vehicle_sha256.empty() && sha != options.expected_vehicle_sha256) {
      if (!options.allow_other_vehicle) {
        throw YamlFieldError("database was built for vehicle '" + database.provenance().vehicle_name + "' with sha256 " + sha +
                         ", expected " + options.expected_vehicle_sha256 + " (another vehicle or changed parameters)");
      }
      note += std::string(note.empty() ? "" : "; ") + "database built for another vehicle (sha256 " + sha + "), accepted as told";
    }
    result.database = std::move(database);
    result.status = Status::Ok(note);
  } catch (const YamlFieldError& error) {
    result.status = Status::Failure(error.what());
  } catch (const YAML::Exception& error) {
    result.status = Status::Failure(std::string("database: malformed YAML: ") + error.what());
  } catch (const std::invalid_argument& error) {
    result.status = Status::Failure(error.what());
  }
  return result;
}

AccelDatabaseLoadResult LoadAccelDatabase(const std::string& path, const AccelDatabaseLoadOptions& options) {
  return ParseTextFile<AccelDatabaseLoadResult>(path, "database", [&options](const std::string& text) { return ParseAccelDatabase(text, options); });
}

}  // namespace tsa
