// The decimator alone, as an asset pipeline links it: index buffers in, the cube's six sides as the region
// labels (no segmentation library), decimation in place to a tenth keeping their boundaries, the counts
// printed.
#include <basin/decimate.hpp>
#include <basin/error.hpp>
#include <basin/mesh.hpp>

#include <cstdio>
#include <set>

#include "cube_mesh.h"

int main() {
  cube_mesh cube;
  if (cube_mesh_make(16, &cube) != 0) return 1;
  try {
    basin::MeshArrays arrays;
    arrays.positions.assign(cube.positions, cube.positions + 3 * cube.vertex_count);
    arrays.triangles.assign(cube.indices, cube.indices + 3 * cube.face_count);
    basin::Mesh mesh = basin::from_arrays(arrays);  // decimated in place
    basin::DecimateOptions options;
    options.ratio = 0.1;
    options.policy = basin::BoundaryPolicy::kPreserve;
    options.face_labels.assign(cube.side, cube.side + cube.face_count);
    const basin::DecimateReport report = basin::decimate(mesh, options);
    const std::set<int32_t> sides(options.face_labels.begin(), options.face_labels.end());
    const std::set<int32_t> kept(report.face_labels.begin(), report.face_labels.end());
    std::printf("regions %zu\n", sides.size());
    std::printf("faces %zu -> %zu (target %zu)\n", report.faces_before, report.faces_after,
                report.target_faces);
    std::printf("regions kept %zu\n", kept.size());
    cube_mesh_free(&cube);
    return 0;
  } catch (const basin::Error& e) {
    std::fprintf(stderr, "consumer_decimate: %s\n", e.what());
    cube_mesh_free(&cube);
    return 1;
  }
}
