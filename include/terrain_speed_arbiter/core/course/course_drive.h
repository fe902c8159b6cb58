// The closed loop: the 18-DOF vehicle drives a course in one continuous simulation while the arbiter
// decides, every decision period of simulated time, on the preview the vehicle would see (the course's
// true height field around it), the fail-safe supervisor shapes the limit as the node does (hold time,
// rise rate, fallback), and a longitudinal controller brings the drive's speed command toward the
// published limit within the vehicle's acceleration and braking limits. What a run counts: time,
// distance, the mode's peak limit exceeded (where, how long, how far), time at the fallback.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "terrain_speed_arbiter/core/arbiter.h"
#include "terrain_speed_arbiter/core/common/status.h"
#include "terrain_speed_arbiter/core/course/course.h"
#include "terrain_speed_arbiter/core/course/course_lidar.h"
#include "terrain_speed_arbiter/core/dynamics/simulator.h"

namespace tsa {

/// What the arbiter's preview is made from.
enum class CourseSensor {
  kIdeal,  ///< the course's true height field
  kLidar,  ///< the map a spinning lidar on the vehicle accumulates (CourseLidar), with its noise and gaps
};
/// "ideal", "lidar".
const char* CourseSensorName(CourseSensor sensor);
/// Parses "ideal" or "lidar"; false otherwise.
bool ParseCourseSensor(const std::string& name, CourseSensor* sensor);

/// The simulator of a course run (its closed loop and its oracle): the defaults with the heading hold on,
/// so that the vehicle keeps to its course over kilometres (HeadingHold).
SimulatorOptions CourseSimulatorOptions();

/// How a closed-loop run is made.
struct CourseDriveOptions {
  CourseSensor sensor = CourseSensor::kIdeal;
  CourseLidarOptions lidar;  ///< the lidar sensor's (sensor kLidar); its map's cells are its grid_resolution_m
  double decision_period_s = 0.1;   ///< simulated time between decisions [s], > 0, a multiple of the simulator's step
  /// The speed command rises at most this fast [m/s^2], >= 0; 0: the vehicle file's drive.max_accel,
  /// 1 m/s^2 where it states none.
  double max_accel_mps2 = 0.0;
  /// And falls at most this fast (braking) [m/s^2], >= 0; 0: the vehicle file's drive.max_decel, where it
  /// states none twice the arbiter's braking deceleration: the envelope plans with half of what the vehicle
  /// can brake, and a limit that falls at once (a stop seen late) is followed as hard as the vehicle can.
  double max_decel_mps2 = 0.0;
  double start_speed_mps = 0.5;     ///< rolling speed at the start of the lead-in [m/s], > 0
  /// Flat straight ground before the course that the vehicle drives first [m], >= 0: it meets the course
  /// at the arbiter's speed, and with the lidar with a map of the ground ahead.
  double lead_in_m = 30.0;
  /// Cells of the ideal sensor's height grid [m], > 0. Bilinear reading of cells this size rounds a
  /// feature's crest: 0.1 m cells read a 0.12 m cosine bump 0.6 m long 8 mm low, and the vehicle then
  /// crosses it 7 % harder than the arbiter predicted; 0.05 m cells read it within 2 mm.
  double grid_resolution_m = 0.05;
  double grid_margin_m = 1.0;       ///< the grid's band beyond each track [m], >= 0
  /// The grid is cut from the course in pieces this long and reused while the preview lies within one [m],
  /// > preview length.
  double grid_piece_m = 120.0;
  /// An exceedance is the mode's peak limit exceeded by more than this fraction (0.1: above 1.1 limit),
  /// > -1 (a negative margin counts the near misses: -0.1, above 0.9 limit).
  double exceedance_margin = 0.1;
  /// Exceedances closer together than this are one [s], >= 0.
  double exceedance_merge_s = 0.5;
  /// The run fails when it takes longer than this many times the course length at 1 m/s [1], > 0.
  double max_time_per_m_s = 10.0;
  /// The run ends, failed and `stopped`, when the front wheels advance less than 0.1 m in this much
  /// simulated time [s], > 0: the arbiter allows no speed there (the mode's limits cannot be kept at the
  /// lowest speed), or the vehicle cannot move.
  double stall_time_s = 10.0;
  double trace_period_s = 0.1;      ///< the trace's sample period [s], > 0

  bool IsValid(std::string* why) const;
};

/// One stretch of time with the peak limit exceeded by more than the margin.
struct Exceedance {
  double start_s_m = 0.0;       ///< arc length of the front wheels where it began [m]
  double end_s_m = 0.0;         ///< and where it ended [m]
  double duration_s = 0.0;      ///< time above the margin [s]
  double worst_accel_mps2 = 0.0;  ///< largest |vertical acceleration| in it [m/s^2]
  double worst_ratio = 0.0;     ///< worst_accel / the mode's peak limit [1]
  std::size_t stretch = 0;      ///< the course's stretch where it began (index)
};

/// A sample of the run every trace_period_s.
struct DriveSample {
  double time_s = 0.0;
  double s_m = 0.0;               ///< front wheels' arc length [m]
  double speed_mps = 0.0;         ///< chassis speed [m/s]
  double command_mps = 0.0;       ///< the drive's speed command [m/s]
  double limit_mps = 0.0;         ///< the published limit [m/s]
  double peak_accel_mps2 = 0.0;   ///< largest |vertical acceleration| since the previous sample [m/s^2]
  double accel_mps2 = 0.0;        ///< the vertical acceleration at the ride point at the sample, gravity excluded [m/s^2]
  double com_s_m = 0.0;           ///< chassis centre of mass's arc length on the course [m] (negative on the lead-in)
  bool fallback = false;          ///< the supervisor was at its fallback (FAILSAFE)
};

/// Outcome of a closed-loop run.
struct CourseDriveResult {
  Status status;                  ///< failure with the reason (the simulation failed, the vehicle stopped)
  std::string mode;
  double accel_limit_mps2 = 0.0;  ///< the mode's peak limit [m/s^2]
  double max_accel_mps2 = 0.0;    ///< the command's rise and fall limits the run used [m/s^2]
  double max_decel_mps2 = 0.0;
  double distance_m = 0.0;        ///< course length driven [m]
  double time_s = 0.0;            ///< the front wheels from the course start to its end [s]
  double mean_speed_mps = 0.0;    ///< distance / time [m/s]
  std::vector<Exceedance> exceedances;  ///< from the front wheels at the start until the rear wheels leave the end
  double exceedance_time_s = 0.0;  ///< their total duration [s]
  double worst_ratio = 0.0;        ///< largest |vertical acceleration| over the limit on the course [1]
  double fallback_time_s = 0.0;    ///< time the supervisor was at its fallback [s]
  /// The vehicle stopped on the course (stall_time_s): where its front wheels stood, in which stretch;
  /// the status says why (the published limit there and the decision's reason).
  bool stopped = false;
  double stop_s_m = 0.0;
  std::size_t stop_stretch = 0;
  long decisions = 0;
  std::vector<DriveSample> trace;
};

/// Drives `layout` with the arbiter's mode `mode_name`, the ideal sensor (the course's height field).
/// Deterministic: decisions use the modelled clock. Throws std::invalid_argument on invalid options or an
/// unknown mode; run-time trouble comes back in the status.
CourseDriveResult DriveCourse(const CourseLayout& layout, const Arbiter& arbiter, const std::string& mode_name,
                              const CourseDriveOptions& options = {});

}  // namespace tsa
