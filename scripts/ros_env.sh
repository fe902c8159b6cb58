# shellcheck shell=bash
# The common set-up of the package's scripts, sourced (not run) by each of them:
#   source "$(dirname "$0")/ros_env.sh"
# Sets PATH with the system's directories first (a private python3 or cmake earlier on PATH is not the
# one used), root (the package's source tree), build_dir (TSA_BUILD_DIR, by default $root/.build) and
# ws ($build_dir/ws, the catkin workspace scripts/build.sh makes). The functions below are for the
# scripts that run ROS programs.
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=${TSA_BUILD_DIR:-$root/.build}
ws=$build_dir/ws

# tsa_require_workspace WHO: exits 1 (with WHO in the message) when the workspace is not built.
tsa_require_workspace() {
  [ -f "$ws/devel/setup.bash" ] || { echo "$1: no workspace at $ws; run scripts/build.sh first" >&2; exit 1; }
}

# tsa_private_ros DIR: ROS_HOME (and ROS_LOG_DIR) in DIR, ROS_MASTER_URI on a free port of 127.0.0.1
# (also in $ros_port, for the master to listen on), so that two runs at once never share them.
tsa_private_ros() {
  export ROS_HOME=$1
  export ROS_LOG_DIR=$1/log
  ros_port=$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
  export ROS_MASTER_URI=http://127.0.0.1:$ros_port
}

# tsa_source_workspace: the workspace's environment (devel/setup.bash, which reads unset variables).
tsa_source_workspace() {
  local nounset=0
  case $- in *u*) nounset=1 ;; esac
  set +u
  # shellcheck disable=SC1091
  source "$ws/devel/setup.bash"
  [ $nounset -eq 0 ] || set -u
}
