#!/usr/bin/env bash
# Submits a sweep as a Slurm job array of N shards and the merge as a job that waits for it
# (docs/cluster.md). Run from the repository root on a shared file system:
#
#   scripts/slurm/submit.sh SWEEP N [OUTPUT] [sbatch options, e.g. --partition=short --time=1:00:00]
#
# OUTPUT (default results-shards) receives the shard folders and the merged run OUTPUT/<name>/.
# $TEBENCH names the binary (default build/harness/tebench); every node must run the same one.
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: $0 SWEEP N [OUTPUT] [sbatch options]" >&2
  exit 2
fi
SWEEP=$1 N=$2
OUTPUT=${3:-results-shards}
shift $(($# < 3 ? $# : 3))
HERE=$(cd "$(dirname "$0")" && pwd)
export TEBENCH=${TEBENCH:-build/harness/tebench}
# The sweep's name names the folders ($NAME overrides it).
NAME=${NAME:-$(/usr/bin/python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["name"])' "$SWEEP" 2>/dev/null ||
  sed -n 's/^[[:space:]]*"name"[[:space:]]*:[[:space:]]*"\([^"]*\)".*/\1/p' "$SWEEP" | head -n 1)}
if [ -z "$NAME" ]; then
  echo "$0: cannot read the sweep's name from $SWEEP (set NAME=...)" >&2
  exit 2
fi
array=$(sbatch --parsable --export=ALL --array="1-$N" "$@" "$HERE/shard.sbatch" "$SWEEP" "$OUTPUT" "$N")
array=${array%%;*}
merge=$(sbatch --parsable --export=ALL --dependency="afterany:$array" "$@" "$HERE/merge.sbatch" "$NAME" "$OUTPUT" "$N")
echo "submitted: shards job $array (array 1-$N), merge job $merge -> $OUTPUT/$NAME/"
