#!/usr/bin/env bash
# Side-by-side speed of two or more dynamics_bench binaries (doc/performance.md, How to measure): runs
# BM_Simulate100mFRoadAt5mps of each in turn, ROUNDS times, pinned to one core, and prints per binary the
# median, least and greatest microseconds per step over the rounds. A binary's speed on this kind of
# machine also depends on where its pages land in physical memory, so before every run the page cache is
# dropped (as root; otherwise a warning, and the figures carry that spread) and each run loads the binary
# afresh.
# Usage: scripts/compare_dynamics_speed.sh [--core C] [--rounds N] BINARY...
#   e.g. scripts/compare_dynamics_speed.sh .build/ws/devel/lib/terrain_speed_arbiter/dynamics_bench \
#          /tmp/tsa_native/ws/devel/lib/terrain_speed_arbiter/dynamics_bench
set -uo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
core=0
rounds=9
usage="usage: $0 [--core C] [--rounds N] BINARY..."
while [ $# -gt 0 ]; do
  case "$1" in
    --core) core=$2; shift 2 ;;
    --rounds) rounds=$2; shift 2 ;;
    --help|-h) echo "$usage"; exit 0 ;;
    -*) echo "$usage" >&2; exit 2 ;;
    *) break ;;
  esac
done
[ $# -ge 1 ] || { echo "$usage" >&2; exit 2; }
case "$core" in ''|*[!0-9]*) echo "--core must be a CPU number, got '$core'" >&2; exit 2 ;; esac
case "$rounds" in ''|*[!0-9]*|0) echo "--rounds must be a positive whole number, got '$rounds'" >&2; exit 2 ;; esac
for binary in "$@"; do
  [ -x "$binary" ] || { echo "compare_dynamics_speed: $binary is not an executable" >&2; exit 1; }
done
drop_cache=true
if ! { [ -w /proc/sys/vm/drop_caches ] && sync && echo 3 > /proc/sys/vm/drop_caches; } 2>/dev/null; then
  drop_cache=false
  echo "compare_dynamics_speed: cannot drop the page cache (not root?): each binary keeps its pages" >&2
fi
results=$(mktemp)
trap 'rm -f "$results"' EXIT
for _ in $(seq "$rounds"); do
  index=0
  for binary in "$@"; do
    if $drop_cache; then sync; echo 3 > /proc/sys/vm/drop_caches; fi
    us=$(taskset -c "$core" "$binary" --benchmark_filter=BM_Simulate100mFRoadAt5mps --benchmark_repetitions=3 \
         --benchmark_report_aggregates_only=true 2>/dev/null | sed -n 's/.*_median .*us_per_step=\([0-9.]*\).*/\1/p')
    [ -n "$us" ] || { echo "compare_dynamics_speed: $binary gave no us_per_step" >&2; exit 1; }
    echo "$index $us" >> "$results"
    index=$((index + 1))
  done
done
echo "us per step over $rounds rounds, core $core (median of 3 repetitions each round):"
index=0
for binary in "$@"; do
  awk -v i="$index" '$1 == i {print $2}' "$results" | sort -g |
    awk -v name="$binary" '{v[NR] = $1} END {printf "  median %.3f  least %.3f  greatest %.3f  %s\n", v[int((NR + 1) / 2)], v[1], v[NR], name}'
  index=$((index + 1))
done
