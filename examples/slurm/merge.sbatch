#!/bin/bash
# Join the shards of a clamp sweep, once every array task has succeeded
# (submit.sh starts it with --dependency=afterok:<array job>):
#
#   sbatch --dependency=afterok:JOB merge.sbatch OUT
#
# writes OUT/merged: metrics.json, summary.md, config.toml, priors, trajectories and
# plots, as one unsharded `clamp run` would.
#SBATCH --job-name=clamp-merge
#SBATCH --cpus-per-task=1
#SBATCH --mem=1G
#SBATCH --output=slurm-%j.out
set -euo pipefail
out=${1:?usage: sbatch merge.sbatch OUT}
clamp=${CLAMP:-clamp}
exec "$clamp" merge "$out"/shard-* --out "$out/merged"
