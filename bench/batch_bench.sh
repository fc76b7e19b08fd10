#!/usr/bin/env bash
# `basin batch` over many generated meshes with -j 1 and -j 2: median wall time and peak memory of several
# runs, and the ratio -j 2 / -j 1 (issue 6's bar: at most 0.6 on a 2-core machine). Also checks that both give
# byte-identical outputs.
#
#   bench/batch_bench.sh [BASIN] [FILES] [RUNS]     defaults: build/release/tools/basin 200 3
#
# The meshes (20k-50k faces: isosurfaces of the five built-in volumes at resolutions spread over a range, half
# binary PLY, half OBJ) are generated once into $BATCH_BENCH_DIR (default /tmp/basin-batch-bench) and reused.
# The work is the batch default: decimate to 10% (--ratio 0.1), no boundaries kept. Needs GNU time
# (/usr/bin/time, Debian package `time`).
set -euo pipefail
basin=$(realpath "${1:-build/release/tools/basin}")
files=${2:-200}
runs=${3:-3}
dir=${BATCH_BENCH_DIR:-/tmp/basin-batch-bench}
work_flags=(--ratio 0.1)

mkdir -p "$dir/in"
manifest="$dir/manifest-$files.txt"
if [ ! -s "$manifest" ]; then
  echo "generating $files meshes in $dir/in ..." >&2
  shapes=(sphere torus cube cylinder union)
  # Resolution ranges that give 20k-50k faces for each shape.
  lo=(64 75 52 56 70)
  hi=(94 110 80 84 100)
  : > "$dir/gen.txt"
  for ((i = 0; i < files; i++)); do
    s=$((i % 5))
    r=$((lo[s] + (i / 5) * (hi[s] - lo[s]) / ((files + 4) / 5)))
    if ((i % 2)); then ext=obj; bin=; else ext=ply; bin=--binary; fi
    name=$(printf "%s-%03d.%s" "${shapes[s]}" "$i" "$ext")
    echo "$basin decimate --shape ${shapes[s]} --resolution $r $dir/in/$name --ratio 1 -q $bin" >> "$dir/gen.txt"
    echo "in/$name" >> "$dir/manifest.tmp"
  done
  xargs -P 2 -I{} sh -c '{}' < "$dir/gen.txt"
  mv "$dir/manifest.tmp" "$manifest"
fi

median() { sort -n | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
# Wall seconds and peak RSS (largest single process, MB) of one run.
one_run() {
  local j=$1 out="$dir/out-j$1"
  rm -rf "$out"
  /usr/bin/time -v "$basin" batch "$manifest" --out-dir "$out" -j "$j" -q "${work_flags[@]}" 2> "$dir/time.txt" ||
    { cat "$dir/time.txt" >&2; exit 1; }
  local wall rss
  wall=$(awk -F': ' '/Elapsed \(wall clock\)/ {n = split($2, p, ":"); s = 0; for (i = 1; i <= n; i++) s = s * 60 + p[i]; print s}' "$dir/time.txt")
  rss=$(awk -F': ' '/Maximum resident set size/ {printf "%.0f", $2 / 1024}' "$dir/time.txt")
  echo "$wall $rss"
}

echo "load before: $(uptime | sed 's/.*load average: //')" >&2
: > "$dir/j1.txt"
: > "$dir/j2.txt"
for ((k = 1; k <= runs; k++)); do
  # Alternate the order so a change in the machine's load hits both alike.
  if ((k % 2)); then order="1 2"; else order="2 1"; fi
  for j in $order; do
    r=$(one_run "$j")
    echo "$r" >> "$dir/j$j.txt"
    echo "run $k -j $j: wall ${r% *} s, peak ${r#* } MB" >&2
  done
done
echo "load after: $(uptime | sed 's/.*load average: //')" >&2

if ! diff -r -q -x batch.csv -x .basin-batch "$dir/out-j1" "$dir/out-j2" > /dev/null; then
  echo "FAIL: -j 1 and -j 2 outputs differ" >&2
  exit 1
fi
w1=$(cut -d' ' -f1 "$dir/j1.txt" | median)
w2=$(cut -d' ' -f1 "$dir/j2.txt" | median)
m1=$(cut -d' ' -f2 "$dir/j1.txt" | median)
m2=$(cut -d' ' -f2 "$dir/j2.txt" | median)
faces=$(awk -F, 'NR > 1 {print $3}' "$dir/out-j1/batch.csv" | sort -n | awk '{a[NR]=$1} END {print a[1] "-" a[NR]}')
ratio=$(awk -v a="$w2" -v b="$w1" 'BEGIN {printf "%.2f", a / b}')
echo "$files files of $faces faces, decimated to 10%; $runs runs each"
echo "| jobs | median wall | peak memory (largest process) |"
echo "|---:|---:|---:|"
echo "| -j 1 | $w1 s | $m1 MB |"
echo "| -j 2 | $w2 s | $m2 MB |"
echo "ratio -j 2 / -j 1: $ratio (bar 0.6); outputs identical"
