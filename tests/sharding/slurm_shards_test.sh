#!/usr/bin/env bash
# Starts a private single-node Slurm cluster (munged, slurmctld and slurmd as root, state, spool, logs,
# sockets and slurm.conf in a temp folder, free non-default ports), submits the repo's own job-array
# script (scripts/slurm/uwbsim-shards.sbatch) as a 3-task array running `uwbsim COMMAND ARGS...`,
# waits for it, merges the 3 shards with `uwbsim merge` and checks the merge is byte-identical to an
# unsharded run. Stops the daemons it started, by PID, on every exit. Time-bounded: the cluster must be
# up within 60 s and the array done within 180 s, else the test fails and prints the daemon logs.
# Without Slurm/munge or root it skips (exit 77); under CI=true that is a failure with the reason.
# Usage: slurm_shards_test.sh UWBSIM SBATCH_SCRIPT COMMAND [ARGS...]   (ARGS without --out and --shard;
# the tasks run in the temp folder, so file arguments must be absolute paths)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
source "$here/shard_checks.sh"
(($# >= 3)) || fail "usage: slurm_shards_test.sh UWBSIM SBATCH_SCRIPT COMMAND [ARGS...]"
bin="$1"
script="$2"
shift 2
[[ -x "$bin" ]] || fail "uwbsim binary $bin is not executable"
bin="$(realpath "$bin")"  # the Slurm tasks run in another folder
[[ -r "$script" ]] || fail "sbatch script $script is not readable"
for tool in munged munge unmunge slurmctld slurmd sbatch sinfo scontrol python3; do
  command -v "$tool" >/dev/null ||
    cannot_run "$tool is not installed (scripts/setup.sh installs slurm-wlm and munge): Slurm sharding NOT checked"
done
[[ $(id -u) == 0 ]] || cannot_run "slurmd must run as root here (uid $(id -u)): Slurm sharding NOT checked"

shards=3
work="$(mktemp -d "${TMPDIR:-/tmp}/uwbsim-slurm.XXXXXX")"
chmod 755 "$work"
pids=()
names=()
print_logs() {
  local f
  for f in "$work"/log/*; do
    [[ -s "$f" ]] || continue
    echo "----- $f (last 40 lines) -----" >&2
    tail -n 40 "$f" >&2
  done
}
cleanup() {
  local status=$? pid
  if ((status != 0 && status != 77)); then print_logs; fi
  # Only the daemons this script started, newest first, by PID; then wait so none outlives the test.
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do
    pid="${pids[i]}"
    kill "$pid" 2>/dev/null || true
  done
  for pid in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
    wait "$pid" 2>/dev/null || true
  done
  if [[ -z "${UWB_KEEP_SLURM_DIR:-}" ]]; then rm -rf "$work"; else echo "kept $work" >&2; fi
  exit "$status"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# start NAME COMMAND...: runs a daemon in the foreground of a background job, output to log/NAME.out.
start() {
  local name="$1"
  shift
  "$@" >"$work/log/$name.out" 2>&1 &
  pids+=($!)
  names+=("$name")
}
# wait_for SECONDS WHAT COMMAND...: polls COMMAND every 0.2 s until it succeeds; fails at once when a
# daemon started here has exited, and after SECONDS.
wait_for() {
  local seconds="$1" what="$2" deadline i
  shift 2
  deadline=$(($(date +%s) + seconds))
  until "$@" >/dev/null 2>&1; do
    for i in "${!pids[@]}"; do
      kill -0 "${pids[i]}" 2>/dev/null || fail "$what: ${names[i]} (pid ${pids[i]}) exited (log/${names[i]}.out below)"
    done
    (($(date +%s) < deadline)) || fail "$what: not within $seconds s"
    sleep 0.2
  done
}

# --- munge: our own key, socket, pid and seed files; the system's munged (if any) is left alone.
mkdir -p "$work/munge-key" "$work/munge" "$work/log" "$work/state" "$work/spool"
chmod 700 "$work/munge-key"
dd if=/dev/urandom of="$work/munge-key/munge.key" bs=1024 count=1 status=none
chmod 600 "$work/munge-key/munge.key"
socket="$work/munge/munge.socket"
start munged munged --foreground --force --socket="$socket" --key-file="$work/munge-key/munge.key" \
  --log-file="$work/log/munged.log" --pid-file="$work/munge/munged.pid" --seed-file="$work/munge/munged.seed"
munge_round_trip() { munge -n -S "$socket" | unmunge -S "$socket"; }
wait_for 20 "munged answering on $socket" munge_round_trip

# --- slurm.conf: this host as the only node, with its real short hostname and CPU count.
host="$(hostname -s)"
cpus="$(nproc)"
read -r ctld_port slurmd_port < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("", 0))
print(*[x.getsockname()[1] for x in s])')
conf="$work/slurm.conf"
cat >"$conf" <<CONF
ClusterName=uwbsimtest
SlurmctldHost=$host
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
MailProg=/bin/true
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ReturnToService=2
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
NodeName=$host CPUs=$cpus RealMemory=256 State=UNKNOWN
PartitionName=uwbsimtest Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$conf"
start slurmctld slurmctld -D -f "$conf"
start slurmd slurmd -D -f "$conf"
node_idle() { [[ "$(sinfo -h -n "$host" -o %T 2>/dev/null)" == idle ]]; }
wait_for 60 "Slurm node $host idle (slurmctld port $ctld_port, slurmd port $slurmd_port)" node_idle
echo "ok: Slurm cluster up: node $host, $cpus CPUs, slurmctld :$ctld_port, slurmd :$slurmd_port"

# --- the unsharded reference, run directly.
"$bin" "$@" --out "$work/whole" || fail "the unsharded run exited $?"

# --- the job array: the repo's script, shards 1..3, each writing $work/parts/part-K.
status=0
UWBSIM="$bin" timeout 180 sbatch --wait --quiet --array="1-$shards" --time=10 --chdir="$work" \
  --output="$work/log/task-%a.out" "$script" "$work/parts" "$@" || status=$?
((status == 0)) || fail "sbatch --wait of the $shards-task array exited $status (124 = not done within 180 s; else the highest task exit code)"
for k in $(seq "$shards"); do
  grep -q "shard $k/$shards on $host" "$work/log/task-$k.out" ||
    fail "array task $k did not run shard $k/$shards on $host: $(cat "$work/log/task-$k.out" 2>&1)"
done
echo "ok: $shards array tasks ran shards 1..$shards/$shards on $host"
parts=()
for k in $(seq "$shards"); do parts+=("$work/parts/part-$k"); done
check_parts_are_partial "$work/whole" "${parts[@]}"
"$bin" merge "${parts[@]}" --out "$work/merged" || fail "merge exited $?"
check_same_files "$work/whole" "$work/merged"
check_merge_refuses_missing_shard "$bin" "$work/incomplete" "$work/parts/part-1" "$work/parts/part-2"
echo "PASS: $* sharded $shards ways as a Slurm job array"
