#!/usr/bin/env bash
# One shard of a tebench sweep per task of a Slurm job array (docs/cluster.md):
#
#   sbatch --array=1-N scripts/slurm/shard.sbatch SWEEP OUTPUT N [tebench run options]
#
# Task K runs `tebench run SWEEP --shard K/N` into OUTPUT/<sweep name>.shard-K-of-N/ with as many
# workers as the task has CPUs. Resubmitting a task (sbatch --array=K ...) resumes its shard.
# scripts/slurm/submit.sh submits the array and the merge as a dependent job.
#SBATCH --job-name=tebench-shard
#SBATCH --cpus-per-task=2
#SBATCH --output=tebench-shard-%A_%a.out
set -euo pipefail
if [ $# -lt 3 ]; then
  echo "usage: sbatch --array=1-N $0 SWEEP OUTPUT N [tebench run options]" >&2
  exit 2
fi
SWEEP=$1 OUTPUT=$2 N=$3
shift 3
K=${SLURM_ARRAY_TASK_ID:?not a job array task: submit with sbatch --array=1-$N}
TEBENCH=${TEBENCH:-build/harness/tebench}
# Every shard must use the same number of workers: with more than one, methods with threads of
# their own run single-threaded, which is part of each case's options.
exec "$TEBENCH" run "$SWEEP" --shard "$K/$N" --output "$OUTPUT" --jobs "${SLURM_CPUS_PER_TASK:-1}" --no-figures "$@"
