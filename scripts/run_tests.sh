#!/usr/bin/env bash
# Builds and runs every gtest, rostest and Python unit test of the package in the catkin workspace,
# then prints the closing line "N passed, N failed, N skipped" counted from the JUnit results. Exits
# non-zero on any failure. Each run gets its own ROS_HOME and master URI, so two runs never share them.
set -uo pipefail
# shellcheck source=scripts/ros_env.sh
source "$(dirname "$0")/ros_env.sh"
tsa_require_workspace run_tests

run_home=$(mktemp -d "$build_dir/ros_home.XXXXXX")
trap 'rm -rf "$run_home"' EXIT
tsa_private_ros "$run_home"
tsa_source_workspace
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
