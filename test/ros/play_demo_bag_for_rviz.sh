#!/usr/bin/env bash
# The RViz rostest's bag player (test/ros/rviz.test): writes the demo bag (scripts/make_demo_bag.py, a few
# seconds) into this run's ROS_HOME, then plays it with the given arguments.
set -eu
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
here=$(cd "$(dirname "$0")" && pwd)
bag=${ROS_HOME:?ROS_HOME must be set (rostest sets it per run)}/demo.bag
/usr/bin/python3 "$here/../../scripts/make_demo_bag.py" --out "$bag" > /dev/null
exec rosbag play "$@" "$bag"
