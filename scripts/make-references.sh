#!/usr/bin/env bash
# Regenerates the stored references problems/catalogue/<name>.reference.json (docs/references.md)
# of every catalogue problem, or of the problems named on the command line.
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$JOBS" --target tebench
if [ "$#" -eq 0 ]; then
  set -- $(find problems/catalogue -maxdepth 1 -name '*.json' ! -name '*.reference.json' -printf '%f\n' | sed 's/\.json$//' | sort)
fi
for p in "$@"; do
  build/harness/tebench reference "$p"
done
