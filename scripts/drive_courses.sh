#!/usr/bin/env bash
# Drives courses in closed loop with every operation mode (`tsa drive-course --json --trace`) and tabulates
# the runs: for each course x mode, DIR/COURSE_MODE_SENSOR.json (the run and its oracle), .csv (the trace)
# and .err (tsa's stderr), then DIR/table.md (scripts/course_table.py), printed at the end.
#
# usage: bash scripts/drive_courses.sh [--courses A,B] [--modes a,b] [--sensor ideal|lidar] [--tsa PATH]
#            [--out-dir DIR] [--jobs N] [-- EXTRA TSA OPTIONS...]
#   --courses  course files, or names of config/courses/NAME.yaml (default every config/courses/*.yaml)
#   --modes    mode names (default every mode of config/modes.yaml, or of --modes FILE given after --)
#   --sensor   the preview's source (default ideal)
#   --tsa      the tool (default the workspace's $TSA_BUILD_DIR/ws/devel/lib/terrain_speed_arbiter/tsa)
#   --out-dir  where the results go (default $TSA_BUILD_DIR/courses, TSA_BUILD_DIR defaulting to .build)
#   --jobs     runs at once (default 1); each run is one process on one core
#   after --   passed to every tsa drive-course (e.g. --no-oracle, --vehicle FILE)
# Exit 0 when every run is ok, 1 when any failed (its row in the table says why), 2 on a usage error.
set -euo pipefail
export PATH=/usr/bin:$PATH
# shellcheck source=scripts/ros_env.sh
source "$(dirname "$0")/ros_env.sh"

usage() { sed -n '6,15s/^# \{0,1\}//p' "$0" >&2; exit 2; }
# need OPTION VALUE: a usage error when the option has no value.
need() { [ -n "${2-}" ] || { echo "drive_courses: $1 needs a value" >&2; exit 2; }; }

courses_arg="" modes_arg="" sensor=ideal tsa="$ws/devel/lib/terrain_speed_arbiter/tsa" out_dir="$build_dir/courses" jobs=1
extra=()
while [ $# -gt 0 ]; do
  case $1 in
    --courses) need "$1" "${2-}"; courses_arg=$2; shift 2 ;;
    --modes) need "$1" "${2-}"; modes_arg=$2; shift 2 ;;
    --sensor) need "$1" "${2-}"; sensor=$2; shift 2 ;;
    --tsa) need "$1" "${2-}"; tsa=$2; shift 2 ;;
    --out-dir) need "$1" "${2-}"; out_dir=$2; shift 2 ;;
    --jobs) need "$1" "${2-}"; jobs=$2; shift 2 ;;
    --) shift; extra=("$@"); break ;;
    -h|--help) usage ;;
    *) echo "drive_courses: unknown option $1" >&2; usage ;;
  esac
done
[[ $jobs =~ ^[1-9][0-9]*$ ]] || { echo "drive_courses: --jobs: expected an integer >= 1, got '$jobs'" >&2; exit 2; }
[ -x "$tsa" ] || { echo "drive_courses: no tsa at $tsa (run scripts/build.sh, or give --tsa PATH)" >&2; exit 2; }

courses=()
if [ -n "$courses_arg" ]; then
  IFS=, read -r -a names <<<"$courses_arg"
  for name in "${names[@]}"; do
    if [ -f "$name" ]; then courses+=("$name")
    elif [ -f "$root/config/courses/$name.yaml" ]; then courses+=("$root/config/courses/$name.yaml")
    else echo "drive_courses: --courses: no course file '$name' (nor config/courses/$name.yaml)" >&2; exit 2
    fi
  done
else
  courses=("$root"/config/courses/*.yaml)
fi

modes=()
if [ -n "$modes_arg" ]; then
  IFS=, read -r -a modes <<<"$modes_arg"
else
  # The modes file tsa reads: --modes FILE among the extra options, else config/modes.yaml.
  modes_file=$root/config/modes.yaml
  for ((i = 0; i + 1 < ${#extra[@]}; ++i)); do
    [ "${extra[i]}" != --modes ] || modes_file=${extra[i + 1]}
  done
  mapfile -t modes < <(/usr/bin/python3 -c '
import sys, yaml
with open(sys.argv[1]) as handle:
    for mode in yaml.safe_load(handle)["modes"]:
        print(mode["name"])' "$modes_file")
  [ ${#modes[@]} -gt 0 ] || { echo "drive_courses: no modes in $modes_file" >&2; exit 2; }
fi
mkdir -p "$out_dir"

# run_one COURSE_FILE MODE: one run; its JSON, trace and stderr under $out_dir. Never fails (the table
# reports a failed run).
run_one() {
  local base started status=0
  base=$out_dir/$(basename "$1" .yaml)_$2_$sensor
  rm -f "$base.json" "$base.csv" "$base.err"
  started=$SECONDS
  "$tsa" drive-course --course "$1" --mode "$2" --sensor "$sensor" --json --trace "$base.csv" ${extra[@]+"${extra[@]}"} \
    >"$base.json.partial" 2>"$base.err" || status=$?
  mv "$base.json.partial" "$base.json"
  echo "drive_courses: $(basename "$base") exit $status after $((SECONDS - started)) s" >&2
}

# Every course x mode, at most $jobs at once.
table_args=()
running=0
for course in "${courses[@]}"; do
  for mode in "${modes[@]}"; do
    table_args+=(--run "$(basename "$course" .yaml)" "$mode" "$out_dir/$(basename "$course" .yaml)_${mode}_$sensor.json")
    run_one "$course" "$mode" &
    running=$((running + 1))
    if [ "$running" -ge "$jobs" ]; then
      wait -n || true
      running=$((running - 1))
    fi
  done
done
wait

/usr/bin/python3 "$root/scripts/course_table.py" --out "$out_dir/table.md" "${table_args[@]}"
# Every run ok: each JSON says so.
for ((i = 3; i < ${#table_args[@]}; i += 4)); do
  /usr/bin/python3 -c 'import json, sys; sys.exit(json.load(open(sys.argv[1])).get("status") != "ok")' "${table_args[i]}" \
    2>/dev/null || exit 1
done
