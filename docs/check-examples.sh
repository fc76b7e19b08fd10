#!/usr/bin/env bash
# Compiles and runs the C++, C and Python examples of README.md, and the two CLI lines beside them, against a
# build tree, so that the entry page stays true. Needs the CLI, the shared libraries and the Python module:
#   cmake --build build/release --target basin basin_python basin_seg_shared basin_decimate_shared basin_c_shared
#   docs/check-examples.sh [BUILD_DIR]          # default build/release
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
build=$(cd "${1:-build/release}" && pwd)
basin=$build/tools/basin
# The python the module was built for (CMake's), unless PYTHON says otherwise; it needs numpy.
python=${PYTHON:-$(sed -n 's/^_Python_EXECUTABLE:INTERNAL=//p' "$build/CMakeCache.txt")}
python=${python:-python3}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# The first fenced block of a language in README.md.
block() { awk -v lang="$1" '$0 == "```" lang {on = 1; next} on && $0 == "```" {exit} on {print}' README.md; }

# Every public include folder of the source tree, and every shared basin library of the build, so the script
# does not depend on how the libraries are split.
includes=()
while IFS= read -r d; do includes+=("-I$d"); done < <(find "$root" -path "$root/build" -prune -o -type d -name include -print)
libs=()
while IFS= read -r f; do libs+=("$f"); done < <(find "$build" -name 'libbasin_*.so' -not -path '*/fuzz/*' | sort)
rpath=$(printf '%s\n' "${libs[@]}" | xargs -n1 dirname | sort -u | paste -sd:)

# A test mesh: the generated CAD-like part as OBJ, written by the Python module.
PYTHONPATH=$build/python "$python" -c "
import basin
V, F, _ = basin.shape('cad-part', density=12, irregular=True, rotate=True)
basin.save('$tmp/part.obj', V, F)"

echo "== C++"
block cpp > "$tmp/example.cpp"
c++ -std=c++17 -O1 -Wall -Wextra -Werror "${includes[@]}" -D_USE_MATH_DEFINES "$tmp/example.cpp" -o "$tmp/example_cpp" \
  "${libs[@]}" -lOpenMeshCore -Wl,-rpath,"$rpath"
"$tmp/example_cpp" "$tmp/part.obj" "$tmp/part-low-cpp.ply"
PYTHONPATH=$build/python "$python" -c "
import basin
V, F = basin.load('$tmp/part-low-cpp.ply'); print('C++: %d faces' % len(F))"

echo "== C"
{
  block c
  cat <<'EOF'
#include <stdio.h>
#include "cube_mesh.h"
int main(void) {
  cube_mesh cube;
  if (cube_mesh_make(16, &cube) != 0) return 1;
  basin_mesh mesh = {cube.positions, BASIN_FLOAT64, 0, cube.vertex_count, cube.indices, cube.face_count};
  int32_t* labels = malloc(cube.face_count * sizeof *labels);
  basin_decimate_result out;
  if (reduce(&mesh, labels, &out) != BASIN_OK) {
    fprintf(stderr, "%s\n", basin_last_error());
    return 1;
  }
  printf("C: %zu -> %zu faces\n", cube.face_count, out.face_count);
  basin_decimate_result_free(&out);
  free(labels);
  cube_mesh_free(&cube);
  return 0;
}
EOF
} > "$tmp/example.c"
cc -std=c99 -Wall -Werror "-I$root/tests/consumer" "${includes[@]}" "$tmp/example.c" -o "$tmp/example_c" \
  "${libs[@]}" -Wl,-rpath,"$rpath"
"$tmp/example_c"

echo "== Python"
block python > "$tmp/example.py"
(cd "$tmp" && PYTHONPATH=$build/python "$python" example.py)
PYTHONPATH=$build/python "$python" -c "
import basin
V, F = basin.load('$tmp/part-low.ply'); print('Python: %d faces' % len(F))"

echo "== CLI"
# The `basin ...` lines of README.md that run on part.obj, with basin the built CLI.
while IFS= read -r line; do
  echo "\$ $line"
  (cd "$tmp" && eval "\"\$basin\" ${line#basin }")
done < <(grep -E '^basin (segment|decimate) part\.obj ' README.md)
echo "check-examples: all README examples ran"
