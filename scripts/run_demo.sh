#!/usr/bin/env bash
# `make demo`: makes the demo bag when missing (scripts/make_demo_bag.py, into the build directory),
# then runs launch/demo.launch headless with its own ROS_HOME and a free master port (roslaunch starts
# the master), prints every mode's limit as the vehicle moves, and writes the speed-profile plot and the
# summary of the decision ticks (demo_summary.json beside it). When the bag ends, the launch shuts down
# by itself (scripts/play_demo_bag.sh); then this prints the summary table (scripts/demo_summary.py).
# Exits 0 when the plot and the summary exist and no process of the launch died; 130 on Ctrl-C.
set -uo pipefail
# shellcheck source=scripts/ros_env.sh
source "$(dirname "$0")/ros_env.sh"
tsa_require_workspace run_demo
demo_dir=$build_dir/demo
bag=$demo_dir/demo.bag
png=$demo_dir/demo_speed_profile.png
summary=$demo_dir/demo_summary.json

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
rm -f "$png" "$summary"
# roslaunch's stderr goes on to the terminal and into a file, where a node's death shows as
# "[name] process has died"; tee -i keeps it running through Ctrl-C, which roslaunch handles itself.
launch_errors=$run_home/roslaunch.stderr
interrupted=0
trap 'interrupted=1' INT TERM
{ roslaunch --port "$ros_port" terrain_speed_arbiter demo.launch bag:="$bag" png:="$png" summary:="$summary" \
    print_summary:=false database:="$database" 2>&1 1>&3 3>&- | tee -i "$launch_errors" >&2; } 3>&1
status=${PIPESTATUS[0]}
trap - INT TERM

failed=0
if [ -f "$summary" ]; then
  echo
  /usr/bin/python3 "$root/scripts/demo_summary.py" "$summary" || failed=1
else
  echo "run_demo: the summary $summary was not written (roslaunch exit $status)" >&2
  failed=1
fi
if [ $interrupted -ne 0 ]; then
  echo "run_demo: interrupted" >&2
  exit 130
fi
if [ ! -f "$png" ]; then
  echo "run_demo: the plot $png was not written (roslaunch exit $status)" >&2
  failed=1
fi
died=$(grep -o "\[[^][]*\] process has died" "$launch_errors" | sort -u | tr '\n' ' ')
if [ -n "$died" ]; then
  echo "run_demo: a process of the launch died: $died(roslaunch's output above)" >&2
  failed=1
fi
if [ "$status" -ne 0 ]; then
  echo "run_demo: roslaunch exited with $status" >&2
  failed=1
fi
[ $failed -eq 0 ] || exit 1
echo "run_demo: plot of the speed profile over the terrain: $png"
echo "run_demo: summary of the decision ticks: $summary"
exit 0
