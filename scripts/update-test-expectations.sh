#!/usr/bin/env bash
# Re-creates tests/data/harness_reduced_expected.json from a fresh run of the reduced sweep
# (tests/data/harness_reduced_sweep.json), after an intended change of a method or the evaluator.
# Review the diff before committing it.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build}
# tebench with the hidden test method registered (tests/testing/): the sweep runs test-pointmass.
TEBENCH="$BUILD/tests/testing/tebench-testing"
[ -x "$TEBENCH" ] || { echo "build $TEBENCH first (cmake --build $BUILD --target tebench-testing)" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$TEBENCH" run tests/data/harness_reduced_sweep.json --output "$tmp" --no-figures
cp "$tmp/reduced/results.json" tests/data/harness_reduced_expected.json
echo "updated tests/data/harness_reduced_expected.json (methods: $("$TEBENCH" list | awk '/^Methods:/{m=1;next} m && /^  [^ ]/{printf "%s ", $1}'))"
