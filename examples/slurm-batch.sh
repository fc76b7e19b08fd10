#!/usr/bin/env bash
# The work of `basin batch` as a Slurm array job: task i decimates the i-th input of the manifest (counting
# entries as basin batch does: blank lines and '#' comments skipped, relative paths relative to the manifest's
# folder) into OUT_DIR/<input's path relative to the manifest's folder> as basin batch names it (an input
# outside that folder: OUT_DIR/<its absolute path>), with a JSON report beside it. Submit one task per entry,
# at most 50 running at once:
#
#   n=$(grep -cv -e '^[[:space:]]*$' -e '^[[:space:]]*#' manifest.txt)
#   sbatch --array=1-"$n"%50 examples/slurm-batch.sh manifest.txt out --ratio 0.1 --preserve-boundaries
#
# Everything after OUT_DIR goes to `basin decimate`. Resubmitting the same array skips the tasks whose output
# is newer than their input (outputs are written atomically, so an output that exists is complete); delete the
# outputs to redo them after changing flags. BASIN names the binary (default: basin on PATH). Without Slurm,
# one task runs as: SLURM_ARRAY_TASK_ID=3 examples/slurm-batch.sh manifest.txt out
#
#SBATCH --job-name=basin-batch
#SBATCH --cpus-per-task=1
#SBATCH --mem=4G
#SBATCH --time=00:30:00
#SBATCH --output=slurm-%A_%a.log
set -euo pipefail
manifest=${1:?usage: slurm-batch.sh MANIFEST OUT_DIR [basin decimate flags]}
out_dir=${2:?usage: slurm-batch.sh MANIFEST OUT_DIR [basin decimate flags]}
shift 2
task=${SLURM_ARRAY_TASK_ID:?not an array task (set SLURM_ARRAY_TASK_ID)}
basin=${BASIN:-basin}

input=$(grep -v -e '^[[:space:]]*$' -e '^[[:space:]]*#' "$manifest" | sed -n "${task}p" |
  sed -e 's/^[[:space:]]*//' -e 's/[[:space:]]*$//')
if [ -z "$input" ]; then
  echo "slurm-batch: $manifest has no entry $task" >&2
  exit 2
fi
case $input in
  /*) ;;
  *) input=$(dirname "$manifest")/$input ;;
esac
# The input's folders mirrored under OUT_DIR, by path alone (GNU realpath: -s keeps symlinks, -m needs no file).
absolute=$(realpath -ms -- "$input")
root=$(realpath -ms -- "$(dirname -- "$manifest")")
case $absolute in
  "$root"/*) output=$out_dir/${absolute#"$root"/} ;;
  *) output=$out_dir/${absolute#/} ;;
esac
mkdir -p -- "$(dirname -- "$output")"
if [ -s "$output" ] && [ "$output" -nt "$input" ]; then
  echo "slurm-batch: $output is up to date" >&2
  exit 0
fi
# The library's OpenMP passes use the task's cores, not the node's.
export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}
exec "$basin" decimate "$input" "$output" --json "$output.json" -q "$@"
