// The paper's result tables on the reference vehicle (Cho et al. 2009, section 4): Table 2 (two single bumps
// and two random roads at a_lim = 2 g, limit 9 m/s) and Table 4 (every operation mode on the two random
// roads). Each decision is the speed search of speed_search.h on a_max simulated over the actual road,
// as the paper does; V1 comes from the fuzzy first guess (the paper's choice).
#pragma once

#include <string>
#include <vector>

#include "terrain_speed_arbiter/core/decision/operation_modes.h"
#include "terrain_speed_arbiter/core/decision/speed_search.h"
#include "terrain_speed_arbiter/core/dynamics/simulator.h"

namespace tsa {

/// One of the paper's roads.
struct PaperRoad {
  std::string name;             ///< e.g. "1 bump 0.20 m"
  bool is_bump = false;         ///< single bump (roads 1-2) or random road (3-4)
  double bump_height_m = 0.0;   ///< roads 1-2
  double s0_micro_m3 = 0.0;              ///< roads 3-4: S(Omega0) [1e-6 m^3]
  TrackProfiles profiles;       ///< the road pair simulated
};

/// The paper's row of Table 2 for comparison.
struct PaperTable2Row {
  double v1_mps, a1_mps2, v2_mps, a2_mps2, v_det_mps, a_max_mps2, solve_time_ms;
};

/// Our result for one road (Table 2) or one road and mode (Table 4).
struct PaperDecision {
  std::string road;
  std::string mode;
  double a_lim_mps2 = 0.0;
  SpeedSearchResult search;
  double solve_time_ms = 0.0;
};

/// Both tables.
struct PaperTables {
  std::vector<PaperRoad> roads;          ///< the four roads, in the paper's order
  std::vector<PaperTable2Row> paper_table2;  ///< the paper's Table 2, same order
  std::vector<PaperDecision> table2;     ///< ours: every road at a_lim = 2 g, cap 9 m/s
  std::vector<PaperDecision> table4;     ///< ours: every mode on roads 3 and 4
};

/// Settings of the reproduction (what the paper leaves open; see doc/method.md).
struct PaperReproductionOptions {
  double random_road_length_m = 60.0;   ///< length of roads 3-4 [m]
  double bump_length_m = 1.0;           ///< cosine bump length of roads 1-2 [m]
  double ds_m = 0.05;                   ///< sample spacing [m]
  unsigned long long seed = 2009;       ///< seed of the random roads
  SpeedSearchOptions search;            ///< min speed, tolerance, evaluations

  bool IsValid(std::string* why) const;
};

/// The four roads of Table 2.
std::vector<PaperRoad> MakePaperRoads(const PaperReproductionOptions& options);

/// Runs Table 2 and Table 4. `modes` are the operation modes (config/modes.yaml); the speed cap of
/// Table 2 is 9 m/s and each mode's own cap in Table 4, both capped by the vehicle's limit.
PaperTables RunPaperTables(const Simulator& simulator, const std::vector<OperationMode>& modes,
                           const PaperReproductionOptions& options = {});

}  // namespace tsa
