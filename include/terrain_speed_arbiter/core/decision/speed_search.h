// The paper's speed search (Cho et al. 2009, Fig. 5), made robust: from a first guess V1, evaluate a_max,
// choose V2 on the side the comparison with the limit points to, then iterate the secant through the
// last two points toward a_lim inside a bracket [highest safe speed below the lowest unsafe one, lowest
// unsafe speed], falling back to bisection when the secant leaves it. The answer is always an evaluated
// speed whose a_max is within the limit (or 0 when even the lowest speed exceeds it), so "amax <= a_lim at
// Vdet" holds by construction.
//
// A speed limit allows every speed below it, and a_max need not grow with speed: over a bump the pitch and
// bounce of the vehicle resonate at some speeds (a 0.25 m bump on the reference vehicle: 22.4 m/s^2 at
// 3 m/s, 12.3 at 4 m/s, 19.6 at 7.3 m/s). So once the search has its answer it checks the speeds of a grid
// below it (every check_step_mps, the database's own speed grid by default), highest first; a check speed
// above the limit becomes the bracket's top and the search goes on below it. The a_max source (database
// lookup or simulation) is injected.
#pragma once

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "terrain_speed_arbiter/core/common/status.h"

namespace tsa {

/// One evaluation of the maximum vertical chassis acceleration at a speed.
struct AccelSample {
  Status status;                                                 ///< failure ends the search with this reason
  /// max |a_z| [m/s^2], gravity excluded; +inf where the vehicle cannot go at this speed at all (a run
  /// that failed, a road the database knows to be beyond the vehicle).
  double a_max_mps2 = std::numeric_limits<double>::quiet_NaN();
};

/// Evaluates a_max at a speed [m/s] (database lookup or simulation of the previewed profiles).
using AccelAtSpeed = std::function<AccelSample(double speed_mps)>;

/// Options of the search.
struct SpeedSearchOptions {
  double min_speed_mps = 0.5;         ///< lowest speed tried [m/s], > 0; a_max above the limit there -> 0
  double tolerance_mps2 = 0.2;        ///< stop when a_lim - tolerance <= a_max <= a_lim [m/s^2], > 0
  double speed_resolution_mps = 0.02;  ///< stop when the bracket is narrower than this [m/s], > 0
  int max_evaluations = 8;            ///< a_max evaluations of the search, the check speeds not counted, >= 2
  /// The answer is checked at every multiple of this below it (and at or above min_speed_mps) [m/s] >= 0;
  /// 0: not checked (a_max assumed to grow with speed).
  double check_step_mps = 1.0;
  double time_budget_s = std::numeric_limits<double>::infinity();  ///< wall time budget [s], > 0
  /// Optional: how long an evaluation at a speed [m/s] will take [s]. With it, no evaluation starts that
  /// would end past the budget, the first one included; without it, the longest evaluation so far is
  /// the estimate (and the first one always runs).
  std::function<double(double speed_mps)> predicted_evaluation_s;

  bool IsValid(std::string* why) const;
};

/// Outcome of a search; fields named as the paper's Table 2.
struct SpeedSearchResult {
  Status status;  ///< failure when an evaluation failed, or the deadline left no safe speed known
  double v1_mps = std::numeric_limits<double>::quiet_NaN();      ///< first speed evaluated [m/s]
  double a1_mps2 = std::numeric_limits<double>::quiet_NaN();     ///< a_max at v1 [m/s^2]
  double v2_mps = std::numeric_limits<double>::quiet_NaN();      ///< second speed evaluated (NaN if none) [m/s]
  double a2_mps2 = std::numeric_limits<double>::quiet_NaN();     ///< a_max at v2 [m/s^2]
  double v_det_mps = 0.0;                                        ///< decided speed [m/s]; 0 = cannot traverse
  double a_max_mps2 = std::numeric_limits<double>::quiet_NaN();  ///< a_max at v_det (NaN when v_det = 0 and none safe)
  double a_lim_mps2 = std::numeric_limits<double>::quiet_NaN();  ///< the limit searched for [m/s^2]
  int evaluations = 0;            ///< a_max evaluations made, the check speeds included
  int check_evaluations = 0;      ///< of those, at the check speeds below the answer
  /// Every check speed below v_det was evaluated within the limit (false when the time budget ran out first).
  bool checked_below = false;
  bool converged = false;         ///< tolerance, resolution, cap or floor reached (not the budget)
  bool deadline_hit = false;      ///< stopped because the next evaluation would exceed the time budget
  std::vector<double> speeds_mps;  ///< dim evaluations: every speed evaluated, in order [m/s]
  std::vector<double> accels_mps2;  ///< dim evaluations: a_max at each [m/s^2]
};

/// Searches the highest speed in [min_speed, v_cap] with a_max <= a_lim. `now_s` is the clock for the
/// time budget (seconds, monotonic); empty uses std::chrono::steady_clock. Throws std::invalid_argument
/// on invalid options or arguments (a_lim, v_cap not finite and > 0, v_cap below min_speed).
SpeedSearchResult SearchSpeed(double v1_guess_mps, double a_lim_mps2, double v_cap_mps, const AccelAtSpeed& accel,
                              const SpeedSearchOptions& options = {}, const std::function<double()>& now_s = {});

}  // namespace tsa
