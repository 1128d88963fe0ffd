#!/bin/bash
# Submit a clamp sweep to Slurm: an array of N shards, then the merge once they all
# succeeded. Prints the two job ids. Extra arguments go to both sbatch calls (e.g.
# --partition=short); CLAMP names the binary (default `clamp` on PATH).
#
#   bash examples/slurm/submit.sh EXPERIMENT.toml OUT N [SBATCH ARGS...]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
exp=${1:?usage: submit.sh EXPERIMENT.toml OUT N [SBATCH ARGS...]}
out=${2:?usage: submit.sh EXPERIMENT.toml OUT N [SBATCH ARGS...]}
n=${3:?usage: submit.sh EXPERIMENT.toml OUT N [SBATCH ARGS...]}
shift 3
mkdir -p "$out"
exp=$(cd "$(dirname "$exp")" && pwd)/$(basename "$exp")
out=$(cd "$out" && pwd)
array=$(sbatch --parsable --array="1-$n" --chdir="$out" "$@" \
    "$here/array.sbatch" "$exp" "$out" | cut -d';' -f1)
merge=$(sbatch --parsable --dependency="afterok:$array" --chdir="$out" "$@" \
    "$here/merge.sbatch" "$out" | cut -d';' -f1)
echo "$array $merge"
