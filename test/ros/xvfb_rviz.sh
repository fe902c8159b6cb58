#!/usr/bin/env bash
# The RViz rostest's RViz (test/ros/rviz.test): RViz on the given configuration under Xvfb with software
# OpenGL, its console output in $ROS_HOME/rviz_xvfb.log for the test to read. Extra arguments (roslaunch's
# __name:=...) go to RViz.
set -u
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH LIBGL_ALWAYS_SOFTWARE=1
config=$1
shift
exec xvfb-run -a -s "-screen 0 1280x720x24" rviz -d "$config" "$@" > "${ROS_HOME:?}/rviz_xvfb.log" 2>&1
