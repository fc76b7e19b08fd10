// The metrics: exact closest points against brute force, surface distances with known answers, normal
// deviation, feature curves and boundary keeping.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "basin/detail/bvh.hpp"
#include "basin/error.hpp"
#include "basin/metrics.hpp"
#include "basin/shapes.hpp"
#include "test_helpers.hpp"

namespace basin {
namespace {

using detail::closest_point_on_segment;
using detail::closest_point_on_triangle;
using detail::ClosestPoint;
using detail::SegmentBvh;
using detail::TriangleBvh;

// The square [x0, x0 + side] x [y0, y0 + side] at height z, as an n x n grid of quads split in two.
Mesh square(int n, double side = 1, double x0 = 0, double y0 = 0, double z = 0) {
  MeshArrays a;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i)
      a.positions.insert(a.positions.end(), {x0 + side * i / n, y0 + side * j / n, z});
  }
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int v = j * (n + 1) + i;
      a.triangles.insert(a.triangles.end(), {v, v + 1, v + n + 2, v, v + n + 2, v + n + 1});
    }
  }
  return from_arrays(a);
}

Mesh transformed(Mesh m, const std::function<Vec3(const Vec3&)>& f) {
  for (auto v : m.vertices()) m.set_point(v, f(m.point(v)));
  return m;
}

double brute_closest(const Mesh& m, const Vec3& p) {
  double best = INFINITY;
  for (auto f : m.faces()) {
    std::vector<Vec3> c;
    for (auto v : m.fv_range(f)) c.push_back(m.point(v));
    best = std::min(best, (closest_point_on_triangle(p, c[0], c[1], c[2]) - p).norm());
  }
  return best;
}

using test::irregular;

// The closest point on a triangle is no farther than any point of a dense barycentric grid over it, and lies
// on it.
TEST(ClosestPoint, TriangleBeatsDenseGrid) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int t = 0; t < 200; ++t) {
    const Vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng)), c(u(rng), u(rng), u(rng));
    const Vec3 p(u(rng), u(rng), u(rng));
    const Vec3 q = closest_point_on_triangle(p, a, b, c);
    double grid = INFINITY;
    const int n = 60;
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; i + j <= n; ++j) {
        const Vec3 g = a + (b - a) * (double(i) / n) + (c - a) * (double(j) / n);
        grid = std::min(grid, (g - p).norm());
      }
    }
    EXPECT_LE((q - p).norm(), grid + 1e-12) << "case " << t;
    EXPECT_GE((q - p).norm(), grid - 0.1) << "case " << t;  // the grid is within a cell of the answer
    // On the triangle's plane, inside it: barycentric coordinates in [0, 1].
    const Vec3 n3 = OpenMesh::cross(b - a, c - a);
    EXPECT_NEAR(OpenMesh::dot(q - a, n3) / n3.norm(), 0, 1e-9);
  }
}

TEST(ClosestPoint, DegenerateTriangleFallsBackToEdges) {
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(2, 0, 0);
  const Vec3 q = closest_point_on_triangle(Vec3(1.5, 1, 0), a, b, c);
  EXPECT_NEAR((q - Vec3(1.5, 0, 0)).norm(), 0, 1e-12);
  const Vec3 r = closest_point_on_triangle(Vec3(3, 0, 1), a, a, a);
  EXPECT_NEAR((r - a).norm(), 0, 1e-12);
}

// The hierarchy answers exactly what a loop over every triangle answers, near the surface and far from it.
TEST(TriangleBvh, AgreesWithBruteForce) {
  const Shape s = make_cad_part(irregular(6, 2));
  const TriangleBvh bvh(s.mesh);
  EXPECT_EQ(bvh.size(), s.mesh.n_faces());
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-3, 3);
  for (int i = 0; i < 300; ++i) {
    const Vec3 p = i % 3 == 0 ? Vec3(u(rng), u(rng), u(rng)) * 5 : Vec3(u(rng), u(rng), u(rng)) * 0.5;
    const ClosestPoint c = bvh.closest(p);
    ASSERT_GE(c.index, 0);
    EXPECT_NEAR(c.distance, brute_closest(s.mesh, p), 1e-12) << "query " << i;
    EXPECT_NEAR((c.point - p).norm(), c.distance, 1e-12);
    // The reported face is one whose closest point is the reported one.
    std::vector<Vec3> corners;
    for (auto v : s.mesh.fv_range(s.mesh.face_handle(c.index))) corners.push_back(s.mesh.point(v));
    EXPECT_NEAR((closest_point_on_triangle(p, corners[0], corners[1], corners[2]) - c.point).norm(), 0,
                1e-12);
  }
  // A bound below the answer finds nothing; one above finds the answer.
  const Vec3 far(10, 0, 0);
  const double d = bvh.closest(far).distance;
  EXPECT_EQ(bvh.closest_within(far, d * 0.99).index, -1);
  EXPECT_NEAR(bvh.closest_within(far, d * 1.01).distance, d, 1e-12);
}

TEST(SegmentBvh, AgreesWithBruteForce) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Segment3> segs(500);
  for (auto& s : segs) {
    s.a = Vec3(u(rng), u(rng), u(rng));
    s.b = s.a + Vec3(u(rng), u(rng), u(rng)) * 0.2;
  }
  const SegmentBvh bvh(segs);
  for (int i = 0; i < 300; ++i) {
    const Vec3 p = Vec3(u(rng), u(rng), u(rng)) * 1.5;
    double best = INFINITY;
    for (const auto& s : segs) best = std::min(best, (closest_point_on_segment(p, s.a, s.b) - p).norm());
    const ClosestPoint c = bvh.closest(p);
    EXPECT_NEAR(c.distance, best, 1e-12);
    EXPECT_NEAR((closest_point_on_segment(p, segs[c.index].a, segs[c.index].b) - p).norm(), best, 1e-12);
  }
  EXPECT_THROW(SegmentBvh(std::vector<Segment3>{}), MeshError);
}

TEST(MeshDistance, ZeroAgainstItself) {
  const Shape s = make_sphere(irregular(8, 1));
  const DistanceReport r = mesh_distance(s.mesh, s.mesh, {20000, 1});
  EXPECT_LT(r.hausdorff, 1e-12);
  EXPECT_LT(r.rms, 1e-12);
  EXPECT_EQ(r.samples, 20000u);
  EXPECT_NEAR(r.diagonal, s.mesh.n_faces() > 0 ? bbox_diagonal(s.mesh) : 0, 1e-12);
  const NormalDeviation n = normal_deviation(s.mesh, s.mesh, {20000, 1});
  EXPECT_LT(n.max_deg, 1e-5);
}

// A unit square against the same square lifted by d: every sample is exactly d away, both ways.
TEST(MeshDistance, SquareMovedAlongItsNormal) {
  const Mesh a = square(4);
  const double d = 0.125;
  const Mesh b = transformed(a, [d](const Vec3& p) { return p + Vec3(0, 0, d); });
  const DistanceReport r = mesh_distance(a, b, {5000, 3});
  const double expect = d / std::sqrt(2.0);  // the reference's diagonal is sqrt(2)
  EXPECT_NEAR(r.diagonal, std::sqrt(2.0), 1e-15);
  for (const OneSided& o : {r.forward, r.backward}) {
    EXPECT_NEAR(o.max, expect, 1e-12);
    EXPECT_NEAR(o.mean, expect, 1e-12);
    EXPECT_NEAR(o.rms, expect, 1e-12);
  }
  EXPECT_NEAR(r.hausdorff, expect, 1e-12);
  EXPECT_NEAR(r.mean, expect, 1e-12);
  EXPECT_NEAR(r.rms, expect, 1e-12);
}

// Shifted by d in its own plane: the strip x < d of one square is (d - x) from the other, so over the unit
// area mean = d^2 / 2, rms = sqrt(d^3 / 3), max = d; the same both ways.
TEST(MeshDistance, SquareMovedInItsPlane) {
  const Mesh a = square(8);
  const double d = 0.2;
  const Mesh b = transformed(a, [d](const Vec3& p) { return p + Vec3(d, 0, 0); });
  const DistanceReport r = mesh_distance(a, b, {200000, 1});
  const double diag = std::sqrt(2.0);
  for (const OneSided& o : {r.forward, r.backward}) {
    EXPECT_NEAR(o.max * diag, d, 1e-4);
    EXPECT_NEAR(o.mean * diag, d * d / 2, 2e-4);
    EXPECT_NEAR(o.rms * diag, std::sqrt(d * d * d / 3), 2e-4);
  }
}

// One-sided: a square inside a larger coplanar one is on it (forward 0); the larger one's far corner (2, 2)
// is sqrt(2) from the small square, which is the small square's diagonal (backward max 1).
TEST(MeshDistance, OneSidedContainment) {
  const Mesh small = square(4, 1), large = square(8, 2);
  const DistanceReport r = mesh_distance(small, large, {100000, 2});
  EXPECT_LT(r.forward.max, 1e-12);
  EXPECT_NEAR(r.backward.max, 1.0, 0.01);
  EXPECT_NEAR(r.hausdorff, r.backward.max, 0);
  // Swapped, the roles swap (the diagonal is now the large square's, 2 sqrt 2).
  const DistanceReport s = mesh_distance(large, small, {100000, 2});
  EXPECT_LT(s.backward.max, 1e-12);
  EXPECT_NEAR(s.forward.max, 0.5, 0.01);
}

TEST(MeshDistance, DeterministicAndValidated) {
  const Shape s = make_torus(irregular(6, 1));
  const Shape t = make_torus(irregular(6, 2));
  const DistanceReport a = mesh_distance(s.mesh, t.mesh, {3000, 4}),
                       b = mesh_distance(s.mesh, t.mesh, {3000, 4});
  EXPECT_EQ(a.hausdorff, b.hausdorff);
  EXPECT_EQ(a.rms, b.rms);
  EXPECT_GT(a.hausdorff, 0);
  EXPECT_THROW(mesh_distance(s.mesh, t.mesh, {0, 1}), OptionError);
  EXPECT_THROW(mesh_distance(Mesh(), t.mesh), MeshError);
  EXPECT_THROW(mesh_distance(s.mesh, Mesh()), MeshError);
}

// Sampling is by area: a square of four times the area gets about four times the samples.
TEST(SampleSurface, SpreadsByArea) {
  MeshArrays arr;
  arr.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 5, 0, 0, 7, 0, 0, 5, 2, 0};  // areas 0.5 and 2
  arr.triangles = {0, 1, 2, 3, 4, 5};
  const Mesh m = from_arrays(arr);
  const SurfaceSamples s = sample_surface(m, 10000, 1);
  const auto first = std::count(s.faces.begin(), s.faces.end(), 0);
  EXPECT_NEAR(static_cast<double>(first), 2000, 1);  // stratified: within one sample of the share
  for (size_t i = 0; i < s.points.size(); ++i) {
    const Vec3& p = s.points[i];
    if (s.faces[i] == 0) {
      EXPECT_TRUE(p[0] >= 0 && p[1] >= 0 && p[0] + p[1] <= 1 + 1e-12);
    } else {
      EXPECT_TRUE(p[0] >= 5 - 1e-12 && p[0] <= 7 && p[1] >= 0 && p[1] <= 2);
    }
  }
}

// A square tilted by 30 degrees about its centre line: every normal is 30 degrees off; a flipped copy is 180.
TEST(NormalDeviation, TiltedAndFlipped) {
  const Mesh a = square(4, 1, -0.5, -0.5);
  const double t = 30 * M_PI / 180;
  const Mesh b =
      transformed(a, [t](const Vec3& p) { return Vec3(p[0] * std::cos(t), p[1], p[0] * std::sin(t)); });
  const NormalDeviation n = normal_deviation(a, b, {5000, 1});
  EXPECT_NEAR(n.mean_deg, 30, 1e-9);
  EXPECT_NEAR(n.p95_deg, 30, 1e-9);
  MeshArrays flipped = to_arrays(a);
  for (size_t f = 0; f < flipped.face_count(); ++f)
    std::swap(flipped.triangles[3 * f + 1], flipped.triangles[3 * f + 2]);
  const NormalDeviation m = normal_deviation(a, from_arrays(flipped), {5000, 1});
  EXPECT_NEAR(m.mean_deg, 180, 1e-6);
  const SurfaceComparison both = compare_surfaces(a, b, {5000, 1});
  EXPECT_EQ(both.normals.mean_deg, n.mean_deg);
  EXPECT_GT(both.distance.hausdorff, 0);
}

double total_length(const std::vector<Segment3>& s) {
  double len = 0;
  for (const auto& x : s) len += (x.b - x.a).norm();
  return len;
}

// The cube [-1, 1]^3 has 12 crease edges of length 2: its six sides as labels, or its sharp edges, give 24.
TEST(FeatureCurves, CubeCreasesAndLabels) {
  ShapeOptions o;
  o.density = 5;
  const Shape cube = make_cube(o);
  const auto labels = label_boundary_segments(cube.mesh, cube.face_patch);
  EXPECT_NEAR(total_length(labels), 24, 1e-9);
  EXPECT_EQ(labels.size(), 12u * 5);
  EXPECT_NEAR(total_length(sharp_edge_segments(cube.mesh, 60)), 24, 1e-9);
  EXPECT_TRUE(sharp_edge_segments(cube.mesh, 100).empty());
  EXPECT_EQ(mesh_edge_segments(cube.mesh).size(), cube.mesh.n_edges());
  EXPECT_THROW(label_boundary_segments(cube.mesh, std::vector<int>(3, 0)), MeshError);
  EXPECT_THROW(sharp_edge_segments(cube.mesh, -1), OptionError);
}

TEST(BoundaryKeeping, KnownCases) {
  const std::vector<Segment3> ref{{Vec3(0, 0, 0), Vec3(1, 0, 0)}, {Vec3(1, 0, 0), Vec3(1, 1, 0)}};
  const BoundaryKeeping same = boundary_keeping(ref, ref, 1e-9, 0.01);
  EXPECT_NEAR(same.kept_fraction, 1, 1e-12);
  EXPECT_NEAR(same.hausdorff, 0, 1e-12);
  EXPECT_NEAR(same.length, 2, 1e-12);
  // The output keeps only the first segment, moved sideways by 0.05 (within a tolerance of 0.1).
  const std::vector<Segment3> half{{Vec3(0, 0.05, 0), Vec3(1, 0.05, 0)}};
  const BoundaryKeeping h = boundary_keeping(ref, half, 0.1, 0.001);
  EXPECT_NEAR(h.kept_fraction, (1 + 0.15) / 2, 0.002);  // and y in [0, 0.15] of the second segment
  EXPECT_NEAR(h.hausdorff, 0.95, 1e-3);                 // from (1, 1) to (1, 0.05)
  // A tolerance of 0.01: only y in [0.04, 0.06] of the second segment is kept.
  EXPECT_NEAR(boundary_keeping(ref, half, 0.01, 0.001).kept_fraction, 0.02 / 2, 0.002);
  EXPECT_EQ(boundary_keeping(ref, {}, 0.1, 0.01).kept_fraction, 0);
  EXPECT_TRUE(std::isinf(boundary_keeping(ref, {}, 0.1, 0.01).hausdorff));
  EXPECT_EQ(boundary_keeping({}, ref, 0.1, 0.01).kept_fraction, 1);
  EXPECT_THROW(boundary_keeping(ref, ref, -1, 0.01), OptionError);
  EXPECT_THROW(boundary_keeping(ref, ref, 0.1, 0), OptionError);
}

// A flat disc of `n` rim vertices around a centre at radius 2, with a ring of `n` vertices at radius 1;
// labels: 0 inside the ring, 1 outside, so the region boundary is the ring, a closed loop of n edges.
Mesh ringed_disc(int n, std::vector<int>& labels) {
  MeshArrays a;
  a.positions.insert(a.positions.end(), {0, 0, 0});
  for (int r = 1; r <= 2; ++r) {
    for (int i = 0; i < n; ++i) {
      const double t = 2 * M_PI * i / n;
      a.positions.insert(a.positions.end(), {r * std::cos(t), r * std::sin(t), 0});
    }
  }
  labels.clear();
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    a.triangles.insert(a.triangles.end(), {0, 1 + i, 1 + j});
    labels.push_back(0);
    a.triangles.insert(a.triangles.end(), {1 + i, 1 + n + i, 1 + n + j, 1 + i, 1 + n + j, 1 + j});
    labels.insert(labels.end(), {1, 1});
  }
  return from_arrays(a);
}

TEST(BoundaryVertexNeeds, CubeKeepsItsCorners) {
  ShapeOptions o;
  o.density = 5;
  const Shape cube = make_cube(o);
  const BoundaryVertexNeeds needs = boundary_vertex_needs(cube.mesh, cube.face_patch, 1e-9);
  EXPECT_EQ(needs.boundary_vertices, 8u + 12u * 4);
  EXPECT_EQ(needs.junctions, 8u);
  EXPECT_EQ(needs.needed, 8u);  // straight edges: their ends hold them (within rounding)
  EXPECT_THROW(boundary_vertex_needs(cube.mesh, std::vector<int>(3, 0), 0), MeshError);
  EXPECT_THROW(boundary_vertex_needs(cube.mesh, cube.face_patch, -1), OptionError);
}

TEST(BoundaryVertexNeeds, CircleAtKnownChords) {
  std::vector<int> labels;
  const int n = 64;
  const Mesh disc = ringed_disc(n, labels);
  EXPECT_EQ(boundary_vertex_needs(disc, labels, 0).needed, size_t(n));  // every vertex is off every chord
  // A chord over k of the ring's edges passes 1 - cos(k pi / n) from the vertex at its middle (radius 1):
  // within that tolerance k = 4 holds and k = 5 does not, so every fourth vertex is kept.
  const double k4 = 1 - std::cos(4 * M_PI / n);
  const BoundaryVertexNeeds needs = boundary_vertex_needs(disc, labels, k4 * (1 + 1e-9));
  EXPECT_EQ(needs.boundary_vertices, size_t(n));
  EXPECT_EQ(needs.junctions, 0u);
  EXPECT_EQ(needs.needed, size_t(n / 4));
  EXPECT_EQ(boundary_vertex_needs(disc, labels, 10).needed, 3u);  // a loop keeps a triangle
  EXPECT_EQ(boundary_vertex_needs(disc, std::vector<int>(labels.size(), 0), 0).needed, 0u);
}

}  // namespace
}  // namespace basin
