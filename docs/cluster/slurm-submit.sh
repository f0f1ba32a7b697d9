#!/bin/bash
# Submits a rov-sim sweep to Slurm as an array of N shards and its merge as a dependent job.
#
#   SPEC=spec.json WORK=/shared/shards OUT=/shared/map.csv docs/cluster/slurm-submit.sh N
set -euo pipefail
n=${1:?usage: SPEC=… WORK=… OUT=… $0 N}
: "${SPEC:?}" "${WORK:?}" "${OUT:?}"
here=$(cd "$(dirname "$0")" && pwd)
export SPEC WORK OUT SHARDS=$n
array=$(sbatch --parsable --export=ALL --array="0-$((n - 1))" "$here/slurm-sweep.sbatch")
array=${array%%;*}
sbatch --parsable --export=ALL --dependency="afterok:$array" "$here/slurm-merge.sbatch"
