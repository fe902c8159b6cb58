<?xml version="1.0"?>
<package format="2">
  <name>terrain_speed_arbiter</name>
  <version>0.1.0</version>
  <description>
    Onboard speed arbiter for off-road 6x6 ground vehicles: from a terrain elevation map and the planned
    path it extracts the wheel-track height profiles, estimates the road roughness (ISO PSD classes),
    looks up the maximum vertical chassis acceleration in a database built offline from an 18-DOF
    multibody simulation, optionally verifies by simulating the previewed profile, and publishes the
    maximum safe speed per operation mode.
  </description>
  <maintainer email="maintainers@terrain-speed-arbiter.invalid">terrain_speed_arbiter maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>

  <depend>roscpp</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>pcl_conversions</depend>
  <depend>grid_map_msgs</depend>
  <depend>octomap_msgs</depend>
  <depend>eigen</depend>
  <depend>yaml-cpp</depend>
  <depend>octomap</depend>
  <depend>libpcl-all-dev</depend>

  <exec_depend>rosbag</exec_depend>
  <exec_depend>rviz</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>

  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>gtest</test_depend>
</package>
