// Generates a cube, segments it, decimates it to a tenth keeping the region boundaries, and prints the
// counts.
#include <basin/decimate.hpp>
#include <basin/error.hpp>
#include <basin/segment.hpp>
#include <basin/shapes.hpp>

#include <cstdio>
#include <set>

int main() {
  try {
    basin::Shape cube = basin::make_shape("cube");
    const basin::Segmentation seg = basin::segment(cube.mesh);
    basin::DecimateOptions options;
    options.ratio = 0.1;
    options.policy = basin::BoundaryPolicy::kPreserve;
    options.face_labels = seg.face_labels;
    const basin::DecimateReport report = basin::decimate(cube.mesh, options);
    const std::set<int32_t> kept(report.face_labels.begin(), report.face_labels.end());
    std::printf("regions %zu\n", seg.region_count());
    std::printf("faces %zu -> %zu (target %zu)\n", report.faces_before, report.faces_after,
                report.target_faces);
    std::printf("vertices %zu -> %zu\n", report.vertices_before, report.vertices_after);
    std::printf("regions kept %zu\n", kept.size());
    std::printf("stop %s\n", basin::to_string(report.stop));
    return 0;
  } catch (const basin::Error& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  }
}
