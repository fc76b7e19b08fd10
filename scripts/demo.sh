#!/usr/bin/env bash
# The run command (README): builds the CLI if needed and runs the whole job on a built-in CAD-like part:
# segmentation, decimation that keeps the region boundaries, and the comparison with plain decimation
# (report.md and pictures in <out>/compare/).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build/release -j"$(nproc 2>/dev/null || echo 2)" --target basin >/dev/null
out="${1:-demo-out}"
build/release/tools/basin demo --out-dir "$out"
build/release/tools/basin compare --out-dir "$out/compare"
