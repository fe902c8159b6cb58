// The compat copies of grid_map_msgs and octomap_msgs (or the system's own) must carry the md5sums
// of the upstream ROS 1 messages, or elevation_mapping and octomap_server cannot talk to the node.
#include <gtest/gtest.h>
#include <ros/message_traits.h>

#include <grid_map_msgs/GridMap.h>
#include <grid_map_msgs/GridMapInfo.h>
#include <octomap_msgs/Octomap.h>
#include <octomap_msgs/OctomapWithPose.h>

#include <terrain_speed_arbiter/RoadAssessment.h>
#include <terrain_speed_arbiter/SetMode.h>
#include <terrain_speed_arbiter/ModelCheck.h>
#include <terrain_speed_arbiter/SpeedLimit.h>
#include <terrain_speed_arbiter/SpeedLimits.h>

#include "terrain_speed_arbiter/ros/conversions.h"

template <typename Message>
std::string Md5Of() {
  return ros::message_traits::MD5Sum<Message>::value();
}

TEST(MessageMd5, GridMapMessagesMatchUpstream) {
  EXPECT_EQ(Md5Of<grid_map_msgs::GridMap>(), "95681e052b1f73bf87b7eb984382b401");
  EXPECT_EQ(Md5Of<grid_map_msgs::GridMapInfo>(), "43ee5430e1c253682111cb6bedac0ef9");
}

TEST(MessageMd5, OctomapMessagesMatchUpstream) {
  EXPECT_EQ(Md5Of<octomap_msgs::Octomap>(), "9a45536b45c5e409cd49f04bb2d9999f");
  EXPECT_EQ(Md5Of<octomap_msgs::OctomapWithPose>(), "20b380aca6a508a657e95526cddaf618");
}

TEST(MessageMd5, MapMessageTypesAreNamedAsUpstream) {
  EXPECT_STREQ(ros::message_traits::DataType<grid_map_msgs::GridMap>::value(), "grid_map_msgs/GridMap");
  EXPECT_STREQ(ros::message_traits::DataType<octomap_msgs::Octomap>::value(), "octomap_msgs/Octomap");
}

TEST(Messages, SpeedLimitsCarriesStatusAndSourceConstants) {
  EXPECT_EQ(terrain_speed_arbiter::SpeedLimits::STATUS_OK, 0);
  EXPECT_EQ(terrain_speed_arbiter::SpeedLimits::STATUS_DEGRADED, 1);
  EXPECT_EQ(terrain_speed_arbiter::SpeedLimits::STATUS_FAILSAFE, 2);
  EXPECT_EQ(terrain_speed_arbiter::SpeedLimit::SOURCE_DATABASE, 0);
  EXPECT_EQ(terrain_speed_arbiter::SpeedLimit::SOURCE_SIMULATION, 1);
  EXPECT_EQ(terrain_speed_arbiter::SpeedLimit::SOURCE_FALLBACK, 2);
  terrain_speed_arbiter::SpeedLimits limits;
  limits.limits.resize(4);
  limits.profile_s = {0.0, 1.0};
  limits.profile_speed = {3.0, 2.5};
  // Round trip through the wire format keeps every field.
  const uint32_t size = ros::serialization::serializationLength(limits);
  std::vector<uint8_t> buffer(size);
  ros::serialization::OStream out(buffer.data(), size);
  ros::serialization::serialize(out, limits);
  terrain_speed_arbiter::SpeedLimits decoded;
  ros::serialization::IStream in(buffer.data(), size);
  ros::serialization::deserialize(in, decoded);
  EXPECT_EQ(decoded.limits.size(), 4u);
  EXPECT_EQ(decoded.profile_speed, limits.profile_speed);
}

// The package's own messages: a consumer built against another definition does not connect, so a
// change of fields shows here (and must come with the consumers' update).
TEST(MessageMd5, OwnMessagesArePinned) {
  EXPECT_EQ(Md5Of<terrain_speed_arbiter::RoadAssessment>(), "4cc2dde665b98394bc514f83825b6a55");
  EXPECT_EQ(Md5Of<terrain_speed_arbiter::SpeedLimits>(), "8611981b2b9f7fb0a1e7ce88a37007fa");
  EXPECT_EQ(Md5Of<terrain_speed_arbiter::ModelCheck>(), "7973f3bcf629800b1e02360e59378c00");
}

TEST(Messages, RoadAssessmentCarriesHoleFillingAndNoiseFields) {
  terrain_speed_arbiter::RoadAssessment road;
  // Defaults: no hole-filled samples, no noise estimate.
  EXPECT_EQ(road.hole_filled_samples, 0u);
  EXPECT_EQ(road.noise_sigma, 0.0);
  EXPECT_FALSE(road.noise_limited);
  EXPECT_EQ(road.noise_source, "");
  road.hole_filled_samples = 17;
  road.noise_sigma = 0.012;
  road.noise_limited = true;
  road.noise_source = "stated";
  const uint32_t size = ros::serialization::serializationLength(road);
  std::vector<uint8_t> buffer(size);
  ros::serialization::OStream out(buffer.data(), size);
  ros::serialization::serialize(out, road);
  terrain_speed_arbiter::RoadAssessment decoded;
  ros::serialization::IStream in(buffer.data(), size);
  ros::serialization::deserialize(in, decoded);
  EXPECT_EQ(decoded.hole_filled_samples, 17u);
  EXPECT_EQ(decoded.noise_sigma, 0.012);
  EXPECT_TRUE(decoded.noise_limited);
  EXPECT_EQ(decoded.noise_source, "stated");
  // From the core's assessment: the hole-filled samples and the roughness estimate's noise.
  tsa::RoadAssessment assessed;
  assessed.status = tsa::Status::Ok();
  assessed.hole_filled_samples = 23;
  assessed.psd.noise_sigma_m = 0.018;
  assessed.psd.noise_limited = true;
  assessed.psd.noise_source = tsa::NoiseSource::kProfile;
  terrain_speed_arbiter::RoadAssessment filled;
  tsa::FillRoadAssessment(assessed, &filled);
  EXPECT_EQ(filled.hole_filled_samples, 23u);
  EXPECT_EQ(filled.noise_sigma, 0.018);
  EXPECT_TRUE(filled.noise_limited);
  EXPECT_EQ(filled.noise_source, "profile");
  // No estimate (a failed assessment): the noise fields stay empty.
  assessed.status = tsa::Status::Failure("insufficient data: test");
  tsa::FillRoadAssessment(assessed, &filled);
  EXPECT_EQ(filled.noise_sigma, 0.0);
  EXPECT_FALSE(filled.noise_limited);
  EXPECT_EQ(filled.noise_source, "");
}

TEST(Messages, SetModeServiceHasRequestAndResponse) {
  terrain_speed_arbiter::SetMode service;
  service.request.mode = "patrol";
  service.response.success = false;
  service.response.message = "unknown";
  EXPECT_EQ(service.request.mode, "patrol");
  EXPECT_FALSE(ros::service_traits::md5sum<terrain_speed_arbiter::SetMode>() == std::string());
}
