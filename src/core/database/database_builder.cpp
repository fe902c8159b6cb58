#include "terrain_speed_arbiter/core/database/database_builder.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <exception>
#include <thread>
#include <utility>

#include "terrain_speed_arbiter/core/common/check.h"
#include "terrain_speed_arbiter/core/common/sha256.h"

namespace tsa {
namespace {

std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

bool StrictlyIncreasingPositive(const std::vector<double>& values) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!(std::isfinite(values[i]) && values[i] > 0.0)) return false;
    if (i > 0 && !(values[i] > values[i - 1])) return false;
  }
  return !values.empty();
}

}  // namespace

bool DatabaseGridOptions::IsValid(std::string* why) const {
  if (!StrictlyIncreasingPositive(levels_s0_micro_m3)) return Invalid(why, "levels_s0 must be a non-empty, strictly increasing list of values > 0");
  if (!StrictlyIncreasingPositive(speeds_mps)) return Invalid(why, "speeds_mps must be a non-empty, strictly increasing list of values > 0");
  if (roads_per_level < 1) return Invalid(why, "roads_per_level must be >= 1, got " + std::to_string(roads_per_level));
  if (jobs < 1) return Invalid(why, "jobs must be >= 1, got " + std::to_string(jobs));
  if (shard_count < 1 || shard_index < 0 || shard_index >= shard_count) {
    return Invalid(why, "shard must be i/N with 0 <= i < N, got " + std::to_string(shard_index) + "/" + std::to_string(shard_count));
  }
  return true;
}

void FadeInFromLevel(double fade_length_m, TrackProfiles* road) {
  RequireNonNegative(fade_length_m, "FadeInFromLevel fade_length_m");
  const std::string problem = road->Inconsistency();
  Require(problem.empty(), "FadeInFromLevel road", "consistent profiles", problem);
  if (road->size() == 0) return;
  const double left0 = road->z_left_m[0], right0 = road->z_right_m[0];
  for (std::size_t i = 0; i < road->size(); ++i) {
    const double s = road->s_m(i) - road->s_start_m;
    if (s >= fade_length_m) break;
    const double weight = 0.5 * (1.0 + std::cos(3.14159265358979323846 * s / fade_length_m));
    road->z_left_m[i] -= left0 * weight;
    road->z_right_m[i] -= right0 * weight;
  }
}

std::uint64_t RoadSeed(std::uint64_t base_seed, double level_s0, int road_index) {
  std::uint64_t level_bits = 0;
  static_assert(sizeof(level_bits) == sizeof(level_s0), "double must be 64 bits");
  std::memcpy(&level_bits, &level_s0, sizeof level_bits);
  return SplitMix64(SplitMix64(SplitMix64(base_seed) ^ level_bits) ^ static_cast<std::uint64_t>(road_index));
}

AccelDatabase BuildAccelDatabase(const DatabaseGridOptions& options, AccelDatabaseProvenance provenance,
                                 const RoadForSeed& generator, const RoadRunnerFactory& runner_factory,
                                 DatabaseBuildStats* stats) {
  RequireValid(options, "BuildAccelDatabase options");
  Require(static_cast<bool>(generator) && static_cast<bool>(runner_factory), "BuildAccelDatabase",
          "a road generator and a runner factory", "an empty function");
  const std::vector<std::size_t> levels = ShardLevels(options.levels_s0_micro_m3.size(), options.shard_index, options.shard_count);
  Require(!levels.empty(), "BuildAccelDatabase shard", "a shard holding at least one level",
          std::to_string(options.shard_index) + "/" + std::to_string(options.shard_count) + " of " +
              std::to_string(options.levels_s0_micro_m3.size()) + " levels");
  const std::size_t speeds = options.speeds_mps.size();
  const std::size_t roads = static_cast<std::size_t>(options.roads_per_level);

  // One work item per (level, road): generate the road once, drive it at every speed.
  std::vector<RoadRun> runs(levels.size() * roads * speeds);
  std::atomic<std::size_t> next_item{0};
  auto worker = [&]() {
    RoadRunner runner = runner_factory();
    for (std::size_t item = next_item++; item < levels.size() * roads; item = next_item++) {
      const std::size_t level_slot = item / roads, road = item % roads;
      const double s0 = options.levels_s0_micro_m3[levels[level_slot]];
      RoadRun* out = &runs[(level_slot * roads + road) * speeds];
      TrackProfiles profile;
      std::string generation_error;
      try {
        profile = generator(s0, RoadSeed(options.base_seed, s0, static_cast<int>(road)));
      } catch (const std::exception& error) {
        generation_error = std::string("road generation failed: ") + error.what();
      }
      for (std::size_t s = 0; s < speeds; ++s) {
        if (!generation_error.empty()) {
          out[s].status = Status::Failure(generation_error);
          continue;
        }
        try {
          out[s] = runner(profile, options.speeds_mps[s]);
        } catch (const std::exception& error) {
          out[s] = RoadRun{};
          out[s].status = Status::Failure(std::string("simulation threw: ") + error.what());
        }
        if (out[s].status.ok && !(std::isfinite(out[s].a_max_mps2) && out[s].a_max_mps2 >= 0.0)) {
          out[s].status = Status::Failure("simulation returned a non-finite or negative a_max");
        }
      }
    }
  };
  std::vector<std::thread> threads;
  for (int j = 1; j < options.jobs; ++j) threads.emplace_back(worker);
  worker();
  for (auto& thread : threads) thread.join();

  if (stats != nullptr) {
    *stats = DatabaseBuildStats{};
    for (const RoadRun& run : runs) {
      ++stats->runs;
      if (!run.status.ok) ++stats->failed_runs;
      stats->simulated_s += run.sim_time_s;
    }
  }
  // A criterion besides the peak is held where every successful run reports it.
  std::array<bool, kNumRideCriteria> held{};
  held.fill(true);
  for (const RoadRun& run : runs) {
    if (!run.status.ok) continue;
    for (const RideCriterion c : AllRideCriteria()) {
      const double value = run.criteria.Get(c);
      if (!(std::isfinite(value) && value >= 0.0)) held[static_cast<int>(c)] = false;
    }
  }
  std::vector<double> level_values;
  std::vector<AccelCell> cells;
  for (std::size_t slot = 0; slot < levels.size(); ++slot) {
    level_values.push_back(options.levels_s0_micro_m3[levels[slot]]);
    for (std::size_t s = 0; s < speeds; ++s) {
      AccelCell cell;
      for (std::size_t road = 0; road < roads; ++road) {
        const RoadRun& run = runs[(slot * roads + road) * speeds + s];
        const double nan = std::numeric_limits<double>::quiet_NaN();
        cell.a_max_per_road_mps2.push_back(run.status.ok ? run.a_max_mps2 : nan);
        for (const RideCriterion c : AllRideCriteria()) {
          if (c != RideCriterion::kPeak && held[static_cast<int>(c)]) cell.PerRoad(c).push_back(run.status.ok ? run.criteria.Get(c) : nan);
        }
        if (!run.status.ok) cell.failure_reasons.push_back("road " + std::to_string(road) + ": " + run.status.reason);
      }
      cells.push_back(std::move(cell));
    }
  }
  provenance.base_seed = options.base_seed;
  provenance.roads_per_level = options.roads_per_level;
  provenance.shard = "all";
  provenance.recipe_levels_s0_micro_m3.clear();
  if (options.shard_count > 1) {
    provenance.shard = std::to_string(options.shard_index) + "/" + std::to_string(options.shard_count);
    provenance.recipe_levels_s0_micro_m3 = options.levels_s0_micro_m3;
  }
  return AccelDatabase(std::move(provenance), level_values, options.speeds_mps, std::move(cells));
}

namespace {

std::string ShortSha(const std::string& sha) { return sha.substr(0, 12) + "..."; }

std::string JoinNumbers(const std::vector<double>& values) {
  std::string text;
  for (const double v : values) text += (text.empty() ? "" : ", ") + DescribeValue(v);
  return text;
}

// What keeps slice `b` (named b_name) from joining slice `a` (a_name); empty when they are slices of one build.
std::string SliceMismatch(const AccelDatabase& a, const std::string& a_name, const AccelDatabase& b, const std::string& b_name) {
  const AccelDatabaseProvenance& pa = a.provenance();
  const AccelDatabaseProvenance& pb = b.provenance();
  const std::string head = b_name + " is not a slice of the build " + a_name + " is from: ";
  if (pb.vehicle_sha256 != pa.vehicle_sha256) {
    return head + "another vehicle ('" + pb.vehicle_name + "', SHA-256 " + ShortSha(pb.vehicle_sha256) + " against '" + pa.vehicle_name +
           "', " + ShortSha(pa.vehicle_sha256) + ")";
  }
  int ia = 0, na = 0, ib = 0, nb = 0;
  ParseShardName(pa.shard, &ia, &na);
  ParseShardName(pb.shard, &ib, &nb);
  if (na != nb) return head + "it is slice " + pb.shard + ", the other " + pa.shard + " (another number of slices)";
  if (pb.recipe_levels_s0_micro_m3 != pa.recipe_levels_s0_micro_m3) {
    return head + "another recipe (its build's levels S(Omega0) " + JoinNumbers(pb.recipe_levels_s0_micro_m3) + " against " +
           JoinNumbers(pa.recipe_levels_s0_micro_m3) + ")";
  }
  if (b.speeds_mps() != a.speeds_mps()) {
    return head + "another recipe (speeds " + JoinNumbers(b.speeds_mps()) + " m/s against " + JoinNumbers(a.speeds_mps()) + ")";
  }
  if (pb.roads_per_level != pa.roads_per_level) {
    return head + "another recipe (" + std::to_string(pb.roads_per_level) + " roads per level against " + std::to_string(pa.roads_per_level) + ")";
  }
  if (pb.base_seed != pa.base_seed) {
    return head + "another recipe (base seed " + std::to_string(pb.base_seed) + " against " + std::to_string(pa.base_seed) + ")";
  }
  if (CanonicalYaml(pb.generator) != CanonicalYaml(pa.generator)) return head + "another recipe (different road generator settings)";
  if (CanonicalYaml(pb.simulator) != CanonicalYaml(pa.simulator)) return head + "another recipe (different simulator settings)";
  if (pb.tool_version != pa.tool_version) return head + "another tool version (" + pb.tool_version + " against " + pa.tool_version + ")";
  if (pb.format_version != pa.format_version || b.CriterionNames() != a.CriterionNames()) {
    return head + "other criteria (" + b.CriterionNames() + " against " + a.CriterionNames() + ")";
  }
  return "";
}

}  // namespace

AccelDatabase MergeAccelDatabases(const std::vector<AccelDatabase>& shards, const std::vector<std::string>& names) {
  Require(!shards.empty(), "MergeAccelDatabases", "at least one slice", 0);
  Require(names.empty() || names.size() == shards.size(), "MergeAccelDatabases names", "one name per slice or none", names.size());
  const auto name = [&names](std::size_t i) { return names.empty() ? "file " + std::to_string(i + 1) : "'" + names[i] + "'"; };
  for (std::size_t i = 0; i < shards.size(); ++i) {
    int index = 0, count = 0;
    if (!ParseShardName(shards[i].provenance().shard, &index, &count)) {
      throw std::invalid_argument(name(i) + " is not a slice of a sharded build (shard: " + shards[i].provenance().shard + ")");
    }
    const std::string mismatch = SliceMismatch(shards.front(), name(0), shards[i], name(i));
    if (!mismatch.empty()) throw std::invalid_argument(mismatch);
  }
  const AccelDatabaseProvenance& first = shards.front().provenance();
  int index = 0, count = 0;
  ParseShardName(first.shard, &index, &count);
  std::vector<int> holder(static_cast<std::size_t>(count), -1);  // file index of each slice
  for (std::size_t i = 0; i < shards.size(); ++i) {
    ParseShardName(shards[i].provenance().shard, &index, &count);
    const std::size_t slot = static_cast<std::size_t>(index);
    if (holder[slot] >= 0) {
      throw std::invalid_argument("slice " + shards[i].provenance().shard + " is given twice: " + name(static_cast<std::size_t>(holder[slot])) +
                                  " and " + name(i));
    }
    holder[slot] = static_cast<int>(i);
  }
  const std::vector<double>& recipe = first.recipe_levels_s0_micro_m3;
  for (std::size_t i = 0; i < shards.size(); ++i) {
    ParseShardName(shards[i].provenance().shard, &index, &count);
    std::vector<double> expected;
    for (const std::size_t l : ShardLevels(recipe.size(), index, count)) expected.push_back(recipe[l]);
    if (expected.empty() || shards[i].levels_s0_micro_m3() != expected) {
      throw std::invalid_argument(name(i) + " (slice " + shards[i].provenance().shard + ") holds the levels " +
                                  JoinNumbers(shards[i].levels_s0_micro_m3()) + ", its recipe gives it " + JoinNumbers(expected));
    }
  }
  std::string missing;
  for (std::size_t slot = 0; slot < holder.size(); ++slot) {
    if (holder[slot] >= 0) continue;
    std::vector<double> levels;
    for (const std::size_t l : ShardLevels(recipe.size(), static_cast<int>(slot), count)) levels.push_back(recipe[l]);
    missing += (missing.empty() ? "" : "; ") + std::to_string(slot) + "/" + std::to_string(count) + " (S(Omega0) " + JoinNumbers(levels) + ")";
  }
  if (!missing.empty()) throw std::invalid_argument("missing slice(s) " + missing + ": build them with --shard and merge again");

  // Every slice present once, each holding exactly its levels (checked on load): assemble in recipe order.
  const std::size_t speeds = shards.front().speeds_mps().size();
  std::vector<AccelCell> cells;
  for (std::size_t l = 0; l < recipe.size(); ++l) {
    const AccelDatabase& shard = shards[static_cast<std::size_t>(holder[l % holder.size()])];
    for (std::size_t s = 0; s < speeds; ++s) cells.push_back(shard.cell(l / holder.size(), s));
  }
  AccelDatabaseProvenance provenance = first;
  provenance.shard = "all";
  provenance.recipe_levels_s0_micro_m3.clear();
  for (const AccelDatabase& shard : shards) provenance.build_date_utc = std::max(provenance.build_date_utc, shard.provenance().build_date_utc);
  return AccelDatabase(std::move(provenance), recipe, shards.front().speeds_mps(), std::move(cells));
}

}  // namespace tsa
