#!/usr/bin/env bash
# Builds an acceleration database on a Slurm cluster: one array task per shard (tsa build-db --shard i/N),
# then a merge job (tsa db-merge) that runs once every task has ended, whatever their outcome, so that a
# failed task is named by the merge instead of leaving it pending.
#
#   scripts/slurm_build_db.sh --shards N --out-dir DIR [--cpus-per-task C] [--only I,J,...] [--tsa PATH]
#                             [--sbatch-option OPT]... -- BUILD-DB-OPTIONS
#
#   --shards N          array tasks; each builds whole roughness levels, so 1 <= N <= the recipe's levels
#   --out-dir DIR       shared by every node: DIR/shard_I_of_N.yaml, DIR/db.yaml (the merged database,
#                       written only when the merge succeeds), DIR/logs/ (shard_I_of_N-jobJ.log per task,
#                       merge-jobJ.log)
#   --cpus-per-task C   threads of each task (tsa build-db --jobs C), default 1
#   --only I,J,...      submit only these shards (a rerun of failed ones), then the merge again
#   --tsa PATH          the tsa executable every node runs (default: tsa on PATH, else beside this script,
#                       else this checkout's build)
#   --sbatch-option OPT passed to both sbatch calls (repeat it: --partition=..., --time=..., --account=...)
#   BUILD-DB-OPTIONS    the recipe: --vehicle FILE and any grid options of tsa build-db (not --jobs, --shard,
#                       --out); paths must be valid on every node
#
# Prints the two job ids (array_job_id=..., merge_job_id=...). Refuses, with exit 2 and nothing submitted:
# a shard count below 1 or above the recipe's levels, an out dir it cannot write, a missing sbatch, a
# recipe tsa build-db refuses.
set -euo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH

fail() {
  echo "slurm_build_db: $*" >&2
  exit 2
}

shards="" out_dir="" cpus=1 only="" tsa="" sbatch_options=() recipe=()
while [ $# -gt 0 ]; do
  case "$1" in
    --shards) shards="${2-}"; shift 2 || fail "--shards needs a value" ;;
    --out-dir) out_dir="${2-}"; shift 2 || fail "--out-dir needs a value" ;;
    --cpus-per-task) cpus="${2-}"; shift 2 || fail "--cpus-per-task needs a value" ;;
    --only) only="${2-}"; shift 2 || fail "--only needs a value" ;;
    --tsa) tsa="${2-}"; shift 2 || fail "--tsa needs a value" ;;
    --sbatch-option) sbatch_options+=("${2-}"); shift 2 || fail "--sbatch-option needs a value" ;;
    --) shift; recipe=("$@"); break ;;
    -h|--help) sed -n '2,22p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) fail "unknown option '$1' (the recipe's build-db options go after --)" ;;
  esac
done

[ ${#recipe[@]} -gt 0 ] || fail "no recipe: give the build-db options after --, e.g. -- --vehicle vehicle.yaml"
for word in "${recipe[@]}"; do
  case "$word" in
    --jobs|--shard|--out|--plan) fail "'$word' is set by this script; give the recipe only" ;;
  esac
done
[[ "$shards" =~ ^[0-9]+$ ]] || fail "--shards: expected a whole number >= 1, got '$shards'"
shards=$((10#$shards))
[ "$shards" -ge 1 ] || fail "--shards: expected at least 1 shard, got $shards"
[[ "$cpus" =~ ^[1-9][0-9]*$ ]] || fail "--cpus-per-task: expected a whole number >= 1, got '$cpus'"

command -v sbatch >/dev/null 2>&1 ||
  fail "sbatch not found on PATH: run this on a Slurm submit host (or load Slurm's environment first)"

if [ -z "$tsa" ]; then  # tsa on PATH, else beside this script (an install space), else this checkout's build
  here="$(cd "$(dirname "$0")" && pwd)"
  for candidate in "$(command -v tsa || true)" "$here/tsa" "${TSA_BUILD_DIR:-$here/../.build}/ws/devel/lib/terrain_speed_arbiter/tsa"; do
    if [ -n "$candidate" ] && [ -x "$candidate" ]; then tsa="$candidate" && break; fi
  done
fi
[ -n "$tsa" ] && [ -x "$tsa" ] || fail "tsa executable '$tsa' not found (build it, or give --tsa PATH)"
tsa="$(cd "$(dirname "$tsa")" && pwd)/$(basename "$tsa")"

# The recipe, checked by tsa itself before anything is submitted.
plan="$("$tsa" build-db "${recipe[@]}" --plan 2>&1)" || fail "tsa build-db refuses the recipe: $(head -1 <<<"$plan")"
levels="$(sed -n 's/.*"levels":\([0-9]*\).*/\1/p' <<<"$plan")"
cells="$(sed -n 's/.*"cells":\([0-9]*\).*/\1/p' <<<"$plan")"
[ -n "$levels" ] || fail "cannot read the recipe's plan: $plan"
if [ "$shards" -gt "$levels" ]; then
  fail "--shards $shards: the recipe has $levels roughness levels ($cells cells of level x speed); a shard builds" \
    "whole levels, so at most $levels shards"
fi

if [ -n "$only" ]; then
  [[ "$only" =~ ^[0-9]+(,[0-9]+)*$ ]] || fail "--only: expected shard numbers like 3 or 1,5, got '$only'"
  IFS=, read -r -a only_list <<<"$only"
  for i in "${only_list[@]}"; do
    [ "$((10#$i))" -lt "$shards" ] || fail "--only: shard $i is not one of 0..$((shards - 1))"
  done
  array="$only"
else
  array="0-$((shards - 1))"
fi

mkdir -p "$out_dir/logs" 2>/dev/null || fail "--out-dir '$out_dir': cannot create it (or its logs/)"
out_dir="$(cd "$out_dir" && pwd)"
probe="$out_dir/.write_probe_$$"
if ! (: >"$probe") 2>/dev/null; then fail "--out-dir '$out_dir': cannot write there"; fi
rm -f "$probe"
rm -f "$out_dir/db.yaml"  # a database from an earlier merge must not outlive a failed one

shard_simulated_s="$(sed -n 's/.*"shard_simulated_s":\([0-9.e+]*\).*/\1/p' <<<"$("$tsa" build-db "${recipe[@]}" --plan --shard "0/$shards")")"
quoted_recipe="$(printf ' %q' "${recipe[@]}")"
quoted_dir="$(printf '%q' "$out_dir")"
quoted_tsa="$(printf '%q' "$tsa")"

task="exec $quoted_tsa build-db$quoted_recipe --jobs $cpus --shard \${SLURM_ARRAY_TASK_ID}/$shards"
task+=" --out $quoted_dir/shard_\${SLURM_ARRAY_TASK_ID}_of_$shards.yaml"
array_job="$(sbatch --parsable --job-name=tsa-db-shard --array="$array" --cpus-per-task="$cpus" --chdir="$PWD" \
  --output="$out_dir/logs/shard_%a_of_$shards-job%A.log" "${sbatch_options[@]}" --wrap "$task")"
array_job="${array_job%%;*}"

# The merge names any shard file that is missing (db-merge reads N from the files it finds).
merge="set -- $quoted_dir/shard_*_of_$shards.yaml; [ -e \"\$1\" ] || { echo \"no shard file in $quoted_dir:"
merge+=" every task of job $array_job failed (see $quoted_dir/logs)\" >&2; exit 1; };"
merge+=" exec $quoted_tsa db-merge --out $quoted_dir/db.yaml \"\$@\""
merge_job="$(sbatch --parsable --job-name=tsa-db-merge --dependency="afterany:$array_job" --chdir="$PWD" \
  --output="$out_dir/logs/merge-job%j.log" "${sbatch_options[@]}" --wrap "$merge")"
merge_job="${merge_job%%;*}"

echo "slurm_build_db: shards $array of $shards as job $array_job (each about $shard_simulated_s s of vehicle time," \
  "$cpus CPU), merge as job $merge_job after them -> $out_dir/db.yaml (logs in $out_dir/logs)"
echo "array_job_id=$array_job"
echo "merge_job_id=$merge_job"
