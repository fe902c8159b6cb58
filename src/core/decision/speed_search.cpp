#include "terrain_speed_arbiter/core/decision/speed_search.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "terrain_speed_arbiter/core/common/check.h"

namespace tsa {

bool SpeedSearchOptions::IsValid(std::string* why) const {
  if (!(std::isfinite(min_speed_mps) && min_speed_mps > 0.0)) return Invalid(why, "min_speed_mps must be finite and > 0");
  if (!(std::isfinite(tolerance_mps2) && tolerance_mps2 > 0.0)) return Invalid(why, "tolerance_mps2 must be finite and > 0");
  if (!(std::isfinite(speed_resolution_mps) && speed_resolution_mps > 0.0)) {
    return Invalid(why, "speed_resolution_mps must be finite and > 0");
  }
  if (max_evaluations < 2) return Invalid(why, "max_evaluations must be >= 2, got " + std::to_string(max_evaluations));
  if (!(time_budget_s > 0.0)) return Invalid(why, "time_budget_s must be > 0");
  return true;
}

SpeedSearchResult SearchSpeed(double v1_guess_mps, double a_lim_mps2, double v_cap_mps, const AccelAtSpeed& accel,
                              const SpeedSearchOptions& options, const std::function<double()>& now_s) {
  RequireValid(options, "SearchSpeed options");
  RequirePositive(a_lim_mps2, "SearchSpeed a_lim_mps2");
  RequirePositive(v_cap_mps, "SearchSpeed v_cap_mps");
  Require(v_cap_mps >= options.min_speed_mps, "SearchSpeed v_cap_mps", ">= min_speed_mps " + DescribeValue(options.min_speed_mps), v_cap_mps);
  Require(static_cast<bool>(accel), "SearchSpeed accel", "an a_max evaluator", "an empty function");

  const auto steady_now = [] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  };
  const std::function<double()> clock = now_s ? now_s : std::function<double()>(steady_now);
  const double start_s = clock();
  double longest_evaluation_s = 0.0;

  SpeedSearchResult result;
  result.a_lim_mps2 = a_lim_mps2;
  const double v_min = options.min_speed_mps;
  // Bracket: the lowest evaluated speed above the limit, and the highest evaluated speed within it below that.
  double safe_v = std::numeric_limits<double>::quiet_NaN(), safe_a = safe_v;
  double unsafe_v = std::numeric_limits<double>::quiet_NaN();
  auto update_bracket = [&] {
    unsafe_v = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t k = 0; k < result.speeds_mps.size(); ++k) {
      if (result.accels_mps2[k] > a_lim_mps2 && !(result.speeds_mps[k] >= unsafe_v)) unsafe_v = result.speeds_mps[k];
    }
    safe_v = safe_a = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t k = 0; k < result.speeds_mps.size(); ++k) {
      const double v = result.speeds_mps[k];
      if (result.accels_mps2[k] <= a_lim_mps2 && !(v >= unsafe_v) && !(v <= safe_v)) {
        safe_v = v;
        safe_a = result.accels_mps2[k];
      }
    }
  };

  auto evaluate = [&](double v) -> bool {
    const double before_s = clock();
    const AccelSample sample = accel(v);
    longest_evaluation_s = std::max(longest_evaluation_s, clock() - before_s);
    ++result.evaluations;
    result.speeds_mps.push_back(v);
    result.accels_mps2.push_back(sample.a_max_mps2);
    if (result.evaluations == 1) {
      result.v1_mps = v;
      result.a1_mps2 = sample.a_max_mps2;
    } else if (result.evaluations == 2) {
      result.v2_mps = v;
      result.a2_mps2 = sample.a_max_mps2;
    }
    // +inf is an answer (beyond every limit at this speed); NaN and -inf are not.
    if (!sample.status.ok || std::isnan(sample.a_max_mps2) || sample.a_max_mps2 == -std::numeric_limits<double>::infinity()) {
      result.status = Status::Failure("a_max at " + DescribeValue(v) + " m/s: " +
                                      (sample.status.ok ? std::string("not a number") : sample.status.reason));
      return false;
    }
    update_bracket();
    return true;
  };
  auto finish = [&](bool converged, const std::string& note) {
    result.converged = converged;
    if (std::isnan(safe_v)) {
      result.v_det_mps = 0.0;
      result.a_max_mps2 = std::numeric_limits<double>::quiet_NaN();
    } else {
      result.v_det_mps = safe_v;
      result.a_max_mps2 = safe_a;
    }
    result.status = Status::Ok(note);
    return result;
  };
  auto evaluated = [&](double v) {
    return std::find(result.speeds_mps.begin(), result.speeds_mps.end(), v) != result.speeds_mps.end();
  };

  // No evaluation starts that would end past the budget.
  auto over_budget = [&](double v) {
    double expected_s = longest_evaluation_s;
    if (options.predicted_evaluation_s) expected_s = std::max(expected_s, options.predicted_evaluation_s(v));
    return clock() - start_s + expected_s > options.time_budget_s;
  };
  const double v_first = std::clamp(std::isfinite(v1_guess_mps) ? v1_guess_mps : v_min, v_min, v_cap_mps);
  if (options.predicted_evaluation_s && over_budget(v_first)) {
    result.deadline_hit = true;
    result.status = Status::Failure("time budget too small for one evaluation");
    return result;
  }
  if (!evaluate(v_first)) return result;
  int search_evaluations = 1;
  while (true) {
    // The search: until its answer is found, or its evaluations or the budget are spent.
    bool converged = false;
    std::string note;
    while (true) {
      const double v_last = result.speeds_mps.back(), a_last = result.accels_mps2.back();
      if (a_last <= a_lim_mps2 && a_last >= a_lim_mps2 - options.tolerance_mps2 && v_last == safe_v) {
        converged = true;
        note = "within tolerance of the limit";
        break;
      }
      if (safe_v == v_cap_mps) {
        converged = true;
        note = "within the limit at the speed cap";
        break;
      }
      if (unsafe_v == v_min) return finish(true, "limit exceeded at the lowest speed: cannot traverse");
      const double low = std::isnan(safe_v) ? v_min : safe_v;
      const double high = std::isnan(unsafe_v) ? v_cap_mps : unsafe_v;
      if (!std::isnan(safe_v) && !std::isnan(unsafe_v) && unsafe_v - safe_v < options.speed_resolution_mps) {
        converged = true;
        note = "bracket narrower than the speed resolution";
        break;
      }
      if (search_evaluations >= options.max_evaluations) {
        note = "evaluation budget spent; highest safe speed found is used";
        break;
      }
      // Next speed: the secant through the last two points (the paper's interpolation), or for the
      // second point the proportional guess a ~ V; clamped to [v_min, v_cap]. It must fall strictly inside
      // the bracket, else bisect (both ends known) or try the open end (v_min or v_cap).
      double next = std::numeric_limits<double>::quiet_NaN();
      const std::size_t n = result.speeds_mps.size();
      if (n >= 2) {
        const double v_a = result.speeds_mps[n - 2], a_a = result.accels_mps2[n - 2];
        if (a_last != a_a) next = v_last + (a_lim_mps2 - a_last) * (v_last - v_a) / (a_last - a_a);
      } else if (a_last > 0.0) {
        next = v_last * a_lim_mps2 / a_last;
      } else {
        next = v_cap_mps;
      }
      if (std::isfinite(next)) next = std::clamp(next, v_min, v_cap_mps);
      const bool low_open = std::isnan(safe_v), high_open = std::isnan(unsafe_v);
      const bool inside = std::isfinite(next) && (low_open ? next >= low : next > low) && (high_open ? next <= high : next < high);
      if (!inside || evaluated(next)) {
        if (!low_open && !high_open) {
          next = 0.5 * (low + high);
        } else if (low_open) {
          next = v_min;
        } else {
          next = v_cap_mps;
        }
      }
      if (over_budget(next)) {
        result.deadline_hit = true;
        if (std::isnan(safe_v)) {
          result.status = Status::Failure("time budget spent before any speed within the limit was found");
          result.v_det_mps = 0.0;
          return result;
        }
        return finish(false, "time budget spent; highest safe speed found is used");
      }
      if (!evaluate(next)) return result;
      ++search_evaluations;
    }
    // The check below the answer, highest check speed first (the cheapest to simulate, and the likeliest to
    // share the answer's resonance). One above the limit caps the bracket, and the search goes on below it.
    if (std::isnan(safe_v) || !(options.check_step_mps > 0.0)) {
      result.checked_below = options.check_step_mps > 0.0;
      return finish(converged, note);
    }
    bool capped = false;
    for (int k = static_cast<int>(std::ceil(safe_v / options.check_step_mps)) - 1; k >= 1 && !capped; --k) {
      const double v = k * options.check_step_mps;
      if (v < v_min || v >= safe_v || evaluated(v)) continue;
      if (over_budget(v)) {
        result.deadline_hit = true;
        return finish(false, note + "; time budget spent before every speed below was checked");
      }
      if (!evaluate(v)) return result;
      ++result.check_evaluations;
      capped = !std::isnan(unsafe_v) && unsafe_v == v;
    }
    if (!capped) {
      result.checked_below = true;
      return finish(converged, note);
    }
    search_evaluations = 0;  // a new search inside the narrower bracket
  }
}

}  // namespace tsa
