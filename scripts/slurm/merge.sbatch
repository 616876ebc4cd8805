#!/usr/bin/env bash
# The merge of a sharded sweep, as a Slurm job that depends on the array (docs/cluster.md):
#
#   sbatch --dependency=afterany:ARRAY_JOB_ID scripts/slurm/merge.sbatch NAME OUTPUT N [MERGED_OUTPUT]
#
# Merges OUTPUT/NAME.shard-1-of-N ... OUTPUT/NAME.shard-N-of-N into MERGED_OUTPUT/NAME/ (default:
# OUTPUT/NAME/), with figures and report.md. `afterany`: the merge also runs when a task failed,
# and then names the shard that is incomplete or missing and its cases.
#SBATCH --job-name=tebench-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=tebench-merge-%j.out
set -euo pipefail
if [ $# -lt 3 ]; then
  echo "usage: sbatch --dependency=afterany:JOB $0 NAME OUTPUT N [MERGED_OUTPUT]" >&2
  exit 2
fi
NAME=$1 OUTPUT=$2 N=$3 MERGED=${4:-$2}
TEBENCH=${TEBENCH:-build/harness/tebench}
shards=()
for k in $(seq 1 "$N"); do shards+=("$OUTPUT/$NAME.shard-$k-of-$N"); done
exec "$TEBENCH" merge "${shards[@]}" --output "$MERGED"
