#include "terrain_speed_arbiter/core/database/accel_database.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "terrain_speed_arbiter/core/common/check.h"
#include "terrain_speed_arbiter/core/common/yaml_fields.h"
#include "terrain_speed_arbiter/core/common/text_file.h"

namespace tsa {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kFormatName = "terrain_speed_arbiter/accel_database";
constexpr int kFormatVersion = 1;

// Position of `value` in an increasing grid: index i and weight w of grid[i+1] (value between them).
struct Bracket {
  std::size_t index = 0;
  double weight = 0.0;
};

Bracket Locate(const std::vector<double>& grid, double value, bool logarithmic) {
  Bracket bracket;
  if (grid.size() == 1 || value <= grid.front()) return bracket;
  const auto upper = std::upper_bound(grid.begin(), grid.end(), value);
  if (upper == grid.end()) {
    bracket.index = grid.size() - 1;
    return bracket;
  }
  bracket.index = static_cast<std::size_t>(upper - grid.begin()) - 1;
  const double low = grid[bracket.index];
  const double high = grid[bracket.index + 1];
  bracket.weight = logarithmic ? std::log(value / low) / std::log(high / low) : (value - low) / (high - low);
  return bracket;
}

bool StrictlyIncreasingPositive(const std::vector<double>& values) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!(std::isfinite(values[i]) && values[i] > 0.0)) return false;
    if (i > 0 && !(values[i] > values[i - 1])) return false;
  }
  return !values.empty();
}

bool NearlyEqual(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  return std::abs(a - b) <= 1e-9 * std::max({1.0, std::abs(a), std::abs(b)});
}

void EmitDoubles(YAML::Emitter& out, const std::vector<double>& values) {
  out << YAML::Flow << YAML::BeginSeq;
  for (const double v : values) out << v;
  out << YAML::EndSeq;
}

}  // namespace

std::string ToString(AccelStatistic statistic) {
  switch (statistic) {
    case AccelStatistic::kMean: return "mean";
    case AccelStatistic::kMeanPlusKSigma: return "mean+ksigma";
    case AccelStatistic::kP90: return "p90";
    case AccelStatistic::kMax: return "max";
  }
  return "unknown";
}

bool ParseAccelStatistic(const std::string& name, AccelStatistic* statistic) {
  for (const AccelStatistic candidate : {AccelStatistic::kMean, AccelStatistic::kMeanPlusKSigma,
                                         AccelStatistic::kP90, AccelStatistic::kMax}) {
    if (name == ToString(candidate)) {
      *statistic = candidate;
      return true;
    }
  }
  return false;
}

void AccelCell::ComputeStatistics() {
  std::vector<double> good;
  failed_runs = 0;
  for (const double a : a_max_per_road_mps2) {
    if (std::isfinite(a)) {
      good.push_back(a);
    } else {
      ++failed_runs;
    }
  }
  mean_mps2 = stddev_mps2 = max_mps2 = p90_mps2 = kNaN;
  if (good.empty()) return;
  double sum = 0.0;
  for (const double a : good) sum += a;
  mean_mps2 = sum / static_cast<double>(good.size());
  double squares = 0.0;
  for (const double a : good) squares += (a - mean_mps2) * (a - mean_mps2);
  stddev_mps2 = good.size() > 1 ? std::sqrt(squares / static_cast<double>(good.size() - 1)) : 0.0;
  std::sort(good.begin(), good.end());
  max_mps2 = good.back();
  const double position = 0.9 * static_cast<double>(good.size() - 1);
  const std::size_t below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, good.size() - 1);
  p90_mps2 = good[below] + (position - static_cast<double>(below)) * (good[above] - good[below]);
}

LevelFit FitMinimaxLine(const std::vector<double>& x, const std::vector<double>& y) {
  Require(x.size() == y.size(), "FitMinimaxLine", "x and y of equal size", std::to_string(x.size()) + " vs " + std::to_string(y.size()));
  Require(x.size() >= 2, "FitMinimaxLine", "at least 2 points", x.size());
  std::vector<std::size_t> order(x.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return x[a] < x[b]; });
  for (std::size_t i = 0; i < x.size(); ++i) {
    Require(std::isfinite(x[i]) && std::isfinite(y[i]), "FitMinimaxLine", "finite points", "a non-finite point");
  }
  Require(x[order.back()] > x[order.front()], "FitMinimaxLine", "points with distinct x", "all x equal");

  auto max_residual = [&](double intercept, double slope) {
    double worst = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) worst = std::max(worst, std::abs(y[i] - intercept - slope * x[i]));
    return worst;
  };
  LevelFit best;
  auto consider = [&](double intercept, double slope) {
    const double residual = max_residual(intercept, slope);
    if (!(residual >= best.max_abs_residual_mps2)) {  // also replaces the initial NaN
      best.intercept_mps2 = intercept;
      best.slope_mps2_per_mps = slope;
      best.max_abs_residual_mps2 = residual;
    }
  };
  // The minimax line equioscillates on three points x_i < x_j < x_k: residuals +h, -h, +h. Its slope
  // is that of the chord (i, k) and its intercept sits halfway between the chord and point j. Trying
  // every triple (and every chord, for two points or collinear data) finds it; grids are small.
  const std::size_t n = order.size();
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t c = a + 1; c < n; ++c) {
      const std::size_t i = order[a], k = order[c];
      if (!(x[k] > x[i])) continue;
      const double slope = (y[k] - y[i]) / (x[k] - x[i]);
      consider(y[i] - slope * x[i], slope);
      for (std::size_t b = a + 1; b < c; ++b) {
        const std::size_t j = order[b];
        consider(0.5 * ((y[i] - slope * x[i]) + (y[j] - slope * x[j])), slope);
      }
    }
  }
  return best;
}

bool AccelLookupOptions::IsValid(std::string* why) const {
  if (!(std::isfinite(k_sigma) && k_sigma >= 0.0)) return Invalid(why, "k_sigma must be finite and >= 0");
  return true;
}

bool AccelDatabaseLoadOptions::IsValid(std::string* why) const {
  if (!expected_vehicle_sha256.empty() && expected_vehicle_sha256.size() != 64) {
    return Invalid(why, "expected_vehicle_sha256 must be empty or 64 hex digits");
  }
  return true;
}

AccelDatabase::AccelDatabase(AccelDatabaseProvenance provenance, std::vector<double> levels_s0_micro_m3,
                             std::vector<double> speeds_mps, std::vector<AccelCell> cells)
    : provenance_(std::move(provenance)),
      levels_s0_micro_m3_(std::move(levels_s0_micro_m3)),
      speeds_mps_(std::move(speeds_mps)),
      cells_(std::move(cells)) {
  Require(StrictlyIncreasingPositive(levels_s0_micro_m3_), "AccelDatabase levels_s0", "a non-empty, strictly increasing list of finite values > 0", levels_s0_micro_m3_.size());
  Require(StrictlyIncreasingPositive(speeds_mps_), "AccelDatabase speeds_mps", "a non-empty, strictly increasing list of finite values > 0", speeds_mps_.size());
  Require(cells_.size() == levels_s0_micro_m3_.size() * speeds_mps_.size(), "AccelDatabase cells",
          std::to_string(levels_s0_micro_m3_.size() * speeds_mps_.size()) + " cells (levels x speeds)", cells_.size());
  Require(provenance_.roads_per_level > 0, "AccelDatabase roads_per_level", "> 0", provenance_.roads_per_level);
  for (std::size_t c = 0; c < cells_.size(); ++c) {
    AccelCell& cell = cells_[c];
    const std::string where = "AccelDatabase cell (level " + std::to_string(c / speeds_mps_.size()) + ", speed " +
                              std::to_string(c % speeds_mps_.size()) + ")";
    Require(cell.runs() == provenance_.roads_per_level, where, std::to_string(provenance_.roads_per_level) + " roads", cell.runs());
    for (const double a : cell.a_max_per_road_mps2) {
      Require(std::isnan(a) || (std::isfinite(a) && a >= 0.0), where, "a_max >= 0 or NaN (failed run)", a);
    }
    cell.ComputeStatistics();
    Require(static_cast<int>(cell.failure_reasons.size()) == cell.failed_runs, where,
            std::to_string(cell.failed_runs) + " failure reasons", cell.failure_reasons.size());
  }
  fits_.resize(levels_s0_micro_m3_.size());
  for (std::size_t level = 0; level < levels_s0_micro_m3_.size(); ++level) {
    std::vector<double> x, y;
    for (std::size_t s = 0; s < speeds_mps_.size(); ++s) {
      if (std::isfinite(cell(level, s).mean_mps2)) {
        x.push_back(speeds_mps_[s]);
        y.push_back(cell(level, s).mean_mps2);
      }
    }
    if (x.size() >= 2) fits_[level] = FitMinimaxLine(x, y);
  }
}

double AccelDatabase::Statistic(const AccelCell& cell, const AccelLookupOptions& options) const {
  switch (options.statistic) {
    case AccelStatistic::kMean: return cell.mean_mps2;
    case AccelStatistic::kMeanPlusKSigma: return cell.mean_mps2 + options.k_sigma * cell.stddev_mps2;
    case AccelStatistic::kP90: return cell.p90_mps2;
    case AccelStatistic::kMax: return cell.max_mps2;
  }
  return kNaN;
}

AccelLookupResult AccelDatabase::Lookup(double speed_mps, double s0_micro_m3, const AccelLookupOptions& options) const {
  AccelLookupResult result;
  std::string why;
  if (!options.IsValid(&why)) {
    result.status = Status::Failure("invalid lookup options: " + why);
    return result;
  }
  if (empty()) {
    result.status = Status::Failure("database is empty");
    return result;
  }
  if (!(std::isfinite(speed_mps) && speed_mps >= 0.0)) {
    result.status = Status::Failure("speed must be finite and >= 0, got " + DescribeValue(speed_mps) + " m/s");
    return result;
  }
  if (!(std::isfinite(s0_micro_m3) && s0_micro_m3 >= 0.0)) {
    result.status = Status::Failure("S(Omega0) must be finite and >= 0, got " + DescribeValue(s0_micro_m3));
    return result;
  }
  if (speed_mps > speeds_mps_.back()) {
    result.status = Status::Failure("speed " + DescribeValue(speed_mps) + " m/s is above the database's top speed " +
                                    DescribeValue(speeds_mps_.back()) + " m/s");
    return result;
  }
  if (s0_micro_m3 > levels_s0_micro_m3_.back()) {
    result.status = Status::Failure("S(Omega0) " + DescribeValue(s0_micro_m3) + " is above the database's roughest level " +
                                    DescribeValue(levels_s0_micro_m3_.back()));
    result.beyond_vehicle = true;
    return result;
  }
  const Bracket in_level = Locate(levels_s0_micro_m3_, std::max(s0_micro_m3, levels_s0_micro_m3_.front()), true);
  const Bracket in_speed = Locate(speeds_mps_, std::max(speed_mps, speeds_mps_.front()), false);
  double value = 0.0;
  for (int dl = 0; dl <= 1; ++dl) {
    const double wl = dl == 0 ? 1.0 - in_level.weight : in_level.weight;
    if (wl == 0.0) continue;
    for (int ds = 0; ds <= 1; ++ds) {
      const double ws = ds == 0 ? 1.0 - in_speed.weight : in_speed.weight;
      if (ws == 0.0) continue;
      const std::size_t level = in_level.index + dl, speed = in_speed.index + ds;
      const AccelCell& c = cell(level, speed);
      if (c.failed_runs > 0) {
        result.status = Status::Failure("cell S(Omega0) " + DescribeValue(levels_s0_micro_m3_[level]) + " at " +
                                        DescribeValue(speeds_mps_[speed]) + " m/s has " +
                                        std::to_string(c.failed_runs) + " failed runs: treated as unsafe");
        result.beyond_vehicle = true;
        return result;
      }
      value += wl * ws * Statistic(c, options);
    }
  }
  result.a_mps2 = value;
  result.status = Status::Ok();
  return result;
}

SpeedForLimitResult AccelDatabase::MaxSpeedWithin(double accel_limit_mps2, double s0_micro_m3,
                                                  const AccelLookupOptions& options) const {
  SpeedForLimitResult result;
  if (!(std::isfinite(accel_limit_mps2) && accel_limit_mps2 > 0.0)) {
    result.status = Status::Failure("acceleration limit must be finite and > 0, got " + DescribeValue(accel_limit_mps2));
    return result;
  }
  double previous_speed = 0.0, previous_a = 0.0;
  for (std::size_t s = 0; s < speeds_mps_.size(); ++s) {
    const AccelLookupResult here = Lookup(speeds_mps_[s], s0_micro_m3, options);
    if (!here.status.ok) {
      result.status = Status::Failure(here.status.reason);
      return result;
    }
    if (here.a_mps2 > accel_limit_mps2) {
      if (s == 0) {
        result.speed_mps = 0.0;
        result.status = Status::Ok("limit exceeded already at the lowest grid speed " + DescribeValue(speeds_mps_[0]) + " m/s");
      } else {
        const double fraction = (accel_limit_mps2 - previous_a) / (here.a_mps2 - previous_a);
        result.speed_mps = previous_speed + fraction * (speeds_mps_[s] - previous_speed);
        result.status = Status::Ok();
      }
      return result;
    }
    previous_speed = speeds_mps_[s];
    previous_a = here.a_mps2;
  }
  result.speed_mps = speeds_mps_.back();
  result.at_grid_top = true;
  result.status = Status::Ok("limit not reached up to the top grid speed");
  return result;
}

std::vector<std::string> AccelDatabase::MonotonicityViolations() const {
  std::vector<std::string> violations;
  for (std::size_t level = 0; level < levels_s0_micro_m3_.size(); ++level) {
    for (std::size_t s = 0; s < speeds_mps_.size(); ++s) {
      const double here = cell(level, s).mean_mps2;
      if (s > 0 && here < cell(level, s - 1).mean_mps2) {
        violations.push_back("S0 " + DescribeValue(levels_s0_micro_m3_[level]) + ": mean falls from " + DescribeValue(speeds_mps_[s - 1]) +
                             " to " + DescribeValue(speeds_mps_[s]) + " m/s (" + DescribeValue(cell(level, s - 1).mean_mps2) +
                             " -> " + DescribeValue(here) + " m/s^2)");
      }
      if (level > 0 && here < cell(level - 1, s).mean_mps2) {
        violations.push_back("at " + DescribeValue(speeds_mps_[s]) + " m/s: mean falls from S0 " + DescribeValue(levels_s0_micro_m3_[level - 1]) +
                             " to " + DescribeValue(levels_s0_micro_m3_[level]) + " (" + DescribeValue(cell(level - 1, s).mean_mps2) +
                             " -> " + DescribeValue(here) + " m/s^2)");
      }
    }
  }
  return violations;
}

std::string AccelDatabaseToYaml(const AccelDatabase& database) {
  const AccelDatabaseProvenance& p = database.provenance();
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::Comment(
      "Acceleration database of terrain_speed_arbiter: max vertical chassis acceleration a_max [m/s^2]\n"
      "(gravity excluded) over random road pairs, per roughness level S(Omega0) [1e-6 m^3] (paper's\n"
      "two-slope PSD, Omega0 = 1/(2 pi) cycle/m) and speed [m/s]. Built by `tsa build-db`; see README.");
  out << YAML::BeginMap;
  out << YAML::Key << "format" << YAML::Value << kFormatName;
  out << YAML::Key << "format_version" << YAML::Value << p.format_version;
  out << YAML::Key << "vehicle" << YAML::Value << YAML::BeginMap << YAML::Key << "name" << YAML::Value << p.vehicle_name
      << YAML::Key << "sha256" << YAML::Value << p.vehicle_sha256 << YAML::EndMap;
  out << YAML::Key << "tool_version" << YAML::Value << p.tool_version;
  out << YAML::Key << "build_date_utc" << YAML::Value << p.build_date_utc;
  out << YAML::Key << "base_seed" << YAML::Value << p.base_seed;
  out << YAML::Key << "roads_per_level" << YAML::Value << p.roads_per_level;
  out << YAML::Key << "shard" << YAML::Value << p.shard;
  out << YAML::Key << "generator" << YAML::Value << (p.generator ? p.generator : YAML::Node(YAML::NodeType::Map));
  out << YAML::Key << "simulator" << YAML::Value << (p.simulator ? p.simulator : YAML::Node(YAML::NodeType::Map));
  out << YAML::Key << "levels_s0" << YAML::Value;
  EmitDoubles(out, database.levels_s0_micro_m3());
  out << YAML::Key << "speeds_mps" << YAML::Value;
  EmitDoubles(out, database.speeds_mps());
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
  std::ofstream file(path);
  if (!file) throw std::runtime_error("cannot write database file '" + path + "'");
  file << text;
  if (!file) throw std::runtime_error("error while writing database file '" + path + "'");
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
    if (p.format_version != kFormatVersion) {
      throw YamlFieldError("database.format_version: expected " + std::to_string(kFormatVersion) + ", got " +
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
    p.generator = YAML::Clone(YamlField(root, "generator", "database"));
    p.simulator = YAML::Clone(YamlField(root, "simulator", "database"));

    const std::vector<double> levels = YamlNumbers(YamlField(root, "levels_s0", "database"), "database.levels_s0");
    const std::vector<double> speeds = YamlNumbers(YamlField(root, "speeds_mps", "database"), "database.speeds_mps");
    if (!StrictlyIncreasingPositive(levels)) throw YamlFieldError("database.levels_s0: expected strictly increasing values > 0");
    if (!StrictlyIncreasingPositive(speeds)) throw YamlFieldError("database.speeds_mps: expected strictly increasing values > 0");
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
    if (!options.expected_vehicle_sha256.empty() && sha != options.expected_vehicle_sha256) {
      if (!options.allow_other_vehicle) {
        throw YamlFieldError("database was built for vehicle '" + database.provenance().vehicle_name + "' with sha256 " + sha +
                         ", expected " + options.expected_vehicle_sha256 + " (another vehicle or changed parameters)");
      }
      note = "database built for another vehicle (sha256 " + sha + "), accepted as told";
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
