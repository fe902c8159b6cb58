// speed_arbiter_node: the onboard speed arbiter (README, Using the node; doc/node.md).
#include <iostream>

#include <ros/ros.h>

#include "terrain_speed_arbiter/ros/node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "speed_arbiter");
  try {
    tsa::SpeedArbiterNode node{ros::NodeHandle(), ros::NodeHandle("~")};
    ros::spin();
  } catch (const std::invalid_argument& error) {
    ROS_FATAL_STREAM("speed_arbiter: refusing to start: " << error.what());
    // Also on stderr itself: without a rosconsole configuration (Debian's packaging installs none)
    // rosconsole prints nothing, and the node exits before /rosout would carry the FATAL line.
    std::cerr << "speed_arbiter: refusing to start: " << error.what() << std::endl;
    return 1;
  }
  return 0;
}
