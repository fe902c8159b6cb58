#!/usr/bin/env bash
# The demo as RViz shows it, headless: under Xvfb (software OpenGL) `demo.launch rviz:=true` replays the
# demo bag with RViz on config/rviz/speed_arbiter.rviz, and a screenshot of the screen is saved once the
# vehicle is over the rough stretch (at --at seconds of bag time, default 14).
#
#   bash scripts/rviz_screenshot.sh [--out doc/images/rviz_demo.png] [--at 14]
#
# Needs rviz, xvfb and imagemagick (scripts/install_deps.sh installs them). RViz's own log is kept in
# <out>.rviz.log.
set -uo pipefail
source "$(dirname "$0")/ros_env.sh"
tsa_require_workspace rviz_screenshot
out=$root/doc/images/rviz_demo.png
at_s=14
while [ $# -gt 0 ]; do
  case $1 in
    --out) out=$2; shift 2 ;;
    --at) at_s=$2; shift 2 ;;
    *) echo "rviz_screenshot: unknown option $1" >&2; exit 2 ;;
  esac
done
run_home=$(mktemp -d "$build_dir/ros_home.XXXXXX")
trap 'rm -rf "$run_home"' EXIT
tsa_private_ros "$run_home"
tsa_source_workspace
bag=$build_dir/demo/demo.bag
if [ ! -f "$bag" ] || [ "$root/scripts/make_demo_bag.py" -nt "$bag" ]; then
  /usr/bin/python3 "$root/scripts/make_demo_bag.py" --out "$bag" || exit 1
fi
mkdir -p "$(dirname "$out")"
export OUT=$out AT_S=$at_s BAG=$bag RUN_HOME=$run_home PORT=$ros_port LIBGL_ALWAYS_SOFTWARE=1
xvfb-run -a -s "-screen 0 1280x720x24" bash -c '
  roslaunch --port "$PORT" terrain_speed_arbiter demo.launch rviz:=true bag:="$BAG" png:="$RUN_HOME/demo.png" \
    print_summary:=false > "$RUN_HOME/launch.log" 2>&1 &
  launch=$!
  sleep $((AT_S + 6))  # the master and nodes start, the player waits 2 s, then the bag plays
  import -window root "$OUT" || echo "rviz_screenshot: import failed" >&2
  wait $launch
'
rviz_log=$(ls "$run_home"/log/*/rviz-*.log 2>/dev/null | head -1)
[ -n "$rviz_log" ] && cp "$rviz_log" "$out.rviz.log"
if [ -s "$out" ]; then echo "rviz_screenshot: wrote $out"; else echo "rviz_screenshot: no screenshot" >&2; exit 1; fi
