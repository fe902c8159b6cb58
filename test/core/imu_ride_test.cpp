#include "terrain_speed_arbiter/core/decision/imu_ride.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace tsa {
namespace {

constexpr double kG = 9.80665;
constexpr double kPi = 3.14159265358979323846;

ImuReading Reading(double t, const Eigen::Vector3d& f_I) {
  ImuReading r;
  r.stamp_s = t;
  r.specific_force_I_mps2 = f_I;
  return r;
}

// At rest and level, or on a mount turned any way with the orientation given, the ride is 0.
TEST(ImuRide, AtRestTheRideIsZeroWhateverTheMount) {
  ImuRide level(ImuMount{});
  ImuReading r = Reading(0.0, Eigen::Vector3d(0.0, 0.0, kG));
  r.has_orientation = true;
  const ImuRideSample at_rest = level.Add(r);
  ASSERT_TRUE(at_rest.status.ok) << at_rest.status.reason;
  EXPECT_NEAR(at_rest.vertical_accel_mps2, 0.0, 1e-12);
  EXPECT_TRUE(at_rest.gravity_by_orientation);

  ImuMount turned;
  turned.R_BI = Eigen::AngleAxisd(0.5 * kPi, Eigen::Vector3d::UnitX()).toRotationMatrix() *
                Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  turned.p_BI_B_m = Eigen::Vector3d(1.2, -0.3, 0.4);
  ImuRide on_turned(turned);
  const Eigen::Matrix3d R_WB = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()).toRotationMatrix();  // parked on a slope
  const Eigen::Matrix3d R_WI = R_WB * turned.R_BI;
  ImuReading t = Reading(0.0, R_WI.transpose() * Eigen::Vector3d(0.0, 0.0, kG));
  t.has_orientation = true;
  t.q_WI = Eigen::Quaterniond(R_WI);
  EXPECT_NEAR(on_turned.Add(t).vertical_accel_mps2, 0.0, 1e-9);
}

// The chassis heaving at 2 Hz: with the orientation the ride is the heave's acceleration exactly; without
// it the high-pass (0.2 Hz) gives its peak within 2 % once settled (gain 0.995, a phase lead of 5.7 deg).
TEST(ImuRide, AHeaveIsMeasuredWithOrWithoutTheOrientation) {
  ImuRide with(ImuMount{}), without(ImuMount{});
  const double amplitude = 3.0, w = 2.0 * kPi * 2.0, dt = 0.005;
  double worst_with = 0.0, peak_without = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const double t = k * dt, a = amplitude * std::sin(w * t);
    ImuReading r = Reading(t, Eigen::Vector3d(0.0, 0.0, kG + a));
    ImuReading o = r;
    o.has_orientation = true;
    const double by_orientation = with.Add(o).vertical_accel_mps2;
    const ImuRideSample high_passed = without.Add(r);
    ASSERT_TRUE(high_passed.status.ok);
    EXPECT_FALSE(high_passed.gravity_by_orientation);
    worst_with = std::max(worst_with, std::abs(by_orientation - a));
    if (t >= 5.0) peak_without = std::max(peak_without, std::abs(high_passed.vertical_accel_mps2));
  }
  EXPECT_LT(worst_with, 1e-9);
  EXPECT_NEAR(peak_without, amplitude, 0.02 * amplitude);
}

// An IMU 1 m ahead of the ride point on a chassis pitching about the ride point (rate w, rising at a):
// it reads the centripetal and tangential accelerations of its own place, which the lever arm takes out.
TEST(ImuRide, TheLeverArmTakesOutTheIMUsOwnRotation) {
  ImuMount mount;
  mount.p_BI_B_m = Eigen::Vector3d(1.0, 0.0, 0.0);
  ImuRide ride(mount);
  const double w = 0.8, a = 2.0, dt = 0.01;
  ImuReading before = Reading(0.0, Eigen::Vector3d(-(w - a * dt) * (w - a * dt), 0.0, kG - a));
  before.has_angular_velocity = true;
  before.angular_velocity_I_rps = Eigen::Vector3d(0.0, w - a * dt, 0.0);
  before.has_orientation = true;
  ASSERT_TRUE(ride.Add(before).status.ok);
  ImuReading now = Reading(dt, Eigen::Vector3d(-w * w, 0.0, kG - a));  // f_P = alpha x p + w x (w x p) - g
  now.has_angular_velocity = true;
  now.angular_velocity_I_rps = Eigen::Vector3d(0.0, w, 0.0);
  now.has_orientation = true;
  const ImuRideSample sample = ride.Add(now);
  ASSERT_TRUE(sample.status.ok);
  EXPECT_NEAR(sample.vertical_accel_mps2, 0.0, 1e-9);

  ImuMount at_ride_point;  // the same readings taken as the ride point's: the rotation's share shows
  ImuRide naive(at_ride_point);
  naive.Add(before);
  EXPECT_NEAR(naive.Add(now).vertical_accel_mps2, -a, 1e-9);
}

// Bad readings are refused with the reason, counted, and leave the stream as it was.
TEST(ImuRide, BadReadingsAreRefusedAndLeaveTheStreamAsItWas) {
  ImuRide ride(ImuMount{});
  ASSERT_TRUE(ride.Add(Reading(0.00, Eigen::Vector3d(0.0, 0.0, kG))).status.ok);
  ASSERT_TRUE(ride.Add(Reading(0.01, Eigen::Vector3d(0.0, 0.0, kG + 1.0))).status.ok);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ImuReading bad_orientation = Reading(0.02, Eigen::Vector3d(0.0, 0.0, kG));
  bad_orientation.has_orientation = true;
  bad_orientation.q_WI = Eigen::Quaterniond(2.0, 0.0, 0.0, 0.0);
  ImuReading bad_rate = Reading(0.02, Eigen::Vector3d(0.0, 0.0, kG));
  bad_rate.has_angular_velocity = true;
  bad_rate.angular_velocity_I_rps = Eigen::Vector3d(nan, 0.0, 0.0);
  const ImuReading refused[] = {Reading(0.02, Eigen::Vector3d(nan, 0.0, kG)), Reading(nan, Eigen::Vector3d(0.0, 0.0, kG)),
                                bad_orientation, bad_rate, Reading(0.02, Eigen::Vector3d(0.0, 0.0, 500.0)),
                                Reading(0.01, Eigen::Vector3d(0.0, 0.0, kG)), Reading(0.005, Eigen::Vector3d(0.0, 0.0, kG))};
  const char* reasons[] = {"linear acceleration not finite", "stamp not finite", "orientation not a unit quaternion",
                           "angular velocity not finite", "spike", "not after the previous", "not after the previous"};
  const char* kinds[] = {"not finite", "not finite", "bad orientation", "not finite", "spike", "out of order", "out of order"};
  for (int i = 0; i < 7; ++i) {
    const ImuRideSample sample = ride.Add(refused[i]);
    EXPECT_FALSE(sample.status.ok) << i;
    EXPECT_NE(sample.status.reason.find(reasons[i]), std::string::npos) << sample.status.reason;
    EXPECT_EQ(sample.refusal_kind, kinds[i]) << sample.status.reason;
  }
  EXPECT_EQ(ride.refused(), 7);
  // The stream goes on as if they had not come: the same as a twin fed only the good readings.
  ImuRide twin(ImuMount{});
  twin.Add(Reading(0.00, Eigen::Vector3d(0.0, 0.0, kG)));
  twin.Add(Reading(0.01, Eigen::Vector3d(0.0, 0.0, kG + 1.0)));
  EXPECT_EQ(ride.Add(Reading(0.02, Eigen::Vector3d(0.0, 0.0, kG + 2.0))).vertical_accel_mps2,
            twin.Add(Reading(0.02, Eigen::Vector3d(0.0, 0.0, kG + 2.0))).vertical_accel_mps2);
}

TEST(ImuRide, RefusesBadOptionsAndAMountThatIsNotARotation) {
  ImuRideOptions options;
  options.high_pass_cutoff_hz = 0.0;
  std::string why;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_NE(why.find("high_pass_cutoff_hz"), std::string::npos) << why;
  EXPECT_THROW(ImuRide(ImuMount{}, options), std::invalid_argument);
  ImuMount mirrored;
  mirrored.R_BI(2, 2) = -1.0;
  EXPECT_THROW(ImuRide{mirrored}, std::invalid_argument);
}

}  // namespace
}  // namespace tsa
