#include "terrain_speed_arbiter/core/database/database_builder.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <random>
#include <set>
#include <stdexcept>

namespace tsa {
namespace {

// A road whose heights scale with sqrt(S0), and a "simulator" whose a_max grows with speed and the
// road's largest height: enough structure to check bookkeeping, not physics.
TrackProfiles FakeRoad(double s0, std::uint64_t seed) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  TrackProfiles road;
  road.ds_m = 0.1;
  for (int i = 0; i < 200; ++i) {
    road.z_left_m.push_back(1e-3 * std::sqrt(s0) * unit(random));
    road.z_right_m.push_back(1e-3 * std::sqrt(s0) * unit(random));
  }
  return road;
}

RoadRun FakeRun(const TrackProfiles& road, double speed_mps) {
  double peak = 0.0;
  for (std::size_t i = 0; i < road.size(); ++i) peak = std::max({peak, std::abs(road.z_left_m[i]), std::abs(road.z_right_m[i])});
  return RoadRun{Status::Ok(), 10.0 * peak * speed_mps};
}

RoadRunnerFactory FakeFactory() {
  return [] { return RoadRunner(FakeRun); };
}

DatabaseGridOptions SmallGrid() {
  DatabaseGridOptions options;
  options.levels_s0_micro_m3 = {16, 64, 256, 1024, 4096};
  options.speeds_mps = {1, 3, 5, 7, 9};
  options.roads_per_level = 6;
  options.base_seed = 99;
  return options;
}

AccelDatabaseProvenance TestProvenance() {
  AccelDatabaseProvenance provenance;
  provenance.vehicle_name = "fake";
  provenance.vehicle_sha256 = std::string(64, 'f');
  provenance.tool_version = "test";
  provenance.generator = YAML::Load("{model: fake}");
  provenance.simulator = YAML::Load("{model: fake}");
  return provenance;
}

void ExpectSameCells(const AccelDatabase& a, const AccelDatabase& b) {
  ASSERT_EQ(a.levels_s0_micro_m3(), b.levels_s0_micro_m3());
  ASSERT_EQ(a.speeds_mps(), b.speeds_mps());
  for (std::size_t c = 0; c < a.cells().size(); ++c) {
    EXPECT_EQ(a.cells()[c].a_max_per_road_mps2, b.cells()[c].a_max_per_road_mps2) << "cell " << c;
  }
}

TEST(RoadSeed, DiffersPerLevelAndRoadAndIsStable) {
  std::set<std::uint64_t> seeds;
  for (const double s0 : {16.0, 64.0, 4096.0}) {
    for (int road = 0; road < 10; ++road) seeds.insert(RoadSeed(1, s0, road));
  }
  EXPECT_EQ(seeds.size(), 30u);
  EXPECT_EQ(RoadSeed(1, 64.0, 3), RoadSeed(1, 64.0, 3));
  EXPECT_NE(RoadSeed(1, 64.0, 3), RoadSeed(2, 64.0, 3));
}

TEST(ShardLevels, SlicesCoverEveryLevelOnce) {
  std::vector<int> count(11, 0);
  for (int shard = 0; shard < 4; ++shard) {
    for (const std::size_t l : ShardLevels(11, shard, 4)) ++count[l];
  }
  for (const int c : count) EXPECT_EQ(c, 1);
}

TEST(BuildAccelDatabase, ResultDoesNotDependOnTheNumberOfThreads) {
  DatabaseGridOptions options = SmallGrid();
  const AccelDatabase one = BuildAccelDatabase(options, TestProvenance(), FakeRoad, FakeFactory());
  options.jobs = 3;
  const AccelDatabase three = BuildAccelDatabase(options, TestProvenance(), FakeRoad, FakeFactory());
  ExpectSameCells(one, three);
  EXPECT_EQ(one.provenance().shard, "all");
  EXPECT_EQ(one.provenance().roads_per_level, 6);
  EXPECT_EQ(one.provenance().base_seed, 99u);
  EXPECT_TRUE(one.MonotonicityViolations().empty());
}

TEST(BuildAccelDatabase, UsesTheSameRoadsAtEverySpeedOfALevel) {
  const AccelDatabase db = BuildAccelDatabase(SmallGrid(), TestProvenance(), FakeRoad, FakeFactory());
  for (int road = 0; road < 6; ++road) {
    // FakeRun is linear in speed, so the same road gives a_max(9) = 9 a_max(1).
    EXPECT_NEAR(db.cell(2, 4).a_max_per_road_mps2[road], 9.0 * db.cell(2, 0).a_max_per_road_mps2[road], 1e-12);
  }
}

TEST(BuildAccelDatabase, AnyCellCanBeRebuiltAlone) {
  const AccelDatabase full = BuildAccelDatabase(SmallGrid(), TestProvenance(), FakeRoad, FakeFactory());
  DatabaseGridOptions alone = SmallGrid();
  alone.levels_s0_micro_m3 = {1024};
  alone.speeds_mps = {7};
  const AccelDatabase one_cell = BuildAccelDatabase(alone, TestProvenance(), FakeRoad, FakeFactory());
  EXPECT_EQ(one_cell.cell(0, 0).a_max_per_road_mps2, full.cell(3, 3).a_max_per_road_mps2);
}

TEST(MergeAccelDatabases, MergedShardsEqualTheSingleBuild) {
  const AccelDatabase single = BuildAccelDatabase(SmallGrid(), TestProvenance(), FakeRoad, FakeFactory());
  std::vector<AccelDatabase> shards;
  for (int i = 0; i < 3; ++i) {
    DatabaseGridOptions options = SmallGrid();
    options.shard_index = i;
    options.shard_count = 3;
    shards.push_back(BuildAccelDatabase(options, TestProvenance(), FakeRoad, FakeFactory()));
    EXPECT_EQ(shards.back().provenance().shard, std::to_string(i) + "/3");
  }
  std::swap(shards[0], shards[2]);  // order of the files does not matter
  const AccelDatabase merged = MergeAccelDatabases(shards);
  ExpectSameCells(merged, single);
  EXPECT_EQ(merged.provenance().shard, "all");
  // Also through the file form, as db-merge does.
  std::vector<AccelDatabase> reloaded;
  for (const auto& shard : shards) reloaded.push_back(ParseAccelDatabase(AccelDatabaseToYaml(shard)).database);
  ExpectSameCells(MergeAccelDatabases(reloaded), single);
}

TEST(MergeAccelDatabases, RefusesIncompleteDuplicatedOrForeignShards) {
  std::vector<AccelDatabase> shards;
  for (int i = 0; i < 2; ++i) {
    DatabaseGridOptions options = SmallGrid();
    options.shard_index = i;
    options.shard_count = 2;
    shards.push_back(BuildAccelDatabase(options, TestProvenance(), FakeRoad, FakeFactory()));
  }
  EXPECT_THROW(MergeAccelDatabases({shards[0]}), std::invalid_argument);
  EXPECT_THROW(MergeAccelDatabases({shards[0], shards[0]}), std::invalid_argument);
  EXPECT_THROW(MergeAccelDatabases({}), std::invalid_argument);
  DatabaseGridOptions other_seed = SmallGrid();
  other_seed.base_seed = 100;
  other_seed.shard_index = 1;
  other_seed.shard_count = 2;
  EXPECT_THROW(MergeAccelDatabases({shards[0], BuildAccelDatabase(other_seed, TestProvenance(), FakeRoad, FakeFactory())}),
               std::invalid_argument);
  const AccelDatabase single = BuildAccelDatabase(SmallGrid(), TestProvenance(), FakeRoad, FakeFactory());
  EXPECT_THROW(MergeAccelDatabases({single, single}), std::invalid_argument);
}

TEST(BuildAccelDatabase, FailedAndThrowingRunsAreRecordedNotDropped) {
  RoadRunnerFactory flaky = [] {
    return RoadRunner([](const TrackProfiles& road, double speed_mps) {
      if (speed_mps > 8.0) throw std::runtime_error("Newton did not converge");
      if (speed_mps > 6.0 && road.z_left_m[0] > 0.0) return RoadRun{Status::Failure("wheel lift-off blow-up")};
      return FakeRun(road, speed_mps);
    });
  };
  const AccelDatabase db = BuildAccelDatabase(SmallGrid(), TestProvenance(), FakeRoad, flaky);
  const AccelCell& top = db.cell(0, 4);
  EXPECT_EQ(top.failed_runs, 6);
  EXPECT_NE(top.failure_reasons[0].find("Newton did not converge"), std::string::npos);
  EXPECT_TRUE(std::isnan(top.mean_mps2));
  int failed_at_7 = 0;
  for (std::size_t l = 0; l < db.levels_s0_micro_m3().size(); ++l) failed_at_7 += db.cell(l, 3).failed_runs;
  EXPECT_GT(failed_at_7, 0);
  EXPECT_FALSE(db.Lookup(9.0, 64.0).status.ok);
  EXPECT_TRUE(db.Lookup(5.0, 64.0).status.ok);
  // The failures survive the file.
  const auto reloaded = ParseAccelDatabase(AccelDatabaseToYaml(db));
  ASSERT_TRUE(reloaded.status.ok) << reloaded.status.reason;
  EXPECT_EQ(reloaded.database.cell(0, 4).failed_runs, 6);
  EXPECT_EQ(reloaded.database.cell(0, 4).failure_reasons, top.failure_reasons);
}

TEST(BuildAccelDatabase, RejectsInvalidOptions) {
  DatabaseGridOptions options = SmallGrid();
  options.jobs = 0;
  EXPECT_THROW(BuildAccelDatabase(options, TestProvenance(), FakeRoad, FakeFactory()), std::invalid_argument);
  options = SmallGrid();
  options.shard_index = 3;
  options.shard_count = 3;
  EXPECT_THROW(BuildAccelDatabase(options, TestProvenance(), FakeRoad, FakeFactory()), std::invalid_argument);
  options = SmallGrid();
  options.shard_index = 5;
  options.shard_count = 6;  // 5 levels: slice 5 of 6 is empty
  EXPECT_THROW(BuildAccelDatabase(options, TestProvenance(), FakeRoad, FakeFactory()), std::invalid_argument);
  options = SmallGrid();
  options.speeds_mps = {3, 1};
  EXPECT_THROW(BuildAccelDatabase(options, TestProvenance(), FakeRoad, FakeFactory()), std::invalid_argument);
}

}  // namespace
}  // namespace tsa
