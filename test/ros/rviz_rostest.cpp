// The shipped RViz view (test/ros/rviz.test): RViz runs under Xvfb on config/rviz/speed_arbiter.rviz for
// the demo bag's length with nothing on its log marked ERROR, subscribed to the arbiter's markers, and the
// markers arrive: the map, both tracks coloured by speed, the limit's text.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <thread>

#include <ros/master.h>
#include <ros/ros.h>
#include <visualization_msgs/MarkerArray.h>
#include <xmlrpcpp/XmlRpcValue.h>

#include "rostest_support.h"

namespace {

std::mutex g_mutex;
std::set<std::string> g_namespaces;  // of the markers received
std::size_t g_map_cells = 0;

bool NodeUp(const std::string& name) {
  std::vector<std::string> nodes;
  if (!ros::master::getNodes(nodes)) return false;
  for (const std::string& node : nodes) {
    if (node == name) return true;
  }
  return false;
}

// Whether `node` subscribes to `topic`, by the master's system state.
bool Subscribes(const std::string& node, const std::string& topic) {
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  if (!ros::master::execute("getSystemState", args, result, payload, true)) return false;
  XmlRpc::XmlRpcValue& subscribers = payload[1];
  for (int i = 0; i < subscribers.size(); ++i) {
    if (static_cast<std::string>(subscribers[i][0]) != topic) continue;
    for (int j = 0; j < subscribers[i][1].size(); ++j) {
      if (static_cast<std::string>(subscribers[i][1][j]) == node) return true;
    }
  }
  return false;
}

TEST(Rviz, RunsWithTheShippedViewAndTheMarkersArrive) {
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed_s = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  while (elapsed_s() < 60.0 && !(NodeUp("/rviz_view") && Subscribes("/rviz_view", "/speed_arbiter/markers"))) {
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
  }
  ASSERT_TRUE(NodeUp("/rviz_view")) << "RViz did not start within 60 s";
  EXPECT_TRUE(Subscribes("/rviz_view", "/speed_arbiter/markers"));
  EXPECT_TRUE(Subscribes("/rviz_view", "/plan"));
  // The bag plays 26 s: RViz keeps running through it.
  double up_s = 0.0;
  while (elapsed_s() < 100.0 && NodeUp("/rviz_view") && up_s < 20.0) {
    std::this_thread::sleep_for(std::chrono::seconds(1));
    up_s += 1.0;
  }
  EXPECT_GE(up_s, 20.0) << "RViz stopped after " << up_s << " s";
  {
    std::lock_guard<std::mutex> lock(g_mutex);
    for (const char* ns : {"map", "left_track", "right_track", "limit"}) EXPECT_EQ(g_namespaces.count(ns), 1u) << ns;
    EXPECT_GT(g_map_cells, 1000u);
  }
  const char* home = std::getenv("ROS_HOME");
  ASSERT_NE(home, nullptr);
  std::ifstream log(std::string(home) + "/rviz_xvfb.log");
  ASSERT_TRUE(log.good()) << "no RViz log";
  std::string line, errors;
  int lines = 0;
  while (std::getline(log, line)) {
    ++lines;
    if (line.find("ERROR") != std::string::npos || line.find("Segmentation fault") != std::string::npos) errors += line + "\n";
  }
  EXPECT_TRUE(errors.empty()) << errors;
  std::cout << "RViz ran " << up_s << " s under Xvfb; " << lines << " lines on its log, none an error\n";
}

}  // namespace

int main(int argc, char** argv) {
  return tsa_test::RostestMain(argc, argv, "rviz_rostest", [](ros::NodeHandle& nh) {
    ros::Subscriber markers = tsa_test::Subscribe<visualization_msgs::MarkerArray>(
        nh, "/speed_arbiter/markers", 10, [](const visualization_msgs::MarkerArray::ConstPtr& msg) {
          std::lock_guard<std::mutex> lock(g_mutex);
          for (const auto& marker : msg->markers) {
            if (marker.action != visualization_msgs::Marker::ADD) continue;
            g_namespaces.insert(marker.ns);
            if (marker.ns == "map") g_map_cells = std::max(g_map_cells, marker.points.size());
          }
        });
    return RUN_ALL_TESTS();
  });
}
