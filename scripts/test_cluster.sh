#!/usr/bin/env bash
# make test-cluster: the sharded database build on a real scheduler, end to end. Starts a private
# single-node Slurm (scripts/private_slurm.sh, under the build directory; stopped on every exit), builds a
# small recipe as a job array through scripts/slurm_build_db.sh and with the README's GNU parallel lines,
# and checks each merged database against a single-process build of the same recipe, byte for byte. Then
# the faults: a shard task killed mid-run makes the merge name the missing
# shard, and a rerun of only that shard completes the build; db-merge refuses a shard of another recipe
# and of another vehicle with the reason; slurm_build_db.sh refuses bad shard counts, an unwritable out
# dir and a missing sbatch. Ends with "test-cluster: N passed, N failed, N skipped"; exit 1 when any
# failed. CLUSTER_TIMEOUT_S (default 300) bounds the wait for each job.
set -uo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
repo="$(cd "$(dirname "$0")/.." && pwd)"
build_dir="${TSA_BUILD_DIR:-$repo/.build}"
tsa_dir="$build_dir/ws/devel/lib/terrain_speed_arbiter"
work="$build_dir/test_cluster"
timeout_s="${CLUSTER_TIMEOUT_S:-300}"
passed=0 failed=0 skipped=0

check() {  # check NAME COMMAND...: runs the command, counts and prints the outcome
  local name="$1"
  shift
  if "$@"; then
    passed=$((passed + 1))
    echo "PASS  $name"
  else
    failed=$((failed + 1))
    echo "FAIL  $name"
  fi
}

# refused EXPECTED-TEXT COMMAND...: the command exits non-zero and says EXPECTED-TEXT on stderr.
refused() {
  local expected="$1" output
  shift
  if output="$("$@" 2>&1 >/dev/null)"; then
    echo "      exited 0; expected a refusal saying: $expected"
    return 1
  fi
  grep -qF -- "$expected" <<<"$output" && return 0
  echo "      said: $output"
  echo "      expected: $expected"
  return 1
}

same_file() {
  cmp -s "$1" "$2" && return 0
  echo "      $1 differs from $2: $(cmp "$1" "$2" 2>&1 | head -1)"
  return 1
}

[ -x "$tsa_dir/tsa" ] || { echo "test-cluster: $tsa_dir/tsa missing: run make build first" >&2; exit 1; }
parallel --version 2>/dev/null | grep -q "GNU parallel" || { echo "test-cluster: GNU parallel missing" >&2; exit 1; }
bash "$repo/scripts/private_slurm.sh" stop "$work/slurm"  # a cluster an interrupted run left
rm -rf "$work"
mkdir -p "$work"
export PATH="$tsa_dir:$PATH"  # tsa, as the README's lines call it
export SOURCE_DATE_EPOCH=1766448000  # one build date for every build, so files compare byte for byte
vehicle="$repo/config/vehicle_666.yaml"
# 12 levels x 3 speeds x 10 roads: about 3 s of CPU per shard of 4, long enough to be killed mid-run
# shellcheck disable=SC2054  # 2,5,8 is one argument
recipe=(--vehicle "$vehicle" --classes CD --speeds 2,5,8 --roads 10)
shards=4

start=$(date +%s)
tsa build-db "${recipe[@]}" --jobs 2 --out "$work/single.yaml" | grep -v "not monotone" | sed 's/^/      /'
echo "      single-process build: $(($(date +%s) - start)) s"

# --- The script's refusals (nothing submitted) ---
check "slurm_build_db refuses 0 shards" refused "expected at least 1 shard" \
  bash "$repo/scripts/slurm_build_db.sh" --shards 0 --out-dir "$work/x" -- "${recipe[@]}"
check "slurm_build_db refuses a shard count that is not a number" refused "expected a whole number >= 1, got '-3'" \
  bash "$repo/scripts/slurm_build_db.sh" --shards -3 --out-dir "$work/x" -- "${recipe[@]}"
check "slurm_build_db refuses more shards than levels" refused "the recipe has 12 roughness levels" \
  bash "$repo/scripts/slurm_build_db.sh" --shards 13 --out-dir "$work/x" -- "${recipe[@]}"
touch "$work/a_file"
check "slurm_build_db refuses an out dir it cannot create" refused "cannot create it" \
  bash "$repo/scripts/slurm_build_db.sh" --shards 2 --out-dir "$work/a_file/out" -- "${recipe[@]}"
# Conditions root cannot make with permissions, made in a private mount namespace: a read-only out dir,
# and a PATH without sbatch (/usr/bin seen through a copy of its links without it).
# shellcheck disable=SC2016  # the namespace's own shell expands them
read_only_dir() {
  mkdir -p "$work/read_only/logs"
  unshare -m bash -c 'mount --bind "$1" "$1" && mount -o remount,bind,ro "$1" && shift && exec bash "$@"' _ "$work/read_only" "$@"
}
# shellcheck disable=SC2016
no_sbatch() {
  unshare -m bash -c '
    mkdir -p "$1/usr_bin" && mount --bind /usr/bin "$1/usr_bin" && mount -t tmpfs tmpfs /usr/bin &&
    for f in "$1"/usr_bin/*; do [ "${f##*/}" = sbatch ] || "$1/usr_bin/ln" -s "$f" /usr/bin/; done &&
    shift && exec bash "$@"' _ "$work" "$@"
}
check "slurm_build_db refuses a recipe tsa refuses" refused "tsa build-db refuses the recipe" \
  bash "$repo/scripts/slurm_build_db.sh" --shards 2 --out-dir "$work/x" -- --vehicle "$work/no_such_vehicle.yaml"
if unshare -m true 2>/dev/null; then
  check "slurm_build_db refuses an out dir it cannot write" refused "cannot write there" \
    read_only_dir "$repo/scripts/slurm_build_db.sh" --shards 2 --out-dir "$work/read_only" -- "${recipe[@]}"
  check "slurm_build_db refuses to run without sbatch" refused "sbatch not found on PATH" \
    no_sbatch "$repo/scripts/slurm_build_db.sh" --shards 2 --out-dir "$work/x" -- "${recipe[@]}"
else
  skipped=$((skipped + 2))
  echo "SKIP  the read-only out dir and the missing sbatch: no private mount namespace here (unshare -m needs root)"
fi

# --- A private Slurm ---
cluster="$work/slurm"
daemon_pids=()
# On every exit (a failed check, an error, Ctrl-C): stop the cluster, then make sure its daemons are gone.
stop_cluster() {
  local pid left=""
  bash "$repo/scripts/private_slurm.sh" stop "$cluster"
  for pid in "${daemon_pids[@]}"; do kill -0 "$pid" 2>/dev/null && left+=" $pid"; done
  if [ -n "$left" ]; then
    echo "FAIL  the private Slurm's daemons are still running after stop:$left" >&2
    exit 1
  fi
}
trap stop_cluster EXIT
trap 'exit 130' INT TERM
if ! slurm_env="$(bash "$repo/scripts/private_slurm.sh" start "$cluster")"; then
  check "private Slurm starts" false
  echo "test-cluster: $passed passed, $failed failed, $skipped skipped"
  exit 1
fi
eval "$slurm_env"
check "private Slurm starts" true
for name in munged slurmctld slurmd; do daemon_pids+=("$(cat "$cluster/run/$name.pid")"); done

job_state() { scontrol show job "$1" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | sort -u | tr '\n' ' '; }
# wait_for JOB: until the job (every task of an array) has left the queue's running states, or the timeout.
wait_for() {
  local deadline=$(($(date +%s) + timeout_s)) state
  while [ "$(date +%s)" -lt "$deadline" ]; do
    state="$(job_state "$1")"
    if [ -n "$state" ] && ! grep -qE "PENDING|RUNNING|CONFIGURING|COMPLETING|SUSPENDED" <<<"$state"; then return 0; fi
    sleep 1
  done
  echo "      job $1 still ${state:-unknown} after $timeout_s s"
  return 1
}
submit() {  # submit OUT-DIR [options]: runs slurm_build_db.sh; sets array_job and merge_job
  local output
  output="$(bash "$repo/scripts/slurm_build_db.sh" --shards "$shards" --out-dir "$1" "${@:2}" -- "${recipe[@]}")" || return 1
  echo "$output" | sed 's/^/      /'
  array_job="$(sed -n 's/^array_job_id=//p' <<<"$output")"
  merge_job="$(sed -n 's/^merge_job_id=//p' <<<"$output")"
}

# --- Slurm: the whole build as a job array and a dependent merge ---
start=$(date +%s)
if submit "$work/slurm_build" --cpus-per-task 1 && wait_for "$merge_job"; then
  echo "      job array and merge: $(($(date +%s) - start)) s"
  check "Slurm: every array task completed" test "$(job_state "$array_job")" = "COMPLETED "
  check "Slurm: the merge completed" test "$(job_state "$merge_job")" = "COMPLETED "
  check "Slurm: the merged database equals the single-process build byte for byte" \
    same_file "$work/slurm_build/db.yaml" "$work/single.yaml"
else
  check "Slurm: the job array and its merge ran" false
fi

# --- Slurm: one task is killed mid-run, the merge names its shard, a rerun of that shard completes the build ---
# kill_when_running I: SIGKILL the build of shard I (the task's tsa process) as soon as it runs.
kill_when_running() {
  local deadline=$(($(date +%s) + timeout_s)) pid
  while [ "$(date +%s)" -lt "$deadline" ]; do
    pid="$(pgrep -f -- "--shard $1/$shards --out $work/slurm_fault/" | head -1)"
    if [ -n "$pid" ] && kill -KILL "$pid" 2>/dev/null; then return 0; fi
    sleep 0.05
  done
  echo "      shard $1's build was not seen running within $timeout_s s"
  return 1
}
if submit "$work/slurm_fault"; then
  check "Slurm fault: shard 2's build is killed while it runs" kill_when_running 2
  wait_for "$merge_job"
  check "Slurm fault: the killed task is FAILED" grep -q "JobState=FAILED" <<<"$(scontrol show job "${array_job}_2" 2>/dev/null)"
  check "Slurm fault: the killed task left no shard file" test ! -e "$work/slurm_fault/shard_2_of_$shards.yaml"
  check "Slurm fault: the merge fails" test "$(job_state "$merge_job")" = "FAILED "
  check "Slurm fault: the merge names the missing shard" grep -qF "missing slice(s) 2/$shards (S(Omega0)" \
    "$work/slurm_fault/logs/merge-job$merge_job.log"
  check "Slurm fault: no merged database is left" test ! -e "$work/slurm_fault/db.yaml"
  if submit "$work/slurm_fault" --only 2 && wait_for "$merge_job"; then
    check "Slurm fault: the rerun of shard 2 alone completes the build" \
      same_file "$work/slurm_fault/db.yaml" "$work/single.yaml"
  else
    check "Slurm fault: the rerun of shard 2 ran" false
  fi
else
  check "Slurm fault: the job array and its merge were submitted" false
fi

# --- GNU parallel: the README's lines, run as written ---
mkdir -p "$work/parallel"
readme_lines="$(grep -E '^    (parallel -j|tsa db-merge --out db.yaml shard_)' "$repo/README.md" | sed 's/^    //')"
check "README gives the GNU parallel lines" test "$(wc -l <<<"$readme_lines")" -eq 2
# shellcheck disable=SC2034  # RECIPE is the README lines' input
(cd "$work/parallel" && RECIPE="${recipe[*]}" && eval "$readme_lines") >"$work/parallel/run.log" 2>&1
check "GNU parallel: the README's lines give the single-process build byte for byte" \
  same_file "$work/parallel/db.yaml" "$work/single.yaml"

# --- db-merge refuses shards of another recipe or vehicle ---
shard_dir="$work/parallel"
tsa build-db "${recipe[@]}" --seed 7 --jobs 2 --shard 1/8 --out "$work/other_seed.yaml" >/dev/null
check "db-merge refuses a shard of another recipe, saying why" refused "another recipe (base seed 7 against 20090101)" \
  tsa db-merge --out "$work/m.yaml" "$shard_dir"/shard_0_of_8.yaml "$work/other_seed.yaml" "$shard_dir"/shard_[2-7]_of_8.yaml
sed 's/^  mass: 1200.0 /  mass: 1500.0 /' "$vehicle" >"$work/other_vehicle.yaml"  # the same vehicle with 300 kg payload
differs() { ! cmp -s "$1" "$2"; }
check "the payload variant differs from the reference vehicle" differs "$vehicle" "$work/other_vehicle.yaml"
tsa build-db --vehicle "$work/other_vehicle.yaml" "${recipe[@]:2}" --jobs 2 --shard 1/8 --out "$work/other_vehicle_shard.yaml" >/dev/null
check "db-merge refuses a shard of another vehicle, saying why" refused "another vehicle" \
  tsa db-merge --out "$work/m.yaml" "$shard_dir"/shard_0_of_8.yaml "$work/other_vehicle_shard.yaml" "$shard_dir"/shard_[2-7]_of_8.yaml
check "db-merge refused without writing" test ! -e "$work/m.yaml"

echo "test-cluster: $passed passed, $failed failed, $skipped skipped"
[ "$failed" -eq 0 ]
