#!/usr/bin/env bash
# Private single-node Slurm cluster (munged + slurmctld + slurmd) living entirely under DIR, for tests such as
# `make test-cluster` (job arrays, dependencies). Nothing in /etc is touched and /etc/munge, /etc/slurm are not used:
# munge key and socket, slurm.conf, state, spool, logs and pid files are all under DIR (SLURM_CONF=DIR/etc/slurm.conf).
# Ports are picked free at start, so two clusters in different DIRs can run at once.
# Usage:
#   scripts/private_slurm.sh start DIR   # start; waits until the node is idle; prints `export SLURM_CONF=...`
#   scripts/private_slurm.sh stop DIR    # stop daemons and leftover job steps; idempotent, exits 0
#   scripts/private_slurm.sh env DIR     # print the export line again
# Typical: eval "$(scripts/private_slurm.sh start /tmp/c1)"; sbatch ...; scripts/private_slurm.sh stop /tmp/c1
# If DIR is long, the unix sockets (munge socket, slurmd spool) go to a short mktemp dir under /tmp (recorded in
# DIR/run/sockdir, removed by stop), since socket paths are limited to 108 bytes.
set -euo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin${PATH:+:$PATH}

die() { echo "private_slurm: $*" >&2; exit 1; }
usage() { echo "usage: $0 start|stop|env DIR" >&2; exit 2; }
[ $# -eq 2 ] || usage
cmd=$1
case $cmd in start | stop | env) ;; *) usage ;; esac
[ "$cmd" != start ] || mkdir -p "$2" || die "cannot create $2"
[ -d "$2" ] || { [ "$cmd" = stop ] && exit 0; die "no directory $2 (not started?)"; }
dir=$(cd "$2" && pwd -P)
conf=$dir/etc/slurm.conf
node=$(hostname -s)

# Pid from DIR/run/NAME.pid if that process is alive and is NAME (guards against reused pids).
live_pid() {
  local f=$dir/run/$1.pid pid
  [ -s "$f" ] || return 1
  pid=$(tr -dc 0-9 <"$f")
  [ -n "$pid" ] && [ "$(cat "/proc/$pid/comm" 2>/dev/null)" = "$1" ] && echo "$pid"
}

# TERM the daemons NAME... (pids from DIR/run/NAME.pid), wait up to ~10 s, then KILL the survivors.
stop_daemons() {
  local name pid pids=() alive
  for name in "$@"; do
    pid=$(live_pid "$name") && pids+=("$pid")
  done
  [ ${#pids[@]} -gt 0 ] || return 0
  kill -TERM "${pids[@]}" 2>/dev/null || true
  for _ in $(seq 50); do
    alive=()
    for pid in "${pids[@]}"; do kill -0 "$pid" 2>/dev/null && alive+=("$pid"); done
    [ ${#alive[@]} -gt 0 ] || return 0
    sleep 0.2
  done
  kill -KILL "${alive[@]}" 2>/dev/null || true
}

# Pids of the given processes and all their descendants.
with_descendants() {
  local p kids
  for p in "$@"; do
    echo "$p"
    mapfile -t kids < <(pgrep -P "$p" || true)
    with_descendants "${kids[@]}"
  done
}

# slurmstepd processes of this cluster (they are not children of slurmd): they have its slurmd log file open.
cluster_stepds() {
  local p f
  for p in $(pgrep -x slurmstepd || true); do
    for f in /proc/"$p"/fd/*; do
      if [ "$(readlink "$f" 2>/dev/null)" = "$dir/log/slurmd.log" ]; then echo "$p"; break; fi
    done
  done
}

do_stop() {
  [ -d "$dir/run" ] || return 0
  local stepds steps
  # Job steps first: slurmstepd ignores TERM, so KILL it and the job processes below it at once.
  mapfile -t stepds < <(cluster_stepds)
  mapfile -t steps < <(with_descendants "${stepds[@]}")
  [ ${#steps[@]} -eq 0 ] || kill -KILL "${steps[@]}" 2>/dev/null || true
  stop_daemons slurmd slurmctld
  stop_daemons munged
  rm -f "$dir"/run/{slurmd,slurmctld,munged}.pid
  if [ -s "$dir/run/sockdir" ]; then
    case $(cat "$dir/run/sockdir") in /tmp/pslurm.*) rm -rf -- "$(cat "$dir/run/sockdir")" ;; esac
    rm -f "$dir/run/sockdir"
  fi
}

# A TCP port that is free now (the kernel picks it).
free_port() {
  /usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("", 0)); print(s.getsockname()[1])'
}

# fail_start MESSAGE [LOG...]: report, show the logs' tails (default: all), stop what was started, exit 1.
fail_start() {
  trap - ERR INT TERM
  echo "private_slurm: start failed: $1" >&2
  shift
  [ $# -gt 0 ] || set -- "$dir/munge/munged.log" "$dir/log/slurmctld.log" "$dir/log/slurmd.log"
  local f
  for f in "$@"; do
    [ -s "$f" ] && { echo "--- tail of $f:" >&2; tail -n 20 "$f" >&2; }
  done
  do_stop
  exit 1
}

# Wait up to 10 s for daemon NAME to have written its pid file (it forks into the background first).
wait_pid() {
  for _ in $(seq 50); do
    live_pid "$1" >/dev/null && return 0
    sleep 0.2
  done
  return 1
}

do_start() {
  [ -z "$(live_pid slurmctld || live_pid slurmd || live_pid munged || true)" ] ||
    die "a cluster is already running in $dir (run: $0 stop $dir)"
  do_stop   # leftovers of an earlier, crashed run
  mkdir -p "$dir"/{etc,state,spool,log,run}
  mkdir -p "$dir/munge"
  chmod 0711 "$dir/munge"   # munged wants x for all on the socket's directory
  # Unix socket paths must stay under 108 bytes (spool sockets are <spool>/<node>_<job>.<step>).
  local sockdir=$dir
  if [ $((${#dir} + ${#node})) -gt 60 ]; then
    sockdir=$(mktemp -d /tmp/pslurm.XXXXXX)
    echo "$sockdir" >"$dir/run/sockdir"
    mkdir "$sockdir/munge" "$sockdir/spool"
    chmod 0711 "$sockdir" "$sockdir/munge"
  fi
  local socket=$sockdir/munge/munge.socket
  trap 'fail_start "interrupted or unexpected error"' ERR INT TERM

  rm -f "$dir/munge/munge.key"
  dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
  chmod 0400 "$dir/munge/munge.key"
  munged --socket="$socket" --key-file="$dir/munge/munge.key" --pid-file="$dir/run/munged.pid" \
    --log-file="$dir/munge/munged.log" --seed-file="$dir/munge/munged.seed" </dev/null >>"$dir/munge/munged.log" 2>&1 ||
    fail_start "munged did not start" "$dir/munge/munged.log"
  wait_pid munged || fail_start "munged is not running" "$dir/munge/munged.log"
  munge -n --socket="$socket" | unmunge --socket="$socket" >/dev/null 2>&1 ||
    fail_start "munge self-test failed" "$dir/munge/munged.log"

  local ctld_port slurmd_port p
  ctld_port=$(free_port)
  slurmd_port=$(free_port)
  while [ "$slurmd_port" = "$ctld_port" ]; do slurmd_port=$(free_port); done
  for p in "$ctld_port" "$slurmd_port"; do
    [ -z "$(ss -Htln "sport = :$p")" ] || fail_start "port $p is in use"
  done

  cat >"$conf" <<EOF
# Private cluster written by scripts/private_slurm.sh; see the header of that script.
ClusterName=ps$(basename "$dir" | tr -dc 'a-z0-9' | head -c 20)
SlurmctldHost=$node(127.0.0.1)
SlurmUser=$(id -un)
SlurmdUser=$(id -un)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$sockdir/spool
SlurmctldPidFile=$dir/run/slurmctld.pid
SlurmdPidFile=$dir/run/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
PlugStackConfig=$dir/etc/plugstack.conf
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
# Schedule queued batch jobs right after a job ends (the default waits up to 3 s).
SchedulerParameters=batch_sched_delay=0
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MinJobAge=3600
MailProg=/bin/true
ReturnToService=2
NodeName=$node NodeAddr=127.0.0.1 CPUs=$(nproc) RealMemory=1000 State=UNKNOWN
PartitionName=main Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
  : >"$dir/etc/plugstack.conf"   # empty: do not pick up /etc/slurm/plugstack.conf
  export SLURM_CONF=$conf

  # -c: ignore job/node state left in DIR/state by an earlier run.
  slurmctld -c </dev/null >>"$dir/log/slurmctld.log" 2>&1 || fail_start "slurmctld did not start" "$dir/log/slurmctld.log"
  wait_pid slurmctld || fail_start "slurmctld is not running" "$dir/log/slurmctld.log"
  slurmd -N "$node" </dev/null >>"$dir/log/slurmd.log" 2>&1 || fail_start "slurmd did not start" "$dir/log/slurmd.log"
  wait_pid slurmd || fail_start "slurmd is not running" "$dir/log/slurmd.log"

  # Wait (60 s at most) until the node is idle; sinfo retries for long when slurmctld is down, hence its timeout.
  local deadline=$((SECONDS + 60)) state=
  while :; do
    for p in slurmctld slurmd; do
      live_pid $p >/dev/null || fail_start "$p exited" "$dir/log/$p.log"
    done
    state=$(timeout 5 sinfo -h -N -n "$node" -o %t 2>/dev/null || true)
    [ "$state" != idle ] || break
    [ $SECONDS -lt $deadline ] || fail_start "node $node is not idle after 60 s (state: '${state:-none}')"
    sleep 0.5
  done
  trap - ERR INT TERM
  echo "export SLURM_CONF=$conf"
}

case $cmd in
  start) do_start ;;
  stop) do_stop; exit 0 ;;
  env) [ -f "$conf" ] || die "no $conf (not started?)"; echo "export SLURM_CONF=$conf" ;;
esac
