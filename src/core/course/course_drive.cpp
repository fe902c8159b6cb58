#include "terrain_speed_arbiter/core/course/course_drive.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "terrain_speed_arbiter/core/common/check.h"
#include "terrain_speed_arbiter/core/decision/fail_safe_supervisor.h"

namespace tsa {
namespace {

Eigen::Vector2d Xy(const CoursePose& pose) { return Eigen::Vector2d(pose.x_m, pose.y_m); }

constexpr double kPathSpacingM = 0.5;  // the planned path's points along the course [m]

// The lead-in is ground the vehicle has come over, and its map holds it: unknown cells of the lidar's map
// there take the course's field (its variance the lidar's range noise). A vehicle that stood blind before
// rings metres apart would never see enough road to start.
void AddKnownLeadIn(const CourseLayout& ground, double lead_m, double piece_begin_m, const CourseLidarOptions& lidar,
                    HeightGrid* map) {
  if (piece_begin_m >= lead_m) return;
  const HeightGrid known = ground.LocalGrid(piece_begin_m, lead_m, map->resolution_m(), lidar.map_margin_m);
  const float variance_m2 = static_cast<float>(lidar.range_noise_sigma_m * lidar.range_noise_sigma_m);
  for (int iy = 0; iy < map->size_y(); ++iy) {
    for (int ix = 0; ix < map->size_x(); ++ix) {
      if (std::isfinite(map->height(ix, iy))) continue;
      int jx = 0, jy = 0;
      if (!known.CellAt(map->CellCenterX(ix), map->CellCenterY(iy), &jx, &jy) || !std::isfinite(known.height(jx, jy))) continue;
      map->set_height(ix, iy, known.height(jx, jy));
      if (map->has_variance()) map->set_variance_m2(ix, iy, variance_m2);
    }
  }
}

// The vehicle frame (at the chassis centre of mass) in the course's world frame: the simulation drives the
// course unrolled along x, its lateral offset and yaw relative to the centreline.
LidarPose PoseOnCourse(const CourseLayout& ground, const VehicleState& state, double ground_length_m) {
  const double s_m = std::clamp(state.q[0], 0.0, ground_length_m);
  const CoursePose centre = ground.PoseAt(s_m);
  const Eigen::Matrix3d& r = state.rotation;
  LidarPose pose;
  pose.s_m = s_m;
  pose.x_m = centre.x_m - std::sin(centre.heading_rad) * state.q[1];
  pose.y_m = centre.y_m + std::cos(centre.heading_rad) * state.q[1];
  pose.z_m = state.q[2];
  pose.yaw_rad = centre.heading_rad + std::atan2(r(1, 0), r(0, 0));
  pose.pitch_rad = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  pose.roll_rad = std::atan2(r(2, 1), r(2, 2));
  return pose;
}

}  // namespace

SimulatorOptions CourseSimulatorOptions() {
  SimulatorOptions options;
  options.heading_hold.enabled = true;
  return options;
}

const char* CourseSensorName(CourseSensor sensor) { return sensor == CourseSensor::kLidar ? "lidar" : "ideal"; }

bool ParseCourseSensor(const std::string& name, CourseSensor* sensor) {
  if (name == "ideal") *sensor = CourseSensor::kIdeal;
  else if (name == "lidar") *sensor = CourseSensor::kLidar;
  else return false;
  return true;
}

bool CourseDriveOptions::IsValid(std::string* why) const {
  std::string inner;
  const auto positive = [&](double value, const char* name) {
    return (std::isfinite(value) && value > 0.0) || Invalid(why, std::string(name) + ": expected a finite value > 0, got " + DescribeValue(value));
  };
  const auto non_negative = [&](double value, const char* name) {
    return (std::isfinite(value) && value >= 0.0) || Invalid(why, std::string(name) + ": expected a finite value >= 0, got " + DescribeValue(value));
  };
  return positive(decision_period_s, "decision_period_s") && non_negative(max_accel_mps2, "max_accel_mps2") &&
         non_negative(max_decel_mps2, "max_decel_mps2") && positive(start_speed_mps, "start_speed_mps") && non_negative(lead_in_m, "lead_in_m") &&
         positive(grid_resolution_m, "grid_resolution_m") && non_negative(grid_margin_m, "grid_margin_m") &&
         positive(grid_piece_m, "grid_piece_m") && ((std::isfinite(exceedance_margin) && exceedance_margin > -1.0) ||
          Invalid(why, "exceedance_margin: expected a finite value > -1, got " + DescribeValue(exceedance_margin))) &&
         non_negative(exceedance_merge_s, "exceedance_merge_s") && positive(max_time_per_m_s, "max_time_per_m_s") && positive(stall_time_s, "stall_time_s") &&
         positive(trace_period_s, "trace_period_s") &&
         (sensor != CourseSensor::kLidar || lidar.IsValid(&inner) || Invalid(why, "lidar." + inner));
}

CourseDriveResult DriveCourse(const CourseLayout& layout, const Arbiter& arbiter, const std::string& mode_name,
                              const CourseDriveOptions& options) {
  RequireValid(options, "CourseDriveOptions");
  const OperationMode* mode = FindMode(arbiter.modes(), mode_name);
  Require(mode != nullptr, "DriveCourse mode", "one of " + ModeNames(arbiter.modes()), mode_name);
  double accel_limit_mps2 = 0.0;
  for (const CriterionLimit& limit : ModeLimits(*mode)) {
    if (limit.criterion == RideCriterion::kPeak) accel_limit_mps2 = limit.limit;
  }
  Require(accel_limit_mps2 > 0.0, "DriveCourse mode " + mode_name, "a peak limit (the closed loop counts peak exceedances)",
          DescribeLimits(ModeLimits(*mode)));
  const double preview_m = arbiter.options().tracks.preview_length_m;
  Require(options.grid_piece_m > preview_m + 10.0, "CourseDriveOptions.grid_piece_m",
          "more than the preview length + 10 m (" + DescribeValue(preview_m + 10.0) + ")", options.grid_piece_m);
  const VehicleModel model(arbiter.vehicle());
  const Simulator simulator(model, CourseSimulatorOptions());
  const double dt = simulator.options().newmark.time_step_s;
  const long steps_per_decision = std::lround(options.decision_period_s / dt);
  Require(steps_per_decision >= 1 && std::abs(steps_per_decision * dt - options.decision_period_s) < 1e-9 * options.decision_period_s + 1e-12,
          "CourseDriveOptions.decision_period_s", "a multiple of the simulator's step " + DescribeValue(dt), options.decision_period_s);
  const long steps_per_sample = std::max(1L, std::lround(options.trace_period_s / dt));

  CourseDriveResult result;
  result.mode = mode_name;
  result.accel_limit_mps2 = accel_limit_mps2;
  const VehicleParams& vehicle = arbiter.vehicle();
  const auto chosen = [](double given, double stated, double otherwise) {
    return given > 0.0 ? given : std::isnan(stated) ? otherwise : stated;
  };
  result.max_accel_mps2 = chosen(options.max_accel_mps2, vehicle.drive_max_accel_mps2, 1.0);
  result.max_decel_mps2 = chosen(options.max_decel_mps2, vehicle.drive_max_decel_mps2, 2.0 * arbiter.options().decision.a_brake_mps2);
  const double length_m = layout.length_m();
  // Before the course's start, flat and straight ground the vehicle drives first, so that it meets the
  // course at the arbiter's speed and, with the lidar, with a map of the ground ahead (a vehicle arrives;
  // it does not start on the course). Arc lengths of the ground are the course's plus lead_m.
  Course extended_course = layout.course();
  const double lead_m = options.lead_in_m;
  if (lead_m > 0.0) {
    CourseStretch lead_in;
    lead_in.type = StretchType::kGrade;
    lead_in.name = "lead-in";
    lead_in.length_m = lead_m;
    extended_course.stretches.insert(extended_course.stretches.begin(), lead_in);
    extended_course.start_x_m -= lead_m * std::cos(extended_course.start_heading_rad);
    extended_course.start_y_m -= lead_m * std::sin(extended_course.start_heading_rad);
  }
  // The ground goes on past the course's end, level and straight, so that the arbiter sees road ahead
  // (not the end of a planned path, where it stops the vehicle) until the vehicle has left the course.
  CourseStretch run_out;
  run_out.type = StretchType::kGrade;
  run_out.name = "run-out";
  run_out.length_m = preview_m + 20.0;
  extended_course.stretches.push_back(run_out);
  const CourseLayoutResult extended = CourseLayout::Build(extended_course);
  if (!extended.status.ok) {
    result.status = Status::Failure("course '" + layout.course().name + "' with its lead-in and run-out: " + extended.status.reason);
    return result;
  }
  const CourseLayout& ground = extended.layout;
  // The lidar scans the ground with the lead-in and the run-out, as the vehicle drives it.
  std::unique_ptr<CourseLidar> lidar;
  if (options.sensor == CourseSensor::kLidar) lidar = std::make_unique<CourseLidar>(ground, options.lidar);
  double next_scan_time_s = 0.0;
  const double ground_length_m = ground.length_m();
  const double start_speed_mps = std::min(options.start_speed_mps, arbiter.vehicle().speed_limit_mps);
  SimulationWorkspace workspace;
  SimulationSession session(simulator, ground.Profiles(), start_speed_mps, &workspace);
  if (!session.running()) {
    result.status = session.Result().status;
    return result;
  }
  FailSafeSupervisor supervisor(arbiter.options().fail_safe);
  DecisionWorkspace decision_workspace(DecisionClock::Modelled());
  HeightGrid grid;
  std::vector<Eigen::Vector2d> path_xy_m;
  double piece_begin_m = 0.0, piece_end_m = -1.0;
  const double max_time_s = options.max_time_per_m_s * (length_m + lead_m) + 60.0;
  const double exceed_above_mps2 = (1.0 + options.exceedance_margin) * accel_limit_mps2;
  double command_mps = start_speed_mps, limit_mps = 0.0, time_s = 0.0, sample_peak_mps2 = 0.0;
  double last_exceed_time_s = -1e300;
  double progress_s_m = -1e300, progress_time_s = 0.0;  // where the front wheels last advanced 0.1 m, and when
  std::string decision_reason;
  double no_speed_from_s_m = -1.0;  // the latest decision's first window without a speed (course arc length), -1: none
  bool fallback = false, exceeding = false;
  long step = 0;
  const double exceed_merge_s = options.exceedance_merge_s;
  // From the front wheels at the course's end until the rear wheels leave it (the wheels' design positions).
  const double wheelbase_m = simulator.CourseLengthM(0.0) - simulator.options().run_in_length_m - arbiter.vehicle().wheel_radius_m;

  while (session.running()) {
    if (step % steps_per_decision == 0) {
      // A decision on the preview from where the vehicle's centre of mass is (the course's start before it).
      const double s_vehicle_m = std::min(std::max(session.state().q[0], 0.0), ground_length_m);
      // The map and the planned path come in pieces that stay the same while the preview lies within one
      // (a planner's path that changed every tick would change the preview's samples with it, and no
      // simulation of the decisions before could be reused).
      if (s_vehicle_m + preview_m + 2.0 > piece_end_m && piece_end_m < ground_length_m) {
        piece_begin_m = std::max(0.0, s_vehicle_m - 5.0);
        piece_end_m = std::min(ground_length_m, piece_begin_m + options.grid_piece_m);
        if (!lidar) grid = ground.LocalGrid(piece_begin_m, piece_end_m, options.grid_resolution_m, options.grid_margin_m);
        path_xy_m.clear();
        for (double s = piece_begin_m; s < piece_end_m; s += kPathSpacingM) path_xy_m.push_back(Xy(ground.PoseAt(s)));
        path_xy_m.push_back(Xy(ground.PoseAt(piece_end_m)));
      }
      if (lidar) {
        // The rotations made up to now, each from the pose the vehicle had, then the map of their returns
        // over the piece (the geometry stays while the piece does).
        for (; next_scan_time_s <= time_s + 1e-9; next_scan_time_s += lidar->options().period_s()) {
          lidar->Scan(next_scan_time_s, PoseOnCourse(ground, session.state(), ground_length_m));
        }
        grid = lidar->Map(piece_begin_m, piece_end_m);
        AddKnownLeadIn(ground, lead_m, piece_begin_m, lidar->options(), &grid);
      }
      const ArbiterDecision decided = arbiter.Decide(grid, path_xy_m, Xy(ground.PoseAt(s_vehicle_m)), &decision_workspace);
      supervisor.MapReceived(time_s, time_s);
      supervisor.PathReceived(time_s, time_s);
      if (!decided.status.ok) {
        supervisor.DecisionMade(decided.status, 0.0, false, "", time_s);
      } else {
        for (const ModeDecision& decision : decided.decisions.modes) {
          if (decision.mode == mode_name) {
            supervisor.DecisionMade(decision.status, decision.max_speed_mps, decision.degraded, decision.reason, time_s);
            decision_reason = decision.reason;
            // Where it allows no speed: its first window at 0 (the path's arc length is the course's from the piece's start).
            no_speed_from_s_m = -1.0;
            for (std::size_t j = 0; j < decision.windows.speed_mps.size() && no_speed_from_s_m < 0.0; ++j) {
              if (decision.windows.speed_mps[j] <= 0.0) {
                no_speed_from_s_m = std::clamp(piece_begin_m + decision.windows.s_start_m[j] - lead_m, 0.0, length_m);
              }
            }
          }
        }
      }
      const SupervisorOutput out = supervisor.Step(time_s, Status::Ok(), Status::Ok());
      limit_mps = std::min(out.commanded_speed_mps, arbiter.vehicle().speed_limit_mps);
      fallback = out.status == ArbiterStatus::kFailsafe;
      ++result.decisions;
    }
    // The longitudinal controller: the command moves toward the limit within the acceleration limits.
    command_mps = limit_mps > command_mps ? std::min(limit_mps, command_mps + result.max_accel_mps2 * dt)
                                          : std::max(limit_mps, command_mps - result.max_decel_mps2 * dt);
    session.Step(command_mps);  // a failed step ends the loop; its reason comes with the result
    ++step;
    time_s += dt;
    const double s_front_raw_m = session.front_wheel_s_m() - lead_m;  // on the course
    if (s_front_raw_m >= 0.0 && s_front_raw_m < length_m) {
      result.time_s += dt;
      if (fallback) result.fallback_time_s += dt;
    }
    if (s_front_raw_m >= 0.0 && s_front_raw_m < length_m + wheelbase_m) {
      const double a_mps2 = std::abs(session.vertical_accel_mps2());
      sample_peak_mps2 = std::max(sample_peak_mps2, a_mps2);
      result.worst_ratio = std::max(result.worst_ratio, a_mps2 / accel_limit_mps2);
      const double s_front_m = std::min(s_front_raw_m, length_m);
      if (a_mps2 > exceed_above_mps2) {
        if (!exceeding && time_s - last_exceed_time_s > exceed_merge_s) {
          Exceedance e;
          e.start_s_m = s_front_m;
          e.stretch = layout.StretchIndexAt(s_front_m);
          result.exceedances.push_back(e);
        }
        Exceedance& e = result.exceedances.back();
        e.end_s_m = s_front_m;
        e.duration_s += dt;
        result.exceedance_time_s += dt;
        e.worst_accel_mps2 = std::max(e.worst_accel_mps2, a_mps2);
        e.worst_ratio = e.worst_accel_mps2 / accel_limit_mps2;
        exceeding = true;
        last_exceed_time_s = time_s;
      } else {
        exceeding = false;
      }
    }
    if (step % steps_per_sample == 0) {
      DriveSample sample;
      sample.time_s = time_s;
      sample.s_m = s_front_raw_m;
      sample.speed_mps = session.state().VelocityW().x();
      sample.command_mps = command_mps;
      sample.limit_mps = limit_mps;
      sample.peak_accel_mps2 = sample_peak_mps2;
      sample.accel_mps2 = session.vertical_accel_mps2();
      sample.com_s_m = session.state().q[0] - lead_m;
      sample.fallback = fallback;
      result.trace.push_back(sample);
      sample_peak_mps2 = 0.0;
    }
    if (s_front_raw_m >= length_m + wheelbase_m + 1.0) break;  // the rear wheels have left the course
    if (s_front_raw_m > progress_s_m + 0.1) {
      progress_s_m = s_front_raw_m;
      progress_time_s = time_s;
    } else if (time_s - progress_time_s > options.stall_time_s && session.running()) {
      result.stopped = true;
      result.stop_s_m = std::clamp(s_front_raw_m, 0.0, length_m);
      result.stop_stretch = layout.StretchIndexAt(result.stop_s_m);
      const auto stretch_named = [&](double s_m) {
        const std::size_t k = layout.StretchIndexAt(s_m);
        return "stretch " + std::to_string(k) + " '" + layout.course().stretches[k].name + "'";
      };
      std::string why = "no progress for " + DescribeValue(options.stall_time_s) + " s at a published limit of " +
                        DescribeValue(limit_mps) + " m/s";
      if (no_speed_from_s_m >= 0.0) {
        why += ": the mode's limits allow no speed from s = " + DescribeValue(std::round(no_speed_from_s_m * 10.0) / 10.0) +
               " m (" + stretch_named(no_speed_from_s_m) + ")";
      }
      if (!decision_reason.empty()) why += " (" + decision_reason + ")";
      session.Abort("the vehicle stopped at s = " + DescribeValue(result.stop_s_m) + " m (" + stretch_named(result.stop_s_m) + "); " + why);
    }
    if (time_s > max_time_s && session.running()) {
      session.Abort("the vehicle had not finished the course after " + DescribeValue(time_s) + " s (at s = " +
                    DescribeValue(s_front_raw_m) + " m, limit " + DescribeValue(limit_mps) + " m/s)");
    }
  }
  const bool left_the_course = session.running();
  const SimulationResult run = session.Result();
  result.status = left_the_course ? Status::Ok() : run.status;
  if (!result.status.ok) {
    result.status.reason = "closed loop on course '" + layout.course().name + "': " + run.status.reason;
    return result;
  }
  result.distance_m = length_m;
  result.mean_speed_mps = result.time_s > 0.0 ? length_m / result.time_s : 0.0;
  return result;
}

}  // namespace tsa
