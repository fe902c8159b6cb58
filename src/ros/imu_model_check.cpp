#include "terrain_speed_arbiter/ros/imu_model_check.h"

#include <algorithm>
#include <cmath>

#include <geometry_msgs/TransformStamped.h>
#include <tf2/exceptions.h>

#include "terrain_speed_arbiter/ModelCheck.h"
#include "terrain_speed_arbiter/adapters/frame_id.h"
#include "terrain_speed_arbiter/core/common/check.h"

namespace tsa {
namespace {

// How far ahead of the reference point the front wheels touch the ground.
double FrontReachM(const Arbiter& arbiter) {
  const PassabilityLimits& reach = arbiter.decider().passability();
  return reach.front_axle_ahead_m + reach.wheel_radius_m;
}

// The check's options with every criterion a mode limits.
DrivenRideOptions WithModeCriteria(DrivenRideOptions options, const Arbiter& arbiter) {
  for (const OperationMode& mode : arbiter.modes()) {
    for (const CriterionLimit& limit : ModeLimits(mode)) {
      if (limit.criterion != RideCriterion::kPeak &&
          std::find(options.criteria.begin(), options.criteria.end(), limit.criterion) == options.criteria.end()) {
        options.criteria.push_back(limit.criterion);
      }
    }
  }
  return options;
}

}  // namespace

ImuModelCheck::ImuModelCheck(ros::NodeHandle nh, ros::NodeHandle private_nh, const NodeOptions& options,
                             std::shared_ptr<const Arbiter> arbiter, const tf2_ros::Buffer& tf)
    : options_(options),
      arbiter_(std::move(arbiter)),
      tf_(tf),
      ride_point_B_m_(arbiter_->vehicle().ride_point_m),
      check_(arbiter_->decider().simulator(), FrontReachM(*arbiter_), WithModeCriteria(options.model_check, *arbiter_)) {
  publisher_ = private_nh.advertise<terrain_speed_arbiter::ModelCheck>("model_check", 20);
  subscriber_ = nh.subscribe(options_.imu_topic, 200, &ImuModelCheck::OnImu, this);
  ROS_INFO_STREAM("speed_arbiter: model check on " << options_.imu_topic << ", " << options_.model_check.stretch_length_m
                                                   << " m stretches, adapt_to_imu " << (options_.adapt_to_imu ? "on" : "off"));
}

void ImuModelCheck::Refuse(const std::string& kind, const std::string& reason) {
  ++refused_;
  ++refused_by_kind_[kind];
  last_refusal_ = reason;
  ROS_WARN_STREAM_THROTTLE(5.0, "speed_arbiter: IMU message ignored: " << reason);
}

void ImuModelCheck::OnImu(const sensor_msgs::Imu::ConstPtr& msg) {
  const double now_s = ros::Time::now().toSec();
  const double stamp_s = msg->header.stamp.toSec();
  std::lock_guard<std::mutex> lock(mutex_);
  if (stamp_s > now_s + options_.imu_timeout_s) {
    Refuse("future stamp", "stamp " + DescribeValue(stamp_s) + " s is in the future (now " + DescribeValue(now_s) + " s)");
    return;
  }
  if (msg->linear_acceleration_covariance[0] == -1.0) {
    Refuse("marked invalid", "linear acceleration marked invalid (linear_acceleration_covariance[0] = -1)");
    return;
  }
  const std::string frame = NormalizeFrameId(msg->header.frame_id);
  if (frame.empty()) {
    Refuse("no frame id", "no frame id");
    return;
  }
  auto found = rides_.find(frame);
  if (found == rides_.end()) {
    ImuMount mount;
    mount.ride_point_B_m = ride_point_B_m_;
    try {
      const geometry_msgs::TransformStamped imu = tf_.lookupTransform(options_.base_frame, frame, ros::Time(0));
      const auto& q = imu.transform.rotation;
      mount.R_BI = Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized().toRotationMatrix();
      mount.p_BI_B_m = Eigen::Vector3d(imu.transform.translation.x, imu.transform.translation.y, imu.transform.translation.z);
    } catch (const tf2::TransformException& error) {
      Refuse("no transform", "no transform from frame '" + frame + "' to " + options_.base_frame + ": " + error.what());
      return;
    }
    found = rides_.emplace(frame, std::make_unique<ImuRide>(mount)).first;
  }
  ImuReading reading;
  reading.stamp_s = stamp_s;
  reading.specific_force_I_mps2 =
      Eigen::Vector3d(msg->linear_acceleration.x, msg->linear_acceleration.y, msg->linear_acceleration.z);
  reading.has_angular_velocity = msg->angular_velocity_covariance[0] != -1.0;
  reading.angular_velocity_I_rps = Eigen::Vector3d(msg->angular_velocity.x, msg->angular_velocity.y, msg->angular_velocity.z);
  const auto& o = msg->orientation;
  // No orientation: marked so (covariance[0] = -1), or all zeros (drivers that never fill it).
  reading.has_orientation = msg->orientation_covariance[0] != -1.0 && !(o.x == 0.0 && o.y == 0.0 && o.z == 0.0 && o.w == 0.0);
  reading.q_WI = Eigen::Quaterniond(o.w, o.x, o.y, o.z);
  const ImuRideSample ride = found->second->Add(reading);
  if (!ride.status.ok) {
    Refuse(ride.refusal_kind, ride.status.reason);
    return;
  }
  ++accepted_;
  last_accepted_s_ = now_s;
  last_stamp_s_ = stamp_s;
  if (!map_frame_.empty()) {
    try {
      const geometry_msgs::TransformStamped base = tf_.lookupTransform(map_frame_, options_.base_frame, ros::Time(0));
      check_.AddPose(base.header.stamp.toSec(), Eigen::Vector2d(base.transform.translation.x, base.transform.translation.y));
    } catch (const tf2::TransformException&) {
      // The decisions see the same tf: they fail with the reason.
    }
  }
  for (const DrivenStretch& stretch : check_.AddRide(ride.stamp_s, ride.vertical_accel_mps2)) {
    Publish(stretch, ros::Time(stretch.end_stamp_s));
    last_stretch_ = stretch;
    has_stretch_ = true;
  }
}

void ImuModelCheck::Publish(const DrivenStretch& stretch, const ros::Time& stamp) {
  // One message per criterion compared (the peak first); an unchecked stretch once, for the peak.
  const std::size_t count = stretch.status.ok ? stretch.criteria.size() : 1;
  for (std::size_t i = 0; i < count; ++i) {
    const DrivenCriterion* c = stretch.status.ok ? &stretch.criteria[i] : nullptr;
    PublishOne(stretch, c, c != nullptr ? c->estimate : stretch.estimate, stamp);
  }
}

void ImuModelCheck::PublishOne(const DrivenStretch& stretch, const DrivenCriterion* criterion,
                               const ModelCheckEstimate& e, const ros::Time& stamp) {
  terrain_speed_arbiter::ModelCheck out;
  out.header.stamp = stamp;
  out.header.frame_id = options_.base_frame;
  out.checked = stretch.status.ok;
  out.reason = stretch.status.ok ? std::string() : stretch.status.reason;
  out.stretch_start = stretch.sample.s_start_m;
  out.stretch_end = stretch.sample.s_end_m;
  out.speed = stretch.sample.speed_mps;
  out.criterion = CriterionKey(criterion != nullptr ? criterion->criterion : RideCriterion::kPeak);
  if (criterion != nullptr) {
    out.predicted = criterion->predicted;
    out.measured = criterion->measured;
    out.ratio = criterion->predicted > 0.0 ? criterion->measured / criterion->predicted : 0.0;
  }
  out.estimate = e.ratio;
  out.estimate_lower = e.lower;
  out.estimate_upper = e.upper;
  out.estimate_confidence = options_.model_check.estimator.confidence;
  out.stretches = e.stretches;
  out.scale = stretch.estimate.scale;  // the peak's: the one the limits use
  out.applied = options_.adapt_to_imu;
  out.warn = e.warn;
  publisher_.publish(out);
}

void ImuModelCheck::AddPreview(const TrackProfiles& preview, double vehicle_s_m, const Eigen::Vector2d& vehicle_xy_m,
                               const std::string& map_frame, double stamp_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  map_frame_ = map_frame;
  check_.AddPose(stamp_s, vehicle_xy_m);
  check_.AddPreview(preview, vehicle_s_m, stamp_s);
}

double ImuModelCheck::DecisionScale() const {
  if (!options_.adapt_to_imu) return 1.0;
  std::lock_guard<std::mutex> lock(mutex_);
  return check_.estimator().estimate().scale;
}

void ImuModelCheck::Diagnose(diagnostic_updater::DiagnosticStatusWrapper& status, double now_s) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const ModelCheckEstimate& e = check_.estimator().estimate();
  const bool stale = last_accepted_s_ < 0.0 || now_s - last_accepted_s_ > options_.imu_timeout_s;
  const std::string scale_note = "the scale " + DescribeValue(e.scale) + " stands" + (options_.adapt_to_imu ? " (applied)" : "");
  if (stale) {
    status.mergeSummary(diagnostic_msgs::DiagnosticStatus::WARN,
                        last_accepted_s_ < 0.0 ? "no IMU message accepted yet: " + scale_note
                                               : "IMU stale for " + DescribeValue(now_s - last_accepted_s_) + " s: " + scale_note);
  }
  for (std::size_t i = 0; i < check_.criteria().size(); ++i) {
    const ModelCheckEstimate& c = check_.estimate(i);
    if (c.warn) {
      status.mergeSummary(diagnostic_msgs::DiagnosticStatus::WARN,
                          std::string(CriterionKey(check_.criteria()[i])) + " measured above the prediction by more than " +
                              DescribeValue(100.0 * options_.model_check.estimator.warn_excess) + " % on " +
                              std::to_string(c.exceeding_in_a_row) + " stretches in a row");
    }
    if (i > 0) status.add("model check estimate " + std::string(CriterionKey(check_.criteria()[i])), c.ratio);
  }
  status.add("model check imu_topic", options_.imu_topic);
  status.add("model check IMU messages accepted", accepted_);
  status.add("model check IMU messages refused", refused_);
  std::string kinds;
  for (const auto& [kind, count] : refused_by_kind_) kinds += (kinds.empty() ? "" : ", ") + kind + " " + std::to_string(count);
  status.add("model check IMU messages refused by kind", kinds);
  status.add("model check last refusal", last_refusal_);
  status.add("model check estimate", e.ratio);
  status.add("model check interval", DescribeValue(e.lower) + " .. " + DescribeValue(e.upper));
  status.add("model check stretches", e.stretches);
  status.add("model check unchecked stretches", check_.unchecked_stretches());
  status.add("model check last unchecked", has_stretch_ && !last_stretch_.status.ok ? last_stretch_.status.reason : std::string());
  status.add("model check scale", e.scale);
  status.add("model check scale applied", options_.adapt_to_imu ? "yes" : "no");
}

}  // namespace tsa
