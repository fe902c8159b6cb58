#!/usr/bin/env bash
# Builds and runs every gtest and rostest of the package in the catkin workspace, then prints the
# closing line "N passed, N failed, N skipped" counted from the JUnit results. Exits non-zero on any
# failure. Each run gets its own ROS_HOME and master URI, so two runs never share them.
set -uo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
root=$(cd "$(dirname "$0")/.." && pwd)
build_dir=${TSA_BUILD_DIR:-$root/.build}
ws=$build_dir/ws
[ -f "$ws/devel/setup.bash" ] || { echo "run_tests: no workspace at $ws; run scripts/build.sh first" >&2; exit 1; }

run_home=$(mktemp -d "$build_dir/ros_home.XXXXXX")
trap 'rm -rf "$run_home"' EXIT
export ROS_HOME=$run_home
export ROS_LOG_DIR=$run_home/log
free_port=$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI=http://127.0.0.1:$free_port

# shellcheck disable=SC1091
set +u
source "$ws/devel/setup.bash"
set -u
results=$ws/build/test_results
rm -rf "$results"
(cd "$ws" && catkin_make run_tests -j"$(nproc)")
make_status=$?
/usr/bin/python3 "$root/scripts/summarize_test_results.py" "$results"
summary_status=$?
if [ $make_status -ne 0 ] && [ $summary_status -eq 0 ]; then
  echo "run_tests: the build of the tests failed (catkin_make exit $make_status)"
  exit $make_status
fi
exit $summary_status
