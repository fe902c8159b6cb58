#!/usr/bin/env bash
# End-to-end latency of speed_arbiter_node (doc/performance.md, End to end): starts roscore
# on a free port with a private ROS_HOME, runs the node with config/arbiter.yaml and verification on
# (or off: --verification false), then bench/node_latency_probe.cpp publishes a 200 m x 200 m grid_map
# at 0.1 m (2000 x 2000 cells), the path and tf at 10 Hz and reports map publish -> speed_limits of
# that map (median, p95, max). Everything it starts is stopped on exit.
# --time-budget S overrides the node's time_budget (wall time for the simulations of one decision, 0.06 s):
# runs predicted not to fit are left out (held answers, or the database with margin).
# --bump-height-mm H adds cosine bumps H mm high every 10 m across the map (bench/large_terrain.h), so that
# every preview holds discrete features.
# Usage: scripts/measure_end_to_end.sh [--verification true|false] [--time-budget S] [--maps N] [--warmup N] [--bump-height-mm H]
set -uo pipefail
# shellcheck source=scripts/ros_env.sh
source "$(dirname "$0")/ros_env.sh"
verification=true
time_budget=
probe_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --verification) verification=$2; shift 2 ;;
    --time-budget) time_budget=$2; shift 2 ;;
    --maps|--warmup|--bump-height-mm) probe_args+=("$1" "$2"); shift 2 ;;
    *) echo "usage: $0 [--verification true|false] [--time-budget S] [--maps N] [--warmup N] [--bump-height-mm H]" >&2; exit 2 ;;
  esac
done
case "$verification" in true|false) ;; *) echo "--verification must be true or false, got '$verification'" >&2; exit 2 ;; esac
bin=$ws/devel/lib/terrain_speed_arbiter
for program in speed_arbiter_node node_latency_probe; do
  [ -x "$bin/$program" ] || { echo "measure_end_to_end: $bin/$program missing; run: bash scripts/build.sh speed_arbiter_node node_latency_probe" >&2; exit 1; }
done

run_home=$(mktemp -d "$build_dir/ros_home.XXXXXX")
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill -INT "$pid" 2>/dev/null; done
  for pid in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
  done
  rm -rf "$run_home"
}
trap cleanup EXIT
tsa_private_ros "$run_home"
tsa_source_workspace

roscore -p "$ros_port" > "$run_home/roscore.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do rosparam list > /dev/null 2>&1 && break; sleep 0.2; done
rosparam list > /dev/null 2>&1 || { echo "measure_end_to_end: roscore did not start" >&2; cat "$run_home/roscore.log" >&2; exit 1; }

sed "s/^verification: .*/verification: $verification/" "$root/config/arbiter.yaml" > "$run_home/arbiter.yaml"
rosparam load "$run_home/arbiter.yaml" /speed_arbiter
[ -z "$time_budget" ] || rosparam set /speed_arbiter/time_budget "$time_budget"
rosparam set /speed_arbiter/vehicle_file "$root/config/vehicle_666.yaml"
rosparam set /speed_arbiter/database_file "$root/config/accel_db_vehicle_666.yaml"
rosparam set /speed_arbiter/modes_file "$root/config/modes.yaml"
"$bin/speed_arbiter_node" __name:=speed_arbiter > "$run_home/node.log" 2>&1 &
pids+=($!)

echo "measure_end_to_end: verification $verification, time_budget $(rosparam get /speed_arbiter/time_budget) s, $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
"$bin/node_latency_probe" "${probe_args[@]}"
status=$?
[ $status -eq 0 ] || { echo "measure_end_to_end: the probe failed; node log:" >&2; tail -20 "$run_home/node.log" >&2; }
exit $status
