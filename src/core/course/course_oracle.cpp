#include "terrain_speed_arbiter/core/course/course_oracle.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "terrain_speed_arbiter/core/common/check.h"

namespace tsa {

bool CourseOracleOptions::IsValid(std::string* why) const {
  if (!(std::isfinite(lead_in_m) && lead_in_m >= 0.0)) return Invalid(why, "lead_in_m: expected a finite value >= 0, got " + DescribeValue(lead_in_m));
  if (!(std::isfinite(speed_step_mps) && speed_step_mps > 0.0)) {
    return Invalid(why, "speed_step_mps: expected a finite value > 0, got " + DescribeValue(speed_step_mps));
  }
  if (!(std::isfinite(tolerance_mps) && tolerance_mps > 0.0 && tolerance_mps <= speed_step_mps)) {
    return Invalid(why, "tolerance_mps: expected a value in (0, speed_step_mps], got " + DescribeValue(tolerance_mps));
  }
  if (!(std::isfinite(min_speed_mps) && min_speed_mps > 0.0)) {
    return Invalid(why, "min_speed_mps: expected a finite value > 0, got " + DescribeValue(min_speed_mps));
  }
  return true;
}

double RideIndexOfRun(const SimulationResult& run, const std::vector<CriterionLimit>& limits, std::string* binding) {
  if (binding != nullptr) binding->clear();
  if (!run.status.ok) return std::numeric_limits<double>::infinity();
  double index = 0.0;
  for (const CriterionLimit& limit : limits) {
    const double ratio = run.criteria.Get(limit.criterion) / limit.limit;
    if (!std::isfinite(ratio)) return std::numeric_limits<double>::infinity();
    if (ratio >= index) {
      index = ratio;
      if (binding != nullptr) *binding = CriterionKey(limit.criterion);
    }
  }
  return index;
}

CourseOracle ComputeCourseOracle(const CourseLayout& layout, const Simulator& simulator, const OperationMode& mode,
                                 const CourseOracleOptions& options) {
  RequireValid(options, "CourseOracleOptions");
  const std::vector<CriterionLimit> limits = ModeLimits(mode);
  Require(!limits.empty(), "ComputeCourseOracle mode " + mode.name, "at least one limit", 0);
  const double top_speed_mps = std::min(mode.speed_cap_mps, simulator.model().params().speed_limit_mps);
  Require(std::isfinite(top_speed_mps) && top_speed_mps >= options.min_speed_mps, "ComputeCourseOracle top speed",
          "at least min_speed_mps " + DescribeValue(options.min_speed_mps), top_speed_mps);
  const TrackProfiles& profiles = layout.Profiles();
  SimulationWorkspace workspace;
  CourseOracle oracle;
  for (const StretchSpan& span : layout.spans()) {
    StretchOracle answer;
    // The stretch with its lead-in, on the course's samples.
    const auto index_at = [&profiles](double s_m) {
      const double k = std::round((s_m - profiles.s_start_m) / profiles.ds_m);
      return static_cast<std::size_t>(std::min(std::max(k, 0.0), static_cast<double>(profiles.size() - 1)));
    };
    const std::size_t first = index_at(span.s_begin_m - options.lead_in_m);
    std::size_t last = std::max(index_at(span.s_end_m), first + 1);
    // The simulator needs a profile at least its run-in long: a short first stretch takes road after it.
    while (profiles.s_m(last) - profiles.s_m(first) < simulator.options().run_in_length_m + 1.0 && last + 1 < profiles.size()) ++last;
    TrackProfiles stretch;
    CopySamples(profiles, first, last, &stretch);
    const double length_m = span.s_end_m - span.s_begin_m;
    double index_at_speed = 0.0;
    std::string binding, last_failure;
    // Whether constant speed v keeps the limits over the stretch.
    const auto keeps = [&](double v) {
      const SimulationResult run = simulator.Run(stretch, v, &workspace, span.s_begin_m);
      ++answer.runs;
      std::string criterion;
      const double index = RideIndexOfRun(run, limits, &criterion);
      if (index <= 1.0) {
        index_at_speed = index;
        binding = criterion;
        return true;
      }
      last_failure = "at " + DescribeValue(v) + " m/s " +
                     (run.status.ok ? DescribeLimits(limits) + " exceeded (ride index " + DescribeValue(index) + ")" : run.status.reason);
      return false;
    };
    double passing = 0.0, failing = top_speed_mps;
    bool found = false;
    for (double v = top_speed_mps; v >= options.min_speed_mps - 1e-12; v -= options.speed_step_mps) {
      if (keeps(v)) {
        passing = v;
        found = true;
        break;
      }
      failing = v;
    }
    if (found && passing == top_speed_mps) {
      answer.at_top_speed = true;
      binding.clear();
    } else if (found) {
      // Highest passing speed below the lowest failing one above it, by bisection.
      double index_passing = index_at_speed;
      std::string binding_passing = binding;
      while (failing - passing > options.tolerance_mps) {
        const double mid = 0.5 * (passing + failing);
        if (keeps(mid)) {
          passing = mid;
          index_passing = index_at_speed;
          binding_passing = binding;
        } else {
          failing = mid;
        }
      }
      index_at_speed = index_passing;
      binding = binding_passing;
    }
    if (!found) {
      answer.impassable = true;
      answer.time_s = std::numeric_limits<double>::infinity();
      answer.status = Status::Failure("stretch at s = " + DescribeValue(span.s_begin_m) + " m: no speed from " +
                                      DescribeValue(options.min_speed_mps) + " m/s up keeps the limits; " + last_failure);
    } else {
      answer.status = Status::Ok();
      answer.speed_mps = passing;
      answer.breaking_speed_mps = answer.at_top_speed ? 0.0 : failing;
      answer.ride_index = index_at_speed;
      answer.binding_criterion = binding;
      answer.time_s = length_m / passing;
    }
    oracle.time_s += answer.time_s;
    oracle.runs += answer.runs;
    oracle.stretches.push_back(answer);
  }
  return oracle;
}

}  // namespace tsa
