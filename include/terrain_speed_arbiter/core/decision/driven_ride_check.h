// The model check on the ground the vehicle has driven (doc/model_check.md): the heights the arbiter
// previewed, the vehicle's positions and the ride its IMU measured (imu_ride.h) in; per driven stretch the
// ride predicted there and the ride measured out, into the running estimate (model_check.h).
//
// The ground: every preview's heights are laid on the vehicle's odometer (the distance its reference point
// has travelled), a preview sample at arc length s at odometer o_vehicle + s - s_vehicle. A preview
// writes only the ground still ahead of the front wheels and only heights it knows, so a stretch keeps what
// the arbiter saw of it before driving it.
//
// A stretch is `stretch_length_m` of the reference point's travel, [a, b). Measured: the largest |ride
// acceleration| while the reference point was in it. Predicted: the arbiter's simulator drives the
// previewed ground from `run_in_m` before a (after its own flat run-in), its speed command following the
// speed the vehicle drove each metre, and the largest |ride acceleration| while its reference point (the
// chassis centre of mass) is in [a, b). Both at the same ride point. Besides the peak (the paper's
// criterion, from which the scale is learned), every criterion in `criteria` is compared the same way: the
// measured ride resampled every `meter_dt_s` and the prediction's every simulator step go through a
// RideCriteriaMeter (ride_criteria.h) settled over the ride before the stretch, accumulated over it; each
// criterion has its own estimate.
#pragma once

#include <deque>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "terrain_speed_arbiter/core/common/status.h"
#include "terrain_speed_arbiter/core/decision/model_check.h"
#include "terrain_speed_arbiter/core/dynamics/ride_criteria.h"
#include "terrain_speed_arbiter/core/dynamics/simulator.h"
#include "terrain_speed_arbiter/core/terrain/track_profile.h"

namespace tsa {

/// How driven stretches are cut and checked.
struct DrivenRideOptions {
  double stretch_length_m = 10.0;   ///< the reference point's travel per stretch [m], > 0
  double run_in_m = 5.0;            ///< previewed ground the prediction drives before a stretch [m], >= 0
  double ds_m = 0.05;               ///< spacing of the recorded ground [m], > 0
  double ground_kept_m = 100.0;     ///< ground kept behind the vehicle [m], >= run_in_m + stretch_length_m
  double min_speed_mps = 0.5;       ///< a stretch driven slower on any metre is not checked [m/s], > 0
  /// A stretch whose predicted peak is below this is not checked [m/s^2], >= 0: on smooth ground the IMU's
  /// noise and bias are a large part of what it measures, and the ratio says nothing about the model.
  double min_predicted_mps2 = 1.0;
  double max_ride_gap_s = 0.1;      ///< a stretch with a longer gap between ride samples is not checked [s], > 0
  double max_pose_jump_m = 2.0;     ///< a pose this far from the previous one restarts the odometer [m], > 0
  /// The criteria compared besides the peak (the peak always is, first); each once.
  std::vector<RideCriterion> criteria;
  double meter_dt_s = 0.005;        ///< the measured ride's resampling for the meter [s], in (0, 0.01]
  double meter_settle_s = 2.0;      ///< ride before the stretch that settles the meter's filters [s], >= 0
  ModelCheckOptions estimator;

  bool IsValid(std::string* why) const;
};

/// One criterion of a checked stretch.
struct DrivenCriterion {
  RideCriterion criterion = RideCriterion::kPeak;
  double predicted = 0.0;      ///< in the criterion's unit
  double measured = 0.0;
  ModelCheckEstimate estimate;  ///< that criterion's, after the stretch
};

/// One driven stretch, checked or not.
struct DrivenStretch {
  /// Failure: the stretch was not checked, and why (unknown ground, a gap in the ride, a stop, a
  /// simulation that failed). Nothing then reaches the estimate.
  Status status;
  double start_stamp_s = 0.0, end_stamp_s = 0.0;  ///< when the reference point entered and left it [s]
  ModelCheckSample sample;          ///< odometer range, mean speed, predicted and measured peak [m/s^2]
  ModelCheckEstimate estimate;      ///< the peak's, after it (the scale)
  /// When checked: the peak, then each of DrivenRideOptions::criteria, with its values and estimate.
  std::vector<DrivenCriterion> criteria;
};

/// The driven stretches of one vehicle. Not thread-safe; deterministic for the same calls.
class DrivenRideCheck {
 public:
  /// `simulator` must outlive the check; `front_reach_m` is how far ahead of the reference point the
  /// front wheels touch the ground (front axle and a wheel radius) [m], >= 0. Throws
  /// std::invalid_argument on invalid options.
  DrivenRideCheck(const Simulator& simulator, double front_reach_m, const DrivenRideOptions& options = {});

  /// The vehicle's reference point at `stamp_s` (any planar frame, the same for every call). A stamp
  /// not after the previous pose's is ignored; a jump beyond max_pose_jump_m, or a non-finite value,
  /// drops the stretch under way and starts afresh from here.
  void AddPose(double stamp_s, const Eigen::Vector2d& xy_m);
  /// A preview decided with the vehicle at `vehicle_s_m` along it (TrackProfiles::s_start_m +
  /// behind_vehicle_m) at `stamp_s`: its heights ahead of the front wheels are recorded, laid on the
  /// odometer as it read at `stamp_s` (between poses, interpolated; after the latest, the latest). Poses
  /// added meanwhile (a decision takes time) do not shift it. A stamp older than the poses kept is ignored.
  void AddPreview(const TrackProfiles& preview, double vehicle_s_m, double stamp_s);
  /// The ride at `stamp_s` [m/s^2] (ImuRide's). Closes, and returns, every stretch the vehicle has left
  /// whose ride is complete; usually none.
  std::vector<DrivenStretch> AddRide(double stamp_s, double vertical_accel_mps2);

  double odometer_m() const { return odometer_m_; }
  /// The peak's estimator (the scale).
  const ModelCheckEstimator& estimator() const { return estimators_.front(); }
  /// The criteria compared: the peak, then DrivenRideOptions::criteria.
  const std::vector<RideCriterion>& criteria() const { return criteria_; }
  /// The estimate of criteria()[i].
  const ModelCheckEstimate& estimate(std::size_t i) const { return estimators_.at(i).estimate(); }
  const DrivenRideOptions& options() const { return options_; }
  long unchecked_stretches() const { return unchecked_; }

 private:
  struct Pose {
    double stamp_s, odometer_m;
  };
  struct Ride {
    double stamp_s, accel_mps2;
  };
  void Restart();
  // When the reference point passed odometer `o`, by the poses (NaN if they do not reach it).
  double StampAt(double odometer_m) const;
  // The odometer at `stamp_s`, by the poses (the latest after them, NaN before them).
  double OdometerAt(double stamp_s) const;
  DrivenStretch Check(double a_m, double b_m, double t_a, double t_b);
  // The ride predicted over [a, b) with `speeds_mps` the speed driven on each metre from a: false on failure
  // (why in `why`).
  bool Predict(double a_m, double b_m, const std::vector<double>& speeds_mps, RideCriteriaValues* predicted,
               std::string* why);
  // The measured criteria over [t_a, t_b) from the rides kept.
  RideCriteriaValues Measure(double t_a, double t_b) const;

  const Simulator& simulator_;
  double front_reach_m_;
  DrivenRideOptions options_;
  std::vector<RideCriterion> criteria_;
  std::vector<ModelCheckEstimator> estimators_;  // one per criterion
  SimulationWorkspace workspace_;
  // The recorded ground: sample k at odometer (first_k_ + k) * ds.
  long first_k_ = 0;
  std::deque<double> z_left_m_, z_right_m_;
  bool has_pose_ = false;
  Eigen::Vector2d last_xy_m_ = Eigen::Vector2d::Zero();
  double last_pose_stamp_s_ = 0.0;
  double odometer_m_ = 0.0;
  std::deque<Pose> poses_;
  std::deque<Ride> rides_;
  double stretch_start_m_ = 0.0;  // of the stretch under way
  bool stretch_started_ = false;
  long unchecked_ = 0;
};

}  // namespace tsa
