// Drives the vehicle at a commanded speed (the chassis speed over the ground, held by the drive's outer
// loop: SpeedControl in newmark.h) over a left/right profile pair and reports its response (the vertical
// acceleration is that of the vehicle's ride point, by default the chassis centre of mass, along world z,
// gravity excluded, and the ride criteria of ride_criteria.h are computed from it). Built once from the
// const VehicleModel, run many times with a reusable SimulationWorkspace (the database builder and the
// online verification do both).
//
// Course along world x = arc length s: a flat run-in at each track's first height, the profile, then a flat
// run-out at each track's last height long enough for the rear wheels to cross the whole profile. The
// vehicle starts in static equilibrium (solved by Newton, not settled by simulation) rolling at the
// commanded speed with its front wheels run_in_length_m before the profile; the three wheels of a side meet
// the profile at their own x. The run ends when the rear wheels have left the profile.
#pragma once

#include <chrono>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "terrain_speed_arbiter/core/common/status.h"
#include "terrain_speed_arbiter/core/dynamics/newmark.h"
#include "terrain_speed_arbiter/core/dynamics/ride_criteria.h"
#include "terrain_speed_arbiter/core/dynamics/vehicle_model.h"
#include "terrain_speed_arbiter/core/terrain/track_profile.h"

namespace tsa {

/// Simulator settings.
struct SimulatorOptions {
  NewmarkOptions newmark;             ///< integration (default dt = 1 ms, beta = 1/4, gamma = 1/2)
  SpeedControl speed_control;         ///< the drive's outer loop, holding the commanded chassis speed
  HeadingHold heading_hold;           ///< skid steering along the course (off: the database's and decisions' runs)
  double run_in_length_m = 5.0;       ///< flat ground the front wheels drive before the profile [m] > wheel radius
  double max_tilt_rad = 1.0471975511965976;  ///< |roll| or |pitch| beyond this ends the run as overturned [rad] in (0, 1.5]
  bool record_trace = false;          ///< keep the time history (SimulationResult::trace)
  int trace_every = 1;                ///< record every n-th step, >= 1

  bool IsValid(std::string* why) const;
};

/// One recorded instant of a run.
struct TraceSample {
  double time_s = 0.0;                ///< [s]
  double x_m = 0.0, z_m = 0.0;        ///< chassis centre of mass in the world [m]
  double roll_rad = 0.0, pitch_rad = 0.0;  ///< [rad]
  double speed_mps = 0.0;             ///< world forward velocity of the chassis centre of mass [m/s]
  double vertical_accel_mps2 = 0.0;   ///< world-vertical acceleration at the ride point, gravity excluded [m/s^2]
  std::array<double, kNumWheels> normal_force_n{};  ///< tyre normal forces [N]
};

/// Outcome of one run. Every figure is over the measured part (front wheels reaching the profile until the
/// rear wheels leave it) and valid only when status.ok.
struct SimulationResult {
  Status status;                      ///< failure with the reason (bad input, NaN, divergence, overturn, Newton)
  double a_max_mps2 = 0.0;            ///< max |world-vertical acceleration at the ride point| [m/s^2]
  double a_rms_mps2 = 0.0;            ///< its root mean square [m/s^2]
  /// Every ride criterion of that acceleration (a_max_mps2 and a_rms_mps2 among them), over the measured
  /// part; the filters run from the start of the run.
  RideCriteriaValues criteria;
  double mean_speed_mps = 0.0;        ///< mean world forward speed of the chassis centre of mass [m/s]
  double max_wheel_rate_radps = 0.0;  ///< largest |wheel spin rate| relative to its arm over the whole run [rad/s]
  double max_pitch_rad = 0.0;         ///< max |pitch| [rad]
  double max_roll_rad = 0.0;          ///< max |roll| [rad]
  double contact_loss_fraction = 0.0;  ///< fraction of wheel-steps without tyre contact, in [0, 1]
  double sim_time_s = 0.0;            ///< simulated time of the whole run, run-in included [s]
  double wall_time_s = 0.0;           ///< wall-clock time of the run (equilibrium and integration) [s]
  double real_time_factor = 0.0;      ///< sim_time_s / wall_time_s
  long steps = 0;                     ///< time steps taken
  long newton_iterations = 0;         ///< Newton iterations over the run
  long newton_matrix_updates = 0;     ///< Newton matrix rebuilds over the run
  std::vector<TraceSample> trace;     ///< when SimulatorOptions::record_trace
};

/// Scratch space of the simulator: reuse it across runs so that runs after the first do not allocate
/// (except for the trace).
struct SimulationWorkspace {
  std::vector<double> z_left_m, z_right_m;  ///< the course (run-in, profile, run-out) heights
  std::vector<double> inverse_length2_left, inverse_length2_right;  ///< of their segments (TrackGround)
  TrackGround ground;
  VehicleState state;
};

/// Static equilibrium of the vehicle rolling at `speed_mps` on `ground` with its chassis centre of mass at
/// world x = `x_m` (y = 0, yaw = 0): solves height, roll, pitch and the six arm angles so that the
/// generalized forces vanish, with wheel rates matching the speed. `state` receives q, u and a.
Status SolveStaticEquilibrium(const VehicleModel& model, const TrackGround& ground, double x_m, double speed_mps,
                              VehicleState* state);

/// The vehicle standing still on flat, level ground (z = 0): its static equilibrium and what holds it.
/// Every figure is valid only when status.ok.
struct RestResult {
  Status status;  ///< failure with the reason: no equilibrium, a wheel off the ground, or an unstable one
  double com_height_m = 0.0;  ///< chassis centre of mass above the ground [m]
  double pitch_rad = 0.0;     ///< chassis pitch (positive nose down) [rad]
  double roll_rad = 0.0;      ///< chassis roll (positive left side up) [rad]
  std::array<double, kNumWheels> arm_angle_rad{};               ///< each arm from its nominal angle [rad]
  std::array<double, kNumWheels> spring_compression_force_n{};  ///< each spring's force, positive in compression [N]
  std::array<double, kNumWheels> tyre_load_n{};                 ///< each tyre's normal force [N]
  /// Largest |h - Q| of the equilibrium's nine equations (vertical force [N], roll and pitch moments and the
  /// six arm moments [N m]) at the solution.
  double residual = 0.0;
};

/// Solves the static equilibrium at rest on flat ground (SolveStaticEquilibrium at speed 0) and checks it:
/// every tyre carries load and the equilibrium is stable. Never throws for a valid model.
RestResult SolveRestOnFlatGround(const VehicleModel& model);

/// The simulator: const after construction.
class Simulator {
 public:
  /// Throws std::invalid_argument when `options` is invalid. `model` must outlive the simulator.
  Simulator(const VehicleModel& model, const SimulatorOptions& options);

  const SimulatorOptions& options() const { return options_; }
  const VehicleModel& model() const { return model_; }

  /// Drives the profiles at `speed_mps`. Throws std::invalid_argument when the speed is not in
  /// (0, speed_limit]; a profile that is inconsistent, shorter than the run-in or has unknown (NaN) heights
  /// gives a failed status. The figures are measured from when the front wheels reach
  /// max(profile start, `measure_from_s_m`) (a later start leaves the profile before it as run-in, so a
  /// stretch of road can be simulated from the vehicle's response to the road before it).
  SimulationResult Run(const TrackProfiles& profiles, double speed_mps, SimulationWorkspace* workspace,
                       double measure_from_s_m = -std::numeric_limits<double>::infinity()) const;
  /// Distance the chassis travels in a Run over a profile `profile_length_m` long: the run-in, the profile,
  /// the wheelbase and a wheel radius [m]. At speed v a run simulates about this / v seconds.
  double CourseLengthM(double profile_length_m) const;

 private:
  const VehicleModel& model_;
  SimulatorOptions options_;
};

/// A run the caller drives step by step, the commanded speed free to change between steps (a vehicle that
/// follows a speed limit as it drives). Simulator::Run is one at a constant command. The course, the start
/// and the measurement are those of Run; the workspace holds the state, so keep it alive and unshared
/// while the session runs.
class SimulationSession {
 public:
  /// Lays the course out over `profiles` in `workspace` and starts the vehicle in its equilibrium rolling
  /// at `initial_speed_mps` (in (0, speed limit], else std::invalid_argument) with its front wheels the
  /// run-in before the profile. A profile Run refuses leaves the session not running, the reason in Result().
  SimulationSession(const Simulator& simulator, const TrackProfiles& profiles, double initial_speed_mps,
                    SimulationWorkspace* workspace, double measure_from_s_m = -std::numeric_limits<double>::infinity());
  ~SimulationSession();
  SimulationSession(const SimulationSession&) = delete;
  SimulationSession& operator=(const SimulationSession&) = delete;

  /// Advances one time step with the drive holding `speed_target_mps` ([0, speed limit], else
  /// std::invalid_argument). Returns whether the session still runs: false once the rear wheels have left
  /// the profile or the run failed (diverged, overturned: the reason in Result()).
  bool Step(double speed_target_mps);
  /// Ends a running session as failed with this reason (a caller's own limit: time, steps).
  void Abort(const std::string& reason);
  /// The outcome, as Run reports it (criteria over the measured part when it ended normally). Call once,
  /// at the end: it hands the result over and stops the session.
  SimulationResult Result();

  bool running() const { return running_; }
  long steps() const { return result_.steps; }
  const VehicleState& state() const;
  /// World x of the chassis centre of mass where the run ends (the rear wheels leave the profile) [m].
  double x_end_m() const { return x_end_m_; }
  /// Arc length under the front-most wheel's design position [m] (the profile's s at the front axle).
  double front_wheel_s_m() const;
  /// Vertical acceleration at the ride point after the last step, gravity excluded [m/s^2].
  double vertical_accel_mps2() const { return vertical_accel_mps2_; }
  /// Whether the last step was in the measured part.
  bool measuring() const { return measuring_; }

 private:
  bool Fail(const Status& why);

  const Simulator& simulator_;
  SimulationWorkspace* ws_;
  std::unique_ptr<NewmarkIntegrator> integrator_;
  IntegratorEnvironment environment_;
  RideCriteriaMeter meter_;
  SimulationResult result_;
  std::chrono::steady_clock::time_point wall_start_;
  Eigen::Vector3d ride_point_m_ = Eigen::Vector3d::Zero();
  double speed_target_mps_ = 0.0;
  double front_wheel_x_m_ = 0.0;
  double x_measure_m_ = 0.0;
  double x_end_m_ = 0.0;
  double vertical_accel_mps2_ = 0.0;
  double sum_speed_mps_ = 0.0;
  long measured_ = 0;
  long lost_ = 0;
  bool measuring_ = false;
  bool running_ = false;
  bool finished_ = false;
  bool failed_ = false;
};

}  // namespace tsa
