#!/bin/bash
# One task of a clamp sweep: shard $SLURM_ARRAY_TASK_ID of $SLURM_ARRAY_TASK_COUNT.
# clamp numbers shards from 1 (`--shard K/N`, 1 <= K <= N), so submit the array as
# --array=1-N (submit.sh does); any other numbering is refused below.
#
#   sbatch --array=1-N array.sbatch EXPERIMENT.toml OUT
#
# Each task writes OUT/shard-K (every pair's record the moment it is solved) and is
# requeued, not restarted from scratch, when preempted: --resume skips what it finished.
#SBATCH --job-name=clamp-sweep
#SBATCH --cpus-per-task=2
#SBATCH --mem=1G
#SBATCH --requeue
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail
exp=${1:?usage: sbatch --array=1-N array.sbatch EXPERIMENT.toml OUT}
out=${2:?usage: sbatch --array=1-N array.sbatch EXPERIMENT.toml OUT}
clamp=${CLAMP:-clamp}
id=${SLURM_ARRAY_TASK_ID:?not a Slurm array task}
count=${SLURM_ARRAY_TASK_COUNT:?not a Slurm array task}
if [ "${SLURM_ARRAY_TASK_MIN:-1}" != 1 ] || [ "${SLURM_ARRAY_TASK_MAX:-$count}" != "$count" ]; then
    echo "array.sbatch: submit with --array=1-N (clamp's shards are 1..N), found" \
        "${SLURM_ARRAY_TASK_MIN}-${SLURM_ARRAY_TASK_MAX} with $count tasks" >&2
    exit 2
fi
# rayon uses the cores Slurm gave the task, not every core of the node.
export RAYON_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}
exec "$clamp" run "$exp" --shard "$id/$count" --resume --out "$out/shard-$id"
