// Fuzz target: decimate-after-segment on arbitrary small meshes (fuzz/mesh_input.hpp gives the byte format):
// the mesh is built with from_arrays' validation, segmented (features or parts mode) and decimated with the
// segmentation's labels under the policy the input picks. basin::Error is an expected answer; a crash, a
// sanitizer report or a broken invariant (a face without a label, an output index out of range, more faces
// out than in) is a finding.
#include <cmath>
#include <cstdint>

#include "basin/decimate.hpp"
#include "basin/error.hpp"
#include "basin/parts.hpp"
#include "basin/segment.hpp"
#include "fuzz_common.hpp"
#include "mesh_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace basin;
  fuzz::MeshInput in;
  if (!fuzz::decode_mesh_input(data, size, in)) return 0;
  Mesh mesh;
  try {
    mesh = from_arrays(in.arrays);
  } catch (const Error&) {
    return 0;
  }
  if (mesh.n_faces() == 0) return 0;
  Segmentation seg;
  try {
    seg = in.parts ? segment_parts(mesh, in.segment) : segment(mesh, in.segment);
  } catch (const Error&) {
    // A mesh segment refuses (coordinates beyond its range) still goes through decimate, without labels.
    DecimateOptions o = in.decimate;
    o.policy = BoundaryPolicy::kNone;
    try {
      (void)decimate(mesh, o);
    } catch (const Error&) {
    }
    return 0;
  }
  if (seg.face_labels.size() != mesh.n_faces()) fuzz::invariant_failed("face label count differs from faces");
  for (int32_t l : seg.face_labels) {
    if (l < 0 || static_cast<size_t>(l) >= seg.region_count()) fuzz::invariant_failed("face label out of range");
  }
  if (seg.vertex_labels.size() != mesh.n_vertices()) fuzz::invariant_failed("vertex label count differs");

  DecimateOptions o = in.decimate;
  if (in.vertex_labels) {
    o.vertex_labels = seg.vertex_labels;
  } else {
    o.face_labels = seg.face_labels;
  }
  const size_t faces_before = mesh.n_faces();
  DecimateReport r;
  try {
    r = decimate(mesh, o);
  } catch (const Error&) {
    return 0;
  }
  if (mesh.n_faces() > faces_before || r.faces_after != mesh.n_faces()) {
    fuzz::invariant_failed("decimate reported or produced the wrong face count");
  }
  if (!o.face_labels.empty() && r.face_labels.size() != mesh.n_faces()) {
    fuzz::invariant_failed("decimate's face labels do not match its faces");
  }
  for (auto f : mesh.faces()) {
    for (auto v : mesh.fv_range(f)) {
      if (!v.is_valid() || static_cast<size_t>(v.idx()) >= mesh.n_vertices()) {
        fuzz::invariant_failed("decimated face uses a vertex out of range");
      }
    }
  }
  return 0;
}
