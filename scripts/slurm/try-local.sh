#!/usr/bin/env bash
# Tries the job-array scripts on a one-node Slurm cluster started on this machine (docs/cluster.md):
# starts munged and the Slurm daemons with a configuration in a temporary folder, submits the
# quick sweep as an array of 3 shards plus the merge (scripts/slurm/submit.sh), runs the quick
# sweep unsharded, and compares the two with `tebench compare` both ways. Stops every daemon it
# started by its pid at the end. Needs root and Debian's slurm-wlm and munge; not part of CI
# (it starts daemons).
#
#   sudo scripts/slurm/try-local.sh [TEBENCH binary, default build/harness/tebench]
set -euo pipefail
cd "$(dirname "$0")/../.."
ROOT=$(pwd)
TEBENCH=$(realpath "${1:-build/harness/tebench}")
for c in slurmctld slurmd sbatch munged; do
  command -v "$c" >/dev/null || { echo "try-local: $c not found: apt-get install slurm-wlm munge" >&2; exit 2; }
done
[ "$(id -u)" -eq 0 ] || { echo "try-local: run as root (SlurmUser=root)" >&2; exit 2; }

D=$(mktemp -d /tmp/tebench-slurm.XXXXXX)
H=$(hostname -s)
pids=()
stop() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  echo "try-local: stopped ${pids[*]:-nothing}; logs in $D"
}
trap stop EXIT

[ -f /etc/munge/munge.key ] || mungekey -c
if ! pgrep -u munge -x munged >/dev/null; then
  mkdir -p /run/munge && chown munge: /run/munge
  runuser -u munge -- munged
  sleep 1
  pids+=("$(cat /run/munge/munged.pid)")
fi
mkdir -p "$D/state" "$D/spool"
cat >"$D/slurm.conf" <<EOF
ClusterName=tebench-local
SlurmctldHost=$H
SlurmUser=root
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
StateSaveLocation=$D/state
SlurmdSpoolDir=$D/spool
SlurmctldPidFile=$D/slurmctld.pid
SlurmdPidFile=$D/slurmd.pid
SlurmctldLogFile=$D/slurmctld.log
SlurmdLogFile=$D/slurmd.log
NodeName=$H CPUs=$(nproc) State=UNKNOWN
PartitionName=debug Nodes=$H Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$D/slurm.conf
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF"
sleep 2
pids+=("$(cat "$D/slurmd.pid")" "$(cat "$D/slurmctld.pid")")

OUT=$D/shards
(cd "$D" && TEBENCH=$TEBENCH "$ROOT/scripts/slurm/submit.sh" "$ROOT/harness/sweeps/quick.json" 3 "$OUT" \
  --cpus-per-task=1) | tee "$D/submit.txt"
merge_job=$(sed -n 's/.*merge job \([0-9]*\).*/\1/p' "$D/submit.txt")
for _ in $(seq 1 600); do
  squeue -h -j "$merge_job" 2>/dev/null | grep -q . || break
  sleep 1
done
"$TEBENCH" run harness/sweeps/quick.json --output "$D/whole" --no-figures -j 1 >/dev/null
rc=0
"$TEBENCH" compare "$D/whole/quick" "$OUT/quick" || rc=1
"$TEBENCH" compare "$OUT/quick" "$D/whole/quick" || rc=1
[ "$rc" -eq 0 ] && echo "try-local: the Slurm array's merged run matches the unsharded run" ||
  echo "try-local: FAILED (job output in $D)"
exit "$rc"
