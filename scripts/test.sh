#!/usr/bin/env bash
# The test command (README): installs what is missing, then configures, builds and runs every test twice:
# a normal Release build and an AddressSanitizer + UndefinedBehaviorSanitizer build; then the fuzz smoke run.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
jobs=$(nproc 2>/dev/null || echo 2)

cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release -DBASIN_WERROR=ON
cmake --build build/release -j"$jobs"
ctest --test-dir build/release --output-on-failure -j"$jobs"

if [ "${BASIN_SKIP_SANITIZE:-0}" != 1 ]; then
  cmake -S . -B build/asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBASIN_SANITIZE=ON -DBASIN_BUILD_BENCH=OFF -DBASIN_WERROR=ON
  cmake --build build/asan -j"$jobs"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build/asan --output-on-failure -j"$jobs"
fi

# Fuzz smoke run: every fuzz target for a few seconds under ASan + UBSan (skipped when clang is missing).
if [ "${BASIN_SKIP_FUZZ:-0}" != 1 ]; then
  ./scripts/fuzz-smoke.sh
else
  echo "test.sh: BASIN_SKIP_FUZZ=1, fuzz smoke run skipped"
fi
