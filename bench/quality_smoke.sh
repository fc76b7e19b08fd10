#!/usr/bin/env bash
# ctest quality_smoke: runs `quality` on corpus_smoke.tsv at one ratio and checks the CSV's header and rows.
# Usage: quality_smoke.sh QUALITY_BINARY MANIFEST OUT_DIR
set -euo pipefail
quality=$1 manifest=$2 out=$3
rm -rf "$out"
"$quality" --manifest "$manifest" --out "$out" --ratios 0.1 --samples 2000 >"$out.log" 2>&1 || {
  cat "$out.log"
  exit 1
}
csv=$out/quality.csv
want='mesh,kind,faces_in,regions,ratio,target,method,faces,stop,hausdorff,hausdorff_in_out,hausdorff_out_in,rms,rms_in_out,rms_out_in,normal_mean_deg,normal_p95_deg,crease_kept,boundary_kept,uv_p95,normal_error_p95,seconds,note,vertices,boundary_needs'
got=$(head -n 1 "$csv")
[[ $got == "$want" ]] || { echo "CSV header: $got"; echo "expected:   $want"; exit 1; }
rows=$(tail -n +2 "$csv" | wc -l)
# The cube: one row per method but the two with attributes; the textured sphere: all eight.
[[ $rows == 14 ]] || { echo "expected 14 rows (6 for the cube, 8 for the sphere), got $rows"; cat "$csv"; exit 1; }
for method in plain lock preserve meshopt meshopt-regions openmesh textured meshopt-uv; do
  # Each method measured: a Hausdorff distance in column 10.
  awk -F, -v m="$method" '$7 == m && $10 != "" { found = 1 } END { exit !found }' "$csv" ||
    { echo "no measured row for $method"; cat "$csv"; exit 1; }
done
for method in textured meshopt-uv; do
  # With attributes: a UV error in column 20, on the sphere only.
  awk -F, -v m="$method" '$7 == m && $1 == "textured-sphere" && $20 != "" { found = 1 } END { exit !found }' "$csv" ||
    { echo "no UV error for $method"; cat "$csv"; exit 1; }
done
# The cube's six sides are its regions: its boundary needs its 8 corners at least, on every row (the last column;
# the notes before it have no comma on these meshes), and each measured row has an output vertex count.
awk -F, '$1 == "cube-8" && !($NF >= 8) { bad = 1 } $10 != "" && $(NF - 1) == "" { bad = 1 } END { exit bad }' \
  <(tail -n +2 "$csv") || { echo "boundary_needs or vertices missing"; cat "$csv"; exit 1; }
grep -q '^## Summary' "$out/quality.md" || { echo "no summary in quality.md"; exit 1; }
# A label file in the manifest (labels=PATH under --shared): the cube's faces in two halves, so two regions.
faces=$(awk -F, '$1 == "cube-8" { print $3; exit }' "$csv")
mkdir -p "$out/shared"
awk -v n="$faces" 'BEGIN { for (i = 0; i < n; ++i) print (i < n / 2 ? 0 : 1) }' >"$out/shared/cube.labels"
printf 'cube-8\tshape:cube:8:irregular,rotate\tgenerated\tlabels=cube.labels\n' >"$out/labelled.tsv"
"$quality" --manifest "$out/labelled.tsv" --shared "$out/shared" --out "$out/labelled" --ratios 0.1 --samples 2000 \
  --methods plain,preserve >"$out.log" 2>&1 || { cat "$out.log"; exit 1; }
awk -F, 'NR > 1 && $4 != 2 { bad = 1 } END { exit bad || NR != 3 }' "$out/labelled/quality.csv" ||
  { echo "the label file's two regions are not in the table"; cat "$out/labelled/quality.csv"; exit 1; }
# One label too few: the run stops with a message naming the file.
head -n -1 "$out/shared/cube.labels" >"$out/shared/short.labels"
sed 's/cube.labels/short.labels/' "$out/labelled.tsv" >"$out/short.tsv"
if "$quality" --manifest "$out/short.tsv" --shared "$out/shared" --out "$out/short" --ratios 0.1 >"$out.log" 2>&1; then
  echo "a label file of the wrong length was taken"; exit 1
fi
grep -q "short.labels: $((faces - 1)) labels for the $faces faces" "$out.log" ||
  { echo "no message naming the short label file:"; cat "$out.log"; exit 1; }
echo "quality_smoke: ok"
