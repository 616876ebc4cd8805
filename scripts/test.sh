#!/usr/bin/env bash
# Builds tebench and runs the whole test suite: first a Release build, then the same tests under
# AddressSanitizer + UndefinedBehaviorSanitizer. Installs missing packages first (seconds when
# everything is there). Exits non-zero when any test fails.
#   TEBENCH_SKIP_SANITIZE=1 scripts/test.sh   skips the sanitizer pass (local iteration)
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=$(nproc 2>/dev/null || echo 2)

bash scripts/install-deps.sh

# ccache, when installed, makes rebuilds cheap; paths are rewritten relative to this checkout so
# that another clone of the same tree hits the same cache entries.
LAUNCHER=()
if command -v ccache >/dev/null 2>&1; then
  export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1
  LAUNCHER=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi

echo "== Release build and tests"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "${LAUNCHER[@]}" >/dev/null
cmake --build build -j"$JOBS"
ctest --test-dir build --output-on-failure -j"$JOBS"

if [ "${TEBENCH_SKIP_SANITIZE:-0}" != "1" ]; then
  echo "== AddressSanitizer + UndefinedBehaviorSanitizer build and tests"
  # -g1 (line tables, enough for the sanitizers' stack traces) instead of -g: objects less than
  # half the size (pmp_test.o 11.2 MB -> 4.8 MB) for the linker and the cache; the same compile time.
  cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" \
        -DTEBENCH_SANITIZE=ON -DTEBENCH_BUILD_BENCHMARKS=OFF "${LAUNCHER[@]}" >/dev/null
  cmake --build build-asan -j"$JOBS"
  # Ipopt's Fortran/MUMPS internals are not built with ASan; leak checking would report their
  # allocations, so only memory errors and undefined behaviour in our code fail the run.
  ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-asan --output-on-failure -j"$JOBS"
fi
echo "== all tests passed"
