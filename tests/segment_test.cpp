// The paper's figures on generated shapes, and the segmentation's invariants.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include "basin/curvature.hpp"
#include "basin/error.hpp"
#include "basin/segment.hpp"
#include "basin/shapes.hpp"
#include "test_helpers.hpp"

namespace basin {
namespace {

using test::irregular;

struct Fig11Case {
  const char* shape;
  size_t regions;
};

class Fig11 : public ::testing::TestWithParam<std::tuple<Fig11Case, int>> {};

// Fig. 11: cube 6 regions, cylinder 3, sphere 1, torus 2, on irregular, randomly rotated tessellations.
TEST_P(Fig11, RegionCountAtDefaultOptions) {
  const auto [c, density] = GetParam();
  for (uint32_t seed = 1; seed <= 3; ++seed) {
    const Shape s = make_shape(c.shape, irregular(density, seed));
    const Segmentation seg = segment(s.mesh);
    EXPECT_EQ(seg.region_count(), c.regions)
        << c.shape << " density " << density << " seed " << seed << ": " << seg.basins.count << " basins";
    EXPECT_EQ(seg.face_labels.size(), s.mesh.n_faces());
  }
}

INSTANTIATE_TEST_SUITE_P(Shapes, Fig11,
                         ::testing::Combine(::testing::Values(Fig11Case{"cube", 6}, Fig11Case{"cylinder", 3},
                                                              Fig11Case{"sphere", 1}, Fig11Case{"torus", 2}),
                                            ::testing::Values(12, 28)),
                         [](const auto& p) {
                           return std::string(std::get<0>(p.param).shape) + "_d" +
                                  std::to_string(std::get<1>(p.param));
                         });

// A torus made the way another program would make one (issue 15): tube centre radius 1, tube radius 1 /
// ratio, `around` segments around the tube and about square cells at the tube's top, every vertex (the
// equators too) jittered by up to `jitter` of a cell in parameter space, a random diagonal per quad, a random
// rotation. make_torus keeps its equators as unjittered patch borders and its R/r at 2.5. From a jitter of
// about 0.28 two neighbouring points can cross, so some quads are no longer convex and a few triangles are
// slivers or fold over: edges of 40-176 degrees on a smooth surface.
Mesh irregular_torus(double ratio, int around, double jitter, uint32_t seed) {
  const double r = 1.0 / ratio;
  const int along = static_cast<int>(std::lround(around * ratio));
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jit(-jitter, jitter);
  // A uniformly random rotation: the unit quaternion (w, x, y, z) of four normal deviates.
  std::normal_distribution<double> gauss;
  double w = gauss(rng), x = gauss(rng), y = gauss(rng), z = gauss(rng);
  const double n = std::sqrt(w * w + x * x + y * y + z * z);
  w /= n, x /= n, y /= n, z /= n;
  const double m[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                          {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                          {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
  constexpr double kTau = 6.283185307179586;
  MeshArrays a;
  for (int j = 0; j < around; ++j) {
    for (int i = 0; i < along; ++i) {
      const double phi = kTau * (i + jit(rng)) / along, theta = kTau * (j + jit(rng)) / around;
      const double p[3] = {(1 + r * std::cos(theta)) * std::cos(phi),
                           (1 + r * std::cos(theta)) * std::sin(phi), r * std::sin(theta)};
      for (const auto& row : m) a.positions.push_back(row[0] * p[0] + row[1] * p[1] + row[2] * p[2]);
    }
  }
  auto id = [&](int i, int j) { return (j % around) * along + i % along; };
  for (int j = 0; j < around; ++j) {
    for (int i = 0; i < along; ++i) {
      const int32_t p = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      const bool other = jitter > 0 ? (rng() & 1) : (i + j) % 2 == 1;
      if (other) {
        a.triangles.insert(a.triangles.end(), {p, b, d, b, c, d});
      } else {
        a.triangles.insert(a.triangles.end(), {p, b, c, p, c, d});
      }
    }
  }
  return from_arrays(a);
}

// Fig. 11 on any torus (issue 15): two regions at the default options for R/r from 2 to 4, at three
// densities, on regular and on irregular (slivers and folds included) rotated tessellations. Before the
// crease floor left point defects alone (curvature.cpp, kMinCreaseVertices), the irregular ones came out as
// one region: the few vertices of their sliver "creases" set the normalisation's scale. R/r = 4 came out as
// one region until the fit had its cubic terms (ring_fit.hpp): its ridge is (sqrt(1 + 1/25) - 1) /
// sqrt(1 + 1/9) = 0.0188 deep in normalised units, and the quadric's noise on the irregular make_torus at
// density 12 (0.0197) held the min_depth floor at 0.02.
TEST(Segment, Fig11AnyTorusHasTwoRegions) {
  for (double ratio : {2.0, 2.5, 3.0, 3.5, 4.0}) {
    for (int around : {24, 36, 48}) {
      for (uint32_t seed = 0; seed <= 2; ++seed) {
        const double jitter = seed == 0 ? 0.0 : 0.3;
        const Segmentation seg = segment(irregular_torus(ratio, around, jitter, seed));
        EXPECT_EQ(seg.region_count(), 2u) << "R/r " << ratio << ", " << around << " around the tube, "
                                          << (seed == 0 ? "regular" : "irregular, seed ") << seed;
      }
    }
  }
}

// The fit's curvature error on irregular triangles falls as the square of the edge length (ring_fit.hpp:
// the cubic terms keep the surface's third-order shape out of the quadratic coefficients). From 48 to 96
// segments around the tube the worst error falls from 0.0213 to 0.0057 (0.27x); with the quadric alone it
// fell from 0.0373 to 0.0153 (0.41x). The torus is centred at
// the origin, so a point's distance d from it gives cos(theta) = (d^2 - 1 - r^2) / (2 r) whatever the
// rotation, and with it the exact total curvature.
TEST(Heights, TotalCurvatureErrorFallsAtSecondOrderOnIrregularTriangles) {
  const double r = 1.0 / 3.0;
  double worst[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    const Mesh m = irregular_torus(3.0, k == 0 ? 48 : 96, 0.3, 7);
    const std::vector<double> h = raw_vertex_height(build_topology(m), HeightKind::kTotal);
    for (auto v : m.vertices()) {
      const double c = (m.point(v).sqrnorm() - 1 - r * r) / (2 * r);
      const double k2 = c / (1 + r * c);
      const double exact = std::sqrt(1 / (r * r) + k2 * k2);
      worst[k] = std::max(worst[k], std::abs(h[v.idx()] / exact - 1));
    }
  }
  // Halving the edges halves a first-order error and quarters a second-order one.
  EXPECT_LT(worst[1], 0.3 * worst[0]) << "worst relative error " << worst[0] << " -> " << worst[1];
  EXPECT_LT(worst[1], 0.01);
  std::printf("[fit] worst relative error of the total curvature, 48 -> 96 around the tube: %.4f -> %.4f\n", worst[0], worst[1]);
}

// The regions found are the shapes' smooth patches: each region is (almost all of) one patch.
TEST(Heights, RobustMaxIsTheSelectedPercentile) {
  // The one-pass heap and its fallback against a selection over a copy: random values, many ties, rising
  // order (which exhausts the heap's budget) and falling order, at sizes around the 1000 where the
  // percentile leaves the maximum.
  std::mt19937 rng(11);
  for (size_t n : {1u, 2u, 999u, 1000u, 1001u, 4321u, 100000u}) {
    for (int pattern = 0; pattern < 4; ++pattern) {
      std::vector<double> v(n);
      for (size_t i = 0; i < n; ++i) {
        v[i] = pattern == 0   ? std::uniform_real_distribution<double>(0, 1)(rng)
               : pattern == 1 ? static_cast<double>(rng() % 7)
               : pattern == 2 ? static_cast<double>(i)
                              : static_cast<double>(n - i);
      }
      std::vector<double> sorted = v;
      std::sort(sorted.begin(), sorted.end());
      const size_t k = std::min(n - 1, static_cast<size_t>(0.999 * static_cast<double>(n)));
      EXPECT_EQ(robust_max(v), sorted[k]) << "n " << n << " pattern " << pattern;
    }
  }
  EXPECT_EQ(robust_max({}), 0.0);
}

TEST(Segment, CubeRegionsAreItsSides) {
  const Shape s = make_cube(irregular(16, 5));
  const Segmentation seg = segment(s.mesh);
  ASSERT_EQ(seg.region_count(), 6u);
  // Majority patch of each region covers >= 95% of its faces.
  for (const Region& r : seg.regions) {
    std::vector<int> count(6, 0);
    for (int32_t f : r.faces) ++count[s.face_patch[f]];
    const int best = *std::max_element(count.begin(), count.end());
    EXPECT_GE(best, 0.95 * r.faces.size()) << "region " << r.id;
  }
}

TEST(Segment, CadPartFindsItsElevenPatches) {
  for (uint32_t seed = 1; seed <= 3; ++seed) {
    const Shape s = make_cad_part(irregular(20, seed));
    const Segmentation seg = segment(s.mesh);
    EXPECT_EQ(seg.region_count(), 11u) << "seed " << seed;
  }
}

// Fig. 10: without merging the watershed over-segments curved surfaces, and noise over-segments every
// surface. A planar face has height 0 exactly (a flat ring, ring_fit.hpp), so each of the cube's faces is
// one flat minimum before any merge; the curved torus and the part's fillets and hole are not.
TEST(Segment, WithoutMergingOverSegments) {
  for (const char* name : {"cube", "torus", "cad-part"}) {
    const Shape s = make_shape(name, irregular(16, 2));
    SegmentOptions none;
    none.threshold = 0;
    none.min_depth = 0;
    SegmentOptions noisy = none;
    noisy.noise = 0.05;
    const Segmentation merged = segment(s.mesh);
    const Segmentation raw = segment(s.mesh, none);
    const Segmentation raw_noisy = segment(s.mesh, noisy);
    if (std::string(name) == "cube") {
      EXPECT_EQ(raw.region_count(), merged.region_count()) << name;
    } else {
      EXPECT_GT(raw.region_count(), merged.region_count()) << name;
    }
    EXPECT_GT(raw_noisy.region_count(), 2 * merged.region_count()) << name;
    EXPECT_EQ(raw.region_count(), static_cast<size_t>(raw.basins.count)) << name;
  }
}

// Fig. 12: uniform noise of 2.5% and 5% of the height range leaves the torus at 2 regions and the cube at 6.
TEST(Segment, Fig12NoiseRobustness) {
  struct C {
    const char* shape;
    size_t regions;
  };
  for (const C c : {C{"torus", 2}, C{"cube", 6}}) {
    const Shape s = make_shape(c.shape, irregular(20, 3));
    for (double noise : {0.025, 0.05}) {
      for (uint32_t seed = 1; seed <= 20; ++seed) {
        SegmentOptions o;
        o.noise = noise;
        o.noise_seed = seed;
        EXPECT_EQ(segment(s.mesh, o).region_count(), c.regions)
            << c.shape << " noise " << noise << " seed " << seed;
      }
    }
    // At 10% the figure is recorded, not asserted (see README: the noise then exceeds the torus's basin
    // depth).
    std::vector<size_t> at10;
    for (uint32_t seed = 1; seed <= 20; ++seed) {
      SegmentOptions o;
      o.noise = 0.10;
      o.noise_seed = seed;
      at10.push_back(segment(s.mesh, o).region_count());
    }
    std::sort(at10.begin(), at10.end());
    std::printf("[fig12] %s at 10%% noise over 20 seeds: regions min %zu, median %zu, max %zu\n", c.shape,
                at10.front(), at10[at10.size() / 2], at10.back());
  }
}

// 4.3: the 12-triangle cube has 8 vertices, too few for the vertex graph to form six basins; the dual can.
TEST(Segment, EdgeGraphSegmentsSparseCube) {
  const Shape s = make_sparse_cube();
  ASSERT_EQ(s.mesh.n_faces(), 12u);
  SegmentOptions edge;
  edge.graph = GraphKind::kEdge;
  const Segmentation by_edge = segment(s.mesh, edge);
  EXPECT_EQ(by_edge.region_count(), 6u);
  // The regions are the six sides: both triangles of a side share a label.
  for (int p = 0; p < 6; ++p) {
    std::vector<int32_t> l;
    for (size_t f = 0; f < s.face_patch.size(); ++f)
      if (s.face_patch[f] == p) l.push_back(by_edge.face_labels[f]);
    EXPECT_EQ(test::distinct(l), 1u) << "side " << p;
  }
  SegmentOptions vert;
  vert.graph = GraphKind::kVertex;
  EXPECT_LT(segment(s.mesh, vert).region_count(), 6u);
  // auto picks the dual here, and the vertex graph for a dense cube.
  EXPECT_EQ(segment(s.mesh).graph_kind, GraphKind::kEdge);
  EXPECT_EQ(segment(make_cube(irregular(12, 1)).mesh).graph_kind, GraphKind::kVertex);
}

TEST(Segment, EdgeGraphAlsoWorksOnDenseShapes) {
  SegmentOptions edge;
  edge.graph = GraphKind::kEdge;
  EXPECT_EQ(segment(make_cube(irregular(12, 4)).mesh, edge).region_count(), 6u);
  EXPECT_EQ(segment(make_cylinder(irregular(12, 4)).mesh, edge).region_count(), 3u);
}

TEST(Segment, EveryHeightKindSegmentsTheCube) {
  for (HeightKind k : {HeightKind::kCovariance, HeightKind::kTotal, HeightKind::kDihedral}) {
    SegmentOptions o;
    o.height = k;
    EXPECT_EQ(segment(make_cube(irregular(16, 6)).mesh, o).region_count(), 6u) << to_string(k);
  }
}

TEST(Segment, TargetRegionCountAndRecut) {
  const Shape s = make_cad_part(irregular(16, 1));
  SegmentOptions o;
  o.threshold = 0;
  o.min_depth = 0;
  Segmentation seg = segment(s.mesh, o);
  const size_t raw = seg.region_count();
  ASSERT_GT(raw, 20u);
  recut(seg, 0, 11);
  EXPECT_EQ(seg.region_count(), 11u);
  recut(seg, SegmentOptions{}.threshold);
  EXPECT_EQ(seg.region_count(), 11u);
  recut(seg, 0, 3);
  EXPECT_EQ(seg.region_count(), 3u);
  recut(seg, 0, 0, 0);
  EXPECT_EQ(seg.region_count(), raw);
  o.regions = 5;
  EXPECT_EQ(segment(s.mesh, o).region_count(), 5u);
}

TEST(Segment, RegionRecordsAreConsistent) {
  const Shape s = make_cad_part(irregular(16, 2));
  const Segmentation seg = segment(s.mesh);
  double area = 0;
  size_t faces = 0;
  for (const Region& r : seg.regions) {
    EXPECT_FALSE(r.faces.empty());
    EXPECT_GT(r.area, 0);
    EXPECT_GE(r.depth, seg.effective_threshold) << "region " << r.id;
    EXPECT_GE(r.min_height, 0);
    EXPECT_LE(r.min_height, 1);
    for (int32_t n : r.neighbours) {
      const auto& other = seg.regions[n].neighbours;
      EXPECT_TRUE(std::binary_search(other.begin(), other.end(), r.id));
    }
    for (int32_t f : r.faces) EXPECT_EQ(seg.face_labels[f], r.id);
    area += r.area;
    faces += r.faces.size();
  }
  EXPECT_EQ(faces, s.mesh.n_faces());
  double mesh_area = 0;
  for (auto f : s.mesh.faces()) mesh_area += face_area(s.mesh, f);
  EXPECT_NEAR(area, mesh_area, 1e-9 * mesh_area);
  // Vertex labels name a region of one of the vertex's faces.
  for (auto v : s.mesh.vertices()) {
    const int32_t l = seg.vertex_labels[v.idx()];
    bool found = false;
    for (auto f : s.mesh.vf_range(v)) found |= seg.face_labels[f.idx()] == l;
    EXPECT_TRUE(found) << "vertex " << v.idx();
  }
}

TEST(Segment, VolumeSaliency) {
  SegmentOptions o;
  o.saliency = Saliency::kVolume;
  o.threshold = 0.002;
  const Segmentation seg = segment(make_cube(irregular(16, 1)).mesh, o);
  EXPECT_EQ(seg.region_count(), 6u);
}

/// `m` turned by `angle` radians about the unit axis `u` through the origin (Rodrigues' formula).
Mesh rotated(Mesh m, const Vec3& u, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  for (auto v : m.vertices()) {
    const Vec3 p = m.point(v);
    m.set_point(v, p * c + OpenMesh::cross(u, p) * s + u * (OpenMesh::dot(u, p) * (1 - c)));
  }
  return m;
}

/// Faces on which two labellings agree once each label of `a` is renamed to the label of `b` it shares most
/// faces with (1: the same partition up to renaming, when the counts match too).
double agreement(const std::vector<int32_t>& a, const std::vector<int32_t>& b) {
  std::map<int32_t, std::map<int32_t, size_t>> overlap;
  for (size_t f = 0; f < a.size(); ++f) ++overlap[a[f]][b[f]];
  size_t agree = 0;
  for (const auto& [label, counts] : overlap) {
    size_t best = 0;
    for (const auto& [other, n] : counts) best = std::max(best, n);
    agree += best;
  }
  return static_cast<double>(agree) / static_cast<double>(a.size());
}

TEST(Segment, DeterministicAndRotationInvariant) {
  const Shape a = make_cad_part(irregular(16, 9));
  const Segmentation s1 = segment(a.mesh), s2 = segment(a.mesh);
  EXPECT_EQ(s1.face_labels, s2.face_labels);
  EXPECT_EQ(s1.vertex_labels, s2.vertex_labels);
  // The same mesh turned about two oblique axes: the same 11 regions on the same faces (up to the rounding
  // of the rotated coordinates, which may move a face or two at a boundary).
  ASSERT_EQ(s1.region_count(), 11u);
  for (const auto& [axis, angle] : {std::pair{Vec3(1, 2, 3), 1.1}, std::pair{Vec3(-3, 1, 0.5), 2.4}}) {
    const Segmentation r = segment(rotated(a.mesh, axis.normalized(), angle));
    EXPECT_EQ(r.region_count(), s1.region_count()) << "axis " << axis << " angle " << angle;
    EXPECT_GE(agreement(s1.face_labels, r.face_labels), 0.995) << "axis " << axis << " angle " << angle;
    EXPECT_GE(agreement(r.face_labels, s1.face_labels), 0.995) << "axis " << axis << " angle " << angle;
  }
}

TEST(Segment, CancelThroughProgress) {
  SegmentOptions o;
  int calls = 0;
  o.progress = [&](double, const char*) { return ++calls < 3; };
  EXPECT_THROW(segment(make_cube().mesh, o), Cancelled);
}

TEST(Segment, BadOptionsThrow) {
  const Mesh m = make_cube().mesh;
  SegmentOptions o;
  o.threshold = -1;
  EXPECT_THROW(segment(m, o), OptionError);
  o = {};
  o.flat = 2;
  EXPECT_THROW(segment(m, o), OptionError);
  o = {};
  o.regions = -3;
  EXPECT_THROW(segment(m, o), OptionError);
  EXPECT_THROW(segment(Mesh{}), MeshError);
}

}  // namespace
}  // namespace basin
