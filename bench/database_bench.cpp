// Acceleration database: lookup a(V, S0) (target <= 100 ns) and the inverse used for the first guess.
// Uses the committed default database when present, else a synthetic one of the default grid's size.
#include <benchmark/benchmark.h>

#include <cmath>
#include <fstream>
#include <random>

#include "terrain_speed_arbiter/core/database/accel_database.h"

namespace {

const tsa::AccelDatabase& Database() {
  static const tsa::AccelDatabase database = [] {
    const std::string path = std::string(TSA_SOURCE_DIR) + "/config/accel_db_vehicle_666.yaml";
    if (std::ifstream(path)) {
      auto loaded = tsa::LoadAccelDatabase(path);
      if (loaded.status.ok) return loaded.database;
    }
    tsa::AccelDatabaseProvenance provenance;
    provenance.roads_per_level = 10;
    std::vector<double> levels, speeds = {1, 2, 3, 4, 5, 6, 7, 8, 9};
    for (int l = 0; l < 48; ++l) levels.push_back(2.0 * std::pow(2.0, l * 0.33));
    std::vector<tsa::AccelCell> cells;
    std::mt19937_64 random(1);
    std::uniform_real_distribution<double> unit(0.9, 1.1);
    for (const double s0 : levels) {
      for (const double v : speeds) {
        tsa::AccelCell cell;
        for (int r = 0; r < 10; ++r) cell.a_max_per_road_mps2.push_back(0.1 * v * std::sqrt(s0) * unit(random));
        cells.push_back(cell);
      }
    }
    return tsa::AccelDatabase(provenance, levels, speeds, cells);
  }();
  return database;
}

void BM_Lookup(benchmark::State& state) {
  const tsa::AccelDatabase& db = Database();
  std::mt19937_64 random(7);
  const double s0_max = db.levels_s0_micro_m3().back(), v_max = db.speeds_mps().back();
  std::uniform_real_distribution<double> log_s0(std::log(db.levels_s0_micro_m3().front()), std::log(s0_max));
  std::uniform_real_distribution<double> speed(0.5, v_max);
  // Points with an answer (cells without failed runs): the decision's hot path. A point without an
  // answer builds its reason string and costs more; that path is not timed here.
  std::vector<std::pair<double, double>> queries;
  while (queries.size() < 1024) {
    const std::pair<double, double> q{speed(random), std::exp(log_s0(random))};
    if (db.Lookup(q.first, q.second).status.ok) queries.push_back(q);
  }
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& q = queries[i++ & 1023];
    benchmark::DoNotOptimize(db.Lookup(q.first, q.second).a_mps2);
  }
}
BENCHMARK(BM_Lookup);

void BM_MaxSpeedWithin(benchmark::State& state) {
  const tsa::AccelDatabase& db = Database();
  const double s0 = db.levels_s0_micro_m3()[db.levels_s0_micro_m3().size() / 2];
  for (auto _ : state) benchmark::DoNotOptimize(db.MaxSpeedWithin(19.6133, s0).speed_mps);
}
BENCHMARK(BM_MaxSpeedWithin);

}  // namespace

BENCHMARK_MAIN();
