#include "terrain_speed_arbiter/core/decision/imu_ride.h"

#include <cmath>

#include "terrain_speed_arbiter/core/common/check.h"

namespace tsa {

bool ImuRideOptions::IsValid(std::string* why) const {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(gravity_mps2)) return Invalid(why, "gravity_mps2 must be finite and > 0");
  if (!positive(high_pass_cutoff_hz)) return Invalid(why, "high_pass_cutoff_hz must be finite and > 0");
  if (!positive(max_sample_gap_s)) return Invalid(why, "max_sample_gap_s must be finite and > 0");
  if (!positive(max_abs_accel_mps2)) return Invalid(why, "max_abs_accel_mps2 must be finite and > 0");
  return true;
}

ImuRide::ImuRide(const ImuMount& mount, const ImuRideOptions& options) : mount_(mount), options_(options) {
  RequireValid(options_, "ImuRide options");
  const Eigen::Matrix3d& R = mount_.R_BI;
  Require(R.allFinite() && (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-6 && R.determinant() > 0.0,
          "ImuRide mount R_BI", "a rotation", R.determinant());
  Require(mount_.p_BI_B_m.allFinite() && mount_.ride_point_B_m.allFinite(), "ImuRide mount", "finite positions", 0);
}

ImuRideSample ImuRide::Add(const ImuReading& reading) {
  ImuRideSample out;
  out.stamp_s = reading.stamp_s;
  std::string why, kind;
  if (!std::isfinite(reading.stamp_s)) {
    why = "stamp not finite";
    kind = "not finite";
  } else if (!reading.specific_force_I_mps2.allFinite()) {
    why = "linear acceleration not finite";
    kind = "not finite";
  } else if (reading.has_angular_velocity && !reading.angular_velocity_I_rps.allFinite()) {
    why = "angular velocity not finite";
    kind = "not finite";
  } else if (reading.has_orientation && !(reading.q_WI.coeffs().allFinite() && std::abs(reading.q_WI.norm() - 1.0) < 1e-3)) {
    why = "orientation not a unit quaternion";
    kind = "bad orientation";
  } else if (reading.specific_force_I_mps2.cwiseAbs().maxCoeff() > options_.max_abs_accel_mps2) {
    why = "linear acceleration beyond " + DescribeValue(options_.max_abs_accel_mps2) + " m/s^2 (a spike)";
    kind = "spike";
  } else if (started_ && !(reading.stamp_s > last_stamp_s_)) {
    why = "stamp " + DescribeValue(reading.stamp_s) + " s not after the previous " + DescribeValue(last_stamp_s_) + " s";
    kind = "out of order";
  }
  if (!why.empty()) {
    ++refused_;
    out.status = Status::Failure(why);
    out.refusal_kind = kind;
    return out;
  }
  const double dt = started_ ? reading.stamp_s - last_stamp_s_ : 0.0;
  const bool continuous = started_ && dt <= options_.max_sample_gap_s;

  // The specific force at the ride point, in the base frame.
  Eigen::Vector3d f_B = mount_.R_BI * reading.specific_force_I_mps2;
  if (reading.has_angular_velocity) {
    const Eigen::Vector3d omega_B = mount_.R_BI * reading.angular_velocity_I_rps;
    const Eigen::Vector3d alpha_B = continuous && last_has_omega_ ? Eigen::Vector3d((omega_B - last_omega_B_) / dt) : Eigen::Vector3d::Zero();
    const Eigen::Vector3d d_B = mount_.ride_point_B_m - mount_.p_BI_B_m;
    f_B += alpha_B.cross(d_B) + omega_B.cross(omega_B.cross(d_B));
    last_omega_B_ = omega_B;
  }
  last_has_omega_ = reading.has_angular_velocity;

  if (reading.has_orientation) {
    const Eigen::Matrix3d R_WB = reading.q_WI.normalized().toRotationMatrix() * mount_.R_BI.transpose();
    out.vertical_accel_mps2 = (R_WB * f_B).z() - options_.gravity_mps2;
    out.gravity_by_orientation = true;
  } else {
    // y[k] = b (y[k-1] + x[k] - x[k-1]), b = RC / (RC + dt): the first sample of a stretch gives 0.
    const double x = f_B.z();
    if (!continuous) {
      high_pass_output_ = 0.0;
    } else {
      const double rc = 1.0 / (2.0 * 3.14159265358979323846 * options_.high_pass_cutoff_hz);
      high_pass_output_ = rc / (rc + dt) * (high_pass_output_ + x - high_pass_input_);
    }
    high_pass_input_ = x;
    out.vertical_accel_mps2 = high_pass_output_;
  }
  started_ = true;
  last_stamp_s_ = reading.stamp_s;
  out.status = Status::Ok();
  return out;
}

}  // namespace tsa
