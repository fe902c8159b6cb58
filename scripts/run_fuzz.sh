#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ with clang (ASan + UBSan) and runs each for FUZZ_SECONDS
# (default 30). Needs `make build` first (generated message headers in the catkin workspace).
# Each target starts from the seeds make_seeds writes (the unit tests' inputs), the inputs committed
# under fuzz/corpus/<target>/ (earlier findings among them) and the corpus kept from earlier runs in
# .build/fuzz/corpus/<target>/. Any crash, leak, timeout (> 10 s), UB or allocation over 2 GB fails the
# run; the input is saved in .build/fuzz/findings/<target>/. One summary line per target.
# Usage: scripts/run_fuzz.sh [target...]   (FUZZ_SECONDS=600 for the long run)
set -uo pipefail
# shellcheck source=scripts/ros_env.sh
source "$(dirname "$0")/ros_env.sh"
fuzz_dir=$build_dir/fuzz
seconds=${FUZZ_SECONDS:-30}
msg_include=$ws/devel/include
if [ ! -f "$msg_include/grid_map_msgs/GridMap.h" ] && [ ! -f /usr/include/grid_map_msgs/GridMap.h ]; then
  echo "fuzz: no generated message headers in $msg_include: run 'make build' first" >&2
  exit 2
fi
cmake -S "$root/fuzz" -B "$fuzz_dir" -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
  -DTSA_MSG_INCLUDE_DIR="$msg_include" >/dev/null || exit 2
cmake --build "$fuzz_dir" -j"$(nproc)" || exit 2
seeds=$(mktemp -d "$fuzz_dir/seeds.XXXXXX")  # per run: two runs on different targets may overlap
trap 'rm -rf "$seeds"' EXIT
"$fuzz_dir/make_seeds" "$seeds" >/dev/null || exit 2

targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  for source in "$root"/fuzz/*_fuzz.cpp; do
    name=$(basename "$source" .cpp)
    targets+=("${name%_fuzz}")
  done
fi

export ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
failed=0
summary=()
for target in "${targets[@]}"; do
  corpus=$fuzz_dir/corpus/$target
  findings=$fuzz_dir/findings/$target
  log=$fuzz_dir/logs/$target.log
  mkdir -p "$corpus" "$findings" "$(dirname "$log")"
  inputs=("$corpus" "$seeds/$target")
  [ -d "$root/fuzz/corpus/$target" ] && inputs+=("$root/fuzz/corpus/$target")
  dict=()
  [ -f "$root/fuzz/dict/$target.dict" ] && dict=(-dict="$root/fuzz/dict/$target.dict")
  echo "fuzz: $target for ${seconds} s (log $log)"
  # The outer timeout only guards against a stuck run; libFuzzer stops itself at max_total_time.
  timeout --signal=KILL $((seconds + 300)) "$fuzz_dir/$target" "${inputs[@]}" "${dict[@]}" \
    -max_total_time="$seconds" -rss_limit_mb=2048 -malloc_limit_mb=2048 -timeout=10 -max_len=8192 \
    -print_final_stats=1 -artifact_prefix="$findings/" >"$log" 2>&1
  rc=$?
  runs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*$')
  last=$(grep -E '^#[0-9]+' "$log" | tail -1)
  cov=$(grep -o 'cov: [0-9]*' <<<"$last" | grep -o '[0-9]*$')
  ft=$(grep -o 'ft: [0-9]*' <<<"$last" | grep -o '[0-9]*$')
  corp=$(grep -o 'corp: [0-9]*/[0-9]*[a-zA-Z]*' <<<"$last" | sed 's/corp: //')
  verdict=ok
  if [ $rc -ne 0 ]; then
    verdict="FAILED (exit $rc): $(grep -m1 -E 'ERROR: |runtime error|property violated' "$log" | cut -c1-160); input in $findings"
    failed=$((failed + 1))
  fi
  summary+=("$(printf '%-20s runs %-9s cov %-5s ft %-6s corpus %-12s %s' "$target" "${runs:-?}" "${cov:-?}" "${ft:-?}" "${corp:-?}" "$verdict")")
done
echo "fuzz summary (${seconds} s per target):"
printf '  %s\n' "${summary[@]}"
echo "fuzz: ${#targets[@]} targets, $failed failed"
[ $failed -eq 0 ]
