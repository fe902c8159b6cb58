#!/usr/bin/env bash
# Runs every Google Benchmark executable of the package (bench/*_bench.cpp) with repetitions and
# prints the median of each (the machines are shared and noisy). Extra arguments go to every benchmark,
# e.g. --benchmark_filter=Lookup.
set -euo pipefail
# shellcheck source=scripts/ros_env.sh
source "$(dirname "$0")/ros_env.sh"
bin_dir=$ws/devel/lib/terrain_speed_arbiter
shopt -s nullglob
benches=("$bin_dir"/*_bench)
[ ${#benches[@]} -gt 0 ] || {
  echo "run_benchmarks: no benchmarks built in $bin_dir (they need Google Benchmark, libbenchmark-dev: make build installs it)" >&2
  exit 1
}
for bench in "${benches[@]}"; do
  echo "== $(basename "$bench")"
  "$bench" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
    --benchmark_display_aggregates_only=true "$@" | grep -v -e "_mean " -e "_stddev " -e "_cv "
done
