#!/usr/bin/env bash
# Fuzz smoke run (CI, from scripts/test.sh): builds the libFuzzer targets of fuzz/ with clang in build/fuzz
# (ASan + UBSan + coverage over the whole library), generates the seed corpus from the built-in shapes, and runs
# every target for a bounded time. Any finding (crash, sanitizer report, broken invariant, timeout, out of
# memory) fails the run; its input is kept in build/fuzz/findings/<target>/.
#
#   BASIN_FUZZ_SECONDS  seconds per target (default 10)
#   BASIN_FUZZ_BUILD    build directory (default build/fuzz)
#   BASIN_FUZZ_TARGETS  space-separated subset of targets (default: all fuzz_* executables but the corpus tool)
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v clang++ >/dev/null 2>&1; then
  echo "fuzz-smoke: clang++ not found (scripts/install-deps.sh installs it); fuzz smoke run skipped"
  exit 0
fi
build=${BASIN_FUZZ_BUILD:-build/fuzz}
seconds=${BASIN_FUZZ_SECONDS:-10}
jobs=$(nproc 2>/dev/null || echo 2)

# -O1 -g: the usual fuzzing trade of speed against build time and readable stack traces; asserts stay on.
CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS=-O1 \
  -DBASIN_BUILD_FUZZ=ON -DBASIN_BUILD_TESTS=OFF -DBASIN_BUILD_BENCH=OFF -DCMAKE_DISABLE_FIND_PACKAGE_OpenMP=ON >/dev/null
cmake --build "$build" --target fuzzers -j"$jobs"

corpus="$build/corpus"
rm -rf "$corpus"
"$build/fuzz/fuzz_make_corpus" "$corpus"

if [ -n "${BASIN_FUZZ_TARGETS:-}" ]; then
  read -r -a targets <<<"$BASIN_FUZZ_TARGETS"
else
  targets=()
  for exe in "$build"/fuzz/fuzz_*; do
    name=$(basename "$exe")
    [ -x "$exe" ] && [ "$name" != fuzz_make_corpus ] && targets+=("$name")
  done
fi

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:symbolize=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
passed=0
failed=()
for t in "${targets[@]}"; do
  findings="$build/findings/$t"
  mkdir -p "$findings" "$corpus/$t"
  log="$build/findings/$t.log"
  echo "fuzz-smoke: $t for ${seconds}s"
  if "$build/fuzz/$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=16384 \
      -artifact_prefix="$findings/" -print_final_stats=1 "$corpus/$t" >"$log" 2>&1; then
    grep -E "^stat::number_of_executed_units|^stat::new_units_added" "$log" | tr '\n' ' ' || true
    echo
    passed=$((passed + 1))
  else
    echo "fuzz-smoke: $t FOUND A PROBLEM (input in $findings/, log $log):"
    grep -E "ERROR|SUMMARY|runtime error|invariant|Test unit written" "$log" | head -20 || tail -30 "$log"
    failed+=("$t")
  fi
done
echo "fuzz-smoke: $passed passed, ${#failed[@]} failed"
[ ${#failed[@]} -eq 0 ]
