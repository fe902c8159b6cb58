// The oracle of a course: for each stretch, the highest constant speed at which the vehicle keeps an
// operation mode's limits on that stretch, found by simulating the stretch alone (with the road before it
// as run-in). Driving every stretch at its oracle speed is the fastest a mode allows with hindsight of the
// whole road; a closed-loop run's time over the oracle's says what the arbiter's caution costs.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "terrain_speed_arbiter/core/common/status.h"
#include "terrain_speed_arbiter/core/course/course.h"
#include "terrain_speed_arbiter/core/decision/operation_modes.h"
#include "terrain_speed_arbiter/core/dynamics/simulator.h"

namespace tsa {

/// How the oracle searches.
struct CourseOracleOptions {
  /// Road before each stretch the vehicle drives first, unmeasured, so that it meets the stretch as it
  /// would on the course [m], >= 0 (the course's start gives less to the first stretch).
  double lead_in_m = 10.0;
  /// Speeds tried: from the top speed (the lower of the mode's cap and the vehicle's limit) down in these
  /// steps [m/s], > 0; the highest that keeps the limits is then refined against the one above it.
  double speed_step_mps = 0.25;
  double tolerance_mps = 0.02;  ///< refinement to this [m/s], in (0, speed_step_mps]
  double min_speed_mps = 0.25;  ///< no speed down to this keeps the limits: the stretch is impassable [m/s], > 0

  bool IsValid(std::string* why) const;
};

/// The oracle's answer for one stretch.
struct StretchOracle {
  /// Failure when the stretch is impassable, with what the slowest speed tried gave.
  Status status;
  double speed_mps = 0.0;    ///< highest constant speed keeping the limits [m/s]; 0 when impassable
  /// The speed just above it found to break them (the search's upper bracket, within tolerance_mps of
  /// speed_mps) [m/s]; 0 at the top speed.
  double breaking_speed_mps = 0.0;
  bool at_top_speed = false;  ///< the top speed keeps them (the stretch does not limit the mode)
  bool impassable = false;    ///< no speed from min_speed_mps up keeps them
  double ride_index = 0.0;    ///< max over the mode's limits of criterion / limit at speed_mps (<= 1 when passable)
  std::string binding_criterion;  ///< the criterion reaching the limit first (CriterionKey); "" at the top speed
  double time_s = 0.0;        ///< length / speed_mps [s]; infinite when impassable
  long runs = 0;              ///< simulations it took
};

/// The oracle of a whole course.
struct CourseOracle {
  std::vector<StretchOracle> stretches;  ///< one per stretch of the course, in order
  double time_s = 0.0;  ///< sum of the stretches' times [s]; infinite when one is impassable
  long runs = 0;        ///< simulations in all
};

/// The ride index of a run for a mode's limits: max_i criterion_i / limit_i (a failed run: infinity), and
/// the criterion that gives it.
double RideIndexOfRun(const SimulationResult& run, const std::vector<CriterionLimit>& limits, std::string* binding = nullptr);

/// The oracle of `layout` for `mode`: each stretch simulated on its own, from `lead_in_m` of the course
/// before it (a stretch shorter than the simulator's run-in at the course's start takes road after it),
/// measured from its start to when the rear wheels leave its end. Deterministic; throws
/// std::invalid_argument on invalid options. A failed simulation (overturned, diverged) at a speed counts as
/// not keeping the limits.
CourseOracle ComputeCourseOracle(const CourseLayout& layout, const Simulator& simulator, const OperationMode& mode,
                                 const CourseOracleOptions& options = {});

}  // namespace tsa
