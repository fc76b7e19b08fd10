// Volumes (paper 4.1): NRRD and raw input, implicit shapes, marching cubes, curvature from the volume, and the
// paper's Figs. 11-12 segmented from volumes.
#include <gtest/gtest.h>

#include <cmath>

#include "basin/error.hpp"
#include "basin/segment.hpp"
#include "basin/shapes.hpp"
#include "test_helpers.hpp"

namespace basin {
namespace {

// segment_with_heights shares segment()'s path: given segment()'s own raw heights it must give the same result.
TEST(SegmentWithHeights, SameAsSegmentForTheMeshOwnHeights) {
  ShapeOptions so;
  so.density = 10;
  const Shape s = make_torus(so);
  const Segmentation a = segment(s.mesh);
  const Topology t = build_topology(s.mesh);
  const Segmentation b = segment_with_heights(s.mesh, raw_vertex_height(t, HeightKind::kTotal));
  EXPECT_EQ(a.vertex_height, b.vertex_height);
  EXPECT_EQ(a.face_labels, b.face_labels);
  EXPECT_EQ(a.region_count(), b.region_count());
}

TEST(SegmentWithHeights, EdgeGraphTakesTheMeanOfItsVertices) {
  const Shape s = make_sparse_cube();
  SegmentOptions o;
  o.graph = GraphKind::kEdge;
  o.smooth = 0;
  std::vector<double> h(s.mesh.n_vertices(), 1.0);
  const Segmentation seg = segment_with_heights(s.mesh, h, o);
  ASSERT_EQ(seg.graph_kind, GraphKind::kEdge);
  for (double x : seg.node_height) EXPECT_EQ(x, 1.0);  // constant in, constant (normalised to 1) out
  EXPECT_EQ(seg.region_count(), 1u);
}

TEST(SegmentWithHeights, RejectsWrongCountOrBadValues) {
  const Shape s = make_sparse_cube();
  EXPECT_THROW(segment_with_heights(s.mesh, std::vector<double>(3, 1.0)), MeshError);
  std::vector<double> h(s.mesh.n_vertices(), 1.0);
  h[2] = std::nan("");
  EXPECT_THROW(segment_with_heights(s.mesh, h), MeshError);
  h[2] = -1;
  EXPECT_THROW(segment_with_heights(s.mesh, h), MeshError);
}

}  // namespace
}  // namespace basin
