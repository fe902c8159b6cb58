#!/usr/bin/env bash
# Creates the catkin workspace under .build/ws (git-ignored) with this package linked in, adds the
# wire-compatible map message packages from compat/ where the system lacks them, and builds in Release.
# Usage: scripts/build.sh [extra catkin_make arguments...]
set -euo pipefail
# shellcheck source=scripts/ros_env.sh
source "$(dirname "$0")/ros_env.sh"
mkdir -p "$ws/src"

link() {  # link NAME TARGET: a symlink in the workspace's src/, replaced if it points elsewhere
  local path=$ws/src/$1
  if [ "$(readlink "$path" 2>/dev/null)" != "$2" ]; then
    rm -f "$path"
    ln -s "$2" "$path"
  fi
}
link terrain_speed_arbiter "$root"

system_has_package() {  # a catkin package installed outside this workspace
  local prefix
  for prefix in /usr /usr/local /opt/ros/*; do
    [ -f "$prefix/share/$1/package.xml" ] && return 0
  done
  return 1
}
for package in grid_map_msgs octomap_msgs; do
  if system_has_package "$package"; then
    echo "build: using the system's $package"
    rm -f "$ws/src/$package"
  else
    link "$package" "$root/compat/$package"
  fi
done

cd "$ws"
catkin_make -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=/usr/bin/python3 \
  -DCATKIN_ENABLE_TESTING=ON -j"$(nproc)" "$@"
