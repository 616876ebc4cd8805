#!/usr/bin/env bash
# Re-creates tests/data/harness_reduced_expected.json from a fresh run of the reduced sweep
# (tests/data/harness_reduced_sweep.json), after an intended change of a method or the evaluator.
# Review the diff before committing it.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build}
TEBENCH="$BUILD/harness/tebench"
[ -x "$TEBENCH" ] || { echo "build $TEBENCH first (cmake --build $BUILD --target tebench)" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
TEBENCH_TEST_METHODS=1 "$TEBENCH" run tests/data/harness_reduced_sweep.json --output "$tmp" --no-figures
cp "$tmp/reduced/results.json" tests/data/harness_reduced_expected.json
echo "updated tests/data/harness_reduced_expected.json (methods: $("$TEBENCH" list | awk '/^Methods:/{m=1;next} m && /^  [^ ]/{printf "%s ", $1}'))"
