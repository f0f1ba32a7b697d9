#!/bin/bash
# Joins the shards of slurm-sweep.sbatch into OUT (queued by slurm-submit.sh with
# --dependency=afterok on the array job, so it runs only when every shard succeeded).
#SBATCH --job-name=rov-merge
#SBATCH --cpus-per-task=1
#SBATCH --mem=256M
#SBATCH --time=00:30:00
#SBATCH --output=rov-merge-%j.log
set -euo pipefail
: "${SPEC:?}" "${WORK:?}" "${OUT:?set OUT to the merged CSV}" "${SHARDS:?set SHARDS to the number of shards}"
files=()
for ((k = 0; k < SHARDS; k++)); do
  files+=("$WORK/shard-$k.csv")
done
rov-sim merge --spec "$SPEC" --out "$OUT" "${files[@]}"
