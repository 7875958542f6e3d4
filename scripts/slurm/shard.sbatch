#!/bin/bash
# One array task = one shard of a modelseg bench or sweep (submitted by scripts/slurm/submit.sh).
#   sbatch --array=1-N --export=ALL,MODELSEG_ARGS="sweep --config C --grid G",MODELSEG_OUT=DIR shard.sbatch
# Shard K of N writes DIR/shard-K; OpenMP uses the task's CPUs (OMP_NUM_THREADS, with the
# config's "threads" left at 0), so tasks sharing a node do not oversubscribe it.
#SBATCH --job-name=modelseg-shard
#SBATCH --cpus-per-task=1
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail
: "${MODELSEG_BIN:?}" "${MODELSEG_ARGS:?}" "${MODELSEG_OUT:?}"
K=${SLURM_ARRAY_TASK_ID:?not an array task}
N=${MODELSEG_SHARDS:-${SLURM_ARRAY_TASK_COUNT:?}}
export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}
# shellcheck disable=SC2086  # MODELSEG_ARGS is a word list
exec "$MODELSEG_BIN" $MODELSEG_ARGS --out "$MODELSEG_OUT/shard-$K" --shard "$K/$N"
