#!/usr/bin/env bash
# Builds the ROS-free core and its unit tests with AddressSanitizer + UndefinedBehaviorSanitizer
# (plain CMake, cmake/standalone) and runs them with ctest. Any sanitizer report fails the run.
set -euo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
root=$(cd "$(dirname "$0")/.." && pwd)
build_dir=${TSA_BUILD_DIR:-$root/.build}/asan
# Without the dynamics' run-time dispatch: its copies are the same source (cpu_dispatch_test in `make test`
# checks they give the same bits), and their probes would triple the sanitized build's dynamics.
cmake -S "$root/cmake/standalone" -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTSA_SANITIZE=ON \
  -Dterrain_speed_arbiter_CORE_DISPATCH=OFF >/dev/null
cmake --build "$build_dir" -j"$(nproc)"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir "$build_dir" --output-on-failure -j"$(nproc)"
