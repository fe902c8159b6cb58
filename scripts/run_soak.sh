#!/usr/bin/env bash
# Soak run (doc/reliability.md, Soak): replays SOAK_SIM_S (default 3600) seconds of bag time at 10 Hz decisions through
# speed_arbiter_node under heaptrack, accelerated by SOAK_RATE (rosbag play --clock -r, default 2), and
# records the receive time (sim time) of every speed_limits message (scripts/soak_recorder.py).
# Reports (scripts/soak_report.py): the node's exit (a crash fails the run), peak and final (leaked at
# exit) heap, heap at sim minute 5 and at the end and its growth between them, and the largest gap
# between receives in periods (must be <= 2). The bag is made once by scripts/make_demo_bag.py --soak (cached in the
# build directory). Not part of `make test` (it runs for SOAK_SIM_S / SOAK_RATE wall seconds and more).
# Usage: scripts/run_soak.sh   (SOAK_SIM_S=120 for a short check)
set -uo pipefail
# shellcheck source=scripts/ros_env.sh
source "$(dirname "$0")/ros_env.sh"
sim_s=${SOAK_SIM_S:-3600}
rate=${SOAK_RATE:-2}
rate_hz=10.0
node=$ws/devel/lib/terrain_speed_arbiter/speed_arbiter_node
[ -x "$node" ] || { echo "run_soak: no $node; run 'bash scripts/build.sh speed_arbiter_node' first" >&2; exit 2; }
command -v heaptrack >/dev/null || { echo "run_soak: heaptrack is not installed" >&2; exit 2; }
soak_dir=$build_dir/soak
mkdir -p "$soak_dir"
bag=$soak_dir/soak_${sim_s%.*}s.bag
out=$(mktemp -d "$soak_dir/run.XXXXXX")
echo "run_soak: output in $out"

tsa_private_ros "$out/ros_home"
tsa_source_workspace

if [ ! -f "$bag" ] || [ "$root/scripts/make_demo_bag.py" -nt "$bag" ]; then
  echo "run_soak: making $bag"
  /usr/bin/python3 "$root/scripts/make_demo_bag.py" --soak "$sim_s" --out "$bag" || exit 2
fi

pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill -INT "$pid" 2>/dev/null; done
  sleep 2
  for pid in "${pids[@]}"; do kill -KILL "$pid" 2>/dev/null; done
}
trap cleanup EXIT

rosmaster --core -p "$ros_port" >"$out/master.log" 2>&1 &
pids+=($!)
for _ in $(seq 50); do rosparam list >/dev/null 2>&1 && break; sleep 0.2; done
rosparam set /use_sim_time true
rosparam load "$root/config/arbiter.yaml" /speed_arbiter
rosparam set /speed_arbiter/rate "$rate_hz"
rosparam set /speed_arbiter/vehicle_file "$root/config/vehicle_666.yaml"
rosparam set /speed_arbiter/database_file "$root/config/accel_db_vehicle_666.yaml"
rosparam set /speed_arbiter/modes_file "$root/config/modes.yaml"

node_start=$(date +%s.%N)
heaptrack -o "$out/heaptrack.speed_arbiter" "$node" __name:=speed_arbiter >"$out/node.log" 2>&1 &
node_pid=$!
pids+=($node_pid)
/usr/bin/python3 "$root/scripts/soak_recorder.py" __name:=soak_recorder _out:="$out/receives.csv" >"$out/recorder.log" 2>&1 &
pids+=($!)
# Under heaptrack the node takes seconds to start: play only once it publishes (its timer runs on sim
# time, so it advertises first and publishes with the clock) and the recorder is subscribed.
for _ in $(seq 600); do
  [ "$(rostopic info /speed_limits 2>/dev/null | grep -c -E '^ \* /(speed_arbiter|soak_recorder) ')" -ge 2 ] && break
  sleep 0.2
done
rostopic info /speed_limits >"$out/topic_before_play.txt" 2>&1

start=$(date +%s)
rosbag play --clock --hz=1000 --quiet -r "$rate" "$bag" >"$out/play.log" 2>&1
play_rc=$?
wall_s=$(( $(date +%s) - start ))
sleep 1
# The node must still be running (no crash): stop it and let heaptrack write its file.
# heaptrack is a shell script that runs the node as its child: signal the node itself.
node_alive=0
node_child=$(pgrep -P "$node_pid" -f speed_arbiter_node | head -1)
[ -n "$node_child" ] && kill -0 "$node_child" 2>/dev/null && node_alive=1
[ -n "$node_child" ] && kill -INT "$node_child" 2>/dev/null
wait "$node_pid"
node_rc=$?
trap - EXIT
cleanup

data=$(ls "$out"/heaptrack.speed_arbiter*.zst "$out"/heaptrack.speed_arbiter*.gz 2>/dev/null | head -1)
[ -n "$data" ] || { echo "run_soak: heaptrack wrote no data file" >&2; exit 1; }
heaptrack_print -f "$data" -p 0 -a 0 -T 0 -l 0 -M "$out/massif.out" >"$out/heaptrack.txt" 2>&1
echo "run_soak: ${sim_s} s of bag at -r ${rate} in ${wall_s} s wall; rosbag play exit ${play_rc}; node alive at the end ${node_alive}, exit ${node_rc} after SIGINT"
echo "$node_start" >"$out/node_start_wall_s.txt"
/usr/bin/python3 "$root/scripts/soak_report.py" "$out" "$rate_hz" "$node_alive" "$node_start"
