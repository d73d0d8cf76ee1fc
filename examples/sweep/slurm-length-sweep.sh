#!/bin/bash
# The length sweep of run-length-sweep.sh (LQR, 91 lengths) as a Slurm job array: each array task runs
# one shard (`--shard ${SLURM_ARRAY_TASK_ID}/${SLURM_ARRAY_TASK_COUNT}`) into its own folder, and a
# merge job that starts only when every task succeeded (afterok) joins them; `flm-cosim merge` checks
# again that no run is missing or duplicated and that all shards share one definition.
#
#   bash examples/sweep/slurm-length-sweep.sh submit      # from the repository root, on the login node
#
# Override with environment variables: FLM_COSIM, SYSTEM, VARY, OUT (shared storage visible to every node).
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

if [[ ${1:-} == submit ]]; then
  array=$(sbatch --parsable --export=ALL "$0")
  sbatch --dependency=afterok:"$array" --job-name=flm-length-merge --export=ALL \
    --wrap "$FLM_COSIM merge $OUT/shard-* --out $OUT/merged"
  echo "submitted array job $array and its merge; result: $OUT/merged/sweep.csv"
  exit 0
fi

: "${SLURM_ARRAY_TASK_ID:?run through sbatch (or: bash $0 submit)}"
: "${SLURM_ARRAY_TASK_COUNT:?run through sbatch (or: bash $0 submit)}"
# Each run is single-threaded; the task's CPUs run runs in parallel.
exec "$FLM_COSIM" sweep "$SYSTEM" --vary "$VARY" --nominal plant.L=0.5 --output-interval 0.002 \
  --jobs "${SLURM_CPUS_PER_TASK:-1}" \
  --shard "${SLURM_ARRAY_TASK_ID}/${SLURM_ARRAY_TASK_COUNT}" \
  --out "$OUT/shard-${SLURM_ARRAY_TASK_ID}"
