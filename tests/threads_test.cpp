// The parallel passes (heights, topology lists, watershed exits, merge pairs, face labels, decimation costs)
// must give the same result for any thread count: each deals its work out in a way that does not change what is
// computed or in what order it is combined.
#include <gtest/gtest.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "basin/decimate.hpp"
#include "basin/segment.hpp"
#include "basin/internal/threads.hpp"
#include "basin/shapes.hpp"

namespace basin {
namespace {

#ifdef _OPENMP
// Runs f with n OpenMP threads, restoring the previous count.
template <class F>
auto with_threads(int n, F f) {
  const int before = omp_get_max_threads();
  omp_set_num_threads(n);
  auto out = f();
  omp_set_num_threads(before);
  return out;
}

// A part large enough that every parallel pass runs in parallel (kParallelMinElements).
const Mesh& part() {
  static const Mesh m = [] {
    ShapeOptions o;
    o.density = 64;
    o.irregular = true;
    o.rotate = true;
    return make_cad_part(o).mesh;
  }();
  return m;
}

TEST(Threads, SegmentationDoesNotDependOnTheThreadCount) {
  ASSERT_GT(part().n_vertices(), 3u * kParallelMinElements / 2);
  for (HeightKind height : {HeightKind::kTotal, HeightKind::kConcave, HeightKind::kCovariance}) {
    for (GraphKind graph : {GraphKind::kVertex, GraphKind::kEdge}) {
      SegmentOptions o;
      o.height = height;
      o.graph = graph;
      const std::string what = std::string(to_string(height)) + " " + to_string(graph);
      const Segmentation one = with_threads(1, [&] { return segment(part(), o); });
      const Segmentation many = with_threads(3, [&] { return segment(part(), o); });
      EXPECT_EQ(one.vertex_height, many.vertex_height) << what;
      EXPECT_EQ(one.node_height, many.node_height) << what;
      EXPECT_EQ(one.basins.label, many.basins.label) << what;
      ASSERT_EQ(one.hierarchy.adjacency.size(), many.hierarchy.adjacency.size()) << what;
      for (size_t i = 0; i < one.hierarchy.adjacency.size(); ++i) {
        const BasinAdjacency &a = one.hierarchy.adjacency[i], &b = many.hierarchy.adjacency[i];
        ASSERT_TRUE(a.a == b.a && a.b == b.b && a.spill == b.spill && a.low == b.low) << what << " pair " << i;
      }
      EXPECT_EQ(one.face_labels, many.face_labels) << what;
      EXPECT_EQ(one.vertex_labels, many.vertex_labels) << what;
      EXPECT_EQ(one.topology->vv, many.topology->vv) << what;
      EXPECT_EQ(one.topology->vf, many.topology->vf) << what;
      if (height == HeightKind::kTotal) {
        EXPECT_GT(one.regions.size(), 1u) << what;  // a real cut was compared
      }
    }
  }
}

TEST(Threads, DecimationDoesNotDependOnTheThreadCount) {
  DecimateOptions o;
  o.ratio = 0.1;
  auto run = [&] {
    Mesh m = part();
    decimate(m, o);
    m.garbage_collection();
    return m;
  };
  const Mesh one = with_threads(1, run);
  const Mesh many = with_threads(3, run);
  ASSERT_EQ(one.n_faces(), many.n_faces());
  ASSERT_EQ(one.n_vertices(), many.n_vertices());
  for (auto v : one.vertices()) ASSERT_EQ(one.point(v), many.point(Mesh::VertexHandle(v.idx()))) << v.idx();
  for (auto f : one.faces()) {
    auto a = one.cfv_iter(f);
    auto b = many.cfv_iter(Mesh::FaceHandle(f.idx()));
    for (int k = 0; k < 3; ++k, ++a, ++b) ASSERT_EQ(a->idx(), b->idx()) << "face " << f.idx();
  }
}
#else
TEST(Threads, SegmentationDoesNotDependOnTheThreadCount) { GTEST_SKIP() << "built without OpenMP"; }
#endif

}  // namespace
}  // namespace basin
