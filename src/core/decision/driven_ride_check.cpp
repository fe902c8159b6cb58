#include "terrain_speed_arbiter/core/decision/driven_ride_check.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "terrain_speed_arbiter/core/common/check.h"
#include "terrain_speed_arbiter/core/common/units.h"

namespace tsa {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kMetre = 1.0;  // the speed driven is read per metre of the stretch
constexpr double kPoseHistoryS = 2.0;  // poses kept before the stretch under way: a preview this late still lands
}  // namespace

bool DrivenRideOptions::IsValid(std::string* why) const {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(stretch_length_m)) return Invalid(why, "stretch_length_m must be finite and > 0");
  if (!(std::isfinite(run_in_m) && run_in_m >= 0.0)) return Invalid(why, "run_in_m must be finite and >= 0");
  if (!positive(ds_m)) return Invalid(why, "ds_m must be finite and > 0");
  if (!(std::isfinite(ground_kept_m) && ground_kept_m >= run_in_m + stretch_length_m)) {
    return Invalid(why, "ground_kept_m must be finite and >= run_in_m + stretch_length_m");
  }
  if (!positive(min_speed_mps)) return Invalid(why, "min_speed_mps must be finite and > 0");
  if (!(std::isfinite(min_predicted_mps2) && min_predicted_mps2 >= 0.0)) {
    return Invalid(why, "min_predicted_mps2 must be finite and >= 0");
  }
  if (!positive(max_ride_gap_s)) return Invalid(why, "max_ride_gap_s must be finite and > 0");
  if (!positive(max_pose_jump_m)) return Invalid(why, "max_pose_jump_m must be finite and > 0");
  for (std::size_t i = 0; i < criteria.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (criteria[i] == criteria[j]) return Invalid(why, std::string("criteria: ") + CriterionKey(criteria[i]) + " twice");
    }
  }
  if (!(meter_dt_s > 0.0 && meter_dt_s <= 0.01)) return Invalid(why, "meter_dt_s must be in (0, 0.01]");
  if (!(std::isfinite(meter_settle_s) && meter_settle_s >= 0.0)) return Invalid(why, "meter_settle_s must be finite and >= 0");
  std::string estimator_why;
  if (!estimator.IsValid(&estimator_why)) return Invalid(why, "estimator: " + estimator_why);
  return true;
}

DrivenRideCheck::DrivenRideCheck(const Simulator& simulator, double front_reach_m, const DrivenRideOptions& options)
    : simulator_(simulator), front_reach_m_(front_reach_m), options_(options) {
  RequireValid(options_, "DrivenRideCheck options");
  criteria_.push_back(RideCriterion::kPeak);
  for (const RideCriterion criterion : options_.criteria) {
    if (criterion != RideCriterion::kPeak) criteria_.push_back(criterion);
  }
  for (std::size_t i = 0; i < criteria_.size(); ++i) estimators_.emplace_back(options_.estimator);
  Require(std::isfinite(front_reach_m) && front_reach_m >= 0.0, "DrivenRideCheck front_reach_m", "a finite value >= 0",
          front_reach_m);
}

void DrivenRideCheck::Restart() {
  z_left_m_.clear();
  z_right_m_.clear();
  poses_.clear();
  rides_.clear();
  stretch_started_ = false;
}

void DrivenRideCheck::AddPose(double stamp_s, const Eigen::Vector2d& xy_m) {
  if (!(std::isfinite(stamp_s) && xy_m.allFinite())) {
    Restart();
    has_pose_ = false;
    return;
  }
  if (has_pose_ && stamp_s <= last_pose_stamp_s_) return;
  if (has_pose_) {
    const double step_m = (xy_m - last_xy_m_).norm();
    if (step_m > options_.max_pose_jump_m) {
      Restart();
    } else {
      odometer_m_ += step_m;
    }
  }
  has_pose_ = true;
  last_xy_m_ = xy_m;
  last_pose_stamp_s_ = stamp_s;
  poses_.push_back({stamp_s, odometer_m_});
  if (!stretch_started_) {
    stretch_started_ = true;
    stretch_start_m_ = odometer_m_;
  }
}

double DrivenRideCheck::OdometerAt(double stamp_s) const {
  if (poses_.empty() || !std::isfinite(stamp_s)) return kNaN;
  if (stamp_s >= poses_.back().stamp_s) return poses_.back().odometer_m;
  if (stamp_s < poses_.front().stamp_s) return kNaN;
  for (std::size_t i = 0; i + 1 < poses_.size(); ++i) {
    const Pose& p = poses_[i];
    const Pose& q = poses_[i + 1];
    if (stamp_s >= p.stamp_s && stamp_s <= q.stamp_s) {
      return p.odometer_m + (stamp_s - p.stamp_s) / (q.stamp_s - p.stamp_s) * (q.odometer_m - p.odometer_m);
    }
  }
  return kNaN;
}

void DrivenRideCheck::AddPreview(const TrackProfiles& preview, double vehicle_s_m, double stamp_s) {
  if (!has_pose_ || preview.size() < 2 || !preview.Inconsistency().empty() || !std::isfinite(vehicle_s_m)) return;
  const double odometer_m = OdometerAt(stamp_s);
  if (std::isnan(odometer_m)) return;
  const double ds = options_.ds_m;
  const double offset_m = odometer_m - vehicle_s_m;  // odometer of preview arc length s: s + offset
  const long k_from = static_cast<long>(std::ceil((odometer_m + front_reach_m_) / ds));
  const long k_to = static_cast<long>(std::floor((preview.s_m(preview.size() - 1) + offset_m) / ds));
  if (k_to < k_from) return;
  if (z_left_m_.empty()) first_k_ = k_from;
  // Grow the record to cover [.., k_to] (unknown where nothing was written), never before first_k_.
  while (first_k_ + static_cast<long>(z_left_m_.size()) <= k_to) {
    z_left_m_.push_back(kNaN);
    z_right_m_.push_back(kNaN);
  }
  for (long k = std::max(k_from, first_k_); k <= k_to; ++k) {
    const double u = (static_cast<double>(k) * ds - offset_m - preview.s_start_m) / preview.ds_m;
    const long i = static_cast<long>(std::floor(u));
    if (i < 0 || i + 1 >= static_cast<long>(preview.size())) continue;
    const double w = u - static_cast<double>(i);
    const double left = (1.0 - w) * preview.z_left_m[i] + w * preview.z_left_m[i + 1];
    const double right = (1.0 - w) * preview.z_right_m[i] + w * preview.z_right_m[i + 1];
    if (!std::isfinite(left) || !std::isfinite(right)) continue;  // never forget a height for an unknown one
    z_left_m_[k - first_k_] = left;
    z_right_m_[k - first_k_] = right;
  }
  // Forget the ground far behind.
  const long keep_from = static_cast<long>(std::floor((odometer_m_ - options_.ground_kept_m) / ds));
  while (first_k_ < keep_from && !z_left_m_.empty()) {
    z_left_m_.pop_front();
    z_right_m_.pop_front();
    ++first_k_;
  }
}

double DrivenRideCheck::StampAt(double odometer_m) const {
  for (std::size_t i = 0; i + 1 < poses_.size(); ++i) {
    const Pose& p = poses_[i];
    const Pose& q = poses_[i + 1];
    if (p.odometer_m <= odometer_m && q.odometer_m >= odometer_m) {
      if (q.odometer_m == p.odometer_m) return p.stamp_s;
      return p.stamp_s + (odometer_m - p.odometer_m) / (q.odometer_m - p.odometer_m) * (q.stamp_s - p.stamp_s);
    }
  }
  return kNaN;
}

std::vector<DrivenStretch> DrivenRideCheck::AddRide(double stamp_s, double vertical_accel_mps2) {
  std::vector<DrivenStretch> closed;
  if (!(std::isfinite(stamp_s) && std::isfinite(vertical_accel_mps2))) return closed;
  if (!rides_.empty() && stamp_s <= rides_.back().stamp_s) return closed;
  rides_.push_back({stamp_s, vertical_accel_mps2});
  while (stretch_started_) {
    const double a = stretch_start_m_, b = a + options_.stretch_length_m;
    const double t_b = StampAt(b);
    if (std::isnan(t_b) || rides_.back().stamp_s < t_b) break;
    closed.push_back(Check(a, b, StampAt(a), t_b));
    stretch_start_m_ = b;
    // What the next stretch needs: the poses from the last one before t_b (and the history a late preview
    // is laid with), the rides from t_b and those that settle the meter before it.
    while (poses_.size() > 1 && poses_[1].stamp_s <= t_b - kPoseHistoryS) poses_.pop_front();
    while (!rides_.empty() && rides_.front().stamp_s < t_b - options_.meter_settle_s) rides_.pop_front();
  }
  // Without a stretch under way (no pose yet), keep only a short tail of rides.
  if (!stretch_started_) {
    while (!rides_.empty() && rides_.front().stamp_s < stamp_s - options_.meter_settle_s) rides_.pop_front();
  }
  return closed;
}

DrivenStretch DrivenRideCheck::Check(double a_m, double b_m, double t_a, double t_b) {
  DrivenStretch stretch;
  stretch.start_stamp_s = t_a;
  stretch.end_stamp_s = t_b;
  stretch.sample.s_start_m = a_m;
  stretch.sample.s_end_m = b_m;
  stretch.sample.speed_mps = (b_m - a_m) / (t_b - t_a);
  const auto unchecked = [&](const std::string& why) {
    stretch.status = Status::Failure(why);
    stretch.estimate = estimator().estimate();
    ++unchecked_;
    return stretch;
  };
  // The speed driven on each metre.
  const int metres = std::max(1, static_cast<int>(std::lround((b_m - a_m) / kMetre)));
  const double piece_m = (b_m - a_m) / metres;
  std::vector<double> speeds(metres);
  double t_prev = t_a;
  for (int j = 0; j < metres; ++j) {
    const double t_next = j + 1 == metres ? t_b : StampAt(a_m + (j + 1) * piece_m);
    speeds[j] = piece_m / (t_next - t_prev);
    if (!(speeds[j] >= options_.min_speed_mps)) {
      return unchecked("driven below min_speed_mps " + DescribeValue(options_.min_speed_mps) + " m/s at odometer " +
                       DescribeValue(a_m + j * piece_m) + " m");
    }
    speeds[j] = std::min(speeds[j], simulator_.model().params().speed_limit_mps);
    t_prev = t_next;
  }
  // The ride measured, with no gap.
  double measured = 0.0, gap = 0.0, previous = t_a;
  for (const Ride& ride : rides_) {
    if (ride.stamp_s < t_a) continue;
    if (ride.stamp_s >= t_b) break;
    gap = std::max(gap, ride.stamp_s - previous);
    previous = ride.stamp_s;
    measured = std::max(measured, std::abs(ride.accel_mps2));
  }
  gap = std::max(gap, t_b - previous);
  if (gap > options_.max_ride_gap_s) {
    return unchecked("ride samples missing: a gap of " + DescribeValue(gap) + " s (max_ride_gap_s " +
                     DescribeValue(options_.max_ride_gap_s) + ")");
  }
  std::string why;
  RideCriteriaValues predicted;
  if (!Predict(a_m, b_m, speeds, &predicted, &why)) return unchecked(why);
  const double predicted_peak = predicted.Get(RideCriterion::kPeak);
  if (predicted_peak < options_.min_predicted_mps2) {
    return unchecked("predicted peak " + DescribeValue(predicted_peak) + " m/s^2 is below min_predicted_mps2 " +
                     DescribeValue(options_.min_predicted_mps2) + ": too smooth to compare");
  }
  RideCriteriaValues measured_values = criteria_.size() > 1 ? Measure(t_a, t_b) : RideCriteriaValues{};
  measured_values.Set(RideCriterion::kPeak, measured);
  const double rms = measured_values.Get(RideCriterion::kRms);
  measured_values.Set(RideCriterion::kCrestFactor, rms > 0.0 ? measured / rms : 0.0);
  stretch.sample.predicted = predicted_peak;
  stretch.sample.measured = measured;
  const Status added = estimators_.front().Add(stretch.sample);
  if (!added.ok) return unchecked(added.reason);
  for (std::size_t i = 0; i < criteria_.size(); ++i) {
    DrivenCriterion c;
    c.criterion = criteria_[i];
    c.predicted = predicted.Get(c.criterion);
    c.measured = measured_values.Get(c.criterion);
    if (i > 0) {
      ModelCheckSample sample = stretch.sample;
      sample.predicted = c.predicted;
      sample.measured = c.measured;
      estimators_[i].Add(sample);  // a refused one (a prediction of 0) is counted in its estimate
    }
    c.estimate = estimators_[i].estimate();
    stretch.criteria.push_back(c);
  }
  stretch.status = Status::Ok();
  stretch.estimate = estimator().estimate();
  return stretch;
}

RideCriteriaValues DrivenRideCheck::Measure(double t_a, double t_b) const {
  RideCriteriaMeter meter(options_.meter_dt_s);
  if (rides_.empty()) return meter.Values();
  const double dt = options_.meter_dt_s;
  std::size_t j = 0;
  for (double t = std::max(rides_.front().stamp_s, t_a - options_.meter_settle_s); t < t_b; t += dt) {
    while (j + 1 < rides_.size() && rides_[j + 1].stamp_s <= t) ++j;
    const Ride& p = rides_[j];
    const Ride& q = j + 1 < rides_.size() ? rides_[j + 1] : p;
    const double w = q.stamp_s > p.stamp_s ? std::clamp((t - p.stamp_s) / (q.stamp_s - p.stamp_s), 0.0, 1.0) : 0.0;
    meter.Add(p.accel_mps2 + w * (q.accel_mps2 - p.accel_mps2), t >= t_a);
  }
  return meter.Values();
}

bool DrivenRideCheck::Predict(double a_m, double b_m, const std::vector<double>& speeds_mps, RideCriteriaValues* predicted,
                              std::string* why) {
  const double ds = options_.ds_m;
  const long k0 = static_cast<long>(std::floor((a_m - options_.run_in_m) / ds));
  const long k1 = static_cast<long>(std::ceil((b_m + front_reach_m_) / ds)) + 1;
  if (z_left_m_.empty() || k0 < first_k_ || k1 >= first_k_ + static_cast<long>(z_left_m_.size())) {
    *why = "ground not previewed: the record holds no heights over odometer " + DescribeValue(k0 * ds) + " .. " +
           DescribeValue(k1 * ds) + " m";
    return false;
  }
  TrackProfiles ground;
  ground.s_start_m = static_cast<double>(k0) * ds;
  ground.ds_m = ds;
  for (long k = k0; k <= k1; ++k) {
    const double left = z_left_m_[k - first_k_], right = z_right_m_[k - first_k_];
    if (!std::isfinite(left) || !std::isfinite(right)) {
      *why = "ground not previewed: unknown height at odometer " + DescribeValue(static_cast<double>(k) * ds) + " m";
      return false;
    }
    ground.z_left_m.push_back(left);
    ground.z_right_m.push_back(right);
  }
  if (ground.length_m() < simulator_.options().run_in_length_m) {
    *why = "ground of " + DescribeValue(ground.length_m()) + " m is shorter than the simulator's run-in";
    return false;
  }
  SimulationSession session(simulator_, ground, speeds_mps.front(), &workspace_);
  if (!session.running()) {
    *why = "prediction: " + session.Result().status.reason;
    return false;
  }
  const double dt = simulator_.options().newmark.time_step_s;
  const long max_steps = static_cast<long>(4.0 * (ground.length_m() + 20.0) / options_.min_speed_mps / dt);
  RideCriteriaMeter meter(dt);
  double peak = 0.0, target = speeds_mps.front();
  while (session.Step(target)) {
    const double x = session.state().q[0];
    if (x >= b_m) {
      *predicted = meter.Values();
      predicted->Set(RideCriterion::kPeak, peak);
      return true;
    }
    meter.Add(session.vertical_accel_mps2(), x >= a_m);
    if (x >= a_m) {
      peak = std::max(peak, std::abs(session.vertical_accel_mps2()));
      // Linear between the metres' middles: a command that steps would jerk the drive.
      const double u = std::clamp((x - a_m) / (b_m - a_m) * speeds_mps.size() - 0.5, 0.0, speeds_mps.size() - 1.0);
      const std::size_t j = std::min(speeds_mps.size() - 2, static_cast<std::size_t>(u));
      target = speeds_mps.size() == 1 ? speeds_mps.front() : speeds_mps[j] + (u - j) * (speeds_mps[j + 1] - speeds_mps[j]);
    }
    if (session.steps() > max_steps) session.Abort("prediction: more than " + DescribeValue(max_steps) + " steps");
  }
  *why = "prediction: " + session.Result().status.reason;
  return false;
}

}  // namespace tsa
