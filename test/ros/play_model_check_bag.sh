#!/usr/bin/env bash
# The model check rostest's bag player (test/ros/model_check.test): makes the bag with the course runner
# (scripts/make_imu_bag.py, a few seconds) in this run's ROS_HOME, then plays it with the given arguments.
set -eu
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
here=$(cd "$(dirname "$0")" && pwd)
bag=${ROS_HOME:?ROS_HOME must be set (rostest sets it per run)}/model_check.bag
/usr/bin/python3 "$here/../../scripts/make_imu_bag.py" --out "$bag" --imu /imu_rough=1.3 --imu /imu=1.0 --bad /imu \
  --stop /imu_rough=52
exec rosbag play "$@" "$bag"
