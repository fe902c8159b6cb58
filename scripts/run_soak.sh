#!/usr/bin/env bash
# Soak run (issue 9): replays SOAK_SIM_S (default 3600) seconds of bag time at 10 Hz decisions through
# speed_arbiter_node under heaptrack, accelerated by SOAK_RATE (rosbag play --clock -r, default 5), and
# records the receive time (sim time) of every speed_limits message (scripts/soak_recorder.py).
# Reports: the node's exit (a crash fails the run), peak and final (leaked at exit) heap, heap at sim
# minute 5 and at the end and its growth between them, and the largest gap between publishes in
# periods (must be <= 2). The bag is made once by scripts/make_demo_bag.py --soak (cached in the
# build directory). Not part of `make test` (it runs for SOAK_SIM_S / SOAK_RATE wall seconds and more).
# Usage: scripts/run_soak.sh   (SOAK_SIM_S=120 for a short check)
set -uo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
root=$(cd "$(dirname "$0")/.." && pwd)
build_dir=${TSA_BUILD_DIR:-$root/.build}
ws=$build_dir/ws
sim_s=${SOAK_SIM_S:-3600}
rate=${SOAK_RATE:-5}
rate_hz=10.0
node=$ws/devel/lib/terrain_speed_arbiter/speed_arbiter_node
[ -x "$node" ] || { echo "run_soak: no $node; run 'bash scripts/build.sh speed_arbiter_node' first" >&2; exit 2; }
command -v heaptrack >/dev/null || { echo "run_soak: heaptrack is not installed" >&2; exit 2; }
soak_dir=$build_dir/soak
mkdir -p "$soak_dir"
bag=$soak_dir/soak_${sim_s%.*}s.bag
out=$(mktemp -d "$soak_dir/run.XXXXXX")
echo "run_soak: output in $out"

export ROS_HOME=$out/ros_home
export ROS_LOG_DIR=$out/ros_home/log
port=$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI=http://127.0.0.1:$port
set +u
# shellcheck disable=SC1091
source "$ws/devel/setup.bash"
set -u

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

rosmaster --core -p "$port" >"$out/master.log" 2>&1 &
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
/usr/bin/python3 - "$out" "$rate_hz" "$node_alive" "$node_start" <<'PY'
import bisect, csv, re, sys
out, rate_hz, alive, node_start = sys.argv[1], float(sys.argv[2]), sys.argv[3] == "1", float(sys.argv[4])
rows = list(csv.DictReader(open(out + "/receives.csv")))
sim = [float(r["receive_sim_s"]) for r in rows]
wall = [float(r["receive_wall_s"]) for r in rows]
status = [int(r["status"]) for r in rows]
t0 = sim[0]
period = 1.0 / rate_hz
# The gap after the first ten seconds (the node's start and the bag's first map are not the steady state).
steady = [(b - a, a - t0) for a, b in zip(sim, sim[1:]) if a - t0 >= 10.0]
gap, at = max(steady)
print("receives: %d over %.0f s sim (%.2f per period); status OK/DEGRADED/FAILSAFE: %d/%d/%d" % (
    len(sim), sim[-1] - t0, len(sim) / ((sim[-1] - t0) / period), status.count(0), status.count(1), status.count(2)))
print("largest gap between publishes: %.3f s = %.2f periods (at sim %.0f s)" % (gap, gap / period, at))
text = open(out + "/heaptrack.txt").read()
peak = re.search(r"peak heap memory consumption: (.*)", text)
leaked = re.search(r"total memory leaked: (.*)", text)
print("heaptrack: peak heap %s; leaked at exit %s" % (peak.group(1) if peak else "?", leaked.group(1) if leaked else "?"))
# Heap over time from the massif export (time in s since the profiled process started), mapped to sim
# time through the recorder's wall clock.
snapshots = [(float(m.group(1)), int(m.group(2))) for m in re.finditer(r"time=([0-9.]+)\nmem_heap_B=(\d+)", open(out + "/massif.out").read())]
if snapshots:
    times = [t for t, _ in snapshots]
    def heap_at_sim(target_s):
        i = min(range(len(sim)), key=lambda k: abs(sim[k] - t0 - target_s))
        j = max(bisect.bisect_right(times, wall[i] - node_start) - 1, 0)  # the last snapshot at or before that instant
        return snapshots[j][1], sim[i] - t0
    h5, s5 = heap_at_sim(300.0 if sim[-1] - t0 > 600.0 else 0.25 * (sim[-1] - t0))
    hend, send = heap_at_sim(sim[-1] - t0)
    print("heap at sim %.0f s: %.2f MB; at sim %.0f s: %.2f MB; growth %.3f MB (%.1f %%); %d snapshots, max %.2f MB" % (
        s5, h5 / 1e6, send, hend / 1e6, (hend - h5) / 1e6, 100.0 * (hend - h5) / h5, len(snapshots),
        max(h for _, h in snapshots) / 1e6))
ok = alive and gap / period <= 2.0
print("soak: %s" % ("ok" if ok else "FAILED"))
sys.exit(0 if ok else 1)
PY
