#!/usr/bin/env bash
# The model check end to end, as its rostest runs it (test/ros/model_check.test): the course runner's bag
# with a 1.3 x IMU ("rough") and a nominal one with broken messages ("nominal") replayed to two arbiters
# with adapt_to_imu; records each ~model_check and plots them along the path.
#
#   bash scripts/run_model_check.sh [OUT.png]     (default doc/images/model_check.png)
#
# The CSVs stay beside the plot (model_check_rough.csv, model_check_nominal.csv in .build/model_check/).
set -uo pipefail
source "$(dirname "$0")/ros_env.sh"
tsa_require_workspace run_model_check
out=${1:-$root/doc/images/model_check.png}
work=$build_dir/model_check
mkdir -p "$work"
run_home=$(mktemp -d "$build_dir/ros_home.XXXXXX")
trap 'kill $(jobs -p) 2>/dev/null; rm -rf "$run_home"' EXIT
tsa_private_ros "$run_home"
tsa_source_workspace

roslaunch --port "$ros_port" "$root/test/ros/model_check.test" > "$run_home/launch.log" 2>&1 &
launch=$!
bag=$run_home/model_check.bag  # where test/ros/play_model_check_bag.sh writes it
for _ in $(seq 60); do pgrep -f "rosbag play.*$bag" > /dev/null && break; sleep 1; done
for ns in rough nominal; do
  rostopic echo -p "/$ns/speed_arbiter/model_check" > "$work/model_check_$ns.csv" &
done
# The player exits when the bag has played.
while pgrep -f "rosbag play.*$bag" > /dev/null; do sleep 1; done
sleep 2
kill -INT $launch; wait $launch
/usr/bin/python3 "$root/scripts/plot_model_check.py" --out "$out" "1.3 x IMU=$work/model_check_rough.csv" \
  "nominal IMU=$work/model_check_nominal.csv" && echo "run_model_check: wrote $out"
