#!/usr/bin/env bash
# The cluster test: a private single-node Slurm cluster on loopback runs examples/sweep's job array for
# real and checks what it gives.
#   1. `slurm-length-sweep.sh submit` (sbatch --array of 4 shards + the afterok merge job), then
#      `slurm-length-sweep.sh wait`: the merged sweep.csv must equal the unsharded sweep byte for byte.
#   2. The same array with one task given a system file that does not exist: that shard exits 3, the
#      merge job stays PENDING (DependencyNeverSatisfied); `wait` must report the task and cancel it.
# Every daemon started here (munged, slurmctld, slurmd) is stopped by its PID and the state folder is
# removed, also when a check fails (EXIT trap); a process left behind fails the test.
#   bash tests/slurm/run.sh          (needs: bash .ci/install-deps.sh main slurm; BUILD=dir, default build/)
# Grid: 6 lengths 0.30-0.80 m (0.50 m, the nominal, is on it), 1 s runs with the plant's exact_hold solver,
# 4 shards of 1 CPU: the cluster part takes seconds, so the stage is about apt, start-up and polling.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build=${BUILD:-$root/build}
example=$root/examples/sweep/slurm-length-sweep.sh
shards=4
vary=plant.L=0.3:0.8:6
stop_time=1
set_items=plant.solver=exact_hold

say() { echo "== slurm: $*"; }
fail() {
  echo "slurm test FAILED: $*" >&2
  exit 1
}

[[ $(id -u) == 0 ]] || fail "needs root (slurmd starts every job as its user)"
for tool in munged mungekey slurmctld slurmd sbatch squeue scancel scontrol sinfo ss; do
  command -v "$tool" >/dev/null || fail "$tool not found: bash .ci/install-deps.sh slurm"
done

# flm-cosim and the paper's systems: reuse the tree (brought up to date), else configure the release one.
if [[ ! -f $build/CMakeCache.txt ]]; then
  [[ $build == "$root/build" ]] || fail "BUILD=$build is not a configured build tree"
  say "configuring $build (cmake --preset release)"
  launcher=()
  if command -v ccache >/dev/null; then
    launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  fi
  (cd "$root" && cmake --preset release "${launcher[@]}")
fi
say "building flm-cosim and the paper's systems in $build"
cmake --build "$build" -j"$(nproc)" --target flm-cosim flm_paper_ssp
say "build ready after $SECONDS s"
cosim=$build/bin/flm-cosim
system=$build/examples/paper/LQR_L050_nodist.ssp
[[ -x $cosim && -f $system ]] || fail "$cosim or $system missing after the build"

pids=()   # daemons, in start order
fg_pid="" # the command `run` waits for

# Runs a command in the background and waits for it, so that INT/TERM reach the trap at once (bash
# runs traps only between foreground commands) and the cleanup can stop it.
run() {
  local rc=0
  "$@" &
  fg_pid=$!
  wait "$fg_pid" || rc=$?
  fg_pid=""
  return "$rc"
}

alive() { # PID: running (a zombie is not)
  [[ -r /proc/$1/stat ]] || return 1
  local st
  st=$(sed 's/.*) //' "/proc/$1/stat" 2>/dev/null | cut -d' ' -f1) || return 1
  [[ -n $st && $st != Z ]]
}

stop_pid() { # PID NAME: SIGTERM, up to 10 s, then SIGKILL
  local pid=$1 name=$2 i
  alive "$pid" || { wait "$pid" 2>/dev/null || true; return 0; }
  kill -TERM "$pid" 2>/dev/null || true
  for ((i = 0; i < 100; i++)); do
    alive "$pid" || break
    sleep 0.1
  done
  if alive "$pid"; then
    echo "slurm test: $name (pid $pid) ignored SIGTERM for 10 s: SIGKILL" >&2
    kill -KILL "$pid" 2>/dev/null || true
  fi
  wait "$pid" 2>/dev/null || true
}

# Processes that carry this run's state folder in their environment (daemons, slurmstepd, job tasks).
ours() {
  local e pid
  for e in /proc/[0-9]*/environ; do
    pid=${e#/proc/}
    pid=${pid%/environ}
    [[ $pid == "$$" || $pid == "$BASHPID" ]] && continue
    if grep -qaF -- "FLM_SLURM_TEST=$state" "$e" 2>/dev/null && alive "$pid"; then echo "$pid"; fi
  done
}

dump_logs() {
  local f
  for f in "$state"/log/*.log "$state"/work/*.log; do
    [[ -f $f ]] || continue
    echo "---- ${f#"$state"/} (last 30 lines)" >&2
    tail -n 30 "$f" >&2
  done
}

cleanup() {
  local rc=$? i p left
  trap - EXIT INT TERM
  [[ -z $fg_pid ]] || stop_pid "$fg_pid" "$(tr '\0' ' ' <"/proc/$fg_pid/cmdline" 2>/dev/null)"
  [[ $rc -eq 0 ]] || dump_logs
  if [[ -n ${ctld_pid:-} ]] && alive "$ctld_pid"; then
    # Jobs first, so that no slurmstepd outlives slurmd.
    scancel --quiet --full --user="$(id -un)" 2>/dev/null || true
    for ((i = 0; i < 150; i++)); do
      [[ -z $(squeue -h -t PENDING,CONFIGURING,RUNNING,COMPLETING,SUSPENDED -o %i 2>/dev/null) ]] && break
      sleep 0.1
    done
  fi
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do
    read -r p name <<<"${pids[i]}"
    stop_pid "$p" "$name"
  done
  left=$(ours)
  if [[ -n $left ]]; then
    echo "slurm test FAILED: processes left behind after the daemons stopped:" >&2
    for p in $left; do
      echo "  $p $(tr '\0' ' ' <"/proc/$p/cmdline" 2>/dev/null)" >&2
      kill -KILL "$p" 2>/dev/null || true
    done
    rc=1
  fi
  rm -rf "$state"
  if [[ $rc -eq 0 ]]; then say "daemons stopped, $state removed"; else echo "slurm test: daemons stopped, $state removed" >&2; fi
  exit "$rc"
}

# ---- the private cluster: one folder for keys, sockets, state, logs and results ----
state=$(mktemp -d -t flm-slurm.XXXXXX)
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM
# munged refuses a socket folder that others cannot traverse (o+x); mktemp -d makes 0700.
chmod 0755 "$state"
mkdir -p "$state/munge" "$state/ctld" "$state/spool" "$state/log" "$state/work" "$state/tmp"
chmod 0755 "$state/munge"
# Temporary files of everything below (flm-cosim's FMU extraction folders, also those of a sweep
# killed by scancel, which it does not remove) go with the state folder.
export TMPDIR=$state/tmp

# Marks every process started from here on (see `ours`); SLURM_CONF points the commands at our cluster.
export FLM_SLURM_TEST=$state
export SLURM_CONF=$state/slurm.conf

free_port() { # a TCP port nothing listens on, outside the ephemeral range, not in EXCLUDE
  local p i
  for ((i = 0; i < 200; i++)); do
    p=$((20000 + RANDOM % 12000))
    [[ " ${1:-} " == *" $p "* ]] && continue
    [[ -z $(ss -Htan "( sport = :$p )") ]] && { echo "$p"; return 0; }
  done
  fail "no free TCP port found in 20000-31999"
}
ctld_port=$(free_port)
slurmd_port=$(free_port "$ctld_port")

cpus=$(nproc)
cat >"$SLURM_CONF" <<CONF
# Private single-node cluster of tests/slurm/run.sh: loopback only, no accounting, no cgroups.
ClusterName=flmtest
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$state/munge/munge.socket
StateSaveLocation=$state/ctld
SlurmdSpoolDir=$state/spool
SlurmctldPidFile=$state/slurmctld.pid
SlurmdPidFile=$state/slurmd.pid
SlurmctldLogFile=$state/log/slurmctld.log
SlurmdLogFile=$state/log/slurmd.log
CommunicationParameters=NoInAddrAny
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MpiDefault=none
MailProg=/bin/true
ReturnToService=2
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=flmtest Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF

wait_until() { # SECONDS WHAT COMMAND...: poll COMMAND every 0.2 s until it succeeds
  local limit=$1 what=$2 t0=$SECONDS
  shift 2
  until "$@"; do
    ((SECONDS - t0 < limit)) || fail "$what: not within $limit s"
    sleep 0.2
  done
}

say "munged (private key and socket in $state/munge)"
mungekey -c -k "$state/munge/munge.key"
munged -F --socket="$state/munge/munge.socket" --key-file="$state/munge/munge.key" \
  --pid-file="$state/munge/munged.pid" --log-file="$state/log/munged.log" \
  --seed-file="$state/munge/munged.seed" >>"$state/log/munged.log" 2>&1 &
pids+=("$! munged")
wait_until 10 "munged socket" test -S "$state/munge/munge.socket"

say "slurmctld on 127.0.0.1:$ctld_port, slurmd (node localhost, $cpus CPUs) on :$slurmd_port"
slurmctld -D -f "$SLURM_CONF" >>"$state/log/slurmctld.out" 2>&1 &
ctld_pid=$!
pids+=("$ctld_pid slurmctld")
ctld_up() { scontrol ping 2>/dev/null | grep "is UP" >/dev/null; }
wait_until 20 "slurmctld answering" ctld_up
slurmd -D -N localhost -f "$SLURM_CONF" >>"$state/log/slurmd.out" 2>&1 &
pids+=("$! slurmd")
node_idle() { [[ $(sinfo -h -n localhost -o %T 2>/dev/null) == idle ]]; }
wait_until 30 "node localhost idle" node_idle

work=$state/work
submit_env=(FLM_COSIM="$cosim" SYSTEM="$system" VARY="$vary" STOP_TIME="$stop_time" SET="$set_items"
  SHARDS="$shards" CPUS_PER_TASK=1)
job_ids() { # OUTPUT-OF-SUBMIT -> "ARRAY MERGE"
  sed -n 's/^array job \([0-9]*\), merge job \([0-9]*\) .*/\1 \2/p' <<<"$1"
}

# ---- 1. the job array and its merge, against the unsharded sweep ----
say "unsharded reference sweep"
# The example's sweep options, without --shard.
run "$cosim" sweep "$system" --vary "$vary" --nominal plant.L=0.5 --output-interval 0.002 \
  --stop-time "$stop_time" --set "$set_items" --jobs 1 --out "$work/unsharded" >"$work/unsharded.log" 2>&1 ||
  fail "the unsharded sweep failed: $(tail -n 3 "$work/unsharded.log")"

say "submit: $shards shards + afterok merge"
t0=$SECONDS
out=$(cd "$work" && env "${submit_env[@]}" OUT="$work/ok" bash "$example" submit)
echo "   $out"
read -r array merge <<<"$(job_ids "$out")"
[[ -n ${array:-} && -n ${merge:-} ]] || fail "submit printed no job ids: $out"
run env "${submit_env[@]}" OUT="$work/ok" WAIT_TIMEOUT=120 bash "$example" wait "$array" "$merge" ||
  fail "the job array or its merge did not complete"
say "array + merge done in $((SECONDS - t0)) s"
# exit_code is the wait status (exit code * 256 + signal); 0 is a clean exit.
tasks=$(squeue -h -t all -r -j "$array" -O 'ArrayTaskID:6,State:12,exit_code:6' | sort -n)
awk '{ printf "   task %s: %s, wait status %s\n", $1, $2, $3 }' <<<"$tasks"
[[ $(awk '$2 == "COMPLETED" && $3 == 0 { n++ } END { print n + 0 }' <<<"$tasks") == "$shards" ]] ||
  fail "not every one of the $shards array tasks COMPLETED with exit code 0"
for ((i = 1; i <= shards; i++)); do
  grep -qx "shard=$i/$shards" "$work/ok/shard-$i/sweep.manifest" ||
    fail "$work/ok/shard-$i/sweep.manifest is not shard $i/$shards"
done
cmp "$work/unsharded/sweep.csv" "$work/ok/merged/sweep.csv" ||
  fail "merged sweep.csv differs from the unsharded sweep"
say "merged sweep.csv ($(($(wc -l <"$work/ok/merged/sweep.csv") - 1)) runs) equals the unsharded one byte for byte"

# ---- 2. one failing shard: task 3 gets a system file that does not exist ----
say "submit: $shards shards, task 3 with a missing system file"
cat >"$work/fail-task-3.sh" <<WRAP
#!/bin/bash
# Array task 3 of this job gets a system file that does not exist; the others the real one.
[[ \$SLURM_ARRAY_TASK_ID != 3 ]] || export SYSTEM=$work/no-such-system.ssp
exec bash $(printf '%q' "$example")
WRAP
t0=$SECONDS
array=$(cd "$work" && env "${submit_env[@]}" OUT="$work/fail" sbatch --parsable --export=ALL \
  --array=1-"$shards" --cpus-per-task=1 --job-name=flm-fail --output=fail_%A_%a.log "$work/fail-task-3.sh")
array=${array%%;*}
merge=$(cd "$work" && sbatch --parsable --dependency=afterok:"$array" --job-name=flm-fail-merge \
  --output=fail-merge_%j.log --wrap "$(printf '%q' "$cosim") merge $work/fail/shard-* --out $work/fail/merged")
merge=${merge%%;*}
rc=0
run env OUT="$work/fail" WAIT_TIMEOUT=120 bash "$example" wait "$array" "$merge" >"$work/fail-wait.txt" 2>&1 ||
  rc=$?
report=$(<"$work/fail-wait.txt")
echo "$report" | sed 's/^/   /'
say "failure detected in $((SECONDS - t0)) s"
[[ $rc -eq 1 ]] || fail "wait exited $rc with a failed shard, expected 1"
grep -q "merge job $merge will not produce a result (PENDING DependencyNeverSatisfied)" <<<"$report" ||
  fail "wait did not report the merge job's DependencyNeverSatisfied"
grep -qxF "  task ${array}_3: FAILED, exit code 3 (NonZeroExitCode), log $work/fail_${array}_3.log" <<<"$report" ||
  fail "wait did not name task 3 as FAILED with exit code 3 and its log"
[[ $(grep -c ": COMPLETED, exit code 0$" <<<"$report") == $((shards - 1)) ]] ||
  fail "wait did not report the other $((shards - 1)) tasks as COMPLETED"
grep -q "cancelled merge job $merge" <<<"$report" || fail "wait did not cancel the merge job"
merge_state=$(squeue -h -t all -j "$merge" -o %T)
[[ $merge_state == CANCELLED ]] || fail "merge job $merge is $merge_state after wait, expected CANCELLED"
grep -q "no-such-system.ssp: no such file" "$work/fail_${array}_3.log" ||
  fail "task 3's log does not name the missing system file"
[[ ! -e $work/fail/merged ]] || fail "a merged result exists although a shard failed"
say "task 3 failed with exit 3 and was reported; the merge job was cancelled; nothing merged"
say "passed after $SECONDS s (build included)"
