<?xml version="1.0"?>
<package format="2">
  <name>octomap_msgs</name>
  <version>0.1.0</version>
  <description>Wire-compatible copy of the octomap_msgs messages (Octomap, OctomapWithPose), built by terrain_speed_arbiter only where the system has no octomap_msgs.</description>
  <maintainer email="maintainers@terrain-speed-arbiter.invalid">terrain_speed_arbiter maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
</package>
