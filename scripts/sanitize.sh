#!/usr/bin/env bash
# Builds the libraries, the CLI and the test suite with AddressSanitizer and
# UndefinedBehaviorSanitizer in ./build-asan (no app, no benchmarks: they add build time and the
# suite does not run them) and runs the whole suite there. Any ASan or UBSan report fails the test
# that met it. CI runs this after the Release build (.ci/run).
#
#   scripts/sanitize.sh [extra cmake arguments]
set -euo pipefail
cd "$(dirname "$0")/.."
build=build-asan
start=$SECONDS
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSM_SANITIZE=ON \
  -DSM_BUILD_APP=OFF -DSM_BUILD_BENCH=OFF "$@" >/dev/null
cmake --build "$build" -j "$(nproc)"
echo "sanitize: build took $((SECONDS - start)) s"

# detect_leaks: the suite must not leak either. A UBSan report aborts (and prints its stack).
export ASAN_OPTIONS="${ASAN_OPTIONS:-}${ASAN_OPTIONS:+:}detect_leaks=1:abort_on_error=1"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-}${UBSAN_OPTIONS:+:}print_stacktrace=1:halt_on_error=1"
test_start=$SECONDS
(cd "$build" && ctest --output-on-failure -j "$(nproc)" --timeout 1800)
echo "sanitize: the suite took $((SECONDS - test_start)) s; everything took $((SECONDS - start)) s"
