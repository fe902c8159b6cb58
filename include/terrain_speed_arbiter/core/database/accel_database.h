// The acceleration database of the paper (Cho et al. 2009, Fig. 6): the maximum vertical chassis
// acceleration a_max [m/s^2] (gravity excluded) expected on a random road of roughness S(Omega0) at a
// speed, from many simulated road pairs per roughness level, and beside it every other ride criterion
// (ride_criteria.h) of the same runs. This header holds the data, its file form (YAML, human-readable;
// format 2 holds every criterion, format 1 the peak only) and the lookup; database_builder.h fills it by
// simulation.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "terrain_speed_arbiter/core/common/status.h"
#include "terrain_speed_arbiter/core/dynamics/ride_criteria.h"

namespace tsa {

/// Which statistic of the per-road a_max a lookup returns.
enum class AccelStatistic {
  kMean,            ///< mean over the roads of a cell (the paper's choice)
  kMeanPlusKSigma,  ///< mean + k * standard deviation (k from AccelLookupOptions)
  kP90,             ///< 90th percentile over the roads
  kMax,             ///< largest a_max over the roads
  /// The quantile of a new road's value at AccelLookupOptions::quantile: the predictive quantile of a
  /// log-normal fitted to the cell's roads, exp(m + t_{n-1}(q) s sqrt(1 + 1/n)) (m, s the mean and sample
  /// standard deviation of the logarithms of the n values, t Student's): the value a road not among the
  /// n stays within with probability q.
  kQuantile,
  /// kQuantile's quantile when S(Omega0) itself is known only as an estimate: the lookup's S(Omega0) is
  /// the estimate, whose spread is a chi-square of AccelLookupOptions::roughness_dof degrees of freedom
  /// (RoadPsdEstimate::degrees_of_freedom), so the roughness is S = nu s0 / chi2_nu. The value returned
  /// is the quantile of a new road's value over both: the cell's predictive distribution (log-normal
  /// with Student's t, its log mean and log deviation interpolated as the other statistics are)
  /// integrated over that roughness (Gauss-Hermite on the Wilson-Hilferty normal form of chi2_nu).
  /// Roughness beyond the roughest level, or on cells with failed runs, counts as above every value; a
  /// failure (beyond_vehicle) when that alone leaves less than the quantile.
  kPosteriorQuantile,
};

/// "mean", "mean+ksigma", "p90", "max", "quantile", "posterior-quantile".
std::string ToString(AccelStatistic statistic);
/// Parses the names of ToString; false on anything else.
bool ParseAccelStatistic(const std::string& name, AccelStatistic* statistic);

/// Statistics of one criterion over a cell's successful roads (NaN with none).
struct CriterionStatistics {
  double mean = std::numeric_limits<double>::quiet_NaN();
  double stddev = std::numeric_limits<double>::quiet_NaN();  ///< sample standard deviation (0 for one road)
  double max = std::numeric_limits<double>::quiet_NaN();
  double p90 = std::numeric_limits<double>::quiet_NaN();     ///< 90th percentile (linear interpolation)
  double log_mean = std::numeric_limits<double>::quiet_NaN();    ///< mean of ln(value) (values floored at 1e-12)
  double log_stddev = std::numeric_limits<double>::quiet_NaN();  ///< their sample standard deviation
  int count = 0;                                              ///< successful roads
};

/// One (roughness level, speed) cell: each ride criterion over the level's road pairs at that speed.
struct AccelCell {
  std::vector<double> a_max_per_road_mps2;  ///< dim roads: a_max of each road [m/s^2], NaN where the run failed
  /// The other criteria's per-road values, indexed by RideCriterion (the kPeak entry stays empty: it is
  /// a_max_per_road_mps2); an empty list where the database does not hold the criterion.
  std::array<std::vector<double>, kNumRideCriteria> other_per_road;
  double mean_mps2 = std::numeric_limits<double>::quiet_NaN();    ///< mean a_max over successful runs [m/s^2]
  double stddev_mps2 = std::numeric_limits<double>::quiet_NaN();  ///< sample standard deviation [m/s^2]
  double max_mps2 = std::numeric_limits<double>::quiet_NaN();     ///< largest a_max [m/s^2]
  double p90_mps2 = std::numeric_limits<double>::quiet_NaN();     ///< 90th percentile (linear interpolation) [m/s^2]
  std::array<CriterionStatistics, kNumRideCriteria> statistics;  ///< of every criterion held
  int failed_runs = 0;                       ///< runs whose simulation failed (never averaged in)
  std::vector<std::string> failure_reasons;  ///< one per failed run, in road order

  /// Number of roads simulated (successful + failed).
  int runs() const { return static_cast<int>(a_max_per_road_mps2.size()); }
  /// The per-road values of a criterion (a_max_per_road_mps2 for kPeak).
  const std::vector<double>& PerRoad(RideCriterion criterion) const;
  std::vector<double>& PerRoad(RideCriterion criterion);
  /// Fills the statistics of every criterion held, mean/stddev/max/p90 (of a_max) and failed_runs.
  void ComputeStatistics();
};

/// Straight line a(V) = intercept + slope * V fitted to a level's cell means by the minimax
/// (Chebyshev) criterion, the paper's "min-max fitting": the line with the smallest largest residual.
struct LevelFit {
  double intercept_mps2 = std::numeric_limits<double>::quiet_NaN();          ///< [m/s^2]
  double slope_mps2_per_mps = std::numeric_limits<double>::quiet_NaN();      ///< [(m/s^2) / (m/s)]
  double max_abs_residual_mps2 = std::numeric_limits<double>::quiet_NaN();   ///< [m/s^2]
};

/// Minimax straight-line fit through (x_i, y_i); needs >= 2 points with distinct x (throws otherwise).
LevelFit FitMinimaxLine(const std::vector<double>& x, const std::vector<double>& y);

/// Where the database came from: enough to rebuild any cell and to refuse it for another vehicle.
struct AccelDatabaseProvenance {
  int format_version = 2;            ///< file format version: 2 written; 1 (peak only) also read
  std::string vehicle_name;          ///< name field of the vehicle file
  std::string vehicle_sha256;        ///< CanonicalYamlSha256 of the vehicle file (64 hex digits)
  std::string tool_version;          ///< package version of the tool that built it
  std::string build_date_utc;        ///< ISO 8601 UTC time of the build
  std::uint64_t base_seed = 0;       ///< every road's seed derives from (base_seed, level index, road index)
  int roads_per_level = 0;           ///< road pairs per roughness level, the same at every speed
  YAML::Node generator;              ///< road generator settings (map), written verbatim
  YAML::Node simulator;              ///< simulator settings (map), written verbatim
  std::string shard = "all";         ///< "all" for a full build, "i/N" for one slice of a sharded build
  /// A slice's file only (empty for a full build): every level of the build it is a slice of, so that a
  /// merge can tell slices of different recipes apart and name the levels of a missing slice.
  std::vector<double> recipe_levels_s0_micro_m3;
};

/// Reads a slice name "i/N" (0 <= i < N, plain decimal integers); false for anything else, "all" included.
bool ParseShardName(const std::string& text, int* index, int* count);
/// Level indices of one shard (l with l % shard_count == shard_index), in increasing order.
std::vector<std::size_t> ShardLevels(std::size_t level_count, int shard_index, int shard_count);

/// Options of a lookup.
struct AccelLookupOptions {
  AccelStatistic statistic = AccelStatistic::kMean;  ///< which statistic to interpolate
  double k_sigma = 1.0;                               ///< k of kMeanPlusKSigma, >= 0
  RideCriterion criterion = RideCriterion::kPeak;     ///< which criterion
  double quantile = 0.9;                              ///< q of kQuantile and kPosteriorQuantile, in (0, 1)
  double roughness_dof = 0.0;                         ///< nu of kPosteriorQuantile, finite and >= 2 there

  bool IsValid(std::string* why) const;
};

/// Result of Lookup.
struct AccelLookupResult {
  Status status;                                            ///< failure outside the grid or on a failed cell
  double a_mps2 = std::numeric_limits<double>::quiet_NaN();  ///< interpolated statistic [m/s^2]
  /// With a failure: true where the database knows the vehicle cannot traverse (S(Omega0) above its roughest
  /// level, or a cell whose runs failed: overturned, stuck, diverged); false for other failures.
  bool beyond_vehicle = false;
};

/// Result of MaxSpeedWithin.
struct SpeedForLimitResult {
  Status status;            ///< failure when the roughness is outside the grid or a needed cell failed
  double speed_mps = 0.0;   ///< highest speed with a(v) <= limit for every v up to it [m/s]; 0 when none
  bool at_grid_top = false;  ///< true when the limit is not reached below the top grid speed
};

/// The database: levels of S(Omega0) [1e-6 m^3] x speeds [m/s], cells level-major.
class AccelDatabase {
 public:
  AccelDatabase() = default;
  /// Validates everything (increasing positive grids, one cell per level and speed, every cell with
  /// the same number of roads, finite statistics on complete cells); throws std::invalid_argument.
  AccelDatabase(AccelDatabaseProvenance provenance, std::vector<double> levels_s0_micro_m3, std::vector<double> speeds_mps,
                std::vector<AccelCell> cells);

  const AccelDatabaseProvenance& provenance() const { return provenance_; }
  const std::vector<double>& levels_s0_micro_m3() const { return levels_s0_micro_m3_; }
  const std::vector<double>& speeds_mps() const { return speeds_mps_; }
  const AccelCell& cell(std::size_t level, std::size_t speed) const { return cells_[level * speeds_mps_.size() + speed]; }
  const std::vector<AccelCell>& cells() const { return cells_; }
  /// Minimax line fit of the cell means of one level in speed.
  const LevelFit& level_fit(std::size_t level) const { return fits_[level]; }
  bool empty() const { return cells_.empty(); }
  /// True where every cell holds the criterion's per-road values (kPeak always).
  bool HasCriterion(RideCriterion criterion) const { return has_criterion_[static_cast<int>(criterion)]; }
  /// "a_max_mps2, a_rms_mps2, ...": the criteria held, for messages.
  std::string CriterionNames() const;

  /// The statistic of options.criterion (its unit: CriterionKey) at (V, S0); the names below say a_max for
  /// any criterion. A criterion the database does not hold: a failed status.
  /// a(V, S0): linear in speed, linear in log S0. Below the smallest S0 the smallest level is used;
  /// below the lowest speed the lowest speed's cell is used (a_max grows with speed: conservative).
  /// Above the largest S0 or the top speed, a NaN/negative input, or a needed cell with failed runs:
  /// a failed status (the caller must treat the speed as unsafe); never an extrapolated number.
  AccelLookupResult Lookup(double speed_mps, double s0_micro_m3, const AccelLookupOptions& options = {}) const;

  /// Highest speed V such that a(v, S0) <= accel_limit_mps2 for every grid-interpolated v <= V
  /// (the first crossing from below). Used for the decision's first guess.
  SpeedForLimitResult MaxSpeedWithin(double accel_limit_mps2, double s0_micro_m3, const AccelLookupOptions& options = {}) const;

  /// Cells where the mean decreases with speed or with roughness ("level i speed j: ..."), for reports.
  std::vector<std::string> MonotonicityViolations() const;

 private:
  double Statistic(const AccelCell& cell, const AccelLookupOptions& options) const;
  /// kPosteriorQuantile's lookup, its inputs checked: from the thread's memo, or SolvePosteriorQuantile.
  AccelLookupResult PosteriorQuantile(double speed_mps, double s0_micro_m3, const AccelLookupOptions& options) const;
  AccelLookupResult SolvePosteriorQuantile(double speed_mps, double s0_micro_m3, const AccelLookupOptions& options) const;

  AccelDatabaseProvenance provenance_;
  std::vector<double> levels_s0_micro_m3_;
  std::vector<double> speeds_mps_;
  std::vector<AccelCell> cells_;
  std::vector<LevelFit> fits_;
  std::array<bool, kNumRideCriteria> has_criterion_{};
  std::uint64_t id_ = 0;  ///< unique per constructed database (copies share it): the key of the lookups kept per thread
};

/// What loading checks beyond the file's own consistency.
struct AccelDatabaseLoadOptions {
  std::string expected_vehicle_sha256;  ///< empty: accept any vehicle; else must match
  bool allow_other_vehicle = false;     ///< true: a mismatching vehicle is accepted with a note in the status

  bool IsValid(std::string* why) const;
};

/// Result of loading a database.
struct AccelDatabaseLoadResult {
  Status status;           ///< failure with the reason (field, value) on anything malformed
  AccelDatabase database;  ///< valid only when status.ok
};

/// Parses database YAML text; never throws on malformed content.
AccelDatabaseLoadResult ParseAccelDatabase(const std::string& yaml_text, const AccelDatabaseLoadOptions& options = {});
/// Reads and parses a database file.
AccelDatabaseLoadResult LoadAccelDatabase(const std::string& path, const AccelDatabaseLoadOptions& options = {});
/// Renders the database as YAML text (numbers with 17 significant digits: a round trip is exact).
std::string AccelDatabaseToYaml(const AccelDatabase& database);
/// Writes AccelDatabaseToYaml to a file: to `path`.partial-PID first, renamed to `path` when complete, so
/// the file either is whole or is not there. Throws std::runtime_error when it cannot be written.
void SaveAccelDatabase(const std::string& path, const AccelDatabase& database);

}  // namespace tsa
