#!/usr/bin/env bash
# make test-install: installs the built workspace into a temporary prefix (a staged install, DESTDIR), then in
# an environment with only that install space sourced (no devel space, no source tree on any path):
#   - rospack finds the package in the install space;
#   - `rosrun terrain_speed_arbiter tsa version` reads its config from the install space's share directory,
#     and `tsa mode-speeds` decides with those defaults;
#   - `roslaunch terrain_speed_arbiter speed_arbiter.launch` runs the installed node: speed_limit at 10 Hz,
#     speed_limits, ~markers, /diagnostics, ~set_mode (scripts/check_installed_node.py);
#   - the demo runs from it: the installed make_demo_bag.py writes the bag, demo.launch replays it and the
#     installed printer writes its plot and summary.
# Prints "test-install: N checks failed" last; exits 1 when any failed.
set -uo pipefail
source "$(dirname "$0")/ros_env.sh"
tsa_require_workspace test_install
stage=$(mktemp -d "$build_dir/install_stage.XXXXXX")
trap 'rm -rf "$stage"' EXIT
failed=0
fail() { echo "FAIL $*"; failed=$((failed + 1)); }

configured=$(sed -n 's/^CMAKE_INSTALL_PREFIX:PATH=//p' "$ws/build/CMakeCache.txt")
echo "test-install: installing into $stage (staged prefix $configured)"
if ! DESTDIR=$stage make -C "$ws/build" install -j"$(nproc)" > "$stage/install.log" 2>&1; then
  tail -20 "$stage/install.log"
  echo "test-install: the install failed"
  exit 1
fi
prefix=$stage$configured
share=$prefix/share/terrain_speed_arbiter
for file in launch/speed_arbiter.launch launch/demo.launch config/arbiter.yaml config/vehicle_666.yaml \
            config/modes.yaml config/accel_db_vehicle_666.yaml; do
  [ -f "$share/$file" ] || fail "not installed: share/terrain_speed_arbiter/$file"
done
for program in speed_arbiter_node tsa play_demo_bag.sh print_limits.py demo_summary.py make_demo_bag.py; do
  [ -x "$prefix/lib/terrain_speed_arbiter/$program" ] || fail "not installed: lib/terrain_speed_arbiter/$program"
done

# Everything below runs with the install space alone.
run_home=$stage/ros_home
mkdir -p "$run_home"
probe=$(cd "$(dirname "$0")" && pwd)/check_installed_node.py
env -i HOME="$run_home" LANG=C.UTF-8 PATH=/usr/bin:/bin:/usr/sbin:/sbin PREFIX="$prefix" PROBE="$probe" \
    bash --noprofile --norc -c '
  source "$PREFIX/setup.bash"
  failed=0
  fail() { echo "FAIL $*"; failed=$((failed + 1)); }
  pass() { echo "ok   $*"; }
  export ROS_HOME=$HOME ROS_LOG_DIR=$HOME/log
  port=$(/usr/bin/python3 -c "import socket; s = socket.socket(); s.bind((\"127.0.0.1\", 0)); print(s.getsockname()[1])")
  export ROS_MASTER_URI=http://127.0.0.1:$port
  share=$PREFIX/share/terrain_speed_arbiter
  found=$(rospack find terrain_speed_arbiter 2>&1)
  [ "$found" = "$share" ] && pass "rospack finds $found" || fail "rospack find: $found (expected $share)"
  config=$(rosrun terrain_speed_arbiter tsa version 2>&1 | sed -n "s/^config: //p")
  [ "$config" = "$share/config" ] && pass "tsa reads its config from $config" || fail "tsa config: \"$config\" (expected $share/config)"
  if rosrun terrain_speed_arbiter tsa mode-speeds > "$HOME/mode_speeds.json" 2> "$HOME/mode_speeds.err" &&
     grep -q "\"name\":\"driving\"" "$HOME/mode_speeds.json"; then
    pass "tsa mode-speeds with the installed defaults"
  else
    fail "tsa mode-speeds: $(head -c 300 "$HOME/mode_speeds.err")"
  fi

  roslaunch --port "$port" terrain_speed_arbiter speed_arbiter.launch output:=log > "$HOME/launch.log" 2>&1 &
  launch=$!
  /usr/bin/python3 "$PROBE" --prefix "$PREFIX" || failed=$((failed + 1))
  kill -INT $launch; wait $launch

  bag=$HOME/demo/demo.bag
  if rosrun terrain_speed_arbiter make_demo_bag.py --out "$bag" > "$HOME/bag.log" 2>&1; then
    pass "make_demo_bag.py wrote the demo bag"
    roslaunch --port "$port" terrain_speed_arbiter demo.launch bag:="$bag" png:="$HOME/demo/demo.png" \
      print_summary:=false > "$HOME/demo.log" 2>&1
    if [ -s "$HOME/demo/demo.png" ] && [ -s "$HOME/demo/demo_summary.json" ]; then
      pass "demo.launch from the install space: plot and summary written"
    else
      fail "demo.launch from the install space: no plot or summary ($(tail -5 "$HOME/demo.log"))"
    fi
  else
    fail "make_demo_bag.py: $(tail -5 "$HOME/bag.log")"
  fi
  exit $failed
'
status=$?
failed=$((failed + status))
echo "test-install: $failed checks failed"
[ $failed -eq 0 ]
