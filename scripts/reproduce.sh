#!/usr/bin/env bash
# The default job: installs what is missing, builds tebench and runs the reference reproduction
# (every method on the catalogue problems across eps^2), printing a table.
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=$(nproc 2>/dev/null || echo 2)
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$JOBS" --target tebench
TEBENCH=build/harness/tebench
if "$TEBENCH" run --help >/dev/null 2>&1; then
  exec "$TEBENCH" run harness/sweeps/default.json "$@"
fi
status=0
for problem in point-mass two-link-line; do
  for method in $("$TEBENCH" list | awk '/^Methods:/{m=1;next} m && /^  [^ ]/{print $1}'); do
    "$TEBENCH" solve --problem "$problem" --method "$method" || status=$?
  done
done
exit $status
