// Segmentation on real meshes from ../shared/meshes (skipped where that folder is absent).
#include <gtest/gtest.h>

#include <cmath>

#include "basin/io.hpp"
#include "basin/segment.hpp"
#include "test_helpers.hpp"

namespace basin {
namespace {

// Fraction of the edges sharper than `angle_deg` whose two faces lie in different regions.
double sharp_edges_on_boundaries(const Segmentation& s, double angle_deg, size_t* sharp_count = nullptr) {
  const Topology& t = *s.topology;
  const double limit = angle_deg * 3.14159265358979 / 180;
  size_t sharp = 0, split = 0;
  for (int32_t e = 0; e < t.edge_count; ++e) {
    if (t.edge_angle(e) <= limit) continue;
    ++sharp;
    split += s.face_labels[t.edge_face[2 * e]] != s.face_labels[t.edge_face[2 * e + 1]];
  }
  if (sharp_count) *sharp_count = sharp;
  return sharp ? static_cast<double>(split) / sharp : 1.0;
}

TEST(SegmentReal, FandiskCreasesBecomeRegionBoundaries) {
  BASIN_REQUIRE_SHARED_MESH(path, "fandisk.obj");
  const LoadedMesh m = load_mesh(path);
  const Segmentation s = segment(m.mesh);
  size_t sharp = 0;
  const double kept = sharp_edges_on_boundaries(s, 60, &sharp);
  std::printf("[fandisk] default options: %zu regions, %.1f%% of %zu edges sharper than 60 deg lie between regions\n",
              s.region_count(), 100 * kept, sharp);
  EXPECT_GE(kept, 0.90);
  EXPECT_LE(s.region_count(), 40u);
  EXPECT_GE(s.region_count(), 10u);  // fandisk has more than ten smooth patches
}

TEST(SegmentReal, EveryFaceLabelledAndCountFallsWithThreshold) {
  for (const char* name : {"fandisk.obj", "rocker-arm.obj", "featuretype.off", "chamfer-cube.off", "stanford-bunny.obj",
                           "fertility.off", "camelhead.off", "armadillo.obj"}) {
    BASIN_REQUIRE_SHARED_MESH(path, name);
    const LoadedMesh m = load_mesh(path);
    SegmentOptions o;
    o.threshold = 0;
    o.min_depth = 0;
    Segmentation s = segment(m.mesh, o);
    size_t previous = s.region_count();
    for (double t : {0.02, 0.05, 0.1, 0.2, 0.4}) {
      recut(s, t, 0, 0);
      ASSERT_EQ(s.face_labels.size(), m.mesh.n_faces()) << name;
      for (int32_t l : s.face_labels) ASSERT_TRUE(l >= 0 && l < static_cast<int32_t>(s.region_count())) << name;
      EXPECT_LE(s.region_count(), previous) << name << " T " << t;
      previous = s.region_count();
    }
    EXPECT_LT(previous, static_cast<size_t>(s.basins.count)) << name;
    // Vertices no face uses (the bunny has 1,113) get -1; all others a region.
    for (auto v : m.mesh.vertices()) {
      EXPECT_EQ(s.vertex_labels[v.idx()] < 0, m.mesh.is_isolated(v)) << name << " vertex " << v.idx();
    }
  }
}

}  // namespace
}  // namespace basin
