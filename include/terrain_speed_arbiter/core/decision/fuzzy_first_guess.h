// The paper's first guess V1 by fuzzy inference (Cho et al. 2009, Fig. 5 step 1): a small Mamdani system from
// the previewed obstacle height, roughness and slope to an initial speed. The closer V1 is to the
// answer, the fewer a_max evaluations the search needs; the answer itself never depends on V1 being
// right (speed_search.h).
//
// Rule base (27 rules, one per combination of the input terms): each input term allows a speed term,
// and a rule concludes the most restrictive of the three:
//   roughness S(Omega0):  smooth (<= class C) -> very fast, rough (D, E) -> medium, very rough (F and up) -> slow
//   obstacle height:      small -> very fast, medium -> slow, large -> very slow
//   slope (|grade|):      flat -> very fast, moderate -> fast, steep -> slow
// AND is min, aggregation max, defuzzification by centroid over [0, v_cap].
#pragma once

#include <string>

namespace tsa {

/// What the fuzzy guess looks at.
struct FuzzyGuessInput {
  double obstacle_height_m = 0.0;  ///< largest step or bump height in the preview [m], >= 0
  double s0_micro_m3 = 0.0;       ///< S(Omega0) [1e-6 m^3], >= 0
  double slope_rad = 0.0;          ///< largest |grade| or cross slope [rad], >= 0
};

/// V1 in [0, v_cap_mps] [m/s]. Throws std::invalid_argument on NaN or negative inputs, or v_cap <= 0.
double FuzzyFirstGuess(const FuzzyGuessInput& input, double v_cap_mps);

}  // namespace tsa
