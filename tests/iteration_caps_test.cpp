// Iteration caps and watchdogs: loops whose end depends on the data (descent over heights, merge rounds) fed
// the inputs that could make them spin: NaN and infinite heights, equal heights everywhere, a flat mesh, and
// coordinates so large that normals and areas overflow. Each must end with labels or a basin::Error.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "basin/decimate.hpp"
#include "basin/error.hpp"
#include "basin/merge.hpp"
#include "basin/segment.hpp"
#include "basin/shapes.hpp"
#include "basin/watershed.hpp"
#include "merge_naive.hpp"
#include "test_helpers.hpp"

namespace basin {
namespace {

using test::merge_naive;

TEST(IterationCaps, WatershedRefusesNaNHeights) {
  const Graph g = test::path_graph(5);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(watershed(g, {0.1, nan, 0.3, 0.2, 0.5}), OptionError);
  // The merge loops only compare heights: NaN makes a depth that is never below the threshold, so they end.
  const Basins b = watershed(g, {0.1, 0.4, 0.3, 0.2, 0.5});
  ASSERT_EQ(b.count, 2);
  EXPECT_EQ(merge_naive(g, {0.1, nan, 0.3, 0.2, 0.5}, b, 0.1).size(), 2u);
  const MergeHierarchy m = build_merge_hierarchy(g, {0.1, nan, 0.3, 0.2, 0.5}, b);
  EXPECT_EQ(cut_by_threshold(m, 0.1).size(), 2u);
  EXPECT_EQ(cut_by_count(m, 1).size(), 2u);
}

TEST(IterationCaps, EqualHeightsEverywhereGiveOneBasin) {
  std::mt19937 rng(3);
  const Graph g = test::random_graph(200, 100, rng);
  const std::vector<double> h(200, 0.25);
  const Basins b = watershed(g, h);
  EXPECT_EQ(b.count, 1);
  for (int32_t l : b.label) EXPECT_EQ(l, 0);
  const std::vector<int32_t> naive = merge_naive(g, h, b, 0.1);
  EXPECT_EQ(naive.size(), 1u);
}

TEST(IterationCaps, InfiniteHeightsStillTerminate) {
  const Graph g = test::path_graph(6);
  const double inf = std::numeric_limits<double>::infinity();
  const Basins b = watershed(g, {inf, 0.0, inf, inf, -inf, inf});
  EXPECT_EQ(b.count, 2);
  for (int32_t l : b.label) EXPECT_GE(l, 0);
  const MergeHierarchy m = build_merge_hierarchy(g, {inf, 0.0, inf, inf, -inf, inf}, b);
  EXPECT_EQ(test::distinct(cut_by_threshold(m, 0.5)), 2u);
}

// A flat square (every height 0 for every estimator): one plateau, every face labelled, and decimation ends
// with the square reduced to its border.
TEST(IterationCaps, FlatMeshSegmentsAndDecimates) {
  MeshArrays a;
  const int n = 6;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) a.positions.insert(a.positions.end(), {double(i), double(j), 0.0});
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int32_t v = j * (n + 1) + i;
      a.triangles.insert(a.triangles.end(), {v, v + 1, v + n + 2, v, v + n + 2, v + n + 1});
    }
  const Mesh flat = from_arrays(a);
  for (HeightKind k : {HeightKind::kCovariance, HeightKind::kTotal, HeightKind::kDihedral,
                       HeightKind::kConcave, HeightKind::kConcaveDihedral}) {
    for (GraphKind g : {GraphKind::kVertex, GraphKind::kEdge}) {
      SegmentOptions o;
      o.height = k;
      o.graph = g;
      const Segmentation s = segment(flat, o);
      ASSERT_EQ(s.face_labels.size(), flat.n_faces()) << to_string(k) << " " << to_string(g);
      EXPECT_EQ(s.region_count(), 1u) << to_string(k) << " " << to_string(g);
      Mesh m = flat;
      DecimateOptions d;
      d.ratio = 0.1;
      d.policy = BoundaryPolicy::kPreserve;
      d.face_labels = s.face_labels;
      const DecimateReport r = decimate(m, d);
      // Every one of the 25 interior vertices goes (two faces each) at no error; the 24 border vertices stay
      // (keep_borders), and with them 22 faces, above the target of 8: no legal collapse is left.
      const std::string what = std::string(to_string(k)) + " " + to_string(g);
      EXPECT_EQ(r.faces_after, flat.n_faces() - 2 * 25) << what;
      EXPECT_EQ(r.vertices_after, 24u) << what;
      EXPECT_EQ(r.stop, StopReason::kNoLegalCollapse) << what;
      EXPECT_EQ(r.max_error, 0.0) << what;
      for (auto v : m.vertices()) {
        const Vec3 p = m.point(v);
        EXPECT_EQ(p[2], 0.0) << what;
        EXPECT_TRUE(p[0] == 0 || p[0] == n || p[1] == 0 || p[1] == n)
            << what << ": vertex " << v.idx() << " inside";
      }
    }
  }
}

// Coordinates where cross products overflow (normals and areas would be NaN or infinite) are refused.
TEST(IterationCaps, HugeCoordinatesAreRefusedBySegment) {
  Mesh m = make_sparse_cube().mesh;
  for (auto v : m.vertices()) m.set_point(v, m.point(v) * 1e200);
  EXPECT_THROW(segment(m), MeshError);
  Mesh ok = make_sparse_cube().mesh;
  for (auto v : ok.vertices()) ok.set_point(v, ok.point(v) * 1e100);
  EXPECT_EQ(segment(ok).face_labels.size(), ok.n_faces());
}

}  // namespace
}  // namespace basin
