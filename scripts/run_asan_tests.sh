#!/usr/bin/env bash
# Builds the ROS-free core and its unit tests with AddressSanitizer + UndefinedBehaviorSanitizer
# (plain CMake, cmake/standalone) and runs them with ctest. Any sanitizer report fails the run.
set -euo pipefail
# shellcheck source=scripts/ros_env.sh
source "$(dirname "$0")/ros_env.sh"
asan_dir=$build_dir/asan
# Without the dynamics' run-time dispatch: its copies are the same source (cpu_dispatch_test in `make test`
# checks they give the same bits), and their probes would triple the sanitized build's dynamics.
cmake -S "$root/cmake/standalone" -B "$asan_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTSA_SANITIZE=ON \
  -Dterrain_speed_arbiter_CORE_DISPATCH=OFF >/dev/null
cmake --build "$asan_dir" -j"$(nproc)"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir "$asan_dir" --output-on-failure -j"$(nproc)"
