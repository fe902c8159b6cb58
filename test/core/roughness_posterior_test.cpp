// The database read over the roughness an estimate allows (AccelStatistic::kPosteriorQuantile), and the
// distributions it is computed with.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "terrain_speed_arbiter/core/common/distributions.h"
#include "terrain_speed_arbiter/core/database/accel_database.h"
#include "terrain_speed_arbiter/core/roughness/road_psd.h"

namespace tsa {
namespace {

constexpr double kExponent = 0.5;  // a grows as S0^0.5 in the test database

// Levels 1 .. 4^10 x speeds 1, 5, 9 x 10 roads: a = 0.3 V (S0 / 64)^0.5 x exp(0.2 e_r), the same e_r
// on every cell, so that every cell has the same log deviation and the log mean is linear in ln S0.
AccelDatabase MakeDatabase() {
  AccelDatabaseProvenance provenance;
  provenance.vehicle_name = "vehicle_666";
  provenance.vehicle_sha256 = std::string(64, 'b');
  provenance.roads_per_level = 10;
  std::vector<double> levels;
  for (int l = 0; l <= 10; ++l) levels.push_back(std::pow(4.0, l));
  const std::vector<double> speeds = {1.0, 5.0, 9.0};
  std::mt19937_64 random(5);
  std::normal_distribution<double> normal;
  std::vector<double> e;
  for (int r = 0; r < 10; ++r) e.push_back(normal(random));
  std::vector<AccelCell> cells;
  for (const double s0 : levels) {
    for (const double v : speeds) {
      AccelCell cell;
      for (const double er : e) cell.a_max_per_road_mps2.push_back(0.3 * v * std::pow(s0 / 64.0, kExponent) * std::exp(0.2 * er));
      cells.push_back(cell);
    }
  }
  return AccelDatabase(provenance, levels, speeds, cells);
}

AccelLookupOptions Posterior(double q, double dof) {
  AccelLookupOptions options;
  options.statistic = AccelStatistic::kPosteriorQuantile;
  options.quantile = q;
  options.roughness_dof = dof;
  return options;
}

TEST(Distributions, StudentTInClosedFormMatchesTheIncompleteBeta) {
  for (int dof = 1; dof <= 12; ++dof) {
    const StudentT t(dof);
    for (const double x : {-7.0, -2.3, -1.0, -0.2, 0.0, 0.4, 1.5, 3.1, 12.0}) {
      EXPECT_NEAR(t.Cdf(x), StudentTCdf(x, dof), 1e-12) << "dof " << dof << " t " << x;
      const double h = 1e-5;
      EXPECT_NEAR(t.Pdf(x), (t.Cdf(x + h) - t.Cdf(x - h)) / (2.0 * h), 1e-8) << "dof " << dof << " t " << x;
    }
  }
  // A cell of many roads: the normal's value.
  EXPECT_NEAR(StudentT(4001).Cdf(1.6448536269514722), 0.95, 1e-4);
  EXPECT_THROW(StudentT(0), std::invalid_argument);
}

TEST(Distributions, GaussHermiteIntegratesTheNormalsMoments) {
  const NormalQuadrature rule = GaussHermiteNormal(16);
  double sum = 0.0, m2 = 0.0, m4 = 0.0, m6 = 0.0, m1 = 0.0;
  for (std::size_t i = 0; i < rule.nodes.size(); ++i) {
    const double z = rule.nodes[i], w = rule.weights[i];
    sum += w;
    m1 += w * z;
    m2 += w * z * z;
    m4 += w * std::pow(z, 4);
    m6 += w * std::pow(z, 6);
    if (i > 0) EXPECT_LT(rule.nodes[i - 1], z);
  }
  EXPECT_NEAR(sum, 1.0, 1e-14);
  EXPECT_NEAR(m1, 0.0, 1e-12);
  EXPECT_NEAR(m2, 1.0, 1e-12);
  EXPECT_NEAR(m4, 3.0, 1e-11);
  EXPECT_NEAR(m6, 15.0, 1e-10);
  EXPECT_THROW(GaussHermiteNormal(0), std::invalid_argument);
}

// P(a <= the value) over the roughness S = nu s0 / chi2_nu and the cell's predictive t, integrated
// independently: 4000 equal-probability bins of the exact chi-square.
double CoverageByIntegration(const AccelDatabase& db, double speed, double s0, double dof, double value) {
  const AccelCell& cell = db.cell(0, 1);  // every cell has the same log deviation
  const CriterionStatistics& st = cell.statistics[0];
  const double n = st.count;
  const double scale = st.log_stddev * std::sqrt(1.0 + 1.0 / n);
  const double log_mean_64 = db.cell(3, 1).statistics[0].log_mean + std::log(speed / 5.0);  // level 3 is S0 = 64
  const int bins = 4000;
  double p = 0.0;
  for (int b = 0; b < bins; ++b) {
    const double chi2 = ChiSquareQuantile((b + 0.5) / bins, dof);
    const double s = dof * s0 / chi2;
    p += StudentTCdf((std::log(value) - (log_mean_64 + kExponent * std::log(s / 64.0))) / scale, n - 1.0) / bins;
  }
  return p;
}

TEST(RoughnessPosterior, TheValueIsCoveredWithTheStatedProbabilityOverTheRoughnessAndTheRoad) {
  const AccelDatabase db = MakeDatabase();
  for (const double dof : {8.0, 55.0, 200.0}) {
    for (const double q : {0.6, 0.9, 0.99}) {
      const AccelLookupResult found = db.Lookup(5.0, 100.0, Posterior(q, dof));
      ASSERT_TRUE(found.status.ok) << found.status.reason;
      EXPECT_NEAR(CoverageByIntegration(db, 5.0, 100.0, dof, found.a_mps2), q, 2e-3) << "dof " << dof << " q " << q;
    }
  }
}

TEST(RoughnessPosterior, LiesBetweenTheKnownRoughnessAndTheProductOfTwoBounds) {
  const AccelDatabase db = MakeDatabase();
  const double q = 0.9;
  AccelLookupOptions known;
  known.statistic = AccelStatistic::kQuantile;
  known.quantile = q;
  AccelLookupOptions each = known;
  each.quantile = std::sqrt(q);
  for (const double dof : {8.0, 55.0, 200.0}) {
    RoadPsdEstimate estimate;
    estimate.status = Status::Ok();
    estimate.s0_micro_m3 = 64.0;
    estimate.degrees_of_freedom = dof;
    const double bound = RoughnessUpperBound(estimate, std::sqrt(q));
    const double posterior = db.Lookup(5.0, 64.0, Posterior(q, dof)).a_mps2;
    EXPECT_GT(posterior, db.Lookup(5.0, 64.0, known).a_mps2) << dof;
    EXPECT_LT(posterior, db.Lookup(5.0, bound, each).a_mps2) << dof;
  }
  // With the roughness known to a great many degrees of freedom, the cell's own predictive quantile.
  EXPECT_NEAR(db.Lookup(5.0, 64.0, Posterior(q, 1e9)).a_mps2, db.Lookup(5.0, 64.0, known).a_mps2, 1e-6);
  // It grows with speed and with the roughness, and falls as the estimate firms up.
  EXPECT_LT(db.Lookup(4.0, 64.0, Posterior(q, 55.0)).a_mps2, db.Lookup(6.0, 64.0, Posterior(q, 55.0)).a_mps2);
  EXPECT_LT(db.Lookup(5.0, 50.0, Posterior(q, 55.0)).a_mps2, db.Lookup(5.0, 80.0, Posterior(q, 55.0)).a_mps2);
  EXPECT_GT(db.Lookup(5.0, 64.0, Posterior(q, 20.0)).a_mps2, db.Lookup(5.0, 64.0, Posterior(q, 80.0)).a_mps2);
}

TEST(RoughnessPosterior, RoughnessBeyondTheDatabaseCountsAgainstTheSpeed) {
  const AccelDatabase db = MakeDatabase();
  const double top = db.levels_s0_micro_m3().back();
  // An estimate at the top level: half of the roughness it allows is beyond it.
  const AccelLookupResult at_top = db.Lookup(5.0, top, Posterior(0.9, 55.0));
  EXPECT_FALSE(at_top.status.ok);
  EXPECT_TRUE(at_top.beyond_vehicle);
  EXPECT_NE(at_top.status.reason.find("beyond the vehicle's database"), std::string::npos) << at_top.status.reason;
  // Near it, the share beyond raises the value above what the same estimate reads far from the top.
  const double near_top = db.Lookup(5.0, top / 2.0, Posterior(0.9, 20.0)).a_mps2;
  const double scaled = db.Lookup(5.0, top / 32.0, Posterior(0.9, 20.0)).a_mps2 * std::pow(16.0, kExponent);
  EXPECT_GT(near_top, scaled);
  // A cell with failed runs inside the roughness allowed: the same.
  std::vector<AccelCell> cells = db.cells();
  const std::size_t level_above = 6;  // S0 4096, above the estimate of 1500
  cells[level_above * 3 + 1].a_max_per_road_mps2[0] = std::numeric_limits<double>::quiet_NaN();
  cells[level_above * 3 + 1].failure_reasons = {"overturned"};
  const AccelDatabase failed(db.provenance(), db.levels_s0_micro_m3(), db.speeds_mps(), cells);
  const AccelLookupResult over_failed = failed.Lookup(5.0, 1500.0, Posterior(0.9, 8.0));
  EXPECT_FALSE(over_failed.status.ok);
  EXPECT_TRUE(over_failed.beyond_vehicle);
  EXPECT_NE(over_failed.status.reason.find("failed runs"), std::string::npos) << over_failed.status.reason;
}

TEST(RoughnessPosterior, OptionsWithoutDegreesOfFreedomAreRefused) {
  const AccelDatabase db = MakeDatabase();
  for (const double dof : {0.0, 1.5, std::nan(""), std::numeric_limits<double>::infinity()}) {
    const AccelLookupResult found = db.Lookup(5.0, 64.0, Posterior(0.9, dof));
    EXPECT_FALSE(found.status.ok) << dof;
    EXPECT_NE(found.status.reason.find("roughness_dof"), std::string::npos) << found.status.reason;
  }
  AccelStatistic parsed;
  ASSERT_TRUE(ParseAccelStatistic("posterior-quantile", &parsed));
  EXPECT_EQ(parsed, AccelStatistic::kPosteriorQuantile);
}

}  // namespace
}  // namespace tsa
