#!/usr/bin/env bash
# catkin_lint on the package (and the compat message packages): any warning or error fails.
set -euo pipefail
# shellcheck source=scripts/ros_env.sh
source "$(dirname "$0")/ros_env.sh"
ws_src=$ws/src
# Lint the workspace links (scripts/build.sh makes them): catkin_lint wants the folder named as the package.
[ -e "$ws_src/terrain_speed_arbiter" ] || { echo "lint: no workspace at $ws_src; run scripts/build.sh first" >&2; exit 1; }
output=$(catkin_lint -W2 --strict "$ws_src/terrain_speed_arbiter" "$root/compat/grid_map_msgs" "$root/compat/octomap_msgs" 2>&1 |
         grep -v -e "cannot load rosdep database" -e "unknown dependencies will be ignored") || true
if echo "$output" | grep -qE ": (error|warning|notice):|found [1-9][0-9]* problem"; then
  echo "$output"
  echo "lint: catkin_lint reported problems" >&2
  exit 1
fi
echo "lint: catkin_lint clean"
