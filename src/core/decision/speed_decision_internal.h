// SpeedDecider's private types shared by speed_decision.cpp and speed_decision_simulation.cpp.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "terrain_speed_arbiter/core/decision/speed_decision.h"

namespace tsa {

// One mode's limit, caps and first guess on an assessed road.
struct SpeedDecider::ModeSetting {
  double a_lim_mps2 = 0.0;
  double cap_mps = 0.0;             // min(mode cap, vehicle limit)
  double db_cap_mps = 0.0;          // and the database's top speed
  double unknown_speed_mps = 0.0;   // UnknownTerrainSpeedMps(mode)
  double s0_micro_m3 = 0.0;                  // the road's S(Omega0) [1e-6 m^3]
  double v1_mps = std::numeric_limits<double>::quiet_NaN();  // first guess
  double discrete_height_m = 0.0;   // DiscreteFeatureHeightM(road)
};

// One stretch's simulated speed for one mode.
struct SpeedDecider::StretchAnswer {
  // A speed was decided by simulation: its a_max within the limit, and every grid speed below it too
  // (search.checked_below false when the budget or the preview left one out: the answer then stands on
  // the speeds simulated, below the one missing).
  bool answered = false;
  bool possible = true;       // false: the preview ends before the rear wheels have left the stretch
  bool deadline_hit = false;  // the time budget left simulations out
  std::string reason;         // why not answered, or a note
  SpeedSearchResult search;   // the stretch's a_max points within the mode's cap, v_det and a_max
};

// Every stretch's a_max(V) and every mode's answer on it.
struct SpeedDecider::Simulations {
  std::vector<Stretch> stretches;
  std::vector<std::vector<StretchAnswer>> answers;  // [stretch][mode]
  SimulationCounts counts;
};

}  // namespace tsa
