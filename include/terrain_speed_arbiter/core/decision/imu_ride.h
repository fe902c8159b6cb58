// The ride an IMU measures, as the arbiter predicts it: the world-vertical acceleration of the vehicle's
// ride point (the chassis point whose ride criteria the simulator computes), gravity excluded, from an
// accelerometer mounted elsewhere on the chassis (doc/model_check.md, The IMU's ride).
//
// An accelerometer at P reads the specific force f_P = a_P - g (g = (0, 0, -g0) in the world). On a rigid
// chassis the specific force at the ride point R is f_R = f_P + alpha x d + omega x (omega x d), d = R - P,
// with the angular velocity omega and acceleration alpha (this from successive rates). The world-vertical
// acceleration of R is then e_z . (R_WB f_R) - g0 with the IMU's orientation; without one, a first-order
// high-pass of the chassis-z specific force (the tilt's share of gravity is a slow offset, taken out).
#pragma once

#include <Eigen/Dense>
#include <string>

#include "terrain_speed_arbiter/core/common/status.h"

namespace tsa {

/// Where the IMU sits on the chassis, and where the ride is taken.
struct ImuMount {
  Eigen::Matrix3d R_BI = Eigen::Matrix3d::Identity();  ///< IMU frame to base frame (from tf), a rotation
  Eigen::Vector3d p_BI_B_m = Eigen::Vector3d::Zero();  ///< the IMU's origin in the base frame [m] (from tf)
  Eigen::Vector3d ride_point_B_m = Eigen::Vector3d::Zero();  ///< the ride point in the base frame [m]
};

/// How the IMU's ride is computed.
struct ImuRideOptions {
  double gravity_mps2 = 9.80665;         ///< g0 [m/s^2], > 0
  double high_pass_cutoff_hz = 0.2;      ///< without orientation: the high-pass corner [Hz], > 0
  double max_sample_gap_s = 0.1;         ///< a longer gap restarts the rates and the high-pass [s], > 0
  double max_abs_accel_mps2 = 200.0;     ///< a reading beyond this on any axis is refused (a spike) [m/s^2], > 0

  bool IsValid(std::string* why) const;
};

/// One IMU message, in the IMU's frame.
struct ImuReading {
  double stamp_s = 0.0;                                     ///< [s]
  Eigen::Vector3d specific_force_I_mps2 = Eigen::Vector3d::Zero();  ///< linear_acceleration [m/s^2]
  bool has_angular_velocity = false;
  Eigen::Vector3d angular_velocity_I_rps = Eigen::Vector3d::Zero();  ///< [rad/s]
  bool has_orientation = false;
  Eigen::Quaterniond q_WI = Eigen::Quaterniond::Identity();  ///< IMU frame to world (unit)
};

/// The ride of one reading.
struct ImuRideSample {
  Status status;                    ///< failure: the reading was refused, reason says why
  /// When refused, its kind for counting: "not finite", "bad orientation", "spike" or "out of order".
  std::string refusal_kind;
  double stamp_s = 0.0;             ///< [s]
  double vertical_accel_mps2 = 0.0;  ///< world-vertical acceleration of the ride point, gravity excluded
  bool gravity_by_orientation = false;  ///< true: by the orientation; false: by the high-pass
};

/// Turns a stream of IMU readings into the ride point's vertical acceleration. Deterministic; one per IMU.
class ImuRide {
 public:
  /// Throws std::invalid_argument on invalid options or a mount whose R_BI is not a rotation.
  ImuRide(const ImuMount& mount, const ImuRideOptions& options = {});

  /// The ride of `reading`. Refused (status failure, nothing else changes): a non-finite field, an
  /// orientation that is not a unit quaternion, a reading beyond max_abs_accel_mps2, a stamp not after the
  /// previous accepted one.
  ImuRideSample Add(const ImuReading& reading);

  long refused() const { return refused_; }

 private:
  ImuMount mount_;
  ImuRideOptions options_;
  bool started_ = false;
  double last_stamp_s_ = 0.0;
  Eigen::Vector3d last_omega_B_ = Eigen::Vector3d::Zero();
  bool last_has_omega_ = false;
  double high_pass_input_ = 0.0, high_pass_output_ = 0.0;
  long refused_ = 0;
};

}  // namespace tsa
