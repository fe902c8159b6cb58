// The RViz markers (conversions.h): the map's cells as one coloured CUBE_LIST, thinned to a bound, and the
// limit's text above the vehicle.
#include <gtest/gtest.h>

#include <cmath>

#include "terrain_speed_arbiter/ros/conversions.h"

namespace tsa {
namespace {

TEST(Markers, TheMapIsThinnedToItsBoundAndColouredByHeight) {
  HeightGrid grid("map", -5.0, -2.0, 0.05, 600, 80);  // 30 m x 4 m, 48000 cells
  for (int ix = 0; ix < grid.size_x(); ++ix) {
    for (int iy = 0; iy < grid.size_y(); ++iy) grid.set_height(ix, iy, ix < 10 ? NAN : 0.001f * ix);
  }
  const visualization_msgs::Marker marker = MakeTerrainMarker(grid, ros::Time(5.0), 20000);
  EXPECT_EQ(marker.ns, "map");
  EXPECT_EQ(marker.header.frame_id, "map");
  EXPECT_EQ(marker.type, visualization_msgs::Marker::CUBE_LIST);
  EXPECT_EQ(marker.action, visualization_msgs::Marker::ADD);
  EXPECT_LE(marker.points.size(), 20000u);
  EXPECT_GT(marker.points.size(), 5000u);
  EXPECT_EQ(marker.colors.size(), marker.points.size());
  EXPECT_DOUBLE_EQ(marker.scale.x, 0.1);  // every second cell, drawn twice as large
  double lowest_x = 1e9;
  for (std::size_t i = 0; i < marker.points.size(); ++i) {
    lowest_x = std::min(lowest_x, marker.points[i].x);
    // Higher is redder.
    if (i > 0 && marker.points[i].z > marker.points[i - 1].z) EXPECT_GE(marker.colors[i].r, marker.colors[i - 1].r);
  }
  EXPECT_GT(lowest_x, -5.0 + 10 * 0.05);  // the unknown cells are not drawn
  EXPECT_EQ(MakeTerrainMarker(HeightGrid(), ros::Time(5.0)).action, visualization_msgs::Marker::DELETE);
}

TEST(Markers, TheLimitStandsAboveTheVehicle) {
  terrain_speed_arbiter::SpeedLimits limits;
  limits.active_mode = "driving";
  limits.commanded_speed = 2.5;
  std::vector<Eigen::Vector3d> left, right;
  std::vector<double> s;
  for (int i = 0; i <= 40; ++i) {
    s.push_back(-4.0 + 0.5 * i);  // the tracks begin 4 m behind the vehicle
    left.emplace_back(10.0 + s.back(), 0.8, 0.1);
    right.emplace_back(10.0 + s.back(), -0.8, 0.1);
  }
  const visualization_msgs::MarkerArray markers = MakeMarkers(limits, left, right, s, "map", ros::Time(5.0));
  ASSERT_EQ(markers.markers.size(), 3u);
  const visualization_msgs::Marker& text = markers.markers[2];
  EXPECT_EQ(text.ns, "limit");
  EXPECT_NEAR(text.pose.position.x, 10.0, 1e-9);
  EXPECT_NEAR(text.pose.position.z, 2.1, 1e-9);
  EXPECT_NE(text.text.find("driving: 2.50 m/s"), std::string::npos) << text.text;
}

}  // namespace
}  // namespace tsa
