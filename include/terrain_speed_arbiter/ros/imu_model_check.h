// The node's model check (doc/model_check.md): sensor_msgs/Imu in, checked against the ride predicted on
// the ground the vehicle drove (DrivenRideCheck), ~model_check out, and the scale the decisions may use.
// The IMU's mount comes from tf (its frame to the base frame), the vehicle's position from tf (the
// decisions' map frame to the base frame). Every refused message is counted with its reason; none changes
// the scale. Thread-safe: the IMU callback and the decision worker share it.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <string>

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <tf2_ros/buffer.h>

#include "terrain_speed_arbiter/core/arbiter.h"
#include "terrain_speed_arbiter/core/decision/driven_ride_check.h"
#include "terrain_speed_arbiter/core/decision/imu_ride.h"
#include "terrain_speed_arbiter/ros/params.h"

namespace tsa {

class ImuModelCheck {
 public:
  /// Subscribes to options.imu_topic and advertises ~model_check. `tf` must outlive it; the arbiter whose
  /// simulator predicts (the one at start: live tuning changes neither the vehicle nor its simulator) is kept.
  ImuModelCheck(ros::NodeHandle nh, ros::NodeHandle private_nh, const NodeOptions& options,
                std::shared_ptr<const Arbiter> arbiter, const tf2_ros::Buffer& tf);

  /// A decision's preview, with the vehicle at `vehicle_xy_m` in `map_frame` at arc length `vehicle_s_m`,
  /// at `stamp_s` (the stamp of the transform that placed it).
  void AddPreview(const TrackProfiles& preview, double vehicle_s_m, const Eigen::Vector2d& vehicle_xy_m,
                  const std::string& map_frame, double stamp_s);
  /// The scale the decisions use: the estimate's with adapt_to_imu, else 1.
  double DecisionScale() const;
  /// WARN when the measured ride exceeds the prediction (ModelCheckOptions::warn_*) or the IMU is stale.
  void Diagnose(diagnostic_updater::DiagnosticStatusWrapper& status, double now_s) const;

 private:
  void OnImu(const sensor_msgs::Imu::ConstPtr& msg);
  // Counts a refused message under its kind ("future stamp", "not finite", ...) and keeps the reason.
  void Refuse(const std::string& kind, const std::string& reason);
  void Publish(const DrivenStretch& stretch, const ros::Time& stamp);
  void PublishOne(const DrivenStretch& stretch, const DrivenCriterion* criterion, const ModelCheckEstimate& estimate,
                  const ros::Time& stamp);

  NodeOptions options_;
  std::shared_ptr<const Arbiter> arbiter_;
  const tf2_ros::Buffer& tf_;
  Eigen::Vector3d ride_point_B_m_ = Eigen::Vector3d::Zero();
  ros::Subscriber subscriber_;
  ros::Publisher publisher_;

  mutable std::mutex mutex_;
  DrivenRideCheck check_;
  std::map<std::string, std::unique_ptr<ImuRide>> rides_;  // per IMU frame (its mount from tf)
  std::string map_frame_;       // of the latest decision: the positions' frame
  double last_accepted_s_ = -1.0;  // wall (ROS) time of the latest accepted message
  double last_stamp_s_ = -1.0;
  long accepted_ = 0, refused_ = 0;
  std::string last_refusal_;
  std::map<std::string, long> refused_by_kind_;
  DrivenStretch last_stretch_;
  bool has_stretch_ = false;
};

}  // namespace tsa
