#include "terrain_speed_arbiter/core/decision/paper_reproduction.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "terrain_speed_arbiter/core/common/check.h"
#include "terrain_speed_arbiter/core/common/units.h"
#include "terrain_speed_arbiter/core/decision/fuzzy_first_guess.h"
#include "terrain_speed_arbiter/core/roughness/features.h"
#include "terrain_speed_arbiter/core/roughness/road_generator.h"

namespace tsa {
namespace {

PaperDecision Decide(const Simulator& simulator, const PaperRoad& road, const std::string& mode, double a_lim_mps2,
                     double cap_mps, const SpeedSearchOptions& search) {
  PaperDecision decision;
  decision.road = road.name;
  decision.mode = mode;
  decision.a_lim_mps2 = a_lim_mps2;
  const auto start = std::chrono::steady_clock::now();
  const RoadFeatures features = ExtractRoadFeatures(road.profiles);
  const double v1 = FuzzyFirstGuess({features.max_step_m, road.is_bump ? 0.0 : road.s0_micro_m3,
                                     std::max(features.max_grade_rad, features.max_cross_slope_rad)},
                                    cap_mps);
  SimulationWorkspace workspace;
  const AccelAtSpeed simulated = [&](double speed_mps) {
    const SimulationResult run = simulator.Run(road.profiles, speed_mps, &workspace);
    return AccelSample{run.status, run.status.ok ? run.a_max_mps2 : std::numeric_limits<double>::quiet_NaN()};
  };
  decision.search = SearchSpeed(v1, a_lim_mps2, cap_mps, simulated, search);
  decision.solve_time_ms = 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return decision;
}

}  // namespace

bool PaperReproductionOptions::IsValid(std::string* why) const {
  if (!(std::isfinite(random_road_length_m) && random_road_length_m > 0.0)) return Invalid(why, "random_road_length_m must be > 0");
  if (!(std::isfinite(bump_length_m) && bump_length_m > 0.0)) return Invalid(why, "bump_length_m must be > 0");
  if (!(std::isfinite(ds_m) && ds_m > 0.0)) return Invalid(why, "ds_m must be > 0");
  return search.IsValid(why);
}

std::vector<PaperRoad> MakePaperRoads(const PaperReproductionOptions& options) {
  RequireValid(options, "MakePaperRoads options");
  std::vector<PaperRoad> roads;
  for (const double height : {0.20, 0.25}) {
    PaperRoad road;
    road.name = std::string(roads.empty() ? "1" : "2") + " bump " + (height < 0.22 ? "0.20" : "0.25") + " m";
    road.is_bump = true;
    road.bump_height_m = height;
    BumpRoadOptions bump;
    bump.shape = BumpShape::kCosine;
    bump.height_m = height;
    bump.length_m = options.bump_length_m;
    bump.run_in_m = 10.0;
    bump.run_out_m = 10.0;
    bump.ds_m = options.ds_m;
    road.profiles = GenerateBumpRoad(bump);
    roads.push_back(road);
  }
  for (const double s0 : {4096.0, 5096.0}) {
    PaperRoad road;
    road.name = std::string(roads.size() == 2 ? "3" : "4") + " random " + (s0 < 5000.0 ? "4096" : "5096");
    road.s0_micro_m3 = s0;
    RoadGeneratorOptions generator;
    generator.length_m = options.random_road_length_m;
    generator.ds_m = options.ds_m;
    // The same seed for both: road 4 is road 3 scaled by sqrt(5096 / 4096), so "rougher" is exact.
    road.profiles = GenerateRandomRoad(RoadPsdModel::Paper(s0), generator, options.seed);
    roads.push_back(road);
  }
  return roads;
}

PaperTables RunPaperTables(const Simulator& simulator, const std::vector<OperationMode>& modes,
                           const PaperReproductionOptions& options) {
  PaperTables tables;
  tables.roads = MakePaperRoads(options);
  tables.paper_table2 = {{5, 13.570, 9, 18.599, 9, 18.599, 552},
                         {3, 18.639, 2.853, 16.357, 3.063, 19.500, 836},
                         {8.5, 12.501, 9, 14.741, 9, 14.741, 400},
                         {5.5, 16.773, 5.632, 17.175, 6.428, 19.169, 477}};
  const double vehicle_limit = simulator.model().params().speed_limit_mps;
  const double a_lim = 2.0 * kStandardGravity_mps2;
  for (const PaperRoad& road : tables.roads) {
    tables.table2.push_back(Decide(simulator, road, "attack (2 g)", a_lim, std::min(9.0, vehicle_limit), options.search));
  }
  for (const OperationMode& mode : modes) {
    for (const PaperRoad& road : tables.roads) {
      if (road.is_bump) continue;
      tables.table4.push_back(Decide(simulator, road, mode.name, mode.accel_limit_mps2,
                                     std::min(mode.speed_cap_mps, vehicle_limit), options.search));
    }
  }
  return tables;
}

}  // namespace tsa
