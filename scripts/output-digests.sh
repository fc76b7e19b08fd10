#!/usr/bin/env bash
# Prints a SHA-256 per output file of a fixed set of runs: `basin demo` on every built-in shape (two densities),
# the comparison report's meshes, and segment + decimate (none, lock, preserve) on the benchmark meshes and on
# ../shared/meshes where present. Run it on two builds and diff the lists to show a change alters no output:
#   scripts/output-digests.sh build/release/tools/basin > after.txt
# Timings are stripped from the JSON reports before hashing; everything else is hashed as written.
set -euo pipefail
basin="${1:-build/release/tools/basin}"
basin="$(cd "$(dirname "$basin")" && pwd)/$(basename "$basin")"
top="$(cd "$(dirname "$0")/.." && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$work"

for shape in cube sparse-cube cylinder sphere torus cad-part; do
  for density in 12 40; do
    "$basin" demo --shape "$shape" --density "$density" --out-dir "demo-$shape-$density" >/dev/null
  done
done
"$basin" demo --out-dir demo-parts --mode parts >/dev/null

run_mesh() {  # name, input
  local name="$1" in="$2"
  "$basin" segment "$in" "seg-$name.ply" --face-labels "seg-$name.txt" --json "seg-$name.json" -q
  "$basin" segment "$in" "parts-$name.ply" --mode parts --face-labels "parts-$name.txt" -q
  "$basin" decimate "$in" "dec-$name-none.ply" --ratio 0.05 --json "dec-$name-none.json" -q
  for policy in lock preserve; do
    "$basin" decimate "$in" "dec-$name-$policy.ply" --ratio 0.05 --preserve-boundaries "$policy" \
      --write-labels "dec-$name-$policy.txt" --json "dec-$name-$policy.json" -q
  done
}
# The benchmark meshes: the demo generator's shapes, irregular and rotated, at the benchmark's middle size.
for shape in cube sphere torus cad-part; do
  "$basin" demo --shape "$shape" --density 100 --out-dir "bench-$shape" >/dev/null
  run_mesh "bench-$shape" "bench-$shape/$shape.ply"
done
shared="$top/../shared/meshes"
if [ -d "$shared" ]; then
  for m in fandisk.obj rocker-arm.obj featuretype.off camelhead.off chamfer-cube.off cad/box.STL cad/round.stl; do
    [ -f "$shared/$m" ] && run_mesh "$(basename "$m" | tr . -)" "$shared/$m"
  done
fi
"$basin" compare --out-dir compare >/dev/null

# Timings differ run to run: drop every JSON member whose name says it is a time, and the work folder's path.
WORK="$work" python3 - <<'PY'
import json, os, pathlib
def strip(v):
    if isinstance(v, dict):
        return {k: strip(x) for k, x in v.items()
                if not (k.startswith("timing") or k.endswith("_s") or "seconds" in k or k.endswith("time"))}
    if isinstance(v, list):
        return [strip(x) for x in v]
    if isinstance(v, str):
        return v.replace(os.environ["WORK"], ".")
    return v
for p in pathlib.Path(".").rglob("*.json"):
    p.write_text(json.dumps(strip(json.loads(p.read_text())), sort_keys=True, indent=1))
PY
find . -type f ! -name '*.png' ! -name '*.md' -print0 | sort -z | xargs -0 sha256sum
