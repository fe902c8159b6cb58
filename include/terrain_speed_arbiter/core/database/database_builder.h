// Builds the acceleration database by simulation (Cho et al. 2009, section 3.1): for every roughness level,
// N random road pairs, each driven at every grid speed; a_max per road recorded, cells summarised.
// The road generator and the simulator are injected, so the builder is tested on its own and any
// vehicle model can fill it.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "terrain_speed_arbiter/core/common/status.h"
#include "terrain_speed_arbiter/core/database/accel_database.h"
#include "terrain_speed_arbiter/core/terrain/track_profile.h"

namespace tsa {

/// The grid and the work split of a build.
struct DatabaseGridOptions {
  std::vector<double> levels_s0_micro_m3;                            ///< S(Omega0) levels [1e-6 m^3], strictly increasing, > 0
  std::vector<double> speeds_mps = {1, 2, 3, 4, 5, 6, 7, 8, 9};  ///< speeds [m/s], strictly increasing, > 0
  int roads_per_level = 10;                                 ///< road pairs per level, >= 1, the same at every speed
  std::uint64_t base_seed = 20090101;                       ///< with (level S0, road index) gives every road's seed
  int jobs = 1;                                             ///< worker threads, >= 1 (the result does not depend on it)
  int shard_index = 0;                                      ///< this slice, 0 <= shard_index < shard_count
  int shard_count = 1;                                      ///< number of slices; level l belongs to slice l % shard_count

  bool IsValid(std::string* why) const;
};

/// Outcome of driving one road at one speed.
struct RoadRun {
  Status status;                                              ///< failed runs are recorded with this reason
  double a_max_mps2 = std::numeric_limits<double>::quiet_NaN();  ///< max |vertical acceleration at the ride point| [m/s^2]
  /// Every ride criterion of the run; a criterion other than the peak is kept in the database where every
  /// successful run of the build reports it (finite, >= 0).
  RideCriteriaValues criteria;
  double sim_time_s = 0.0;  ///< vehicle time simulated, run-in included [s] (the cost of the run)
};

/// What a build did, for its report.
struct DatabaseBuildStats {
  long runs = 0;             ///< road-speed runs done
  long failed_runs = 0;      ///< of them, failed
  double simulated_s = 0.0;  ///< vehicle time simulated over all runs [s]
};

/// Makes the road pair of a level for a seed. Called from several threads at once: must be pure.
using RoadForSeed = std::function<TrackProfiles(double s0_micro_m3, std::uint64_t seed)>;
/// Drives a road at a speed. Each worker thread gets its own from a RoadRunnerFactory, so it may keep
/// scratch space between calls.
using RoadRunner = std::function<RoadRun(const TrackProfiles& road, double speed_mps)>;
using RoadRunnerFactory = std::function<RoadRunner()>;

/// Makes a random road pair start level: each track's first height is faded out over the first
/// `fade_length_m` (z -= z_0 (1 + cos(pi s / L)) / 2 for s < L), so both tracks begin at height 0 and the
/// vehicle starts on the flat run-in in its level equilibrium; beyond L the road is unchanged. Throws
/// std::invalid_argument on inconsistent profiles or a fade length that is not finite and >= 0.
void FadeInFromLevel(double fade_length_m, TrackProfiles* road);

/// Seed of road `road_index` of the level with roughness `level_s0`: a SplitMix64 mix of the base seed,
/// the bits of level_s0 and the road index, so a cell can be rebuilt alone, whatever the grid, the
/// number of threads or the shard.
std::uint64_t RoadSeed(std::uint64_t base_seed, double level_s0, int road_index);

/// Builds the shard's levels. `provenance` supplies vehicle, tool, generator and simulator fields; the
/// builder sets base_seed, roads_per_level, shard and (for a slice) recipe_levels_s0_micro_m3. Throws std::invalid_argument on invalid options.
/// A simulation that fails or throws is recorded as a failed run with its reason, never dropped.
/// `stats`, when given, receives what the build did.
AccelDatabase BuildAccelDatabase(const DatabaseGridOptions& options, AccelDatabaseProvenance provenance,
                                 const RoadForSeed& generator, const RoadRunnerFactory& runner_factory,
                                 DatabaseBuildStats* stats = nullptr);

/// Joins the slices of a sharded build into one database, equal to the build done in one piece (its build
/// date the latest of the slices'). Throws std::invalid_argument, with the reason, unless every file is a
/// slice of one recipe (vehicle, levels, speeds, roads, seed, generator, simulator, tool and criteria) and
/// together they hold every slice i/N exactly once; missing slices are named with their levels.
/// `names` (the files' paths, or empty) name the slices in the messages.
AccelDatabase MergeAccelDatabases(const std::vector<AccelDatabase>& shards, const std::vector<std::string>& names = {});

}  // namespace tsa
