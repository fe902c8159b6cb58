// The decider's test fixture (speed_decision_test.cpp, speed_decision_low_speed_test.cpp): a synthetic
// database, the paper's modes, random and bump roads, and the reference vehicle's decider.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "terrain_speed_arbiter/core/common/units.h"
#include "terrain_speed_arbiter/core/decision/speed_decision.h"
#include "terrain_speed_arbiter/core/dynamics/vehicle_params.h"
#include "terrain_speed_arbiter/core/roughness/road_generator.h"

namespace tsa {
namespace speed_decision_fixtures {

// A database whose a_max grows as 0.25 V sqrt(S0 / 16): a stand-in with the real one's shape, so the
// decision logic is tested on its own (the committed database is checked in accel_db_default_test). Two
// equal roads per cell: no road-to-road spread, so the confidence acts through the roughness alone.
inline AccelDatabase SyntheticDatabase(double lowest_speed_mps = 1.0) {
  AccelDatabaseProvenance provenance;
  provenance.roads_per_level = 2;
  std::vector<double> levels = {1, 4, 16, 64, 256, 1024, 4096, 16384, 65536};
  std::vector<double> speeds;
  for (double v = lowest_speed_mps; v <= 9.0; v += 1.0) speeds.push_back(v);
  std::vector<AccelCell> cells;
  for (const double s0 : levels) {
    for (const double v : speeds) {
      AccelCell cell;
      cell.a_max_per_road_mps2 = {0.25 * v * std::sqrt(s0 / 16.0), 0.25 * v * std::sqrt(s0 / 16.0)};
      cells.push_back(cell);
    }
  }
  return AccelDatabase(provenance, levels, speeds, cells);
}

inline std::vector<OperationMode> PaperModes() {
  return {{"patrol", "slow", 0.8 * kStandardGravity_mps2, 3.0},
          {"driving", "middle", 1.4 * kStandardGravity_mps2, 6.0},
          {"attack", "high", 2.0 * kStandardGravity_mps2, 9.0},
          {"retreat", "very high", 2.5 * kStandardGravity_mps2, 9.0}};
}

inline TrackProfiles RandomRoad(double s0, double length_m, std::uint64_t seed) {
  RoadGeneratorOptions options;
  options.length_m = length_m;
  options.ds_m = 0.05;
  return GenerateRandomRoad(RoadPsdModel::Paper(s0), options, seed);
}

// A 0.2 m x 1.0 m cosine bump at 12 m on flat ground, 30 m in all.
inline TrackProfiles BumpOnFlat() {
  BumpRoadOptions bump;
  bump.height_m = 0.2;
  bump.length_m = 1.0;
  bump.run_in_m = 12.0;
  bump.run_out_m = 17.0;
  return GenerateBumpRoad(bump);
}

class SpeedDeciderTest : public ::testing::Test {
 protected:
  SpeedDeciderTest()
      : params_(LoadVehicleParams(std::string(TSA_SOURCE_DIR) + "/config/vehicle_666.yaml").params),
        model_(params_),
        simulator_(model_, SimulatorOptions{}),
        database_(SyntheticDatabase()) {}

  SpeedDecider MakeDecider(const SpeedDecisionOptions& options = {}) {
    return SpeedDecider(simulator_, database_, PaperModes(), options);
  }

  VehicleParams params_;
  VehicleModel model_;
  Simulator simulator_;
  AccelDatabase database_;
  DecisionWorkspace ws_{DecisionClock::Modelled()};  // budgets on the modelled clock: deterministic
};

}  // namespace speed_decision_fixtures
}  // namespace tsa
