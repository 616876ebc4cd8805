#!/usr/bin/env bash
# The default job: installs what is missing, builds tebench, runs the reference reproduction
# (every method on the catalogue problems across eps^2) into a scratch folder, and compares it
# case by case with the committed reference run results/default (`tebench compare`), ending with a
# one-line verdict. It never writes into results/: `git status` stays clean. To replace the
# committed reference deliberately, run scripts/refresh-reference.sh.
#
#   OUT=<folder> bash scripts/reproduce.sh [tebench run options]   (default OUT: build/reproduce)
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=$(nproc 2>/dev/null || echo 2)
OUT=${OUT:-build/reproduce}
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$JOBS" --target tebench
TEBENCH=build/harness/tebench
"$TEBENCH" run harness/sweeps/default.json --output "$OUT" "$@"

run="$OUT/default"
log="$run/compare.txt"
set +e
"$TEBENCH" compare --verbose results/default "$run" >"$log" 2>&1
rc=$?
set -e
total=$(grep -c '^{' results/default/results.json || true)
differ=$(sed -nE 's/^(REGRESSION|changed) +(.*eps2=[^:]*): .*/\2/p' "$log" | sort -u | wc -l)
if [ "$rc" -eq 0 ] && [ "$differ" -eq 0 ]; then
  echo "reproduced: $((total - differ)) of $total cases within tolerance (run: $run, comparison: $log)"
  exit 0
fi
echo "NOT reproduced: $((total - differ)) of $total cases within tolerance; $(grep '^compared ' "$log" || echo "compare failed (exit $rc)")"
grep -E '^(REGRESSION|changed) ' "$log" | head -20 || true
echo "full comparison: $log"
exit 1
