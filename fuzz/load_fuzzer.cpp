// Fuzz target for one mesh loader: the input is the whole file, loaded through the public path
// (basin::load_mesh, which picks the reader by extension), then welded. Built once per format with
// BASIN_FUZZ_FORMAT set to its extension (fuzz/CMakeLists.txt). Throwing basin::Error is the expected
// answer to bad input; anything else (a crash, a sanitizer report, another exception, a broken invariant
// of a mesh that did load) is a finding.
#include <cmath>
#include <cstdint>

#include "basin/error.hpp"
#include "basin/io.hpp"
#include "fuzz_common.hpp"

#ifndef BASIN_FUZZ_FORMAT
#error "BASIN_FUZZ_FORMAT must name the extension, e.g. \"obj\""
#endif

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace basin;
  const std::string& path = fuzz::scratch_path(BASIN_FUZZ_FORMAT);
  if (!fuzz::write_scratch(path, data, size)) return 0;
  LoadedMesh loaded;
  try {
    loaded = load_mesh(path);
  } catch (const Error&) {
    return 0;
  }
  const Mesh& m = loaded.mesh;
  if (m.n_faces() == 0) fuzz::invariant_failed("load_mesh returned a mesh without faces");
  // Every vertex of the file is in the mesh (isolated ones too) but the STL corners joined on reading and,
  // in a file with attributes, the copies at one position welded (with the unused vertices); and the copies
  // that faces kept apart from the rest have, after them.
  if (m.n_vertices() + loaded.report.stl_joined_vertices + loaded.report.welded_vertices !=
      loaded.report.vertices_read + loaded.report.vertex_copies) {
    fuzz::invariant_failed("vertex count differs from the report");
  }
  // Attributes, where there are any, name a wedge for every corner.
  const CornerAttributes& a = loaded.attributes;
  if (!a.empty()) {
    if (a.corners.size() != 3 * m.n_faces()) fuzz::invariant_failed("attributes do not cover every corner");
    for (int32_t w : a.corners) {
      if (w < 0 || static_cast<size_t>(w) >= a.wedge_count()) fuzz::invariant_failed("a corner's wedge is out of range");
    }
    for (float x : a.values) {
      if (!std::isfinite(x)) fuzz::invariant_failed("an attribute value is not finite");
    }
  }
  for (auto v : m.vertices()) {
    const Vec3& p = m.point(v);
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) {
      fuzz::invariant_failed("a loaded vertex is not finite");
    }
  }
  // Welding at a tolerance relative to the size, as --weld does.
  MeshArrays arrays = to_arrays(m);
  weld_vertices(arrays, 1e-3 * bbox_diagonal(m));
  for (int32_t i : arrays.triangles) {
    if (i < 0 || static_cast<size_t>(i) >= arrays.vertex_count()) fuzz::invariant_failed("weld left a bad index");
  }
  try {
    (void)from_arrays(arrays);
  } catch (const Error&) {
    fuzz::invariant_failed("from_arrays refused welded arrays of a loaded mesh");
  }
  return 0;
}
