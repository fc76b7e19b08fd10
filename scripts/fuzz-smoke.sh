#!/usr/bin/env bash
# Fuzz smoke run (CI, from scripts/test.sh): builds the libFuzzer targets of fuzz/ with clang in build/fuzz
# (ASan + UBSan + coverage over the whole library), generates the seed corpus from the built-in shapes, and runs
# every target for a bounded number of inputs. Any finding (crash, sanitizer report, broken invariant, timeout,
# out of memory) fails the run: the targets take every basin::Error as an expected answer, and anything else,
# basin::InvariantError among them, escapes and is a crash; its input is kept in build/fuzz/findings/<target>/.
#
# The run is reproducible: a fixed seed and a fixed number of inputs make libFuzzer try the same inputs on every
# machine, so CI fails on a finding of the code under test, not of the day's luck. The time cap only shortens
# the run on a slow machine (the inputs tried are then a prefix of the same sequence). For a real search, give
# a random seed and more time: BASIN_FUZZ_SEED=0 BASIN_FUZZ_RUNS=-1 BASIN_FUZZ_SECONDS=600.
#
#   BASIN_FUZZ_RUNS     inputs per target (default 20000; -1: no limit)
#   BASIN_FUZZ_SEED     libFuzzer seed (default 1; 0: random)
#   BASIN_FUZZ_SECONDS  cap in seconds per target (default 20)
#   BASIN_FUZZ_BUILD    build directory (default build/fuzz)
#   BASIN_FUZZ_TARGETS  space-separated subset of targets (default: all fuzz_* executables but the corpus tool)
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v clang++ >/dev/null 2>&1; then
  echo "fuzz-smoke: clang++ not found (scripts/install-deps.sh installs it); fuzz smoke run skipped"
  exit 0
fi
build=${BASIN_FUZZ_BUILD:-build/fuzz}
seconds=${BASIN_FUZZ_SECONDS:-20}
runs=${BASIN_FUZZ_RUNS:-20000}
seed=${BASIN_FUZZ_SEED:-1}
jobs=$(nproc 2>/dev/null || echo 2)

# -O1 -g: the usual fuzzing trade of speed against build time and readable stack traces; asserts stay on.
# OpenMP is on, as in the release build (clang's runtime, libomp), and the targets run with two threads, so the
# fuzzed code is the code users run, parallel regions and all.
CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS=-O1 \
  -DBASIN_BUILD_FUZZ=ON -DBASIN_BUILD_TESTS=OFF -DBASIN_BUILD_BENCH=OFF >/dev/null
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
export OMP_NUM_THREADS=2
passed=0
failed=()
for t in "${targets[@]}"; do
  findings="$build/findings/$t"
  mkdir -p "$findings" "$corpus/$t"
  log="$build/findings/$t.log"
  echo "fuzz-smoke: $t, $runs inputs at most ${seconds}s, seed $seed"
  if "$build/fuzz/$t" -seed="$seed" -runs="$runs" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=16384 \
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
