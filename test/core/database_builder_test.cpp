#include "terrain_speed_arbiter/core/database/database_builder.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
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

// The message of the std::invalid_argument MergeAccelDatabases throws ("" when it does not).
std::string MergeRefusal(const std::vector<AccelDatabase>& shards, const std::vector<std::string>& names = {}) {
  try {
    MergeAccelDatabases(shards, names);
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "";
}

std::vector<AccelDatabase> Slices(DatabaseGridOptions options, int count, AccelDatabaseProvenance provenance = TestProvenance()) {
  std::vector<AccelDatabase> slices;
  options.shard_count = count;
  for (int i = 0; i < count; ++i) {
    options.shard_index = i;
    slices.push_back(BuildAccelDatabase(options, provenance, FakeRoad, FakeFactory()));
  }
  return slices;
}

TEST(MergeAccelDatabases, NamesTheMissingSliceWithItsLevels) {
  const std::vector<AccelDatabase> slices = Slices(SmallGrid(), 3);
  const std::string refusal = MergeRefusal({slices[0], slices[2]});
  EXPECT_NE(refusal.find("missing slice(s) 1/3 (S(Omega0) 64, 4096)"), std::string::npos) << refusal;
  EXPECT_NE(MergeRefusal({slices[1]}).find("0/3 (S(Omega0) 16, 1024); 2/3 (S(Omega0) 256)"), std::string::npos);
  EXPECT_FALSE(MergeRefusal({}).empty());
}

TEST(MergeAccelDatabases, RefusesADuplicatedSliceOrAFullBuild) {
  const std::vector<AccelDatabase> slices = Slices(SmallGrid(), 2);
  EXPECT_NE(MergeRefusal({slices[0], slices[0]}, {"a.yaml", "b.yaml"}).find("slice 0/2 is given twice: 'a.yaml' and 'b.yaml'"),
            std::string::npos);
  const AccelDatabase single = BuildAccelDatabase(SmallGrid(), TestProvenance(), FakeRoad, FakeFactory());
  EXPECT_NE(MergeRefusal({single, single}).find("not a slice of a sharded build (shard: all)"), std::string::npos);
}

TEST(MergeAccelDatabases, RefusesASliceOfAnotherRecipeOrVehicleWithTheReason) {
  const std::vector<AccelDatabase> slices = Slices(SmallGrid(), 2);
  const auto refusal_with_second = [&](DatabaseGridOptions options, AccelDatabaseProvenance provenance) {
    return MergeRefusal({slices[0], Slices(options, 2, provenance)[1]}, {"shard_0.yaml", "shard_1.yaml"});
  };
  AccelDatabaseProvenance other_vehicle = TestProvenance();
  other_vehicle.vehicle_name = "heavier";
  other_vehicle.vehicle_sha256 = std::string(64, 'e');
  EXPECT_NE(refusal_with_second(SmallGrid(), other_vehicle).find("'shard_1.yaml' is not a slice of the build 'shard_0.yaml' is from: "
                                                                 "another vehicle ('heavier'"),
            std::string::npos);
  DatabaseGridOptions options = SmallGrid();
  options.base_seed = 100;
  EXPECT_NE(refusal_with_second(options, TestProvenance()).find("another recipe (base seed 100 against 99)"), std::string::npos);
  options = SmallGrid();
  options.roads_per_level = 5;
  EXPECT_NE(refusal_with_second(options, TestProvenance()).find("5 roads per level against 6"), std::string::npos);
  options = SmallGrid();
  options.speeds_mps = {1, 3, 5, 7, 8};
  EXPECT_NE(refusal_with_second(options, TestProvenance()).find("another recipe (speeds"), std::string::npos);
  // Another level grid whose slice 1/2 would fill the gap of this one: told apart by the recipe's levels.
  options = SmallGrid();
  options.levels_s0_micro_m3 = {16, 80, 256, 2000, 4096};
  EXPECT_NE(refusal_with_second(options, TestProvenance()).find("another recipe (its build's levels S(Omega0) 16, 80, 256, 2000, 4096"),
            std::string::npos);
  AccelDatabaseProvenance other_generator = TestProvenance();
  other_generator.generator = YAML::Load("{model: other}");
  EXPECT_NE(refusal_with_second(SmallGrid(), other_generator).find("different road generator settings"), std::string::npos);
  EXPECT_NE(MergeRefusal({slices[0], Slices(SmallGrid(), 3)[1]}).find("another number of slices"), std::string::npos);
}

TEST(MergeAccelDatabases, TakesTheLatestBuildDateOfItsSlices) {
  AccelDatabaseProvenance early = TestProvenance(), late = TestProvenance();
  early.build_date_utc = "2026-01-01T00:00:00Z";
  late.build_date_utc = "2026-03-01T00:00:00Z";
  const AccelDatabase merged = MergeAccelDatabases({Slices(SmallGrid(), 2, early)[0], Slices(SmallGrid(), 2, late)[1]});
  EXPECT_EQ(merged.provenance().build_date_utc, "2026-03-01T00:00:00Z");
  EXPECT_TRUE(merged.provenance().recipe_levels_s0_micro_m3.empty());
}

TEST(ParseAccelDatabase, ASliceFileMustHoldItsShareOfItsRecipe) {
  const AccelDatabase slice = Slices(SmallGrid(), 2)[1];
  const std::string text = AccelDatabaseToYaml(slice);
  const AccelDatabaseLoadResult back = ParseAccelDatabase(text);
  ASSERT_TRUE(back.status.ok) << back.status.reason;
  EXPECT_EQ(back.database.provenance().recipe_levels_s0_micro_m3, SmallGrid().levels_s0_micro_m3);
  const auto refusal = [&text](const std::string& from, const std::string& to) {
    std::string edited = text;
    const auto at = edited.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    edited.replace(at, from.size(), to);
    return ParseAccelDatabase(edited).status.reason;
  };
  EXPECT_NE(refusal("shard: 1/2", "shard: 2/2").find("database.shard: expected 'all' or i/N"), std::string::npos);
  EXPECT_NE(refusal("shard: 1/2", "shard: 0/2").find("slice 0/2 must hold levels 0, 0 + 2"), std::string::npos);
  EXPECT_NE(refusal("recipe_levels_s0: [16, 64, 256, 1024, 4096]", "recipe_levels_s0: [16, 64, 256, 2048, 4096]")
                .find("slice 1/2 must hold levels"),
            std::string::npos);
  EXPECT_NE(refusal("recipe_levels_s0:", "recipe_levels:").find("recipe_levels_s0"), std::string::npos);
}

TEST(SaveAccelDatabase, WritesTheWholeFileOrNone) {
  const std::string dir = ::testing::TempDir() + "tsa_save_" + std::to_string(::getpid());
  ASSERT_EQ(std::system(("rm -rf " + dir + " && mkdir -p " + dir + "/taken.yaml").c_str()), 0);
  const AccelDatabase database = BuildAccelDatabase(SmallGrid(), TestProvenance(), FakeRoad, FakeFactory());
  // A target that cannot be replaced (here a directory): refused, and nothing is left beside it.
  EXPECT_THROW(SaveAccelDatabase(dir + "/taken.yaml", database), std::runtime_error);
  EXPECT_THROW(SaveAccelDatabase(dir + "/no_such_dir/db.yaml", database), std::runtime_error);
  SaveAccelDatabase(dir + "/db.yaml", database);
  SaveAccelDatabase(dir + "/db.yaml", database);  // replaces
  const AccelDatabaseLoadResult back = LoadAccelDatabase(dir + "/db.yaml");
  ASSERT_TRUE(back.status.ok) << back.status.reason;
  ExpectSameCells(back.database, database);
  std::FILE* listing = ::popen(("ls -A " + dir).c_str(), "r");
  ASSERT_NE(listing, nullptr);
  std::string names;
  char buffer[256];
  while (std::fgets(buffer, sizeof buffer, listing) != nullptr) names += buffer;
  ::pclose(listing);
  EXPECT_EQ(names, "db.yaml\ntaken.yaml\n");
  std::system(("rm -rf " + dir).c_str());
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
