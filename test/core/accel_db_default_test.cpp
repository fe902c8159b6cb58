// The committed default database (config/accel_db_vehicle_666.yaml, built by `tsa build-db` with the
// defaults): it belongs to the reference vehicle, its cells rebuild exactly from its own provenance,
// fresh roads agree with it, and it grows with roughness.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>

#include "terrain_speed_arbiter/core/common/cpu_dispatch.h"
#include "terrain_speed_arbiter/core/common/sha256.h"
#include "terrain_speed_arbiter/core/database/accel_database.h"
#include "terrain_speed_arbiter/core/database/database_builder.h"
#include "terrain_speed_arbiter/core/database/standard_build.h"
#include "terrain_speed_arbiter/core/dynamics/vehicle_params.h"
#include "terrain_speed_arbiter/core/roughness/road_psd.h"

namespace tsa {
namespace {

const std::string kVehicle = std::string(TSA_SOURCE_DIR) + "/config/vehicle_666.yaml";
const std::string kDatabase = std::string(TSA_SOURCE_DIR) + "/config/accel_db_vehicle_666.yaml";

class DefaultDatabaseTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    AccelDatabaseLoadOptions options;
    options.expected_vehicle_sha256 = CanonicalYamlSha256(YAML::LoadFile(kVehicle));
    loaded_ = new AccelDatabaseLoadResult(LoadAccelDatabase(kDatabase, options));
  }
  static void TearDownTestSuite() { delete loaded_; }

  // Rebuilds one cell (level s0, one speed) with the file's own settings and seeds.
  static AccelCell Rebuild(double s0, double speed_mps, std::uint64_t base_seed, int roads = 0) {
    const AccelDatabase& db = loaded_->database;
    const StandardBuildSettings settings = StandardBuildSettings::FromProvenance(db.provenance());
    const VehicleParams params = LoadVehicleParams(kVehicle).params;
    const VehicleModel model(params);
    const Simulator simulator(model, settings.simulator);
    DatabaseGridOptions grid;
    grid.levels_s0_micro_m3 = {s0};
    grid.speeds_mps = {speed_mps};
    grid.roads_per_level = roads > 0 ? roads : db.provenance().roads_per_level;
    grid.base_seed = base_seed;
    grid.jobs = 2;
    const AccelDatabase one = BuildAccelDatabase(grid, db.provenance(), StandardRoadForSeed(settings), SimulatorRunnerFactory(simulator));
    return one.cell(0, 0);
  }

  static std::size_t LevelIndex(double s0) {
    const auto& levels = loaded_->database.levels_s0_micro_m3();
    for (std::size_t l = 0; l < levels.size(); ++l) {
      if (std::abs(levels[l] - s0) <= 1e-9 * s0) return l;
    }
    ADD_FAILURE() << "level " << s0 << " not in the database";
    return 0;
  }

  static AccelDatabaseLoadResult* loaded_;
};
AccelDatabaseLoadResult* DefaultDatabaseTest::loaded_ = nullptr;

TEST_F(DefaultDatabaseTest, LoadsForTheReferenceVehicleWithTheDefaultGrid) {
  ASSERT_TRUE(loaded_->status.ok) << loaded_->status.reason;
  const AccelDatabase& db = loaded_->database;
  EXPECT_EQ(db.provenance().vehicle_name, "vehicle_666");
  EXPECT_EQ(db.provenance().roads_per_level, 10);
  EXPECT_EQ(db.speeds_mps(), (std::vector<double>{1, 2, 3, 4, 5, 6, 7, 8, 9}));
  std::vector<double> expected_levels;
  for (const char c : std::string("ABCDEFGH")) {
    for (const double s0 : PaperSubLevelValues(c)) expected_levels.push_back(s0);
  }
  ASSERT_EQ(db.levels_s0_micro_m3().size(), expected_levels.size());
  for (std::size_t l = 0; l < expected_levels.size(); ++l) EXPECT_NEAR(db.levels_s0_micro_m3()[l], expected_levels[l], 1e-9 * expected_levels[l]);
  // The paper's six F levels are among them.
  for (const double s0 : PaperSubLevelValues('F')) LevelIndex(s0);
}

TEST_F(DefaultDatabaseTest, CellsRebuildExactlyFromTheFilesOwnSettings) {
  ASSERT_TRUE(loaded_->status.ok) << loaded_->status.reason;
  const AccelDatabase& db = loaded_->database;
  const struct {
    double s0;
    std::size_t speed_index;
  } cells[] = {{PaperSubLevelValues('F')[2], 4}, {PaperSubLevelValues('C')[1], 8}};
  // The file comes from the default build, and the default build gives the same bits whichever copy of the
  // dynamics' hot functions the CPU runs (run-time dispatch, cpu_dispatch.h): exact equality here checks the
  // x86-64-v3 copy against the baseline one that built the file. A core compiled for another instruction
  // set (build option terrain_speed_arbiter_CORE_MARCH, compile definition TSA_CORE_MARCH) fuses
  // multiplications and additions and sums Eigen's products in wider packets: the same physics, other last
  // digits, which a run over a rough road carries into a_max through the Newton iterations' tolerance. There
  // every road must agree to 1e-4 relative instead of exactly (-march=native on the development machine:
  // 7e-6; doc/performance.md, Build options).
  const bool default_instruction_set = std::string(TSA_CORE_MARCH).empty();
  std::cout << "dynamics instruction set: " << DynamicsInstructionSet() << "\n";
  double worst_relative = 0.0;
  for (const auto& c : cells) {
    const AccelCell rebuilt = Rebuild(c.s0, db.speeds_mps()[c.speed_index], db.provenance().base_seed);
    const AccelCell& stored = db.cell(LevelIndex(c.s0), c.speed_index);
    ASSERT_EQ(rebuilt.a_max_per_road_mps2.size(), stored.a_max_per_road_mps2.size());
    for (std::size_t r = 0; r < stored.a_max_per_road_mps2.size(); ++r) {
      const double want = stored.a_max_per_road_mps2[r], got = rebuilt.a_max_per_road_mps2[r];
      worst_relative = std::max(worst_relative, std::abs(got - want) / want);
      if (default_instruction_set) {
        EXPECT_EQ(got, want) << "S0 " << c.s0 << " road " << r;
      } else {
        EXPECT_NEAR(got, want, 1e-4 * want) << "S0 " << c.s0 << " road " << r << " (core built for -march=" << TSA_CORE_MARCH << ")";
      }
    }
  }
  if (!default_instruction_set) {
    std::cout << "core built for -march=" << TSA_CORE_MARCH << ": largest relative difference " << worst_relative << "\n";
  }
}

TEST_F(DefaultDatabaseTest, FreshRoadsAtAGridPointAgreeWithTheCellMean) {
  ASSERT_TRUE(loaded_->status.ok) << loaded_->status.reason;
  const AccelDatabase& db = loaded_->database;
  const double s0 = PaperSubLevelValues('F')[4];
  // 40 fresh roads (seeds not in the database): the comparison is then limited by the database's own
  // 10 roads per cell (their mean has a standard error of about 5% here), not by the check's.
  const AccelCell fresh = Rebuild(s0, 5.0, db.provenance().base_seed + 1, 40);
  const AccelCell& stored = db.cell(LevelIndex(s0), 4);
  ASSERT_EQ(fresh.failed_runs, 0);
  std::cout << "S0 " << s0 << " at 5 m/s: database mean " << stored.mean_mps2 << " (sd " << stored.stddev_mps2
            << "), fresh roads mean " << fresh.mean_mps2 << " (sd " << fresh.stddev_mps2 << ") m/s^2\n";
  EXPECT_NEAR(fresh.mean_mps2, stored.mean_mps2, 0.10 * stored.mean_mps2);
}

TEST_F(DefaultDatabaseTest, LookupEqualsTheCellsAtGridPoints) {
  ASSERT_TRUE(loaded_->status.ok) << loaded_->status.reason;
  const AccelDatabase& db = loaded_->database;
  for (std::size_t l = 0; l < db.levels_s0_micro_m3().size(); l += 5) {
    for (std::size_t s = 0; s < db.speeds_mps().size(); ++s) {
      if (db.cell(l, s).failed_runs > 0) continue;
      const AccelLookupResult found = db.Lookup(db.speeds_mps()[s], db.levels_s0_micro_m3()[l]);
      ASSERT_TRUE(found.status.ok) << found.status.reason;
      EXPECT_DOUBLE_EQ(found.a_mps2, db.cell(l, s).mean_mps2);
    }
  }
}

TEST_F(DefaultDatabaseTest, GrowsFromClassToClassAtEverySpeed) {
  ASSERT_TRUE(loaded_->status.ok) << loaded_->status.reason;
  const AccelDatabase& db = loaded_->database;
  const auto violations = db.MonotonicityViolations();
  std::cout << violations.size() << " cells where the mean is not monotone (level to level or speed to speed):\n";
  for (const auto& v : violations) std::cout << "  " << v << "\n";
  // Between classes (a factor 4 in S(Omega0)) the mean must grow wherever both cells hold data.
  for (std::size_t l = 0; l + 6 < db.levels_s0_micro_m3().size(); ++l) {
    for (std::size_t s = 0; s < db.speeds_mps().size(); ++s) {
      const AccelCell& low = db.cell(l, s);
      const AccelCell& high = db.cell(l + 6, s);
      if (low.failed_runs > 0 || high.failed_runs > 0) continue;
      EXPECT_GT(high.mean_mps2, low.mean_mps2) << "S0 " << db.levels_s0_micro_m3()[l] << " -> " << db.levels_s0_micro_m3()[l + 6] << " at "
                                               << db.speeds_mps()[s] << " m/s";
    }
  }
}

}  // namespace
}  // namespace tsa
