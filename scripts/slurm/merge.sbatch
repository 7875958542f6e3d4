#!/bin/bash
# The merge job: runs after every array task succeeded (--dependency=afterok:<array job>) and
# combines DIR/shard-1 .. DIR/shard-N into DIR/merged (submitted by scripts/slurm/submit.sh).
#SBATCH --job-name=modelseg-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=slurm-%j.out
set -euo pipefail
: "${MODELSEG_BIN:?}" "${MODELSEG_OUT:?}" "${MODELSEG_SHARDS:?}"
shards=()
for k in $(seq 1 "$MODELSEG_SHARDS"); do shards+=("$MODELSEG_OUT/shard-$k"); done
exec "$MODELSEG_BIN" merge "${shards[@]}" --out "$MODELSEG_OUT/merged"
