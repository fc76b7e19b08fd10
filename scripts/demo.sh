#!/usr/bin/env bash
# The run command (README): builds the CLI if needed and runs the whole job on a built-in CAD-like part.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build/release -j"$(nproc 2>/dev/null || echo 2)" --target basin >/dev/null
exec build/release/tools/basin demo --out-dir "${1:-demo-out}"
