#include "terrain_speed_arbiter/core/database/accel_database.h"

#include <algorithm>
#include <atomic>
#include <cstring>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "terrain_speed_arbiter/core/common/check.h"
#include "terrain_speed_arbiter/core/common/distributions.h"
#include "terrain_speed_arbiter/core/common/yaml_fields.h"
#include "accel_database_internal.h"

namespace tsa {
namespace {

using accel_database_internal::StrictlyIncreasingPositive;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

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

// StudentTQuantile for a cell's count: a lookup reads a few cells, a decision makes hundreds of lookups,
// and they come with the same few (probability, degrees of freedom), each a root search of the incomplete
// beta function. The last few answers are kept per thread (the database is shared by threads).
double CellStudentTQuantile(double probability, double dof) {
  struct Entry {
    double probability = 0.0;  // never a valid probability: an empty entry matches nothing
    double dof = 0.0;
    double t = 0.0;
  };
  constexpr std::size_t kEntries = 8;
  thread_local Entry entries[kEntries];
  thread_local std::size_t next = 0;
  for (const Entry& entry : entries) {
    if (entry.probability == probability && entry.dof == dof) return entry.t;
  }
  const double t = StudentTQuantile(probability, dof);
  entries[next] = Entry{probability, dof, t};
  next = (next + 1) % kEntries;
  return t;
}

}  // namespace

std::string ToString(AccelStatistic statistic) {
  switch (statistic) {
    case AccelStatistic::kMean: return "mean";
    case AccelStatistic::kMeanPlusKSigma: return "mean+ksigma";
    case AccelStatistic::kP90: return "p90";
    case AccelStatistic::kMax: return "max";
    case AccelStatistic::kQuantile: return "quantile";
    case AccelStatistic::kPosteriorQuantile: return "posterior-quantile";
  }
  return "unknown";
}

bool ParseAccelStatistic(const std::string& name, AccelStatistic* statistic) {
  for (const AccelStatistic candidate : {AccelStatistic::kMean, AccelStatistic::kMeanPlusKSigma,
                                         AccelStatistic::kP90, AccelStatistic::kMax, AccelStatistic::kQuantile,
                                         AccelStatistic::kPosteriorQuantile}) {
    if (name == ToString(candidate)) {
      *statistic = candidate;
      return true;
    }
  }
  return false;
}

namespace {

CriterionStatistics StatisticsOf(const std::vector<double>& values) {
  CriterionStatistics st;
  std::vector<double> good;
  for (const double v : values) {
    if (std::isfinite(v)) good.push_back(v);
  }
  st.count = static_cast<int>(good.size());
  if (good.empty()) return st;
  const double n = static_cast<double>(good.size());
  double sum = 0.0, log_sum = 0.0;
  for (const double v : good) {
    sum += v;
    log_sum += std::log(std::max(v, 1e-12));
  }
  st.mean = sum / n;
  st.log_mean = log_sum / n;
  double squares = 0.0, log_squares = 0.0;
  for (const double v : good) {
    squares += (v - st.mean) * (v - st.mean);
    const double d = std::log(std::max(v, 1e-12)) - st.log_mean;
    log_squares += d * d;
  }
  st.stddev = good.size() > 1 ? std::sqrt(squares / (n - 1.0)) : 0.0;
  st.log_stddev = good.size() > 1 ? std::sqrt(log_squares / (n - 1.0)) : 0.0;
  std::sort(good.begin(), good.end());
  st.max = good.back();
  const double position = 0.9 * (n - 1.0);
  const std::size_t below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, good.size() - 1);
  st.p90 = good[below] + (position - static_cast<double>(below)) * (good[above] - good[below]);
  return st;
}

}  // namespace

const std::vector<double>& AccelCell::PerRoad(RideCriterion criterion) const {
  return criterion == RideCriterion::kPeak ? a_max_per_road_mps2 : other_per_road[static_cast<int>(criterion)];
}

std::vector<double>& AccelCell::PerRoad(RideCriterion criterion) {
  return criterion == RideCriterion::kPeak ? a_max_per_road_mps2 : other_per_road[static_cast<int>(criterion)];
}

void AccelCell::ComputeStatistics() {
  failed_runs = 0;
  for (const double a : a_max_per_road_mps2) {
    if (!std::isfinite(a)) ++failed_runs;
  }
  for (const RideCriterion c : AllRideCriteria()) {
    statistics[static_cast<int>(c)] = StatisticsOf(PerRoad(c));
  }
  const CriterionStatistics& peak = statistics[static_cast<int>(RideCriterion::kPeak)];
  mean_mps2 = peak.mean;
  stddev_mps2 = peak.stddev;
  max_mps2 = peak.max;
  p90_mps2 = peak.p90;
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
  if (!(quantile > 0.0 && quantile < 1.0)) return Invalid(why, "quantile must be in (0, 1), got " + DescribeValue(quantile));
  if (statistic == AccelStatistic::kPosteriorQuantile && !(std::isfinite(roughness_dof) && roughness_dof >= 2.0)) {
    return Invalid(why, "roughness_dof of posterior-quantile must be finite and >= 2, got " + DescribeValue(roughness_dof));
  }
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
  static std::atomic<std::uint64_t> next_id{1};
  id_ = next_id++;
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
    for (const RideCriterion criterion : AllRideCriteria()) {
      const std::vector<double>& values = cell.PerRoad(criterion);
      if (criterion == RideCriterion::kPeak) continue;
      const bool held = !values.empty();
      if (c == 0) has_criterion_[static_cast<int>(criterion)] = held;
      Require(held == has_criterion_[static_cast<int>(criterion)], where + " " + CriterionKey(criterion),
              has_criterion_[static_cast<int>(criterion)] ? "per-road values as in the first cell" : "none, as in the first cell",
              values.size());
      if (!held) continue;
      Require(values.size() == cell.a_max_per_road_mps2.size(), where + " " + CriterionKey(criterion), std::to_string(cell.runs()) + " roads",
              values.size());
      for (std::size_t r = 0; r < values.size(); ++r) {
        const bool failed = std::isnan(cell.a_max_per_road_mps2[r]);
        Require(failed ? std::isnan(values[r]) : (std::isfinite(values[r]) && values[r] >= 0.0), where + " " + CriterionKey(criterion),
                failed ? "NaN where a_max is (a failed run)" : "a finite value >= 0", values[r]);
      }
    }
    cell.ComputeStatistics();
    Require(static_cast<int>(cell.failure_reasons.size()) == cell.failed_runs, where,
            std::to_string(cell.failed_runs) + " failure reasons", cell.failure_reasons.size());
  }
  has_criterion_[static_cast<int>(RideCriterion::kPeak)] = true;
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
  const CriterionStatistics& st = cell.statistics[static_cast<int>(options.criterion)];
  switch (options.statistic) {
    case AccelStatistic::kMean: return st.mean;
    case AccelStatistic::kMeanPlusKSigma: return st.mean + options.k_sigma * st.stddev;
    case AccelStatistic::kP90: return st.p90;
    case AccelStatistic::kMax: return st.max;
    case AccelStatistic::kQuantile: {
      if (st.count < 2) return kNaN;
      const double n = st.count;
      return std::exp(st.log_mean + CellStudentTQuantile(options.quantile, n - 1.0) * st.log_stddev * std::sqrt(1.0 + 1.0 / n));
    }
    case AccelStatistic::kPosteriorQuantile: return kNaN;  // not a statistic of one cell: PosteriorQuantile
  }
  return kNaN;
}

std::string AccelDatabase::CriterionNames() const {
  std::string names;
  for (const RideCriterion c : AllRideCriteria()) {
    if (!HasCriterion(c)) continue;
    names += (names.empty() ? "" : ", ") + std::string(CriterionKey(c));
  }
  return names;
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
  if (!HasCriterion(options.criterion)) {
    result.status = Status::Failure(std::string("the database holds no ") + CriterionKey(options.criterion) + " (it holds " +
                                    CriterionNames() + ")");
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
  if (options.statistic == AccelStatistic::kPosteriorQuantile) return PosteriorQuantile(speed_mps, s0_micro_m3, options);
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
      const double statistic = Statistic(c, options);
      if (!std::isfinite(statistic)) {
        result.status = Status::Failure("cell S(Omega0) " + DescribeValue(levels_s0_micro_m3_[level]) + " at " +
                                        DescribeValue(speeds_mps_[speed]) + " m/s has no " + ToString(options.statistic) + " of " +
                                        CriterionKey(options.criterion) + " (too few roads)");
        return result;
      }
      value += wl * ws * statistic;
    }
  }
  result.a_mps2 = value;
  result.status = Status::Ok();
  return result;
}

namespace {
// One roughness of the posterior: the cell's predictive distribution of ln(value) there.
struct PosteriorComponent {
  double weight = 0.0;
  double log_mean = 0.0;
  double log_scale = 0.0;  // log deviation x sqrt(1 + 1/n)
};

constexpr int kPosteriorNodes = 16;

const NormalQuadrature& PosteriorRule() {
  static const NormalQuadrature rule = GaussHermiteNormal(kPosteriorNodes);
  return rule;
}

// The last posterior quantiles found, per thread: a decision reads the same windows' roughness at the same
// speeds as the decision before it, and each is a root search over 16 roughnesses. Direct-mapped by a hash
// of the key; only successful lookups are kept.
struct PosteriorMemo {
  std::uint64_t database_id = 0;  // 0: empty
  double speed_mps = 0.0, s0_micro_m3 = 0.0, dof = 0.0, quantile = 0.0;
  int criterion = 0;
  double a_mps2 = 0.0;
};
constexpr std::size_t kPosteriorMemoEntries = 1024;

std::uint64_t Bits(double value) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &value, sizeof bits);
  return bits;
}

PosteriorMemo& PosteriorMemoSlot(std::uint64_t database_id, double speed_mps, double s0_micro_m3, const AccelLookupOptions& options) {
  thread_local std::vector<PosteriorMemo> memo(kPosteriorMemoEntries);
  std::uint64_t h = database_id * 0x9E3779B97F4A7C15ull;
  for (const std::uint64_t part : {Bits(speed_mps), Bits(s0_micro_m3), Bits(options.roughness_dof), Bits(options.quantile),
                                   static_cast<std::uint64_t>(options.criterion)}) {
    h = (h ^ part) * 0x100000001B3ull;
    h ^= h >> 29;
  }
  return memo[h % kPosteriorMemoEntries];
}
}  // namespace

AccelLookupResult AccelDatabase::PosteriorQuantile(double speed_mps, double s0_micro_m3, const AccelLookupOptions& options) const {
  AccelLookupResult result;
  PosteriorMemo& slot = PosteriorMemoSlot(id_, speed_mps, s0_micro_m3, options);
  if (slot.database_id == id_ && slot.speed_mps == speed_mps && slot.s0_micro_m3 == s0_micro_m3 && slot.dof == options.roughness_dof &&
      slot.quantile == options.quantile && slot.criterion == static_cast<int>(options.criterion)) {
    result.a_mps2 = slot.a_mps2;
    result.status = Status::Ok();
    return result;
  }
  result = SolvePosteriorQuantile(speed_mps, s0_micro_m3, options);
  if (result.status.ok) {
    slot = PosteriorMemo{id_, speed_mps, s0_micro_m3, options.roughness_dof, options.quantile, static_cast<int>(options.criterion),
                         result.a_mps2};
  }
  return result;
}

AccelLookupResult AccelDatabase::SolvePosteriorQuantile(double speed_mps, double s0_micro_m3, const AccelLookupOptions& options) const {
  AccelLookupResult result;
  const NormalQuadrature& rule = PosteriorRule();
  const double nu = options.roughness_dof;
  const double wh = std::sqrt(2.0 / (9.0 * nu));  // chi2_nu ~ nu (1 - 2 / (9 nu) + z wh)^3, z standard normal
  const Bracket in_speed = Locate(speeds_mps_, std::max(speed_mps, speeds_mps_.front()), false);
  std::array<PosteriorComponent, kPosteriorNodes> parts;
  std::size_t count = 0;
  double known_weight = 0.0;
  int roads = std::numeric_limits<int>::max();
  std::string above_top, failed_cell;  // why some of the roughness allowed is beyond the database
  for (int k = 0; k < kPosteriorNodes; ++k) {
    const double base = 1.0 - 2.0 / (9.0 * nu) + rule.nodes[k] * wh;
    const double s0 = base > 0.0 ? s0_micro_m3 / (base * base * base) : std::numeric_limits<double>::infinity();
    if (!(s0 <= levels_s0_micro_m3_.back())) {
      above_top = "S(Omega0) above the database's roughest level " + DescribeValue(levels_s0_micro_m3_.back());
      continue;
    }
    const Bracket in_level = Locate(levels_s0_micro_m3_, std::max(s0, levels_s0_micro_m3_.front()), true);
    PosteriorComponent part;
    part.weight = rule.weights[k];
    double log_sd = 0.0;
    bool failed = false;
    for (int dl = 0; dl <= 1 && !failed; ++dl) {
      const double wl = dl == 0 ? 1.0 - in_level.weight : in_level.weight;
      if (wl == 0.0) continue;
      for (int ds = 0; ds <= 1; ++ds) {
        const double ws = ds == 0 ? 1.0 - in_speed.weight : in_speed.weight;
        if (ws == 0.0) continue;
        const AccelCell& c = cell(in_level.index + dl, in_speed.index + ds);
        if (c.failed_runs > 0) {
          failed = true;
          if (failed_cell.empty()) {
            failed_cell = "cell S(Omega0) " + DescribeValue(levels_s0_micro_m3_[in_level.index + dl]) + " at " +
                     DescribeValue(speeds_mps_[in_speed.index + ds]) + " m/s has " + std::to_string(c.failed_runs) + " failed runs";
          }
          break;
        }
        const CriterionStatistics& st = c.statistics[static_cast<int>(options.criterion)];
        if (st.count < 2 || !std::isfinite(st.log_mean) || !std::isfinite(st.log_stddev)) {
          result.status = Status::Failure("cell S(Omega0) " + DescribeValue(levels_s0_micro_m3_[in_level.index + dl]) + " at " +
                                          DescribeValue(speeds_mps_[in_speed.index + ds]) + " m/s has no posterior-quantile of " +
                                          CriterionKey(options.criterion) + " (too few roads)");
          return result;
        }
        roads = std::min(roads, st.count);
        part.log_mean += wl * ws * st.log_mean;
        log_sd += wl * ws * st.log_stddev;
      }
    }
    if (failed) continue;
    known_weight += part.weight;
    part.log_scale = std::max(log_sd * std::sqrt(1.0 + 1.0 / roads), 1e-9);
    parts[count++] = part;
  }
  const double q = options.quantile;
  const auto beyond_database = [&result, &above_top, &failed_cell, q]() {
    const std::string why = above_top + (above_top.empty() || failed_cell.empty() ? "" : "; ") + failed_cell;
    result.status = Status::Failure("a probability of at least " + DescribeValue(1.0 - q) +
                                    " that the road is beyond the vehicle's database: " + why);
    result.beyond_vehicle = true;
    return result;
  };
  if (count == 0 || known_weight <= q) return beyond_database();
  // ln(value) with P = sum w_k T((x - m_k) / s_k) = q: between the components' own quantiles (widened
  // above while the roughness beyond the database takes its share), by Newton's steps kept in the bracket.
  const StudentT t(roads - 1);
  const double t_q = CellStudentTQuantile(q, roads - 1.0);
  double low = std::numeric_limits<double>::infinity(), high = -low, widest = 0.0;
  for (std::size_t k = 0; k < count; ++k) {
    low = std::min(low, parts[k].log_mean + t_q * parts[k].log_scale);
    high = std::max(high, parts[k].log_mean + t_q * parts[k].log_scale);
    widest = std::max(widest, parts[k].log_scale);
  }
  const auto probability = [&](double x, double* density) {
    double p = 0.0, d = 0.0;
    for (std::size_t k = 0; k < count; ++k) {
      double pdf = 0.0;
      p += parts[k].weight * t.CdfAndPdf((x - parts[k].log_mean) / parts[k].log_scale, &pdf);
      d += parts[k].weight * pdf / parts[k].log_scale;
    }
    *density = d;
    return p;
  };
  double density = 0.0;
  for (int i = 0; i < 200 && probability(high, &density) < q; ++i) high += widest;
  if (probability(high, &density) < q) return beyond_database();
  // Start from the mean component's quantile: the mixture's is near it.
  double start = 0.0, total = 0.0;
  for (std::size_t k = 0; k < count; ++k) {
    start += parts[k].weight * (parts[k].log_mean + t_q * parts[k].log_scale);
    total += parts[k].weight;
  }
  double x = std::min(std::max(start / total, low), high);
  for (int i = 0; i < 100 && high - low > 1e-12; ++i) {
    const double p = probability(x, &density);
    if (std::fabs(p - q) < 1e-11) break;
    (p < q ? low : high) = x;
    const double newton = density > 0.0 ? x - (p - q) / density : 0.5 * (low + high);
    x = newton > low && newton < high ? newton : 0.5 * (low + high);
  }
  result.a_mps2 = std::exp(x);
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

}  // namespace tsa
