#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz) with Clang, ASan and UBSan in ./build-fuzz, writes
# their generated seed corpora, and runs each target for SECONDS (default: $FUZZ_SECONDS, else 30)
# over the generated corpus and the committed one (tests/fuzz/corpus/<target>: hand-made
# real-style and hostile files, one per finding it guards). Fails on any crash, sanitizer report,
# leak, timeout or allocation over 1 GiB, printing the reproducer. A long local run:
# `scripts/fuzz.sh 3600` (new inputs libFuzzer finds go to build-fuzz/corpus, not the committed
# folders; copy a small, telling one there by hand when it guards a fix).
#
#   scripts/fuzz.sh [SECONDS]
#   rerun a finding:  build-fuzz/tests/fuzz/<target> <reproducer>
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-${FUZZ_SECONDS:-30}}"
build=build-fuzz
targets=(fuzz_document fuzz_journal fuzz_oplog fuzz_ply fuzz_interop fuzz_inputs)

start=$SECONDS
CC=clang CXX=clang++ cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_C_FLAGS=-g -DCMAKE_CXX_FLAGS=-g \
  -DSM_BUILD_FUZZERS=ON -DSM_BUILD_TESTS=ON -DSM_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" -j "$(nproc)" --target sm_fuzzers
echo "fuzz: build took $((SECONDS - start)) s"

corpus="$build/corpus"
"$build/tests/fuzz/sm_fuzz_make_corpus" "$corpus"

# A UBSan report aborts like an ASan one; libFuzzer itself checks leaks after each input.
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-}${UBSAN_OPTIONS:+:}print_stacktrace=1:halt_on_error=1"
export ASAN_OPTIONS="${ASAN_OPTIONS:-}${ASAN_OPTIONS:+:}detect_leaks=1"

# One target per core at a time; each gets its own SECONDS.
parallel=$(nproc)
run_target() {
  local target=$1 artifacts="$build/artifacts/$1" log="$build/logs/$1.log"
  local args=(-max_total_time="$seconds" -rss_limit_mb=2048 -malloc_limit_mb=1024 -timeout=10
              -print_final_stats=1 -artifact_prefix="$artifacts/")
  case "$target" in
    fuzz_oplog) args+=(-dict=tests/fuzz/oplog.dict) ;;
    fuzz_ply) args+=(-dict=tests/fuzz/ply.dict) ;;
    fuzz_interop) args+=(-dict=tests/fuzz/interop.dict) ;;
    fuzz_inputs) args+=(-dict=tests/fuzz/inputs.dict) ;;
  esac
  local rc=0
  # The first folder takes what libFuzzer finds; the committed one only seeds.
  local seeds=()
  [ -d "tests/fuzz/corpus/$target" ] && seeds=("tests/fuzz/corpus/$target")
  "$build/tests/fuzz/$target" "${args[@]}" "$corpus/$target" "${seeds[@]}" >"$log" 2>&1 || rc=$?
  echo "$rc" >"$build/logs/$target.rc"
}

run_start=$SECONDS
mkdir -p "$build/logs"
for target in "${targets[@]}"; do
  mkdir -p "$build/artifacts/$target" "$corpus/$target"
  rm -f "$build/logs/$target.rc"
  echo "fuzz: $target for ${seconds} s (log: $build/logs/$target.log)"
  run_target "$target" &
  while [ "$(jobs -rp | wc -l)" -ge "$parallel" ]; do wait -n || true; done
done
wait

failed=()
for target in "${targets[@]}"; do
  log="$build/logs/$target.log"
  rc=$(cat "$build/logs/$target.rc" 2>/dev/null || echo missing)
  if [ "$rc" = 0 ]; then
    echo "fuzz: $target: $(grep -E '^stat::number_of_executed_units' "$log" | sed 's/.*: *//') runs, no findings"
    continue
  fi
  failed+=("$target")
  echo "fuzz: $target FAILED (exit $rc); the end of its log:" >&2
  tail -n 60 "$log" >&2
  reproducer=$(grep -oE 'Test unit written to .*' "$log" | tail -n 1 | sed 's/^Test unit written to //' || true)
  if [ -n "$reproducer" ]; then
    echo "fuzz: reproducer: $reproducer  (rerun: $build/tests/fuzz/$target $reproducer)" >&2
  else
    echo "fuzz: no reproducer was written; see $log" >&2
  fi
done
echo "fuzz: running took $((SECONDS - run_start)) s; everything took $((SECONDS - start)) s"

if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: failed: ${failed[*]}" >&2
  exit 1
fi
echo "fuzz: no findings"
