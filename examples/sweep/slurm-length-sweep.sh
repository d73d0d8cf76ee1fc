#!/bin/bash
# The length sweep of run-length-sweep.sh (LQR, 91 lengths) as a Slurm job array: each array task runs
# one shard (`--shard ${SLURM_ARRAY_TASK_ID}/${SLURM_ARRAY_TASK_COUNT}`) into its own folder, and a
# merge job that starts only when every task succeeded (afterok) joins them; `flm-cosim merge` checks
# again that no run is missing or duplicated and that all shards share one definition.
#
#   bash examples/sweep/slurm-length-sweep.sh submit      # from the repository root, on the login node
#   bash examples/sweep/slurm-length-sweep.sh wait ARRAY_JOB MERGE_JOB
#
# `submit` prints "array job A, merge job M". `wait A M` polls squeue until the merge job completed
# (exit 0) or cannot run: a failed task leaves the afterok merge job PENDING forever with reason
# DependencyNeverSatisfied; `wait` then names the failed tasks, cancels the merge job and exits 1
# (WAIT_TIMEOUT seconds, default 7200, bound the wait; exit 1 too when it runs out).
#
# Environment (the defaults are the real length sweep):
#   FLM_COSIM, SYSTEM, VARY  the program, the system file and the grid
#   OUT                      output folder, on storage that every node sees: OUT/shard-<i>, OUT/merged
#   SHARDS                   shards: `submit` makes array tasks 1-SHARDS; default the #SBATCH --array
#                            below (8). A task runs shard TASK_ID/SHARDS (else /SLURM_ARRAY_TASK_COUNT),
#                            so one failed shard can be rerun alone: SHARDS=8 sbatch --array=3 THIS_FILE
#   CPUS_PER_TASK            CPUs of each task (its runs go in parallel), default #SBATCH below (2)
#   STOP_TIME                stop time of every run, default the system file's (5 s)
#   SET                      extra `--set inst.var=value` of every run, whitespace-separated
#                            (e.g. SET=plant.solver=exact_hold for the fast plant solver)
#SBATCH --job-name=flm-length-sweep
#SBATCH --array=1-8
#SBATCH --cpus-per-task=2
#SBATCH --time=00:30:00
#SBATCH --output=flm-length-sweep_%A_%a.log
set -euo pipefail
FLM_COSIM=${FLM_COSIM:-build/bin/flm-cosim}
SYSTEM=${SYSTEM:-build/examples/paper/LQR_L050_nodist.ssp}
VARY=${VARY:-plant.L=0.3:1.2:91}
OUT=${OUT:-results/length-sweep-slurm}

case ${1:-} in
  submit)
    # Command-line options override the #SBATCH lines; unset variables keep them.
    array=$(sbatch --parsable --export=ALL ${SHARDS:+--array=1-$SHARDS} \
      ${CPUS_PER_TASK:+--cpus-per-task=$CPUS_PER_TASK} "$0")
    array=${array%%;*}
    merge=$(sbatch --parsable --dependency=afterok:"$array" --job-name=flm-length-merge --export=ALL \
      --output=flm-length-merge_%j.log \
      --wrap "$(printf '%q ' "$FLM_COSIM" merge)$(printf '%q' "$OUT")/shard-* --out $(printf '%q' "$OUT/merged")")
    merge=${merge%%;*}
    echo "array job $array, merge job $merge (afterok:$array); result: $OUT/merged/sweep.csv"
    exit 0 ;;
  wait)
    array=${2:?usage: $0 wait ARRAY_JOB MERGE_JOB}
    merge=${3:?usage: $0 wait ARRAY_JOB MERGE_JOB}
    limit=${WAIT_TIMEOUT:-7200}
    deadline=$((SECONDS + limit))
    while :; do
      # Without accounting, finished jobs stay visible in squeue for MinJobAge (default 300 s).
      state=$(squeue -h -t all -j "$merge" -o '%T %r' 2>/dev/null || true)
      case $state in
        COMPLETED*)
          echo "merge job $merge completed: $OUT/merged/sweep.csv"
          exit 0 ;;
        "")
          echo "merge job $merge: not known to squeue (finished over MinJobAge ago, or a wrong id)" >&2
          exit 1 ;;
        "PENDING DependencyNeverSatisfied" | FAILED* | CANCELLED* | TIMEOUT* | NODE_FAIL* | OUT_OF_MEMORY*)
          # The merge will not give a result; report once every task has ended.
          active=$(squeue -h -r -j "$array" -t PENDING,CONFIGURING,RUNNING,COMPLETING,SUSPENDED -o %i)
          if [[ -z $active ]]; then
            echo "merge job $merge will not produce a result ($state); tasks of array job $array:" >&2
            # exit_code is the wait status: exit code * 256 + signal.
            while read -r job task st reason status; do
              line="  task ${job}_${task}: $st, exit code $((status / 256))"
              ((status % 128 == 0)) || line+=", signal $((status % 128))"
              if [[ $st != COMPLETED ]]; then
                log=$(scontrol show job "${job}_${task}" 2>/dev/null | sed -n 's/^ *StdOut=//p')
                line+=" ($reason)${log:+, log $log}"
              fi
              echo "$line" >&2
            done < <(squeue -h -t all -r -j "$array" -O 'ArrayJobID:12,ArrayTaskID:8,State:12,Reason:20,exit_code:8' |
              sort -n -k2)
            if [[ $state == PENDING* ]]; then
              scancel "$merge"
              echo "cancelled merge job $merge" >&2
            else
              log=$(scontrol show job "$merge" 2>/dev/null | sed -n 's/^ *StdOut=//p')
              echo "  merge job $merge: ${state}${log:+, log $log}" >&2
            fi
            exit 1
          fi ;;
      esac
      if ((SECONDS >= deadline)); then
        echo "merge job $merge still '$state' after $limit s; left as it is" >&2
        exit 1
      fi
      sleep 1
    done ;;
esac

: "${SLURM_ARRAY_TASK_ID:?run through sbatch (or: bash $0 submit)}"
: "${SLURM_ARRAY_TASK_COUNT:?run through sbatch (or: bash $0 submit)}"
read -ra set_items <<<"${SET:-}"
sets=()
for s in "${set_items[@]}"; do sets+=(--set "$s"); done
# Each run is single-threaded; the task's CPUs run runs in parallel.
exec "$FLM_COSIM" sweep "$SYSTEM" --vary "$VARY" --nominal plant.L=0.5 --output-interval 0.002 \
  ${STOP_TIME:+--stop-time "$STOP_TIME"} "${sets[@]}" \
  --jobs "${SLURM_CPUS_PER_TASK:-1}" \
  --shard "${SLURM_ARRAY_TASK_ID}/${SHARDS:-$SLURM_ARRAY_TASK_COUNT}" \
  --out "$OUT/shard-${SLURM_ARRAY_TASK_ID}"
