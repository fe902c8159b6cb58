#!/usr/bin/env bash
# `make demo`: makes the demo bag when missing (scripts/make_demo_bag.py, into the build directory),
# then runs launch/demo.launch headless with its own ROS_HOME and a free master port (roslaunch starts
# the master), prints every mode's limit as the vehicle moves, and writes the speed-profile plot.
# Exits 0 when the bag has ended and the plot exists.
set -uo pipefail
# shellcheck source=scripts/ros_env.sh
source "$(dirname "$0")/ros_env.sh"
tsa_require_workspace run_demo
demo_dir=$build_dir/demo
bag=$demo_dir/demo.bag
png=$demo_dir/demo_speed_profile.png

run_home=$(mktemp -d "$build_dir/ros_home.XXXXXX")
trap 'rm -rf "$run_home"' EXIT
tsa_private_ros "$run_home"
tsa_source_workspace

if [ ! -f "$bag" ] || [ "$root/scripts/make_demo_bag.py" -nt "$bag" ]; then
  echo "run_demo: making $bag"
  /usr/bin/python3 "$root/scripts/make_demo_bag.py" --out "$bag" || exit 1
fi
database=$root/config/accel_db_vehicle_666.yaml
if [ ! -f "$database" ]; then
  database=$root/test/data/accel_db_test.yaml
  echo "run_demo: config/accel_db_vehicle_666.yaml is missing; using the small test database $database"
fi
rm -f "$png"
roslaunch --port "$ros_port" terrain_speed_arbiter demo.launch bag:="$bag" png:="$png" database:="$database"
status=$?
if [ ! -f "$png" ]; then
  echo "run_demo: the plot $png was not written (roslaunch exit $status)" >&2
  exit 1
fi
echo "run_demo: plot of the speed profile over the terrain: $png"
exit 0
