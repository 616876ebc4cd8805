#!/usr/bin/env bash
# Replaces the committed reference run results/default with a fresh run of the default sweep, on
# purpose (after an intended change of a method, the evaluator or the catalogue). Review
# `tebench compare` of the old and new run and `git diff results/default` before committing.
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$JOBS" --target tebench
build/harness/tebench run harness/sweeps/default.json --output results --force "$@"
