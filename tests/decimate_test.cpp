// Decimation: the stages (quadrics, constraints) on tiny meshes, the boundary policies on generated and real
// meshes (issue 3, "Tests that must hold"), and the invariants over every shape and shared mesh.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <set>

#include "basin/constraints.hpp"
#include "basin/crease_merge.hpp"
#include "basin/decimate.hpp"
#include "basin/detail/bvh.hpp"
#include "basin/error.hpp"
#include "basin/io.hpp"
#include "basin/metrics.hpp"
#include "basin/quadric.hpp"
#include "basin/segment.hpp"
#include "basin/shapes.hpp"
#include "test_helpers.hpp"

namespace basin {
namespace {

ShapeOptions shape_options(int density, bool irregular = true, bool rotate = false, uint32_t seed = 3) {
  ShapeOptions o;
  o.density = density;
  o.irregular = irregular;
  o.rotate = rotate;
  o.seed = seed;
  return o;
}

// V - E + F over the vertices some face uses.
long euler(const Mesh& m) {
  long v = 0;
  for (auto vh : m.vertices()) v += m.valence(vh) > 0;
  return v - static_cast<long>(m.n_edges()) + static_cast<long>(m.n_faces());
}

bool manifold(const Mesh& m) {
  for (auto v : m.vertices()) {
    if (!m.is_manifold(v)) return false;
  }
  return true;
}

// Output faces whose normal points against (more than 120 degrees from) the input's vertex normals at all three
// of their source vertices. (A face cutting a crease may stand at 90 degrees to its corners' normals.) An
// input face kept as it is does not count: a scan's folds have such faces already (nefertiti's base has three,
// which the crease planes keep).
size_t flipped_faces(const Mesh& in, const Mesh& out, const std::vector<int32_t>& source) {
  Mesh normals = in;
  normals.request_vertex_normals();
  normals.update_face_normals();
  normals.update_vertex_normals();
  std::map<std::array<int, 3>, Vec3> input_faces;  // by sorted corners: the face's normal
  for (auto f : in.faces()) {
    std::array<int, 3> t;
    int k = 0;
    for (auto v : in.fv_range(f)) t[k++] = v.idx();
    std::sort(t.begin(), t.end());
    input_faces[t] = normals.normal(f);
  }
  size_t flipped = 0;
  for (auto f : out.faces()) {
    auto it = out.cfv_iter(f);
    const auto v0 = *it, v1 = *++it, v2 = *++it;
    bool unmoved = true;
    for (auto v : {v0, v1, v2}) unmoved = unmoved && out.point(v) == in.point(in.vertex_handle(source[v.idx()]));
    std::array<int, 3> t{source[v0.idx()], source[v1.idx()], source[v2.idx()]};
    std::sort(t.begin(), t.end());
    const Vec3 n = (out.point(v1) - out.point(v0)) % (out.point(v2) - out.point(v0));
    const auto kept = input_faces.find(t);
    if (unmoved && kept != input_faces.end() && (kept->second | n) > 0) continue;
    int against = 0;
    for (auto v : {v0, v1, v2}) {
      against += (n | normals.normal(normals.vertex_handle(source[v.idx()]))) < -0.5 * n.norm();
    }
    flipped += against == 3;
  }
  return flipped;
}

std::vector<int> to_int(const std::vector<int32_t>& v) { return std::vector<int>(v.begin(), v.end()); }

// Fraction of the reference curves within `tolerance` (a fraction of the diagonal) of the output curves.
double kept(const std::vector<Segment3>& ref, const std::vector<Segment3>& out, double diagonal, double tolerance) {
  return boundary_keeping(ref, out, tolerance * diagonal, 0.25 * tolerance * diagonal).kept_fraction;
}

bool has_point(const Mesh& m, const Vec3& p) {
  for (auto v : m.vertices()) {
    if (m.point(v) == p) return true;
  }
  return false;
}

// How many of the cube [-1,1]^3's corners are vertices of m, exactly.
size_t cube_corners(const Mesh& m) {
  size_t n = 0;
  for (int i = 0; i < 8; ++i) n += has_point(m, Vec3(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1));
  return n;
}

std::vector<uint8_t> bytes(const Mesh& m) {
  const MeshArrays a = to_arrays(m);
  std::vector<uint8_t> out(a.positions.size() * sizeof(double) + a.triangles.size() * sizeof(int32_t));
  std::memcpy(out.data(), a.positions.data(), a.positions.size() * sizeof(double));
  std::memcpy(out.data() + a.positions.size() * sizeof(double), a.triangles.data(),
              a.triangles.size() * sizeof(int32_t));
  return out;
}

// A square [0,2]^2 split into 8 triangles around the centre vertex 4 (an open mesh with one interior vertex).
Mesh square_with_centre() {
  MeshArrays a;
  a.positions = {0, 0, 0, 1, 0, 0, 2, 0, 0, 0, 1, 0, 1, 1, 0, 2, 1, 0, 0, 2, 0, 1, 2, 0, 2, 2, 0};
  a.triangles = {0, 1, 4, 0, 4, 3, 1, 2, 4, 2, 5, 4, 3, 4, 6, 4, 7, 6, 4, 5, 8, 4, 8, 7};
  return from_arrays(a);
}

// ---- the quadric stage ----

TEST(Quadric, ErrorIsWeightedSquaredDistance) {
  const Quadric q = Quadric::plane(Vec3(0, 0, 1), Vec3(5, 5, 2), 3.0);
  EXPECT_DOUBLE_EQ(q.error(Vec3(1, 1, 4)), 3.0 * 4.0);
  EXPECT_DOUBLE_EQ(q.error(Vec3(-7, 9, 2)), 0.0);
  EXPECT_DOUBLE_EQ(q.weight, 3.0);
}

TEST(Quadric, MinimiserOfThreePlanesIsTheirCorner) {
  const Quadric q = Quadric::plane(Vec3(1, 0, 0), Vec3(1, 2, 3), 1) + Quadric::plane(Vec3(0, 1, 0), Vec3(1, 2, 3), 2) +
                    Quadric::plane(Vec3(0, 0, 1), Vec3(1, 2, 3), 0.5);
  Vec3 x;
  ASSERT_TRUE(q.minimiser(x));
  EXPECT_NEAR((x - Vec3(1, 2, 3)).norm(), 0.0, 1e-12);
  // Two planes meet in a line: no unique minimiser, the caller falls back.
  const Quadric line = Quadric::plane(Vec3(1, 0, 0), Vec3(0, 0, 0), 1) + Quadric::plane(Vec3(0, 1, 0), Vec3(0, 0, 0), 1);
  EXPECT_FALSE(line.minimiser(x));
}

// ---- the constraint stage ----

TEST(Constraints, CubePatchesGiveCornersAndCurves) {
  const int d = 8;
  const Shape s = make_cube(shape_options(d, false));
  ConstraintOptions o;
  o.policy = BoundaryPolicy::kPreserve;
  o.face_labels = std::vector<int32_t>(s.face_patch.begin(), s.face_patch.end());
  const Constraints c = classify(s.mesh, o);
  EXPECT_EQ(c.count(VertexKind::kCorner), 8u) << "the cube's corners meet three sides";
  EXPECT_EQ(c.count(VertexKind::kBoundary), 12u * (d - 1)) << "vertices inside the 12 cube edges";
  EXPECT_EQ(c.count(VertexKind::kInterior), 6u * (d - 1) * (d - 1));
  o.policy = BoundaryPolicy::kLock;
  const Constraints lock = classify(s.mesh, o);
  EXPECT_EQ(lock.count(VertexKind::kLocked), 8u + 12u * (d - 1)) << "lock: no boundary vertex moves";
  // An edge along a cube edge between two curve vertices may collapse both ways under preserve, never freely.
  size_t along = 0;
  for (auto e : s.mesh.edges()) along += c.edge_rule[e.idx()] == (kMoveFromTo | kMoveToFrom);
  EXPECT_EQ(along, 12u * (d - 2));
}

TEST(Constraints, FeatureEdgesAreCurvesUnderPreserve) {
  const int d = 8;
  const Shape s = make_cube(shape_options(d, false));
  ConstraintOptions o;
  o.policy = BoundaryPolicy::kPreserve;
  o.face_labels.assign(s.mesh.n_faces(), 7);  // one label: only the cube's 90-degree edges are curves
  const Constraints c = classify(s.mesh, o);
  EXPECT_EQ(c.count(VertexKind::kCorner), 8u) << "three feature edges meet at each corner";
  EXPECT_EQ(c.count(VertexKind::kBoundary), 12u * (d - 1)) << "vertices inside the 12 sharp cube edges";
  size_t bits = 0;
  for (uint8_t m : c.face_feature) bits += (m & 1) + ((m >> 1) & 1) + ((m >> 2) & 1);
  EXPECT_EQ(bits, 2u * 12u * d) << "each sharp edge is marked in both of its faces";
  o.feature_angle_deg = 180;
  EXPECT_EQ(classify(s.mesh, o).count(VertexKind::kInterior), s.mesh.n_vertices()) << "features off";
}

// A region boundary follows mesh edges: on an irregular triangulation it zigzags from vertex to vertex where the
// region's outline runs straight. Under preserve only the outline's own corner (the L's 90 degrees) is a corner,
// not the zigzag's; the turn is measured over three curve edges each way.
TEST(Constraints, AZigzagBoundaryTurnsOnlyAtItsOutlinesCorner) {
  const int n = 24;
  MeshArrays a;
  uint32_t seed = 7;
  auto rnd = [&seed] { seed = seed * 1664525u + 1013904223u; return (seed >> 8) / 16777216.0; };
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      const bool inner = i > 0 && i < n && j > 0 && j < n;
      a.positions.push_back((i + (inner ? 0.6 * (rnd() - 0.5) : 0)) / n);
      a.positions.push_back((j + (inner ? 0.6 * (rnd() - 0.5) : 0)) / n);
      a.positions.push_back(0);
    }
  }
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int v = j * (n + 1) + i, r = v + 1, u = v + n + 1, ur = u + 1;
      if (rnd() < 0.5) {
        a.triangles.insert(a.triangles.end(), {v, r, ur, v, ur, u});
      } else {
        a.triangles.insert(a.triangles.end(), {v, r, u, r, ur, u});
      }
    }
  }
  const Mesh m = from_arrays(a);
  ConstraintOptions o;
  o.policy = BoundaryPolicy::kPreserve;
  o.keep_borders = true;
  for (auto f : m.faces()) {  // the L: the quarter x, y > 0.5 against the rest, by face centroid
    Vec3 c(0, 0, 0);
    for (auto v : m.fv_range(f)) c += m.point(v) / 3.0;
    o.face_labels.push_back(c[0] > 0.5 && c[1] > 0.5 ? 1 : 0);
  }
  const Constraints c = classify(m, o);
  size_t boundary = 0, zigzag = 0;
  std::vector<Vec3> corners;
  for (auto v : m.vertices()) {
    const VertexKind k = c.vertex_kind[v.idx()];
    if (m.is_boundary(v)) continue;  // the arms' ends on the mesh border are corners too
    boundary += k == VertexKind::kBoundary;
    if (k == VertexKind::kCorner) corners.push_back(m.point(v));
    if (k != VertexKind::kBoundary) continue;
    std::vector<Vec3> ends;  // the vertex's two neighbours along the boundary
    for (auto h : m.voh_range(v)) {
      if (o.face_labels[m.face_handle(h).idx()] != o.face_labels[m.opposite_face_handle(h).idx()]) {
        ends.push_back(m.point(m.to_vertex_handle(h)));
      }
    }
    ASSERT_EQ(ends.size(), 2u);
    const Vec3 in = m.point(v) - ends[0], out = ends[1] - m.point(v);
    zigzag += (in | out) < 0.5 * in.norm() * out.norm();
  }
  EXPECT_GT(boundary, 20u) << "the L's two arms";
  EXPECT_GE(zigzag, 2u) << "boundary vertices where the curve turns more than 60 degrees from edge to edge";
  ASSERT_EQ(corners.size(), 1u) << "the outline's corner alone";
  EXPECT_LT((corners[0] - Vec3(0.5, 0.5, 0)).norm(), 2.0 / n);
}

// A strip along a polyline that turns by `turn` degrees at its middle vertex, the polyline a texture seam (or a
// region boundary): the middle vertex is a seam corner only past seam_corner_angle_deg (80), and a region
// boundary's corner past corner_angle_deg (60).
TEST(Constraints, ASeamTurningLessThanARightAngleMovesAlongItself) {
  auto strip = [](double turn_deg, std::vector<uint8_t>* seam_bits, std::vector<int32_t>* labels) {
    const int k = 7, mid = 3;  // polyline points c0..c6, the turn at c3
    const double t = turn_deg * M_PI / 180;
    MeshArrays a;
    std::vector<Vec3> c(k);
    for (int i = 0; i < k; ++i) {
      const double s = i - mid;
      c[i] = s <= 0 ? Vec3(s, 0, 0) : Vec3(s * std::cos(t), s * std::sin(t), 0);
    }
    for (int i = 0; i < k; ++i) {  // per point: left, centre, right, offset along the bisector's normal
      const Vec3 d = i == 0 ? c[1] - c[0] : i == k - 1 ? c[k - 1] - c[k - 2] : (c[i + 1] - c[i - 1]);
      const Vec3 n = Vec3(-d[1], d[0], 0) / d.norm();
      for (const Vec3& p : {c[i] + 0.5 * n, c[i], c[i] - 0.5 * n}) {
        a.positions.insert(a.positions.end(), {p[0], p[1], p[2]});
      }
    }
    for (int i = 0; i + 1 < k; ++i) {
      for (int side = 0; side < 2; ++side) {
        const int32_t p = 3 * i + side, q = p + 1, p2 = p + 3, q2 = q + 3;
        a.triangles.insert(a.triangles.end(), {p, q, q2, p, q2, p2});
      }
    }
    const Mesh m = from_arrays(a);
    for (auto f : m.faces()) {
      std::vector<int> v;
      for (auto x : m.fv_range(f)) v.push_back(x.idx());
      uint8_t bits = 0;
      for (int e = 0; e < 3; ++e) {
        const int x = v[e], y = v[(e + 1) % 3];
        if (x % 3 == 1 && y % 3 == 1) bits |= uint8_t(1u << e);  // both on the polyline: the seam
      }
      if (seam_bits) seam_bits->push_back(bits);
      Vec3 centre(0, 0, 0);
      for (int x : v) centre += m.point(Mesh::VertexHandle(x)) / 3.0;
      int side = 0;
      for (int x : v) side += x % 3 == 0 ? 1 : x % 3 == 2 ? -1 : 0;
      if (labels) labels->push_back(side > 0 ? 1 : 0);
    }
    return m;
  };
  const int32_t mid = 3 * 3 + 1;
  for (const double turn : {0.0, 70.0, 90.0}) {
    ConstraintOptions seams;
    seams.keep_borders = false;
    const Mesh m = strip(turn, &seams.seam_edges, nullptr);
    const VertexKind k = classify(m, seams).vertex_kind[mid];
    EXPECT_EQ(k, turn > 80 ? VertexKind::kCorner : VertexKind::kBoundary) << "a seam turning " << turn;
    ConstraintOptions regions;
    regions.policy = BoundaryPolicy::kPreserve;
    regions.keep_borders = false;
    const Mesh r = strip(turn, nullptr, &regions.face_labels);
    EXPECT_EQ(classify(r, regions).vertex_kind[mid], turn > 60 ? VertexKind::kCorner : VertexKind::kBoundary)
        << "a region boundary turning " << turn;
  }
}

TEST(Constraints, KeptBordersAreLockedAndFreedBordersMoveAlongThem) {
  const Mesh m = square_with_centre();
  ConstraintOptions o;
  Constraints c = classify(m, o);
  EXPECT_EQ(c.count(VertexKind::kLocked), 8u);
  EXPECT_EQ(c.vertex_kind[4], VertexKind::kInterior);
  o.keep_borders = false;
  c = classify(m, o);
  EXPECT_EQ(c.count(VertexKind::kBorder), 4u) << "the border's straight runs";
  EXPECT_EQ(c.count(VertexKind::kCorner), 4u) << "the square's corners (the border turns 90 degrees)";
}

TEST(Constraints, PolicyWithoutLabelsOrWrongLengthIsRefused) {
  const Mesh m = square_with_centre();
  ConstraintOptions o;
  o.policy = BoundaryPolicy::kPreserve;
  EXPECT_THROW(classify(m, o), OptionError);
  o.face_labels = {1, 2, 3};
  EXPECT_THROW(classify(m, o), OptionError);
}

// ---- tiny meshes, exact results ----

TEST(Decimate, SquareCentreCollapsesIntoACornerAndBordersStay) {
  Mesh m = square_with_centre();
  DecimateOptions o;
  o.target_faces = 1;
  const DecimateReport r = decimate(m, o);
  EXPECT_EQ(r.faces_after, 6u) << "one collapse of the centre into a border vertex (two faces go)";
  EXPECT_EQ(r.stop, StopReason::kNoLegalCollapse);
  EXPECT_GT(r.refused.border, 0u);
  EXPECT_EQ(r.vertices_after, 8u);
  for (auto v : m.vertices()) EXPECT_TRUE(m.is_boundary(v));
}

TEST(Decimate, TetrahedronCannotShrink) {
  MeshArrays a;
  a.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  a.triangles = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  Mesh m = from_arrays(a);
  DecimateOptions o;
  o.target_faces = 1;
  const DecimateReport r = decimate(m, o);
  EXPECT_EQ(r.faces_after, 4u);
  EXPECT_EQ(r.stop, StopReason::kNoLegalCollapse);
  EXPECT_GT(r.refused.topology, 0u);
}

// A tetrahedron's faces stand 54.7 degrees from the cube's: beyond the 45-degree drift limit, which gives way
// when nothing else can collapse, so the limit never stops a run by itself.
TEST(Decimate, DriftLimitGivesWayWhenNothingElseCollapses) {
  for (const double drift : {45.0, 10.0}) {
    Mesh m = make_sparse_cube().mesh;
    DecimateOptions o;
    o.target_faces = 4;
    o.max_drift_angle_deg = drift;
    const DecimateReport r = decimate(m, o);
    EXPECT_EQ(r.faces_after, 4u) << drift;
    EXPECT_EQ(r.stop, StopReason::kTargetReached) << drift;
  }
}

// The largest distance, over the diagonal, from an output face's centroid or edge midpoint to the input.
double farthest_face_point(const Mesh& input, const Mesh& output) {
  const detail::TriangleBvh bvh(input);
  double worst = 0;
  for (Mesh::FaceHandle f : output.faces()) {
    Vec3 q[3];
    int k = 0;
    for (Mesh::VertexHandle v : output.fv_range(f)) q[k++] = output.point(v);
    const Vec3 points[4] = {(q[0] + q[1] + q[2]) / 3.0, 0.5 * (q[0] + q[1]), 0.5 * (q[1] + q[2]),
                            0.5 * (q[2] + q[0])};
    for (const Vec3& x : points) worst = std::max(worst, bvh.closest(x).distance);
  }
  return worst / bbox_diagonal(input);
}

// The irregular CAD part at 1% (46 faces): with no distance limit faces end across its hole and its chamfer,
// 5% of the diagonal off the surface though every corner of theirs is on it; under the default 1% limit (which
// doubles where 46 faces cannot hold it) the farthest is 2%, and the run reaches the same face count. (An
// irregular cube did this too, until a pass stopped taking a refused collapse's dearer fallback out of cost
// order at the end of its window.)
TEST(Decimate, SurfaceDistanceLimitKeepsFacesOnTheInput) {
  ShapeOptions so;
  so.irregular = true;
  so.jitter = 0.3;
  so.seed = 1;
  const Mesh input = make_cad_part(so).mesh;
  DecimateOptions o;
  o.ratio = 0.01;
  ASSERT_EQ(o.max_surface_distance, 0.01);
  Mesh limited = input;
  const DecimateReport r = decimate(limited, o);
  EXPECT_EQ(r.stop, StopReason::kTargetReached);
  EXPECT_GT(r.refused.distance, 0u);
  o.max_surface_distance = 0;
  Mesh free = input;
  const DecimateReport rf = decimate(free, o);
  EXPECT_EQ(rf.faces_after, r.faces_after);
  EXPECT_EQ(rf.refused.distance, 0u);
  EXPECT_GT(farthest_face_point(input, free), 0.04);
  EXPECT_LT(farthest_face_point(input, limited), 0.5 * farthest_face_point(input, free));
}

// A cylinder's rims are creases. Without their planes a rim vertex sits where its faces' planes meet, at no
// error, wherever chords along the rim cut it; with them the chords cost what they cut, and the farthest
// point of the output comes nearly twice as near the input (0.0094% of the diagonal against 0.0170%). The
// corpus cylinder (24, irregular, rotated) at 10%.
TEST(Decimate, CreasePlanesHoldACylindersRims) {
  const Mesh input = make_cylinder(shape_options(24, true, true, 1)).mesh;
  DecimateOptions o;
  o.ratio = 0.1;
  ASSERT_EQ(o.crease_plane_weight, 8.0);
  Mesh held = input;
  decimate(held, o);
  o.crease_plane_weight = 0;
  Mesh free = input;
  decimate(free, o);
  EXPECT_EQ(held.n_faces(), free.n_faces());
  const double h = farthest_face_point(input, held), f = farthest_face_point(input, free);
  EXPECT_LT(h, 0.6 * f) << h << " with the planes, " << f << " without";
}

// The planes are only along creases: a sphere has none, and decimates to the same output with any weight.
TEST(Decimate, CreasePlanesLeaveASmoothMeshAlone) {
  const Mesh input = make_sphere(shape_options(16, true, true, 2)).mesh;
  DecimateOptions o;
  o.ratio = 0.1;
  Mesh a = input, b = input;
  decimate(a, o);
  o.crease_plane_weight = 0;
  decimate(b, o);
  ASSERT_EQ(a.n_vertices(), b.n_vertices());
  for (auto v : a.vertices()) ASSERT_EQ(a.point(v), b.point(v));
}

// An irregular cube decimates onto its own faces with any crease plane weight, rotated or not. A pass used to
// take a refused collapse's dearer fallback at the end of its window whatever it cost: at weight 4 a cube edge
// vertex and its neighbour went to their midpoint, 0.4% of the diagonal off a side, where a cheaper collapse
// was waiting outside the window.
TEST(Decimate, IrregularCubeStaysOnItsSidesWithAnyCreasePlaneWeight) {
  for (const bool rotate : {false, true}) {
    const Mesh input = make_cube(shape_options(24, true, rotate, 1)).mesh;
    for (const double w : {0.0, 2.0, 4.0, 8.0, 16.0}) {
      Mesh m = input;
      DecimateOptions o;
      o.ratio = 0.1;
      o.crease_plane_weight = w;
      decimate(m, o);
      EXPECT_LT(farthest_face_point(input, m), 1e-9) << "weight " << w << (rotate ? ", rotated" : "");
    }
  }
}

// Like the drift limit, the distance limit gives way when nothing else can collapse: the sparse cube still
// ends as a tetrahedron, whose faces cut 19% of the diagonal into the cube.
TEST(Decimate, SurfaceDistanceLimitGivesWayWhenNothingElseCollapses) {
  Mesh m = make_sparse_cube().mesh;
  DecimateOptions o;
  o.target_faces = 4;
  const DecimateReport r = decimate(m, o);
  EXPECT_EQ(r.faces_after, 4u);
  EXPECT_EQ(r.stop, StopReason::kTargetReached);
  EXPECT_GT(r.refused.distance, 0u);
}

// A fang on a gently curved sheet: one triangle of the grid replaced by a thin three-sided spike. Each face of
// the spike holds two of its three base corners, so the quadrics see collapsing the tip into a base corner as
// almost free, and the surface distance limit, which holds the new faces near the input, does not see the
// spike go either: the tip must stay within the limit of the faces that would replace it. The kept border
// stops the run short of its target (51 faces; a sheet with 64 border vertices kept), so the limit doubles
// until it is off: the tip stands 0.4 high, 28% of the diagonal, beyond the limit up to 32%. (At 0.2 high it
// went once the limit passed 16%, or not, by the collapse order.) The spike's six edges are a crease, whose
// planes let the run reach 64 faces instead of 70 and so take the tip once the limit has doubled past its
// height: the test turns them off, to show the rule on the quadrics that miss the tip.
TEST(Decimate, SurfaceDistanceLimitKeepsASpikesTip) {
  MeshArrays a;
  const int n = 16;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      const double x = i / double(n), y = j / double(n);
      a.positions.insert(a.positions.end(), {x, y, 0.05 * std::sin(3 * x) * std::cos(2 * y)});
    }
  }
  const int32_t tip = (n + 1) * (n + 1);
  Vec3 tip_at;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int32_t v = j * (n + 1) + i;
      if (i == n / 2 && j == n / 2) {
        const double cx = (3 * i + 2.0) / (3.0 * n), cy = (3 * j + 1.0) / (3.0 * n);  // the centroid
        tip_at = Vec3(cx, cy, 0.4);
        a.positions.insert(a.positions.end(), {cx, cy, 0.4});
        a.triangles.insert(a.triangles.end(), {v, v + 1, tip, v + 1, v + n + 2, tip, v + n + 2, v, tip});
      } else {
        a.triangles.insert(a.triangles.end(), {v, v + 1, v + n + 2});
      }
      a.triangles.insert(a.triangles.end(), {v, v + n + 2, v + n + 1});
    }
  }
  const Mesh input = from_arrays(a);
  for (const double limit : {0.01, 0.0}) {
    Mesh m = input;
    DecimateOptions o;
    o.ratio = 0.1;
    o.max_surface_distance = limit;
    o.crease_plane_weight = 0;
    decimate(m, o);
    double nearest = std::numeric_limits<double>::infinity();
    for (auto v : m.vertices()) nearest = std::min(nearest, (m.point(v) - tip_at).norm());
    if (limit > 0) {
      EXPECT_LT(nearest, 0.01 * bbox_diagonal(input)) << "the fang's tip went";
    } else {
      EXPECT_GT(nearest, 0.1) << "without the limit the tip goes (or the test no longer shows the rule)";
    }
  }
}

// With no collapse left above the target, the parts lying on the rest go (the tiles on the sheet), smallest
// first, until the target; the square on its own and the sheet stay.
TEST(Decimate, SeparatePartsOnTheRestGoWhereNothingElseCanCollapse) {
  const Mesh input = test::tiled_sheet(50);
  auto floating_kept = [](const Mesh& m) {
    for (auto v : m.vertices()) {
      if (std::fabs(m.point(v)[2] - 0.5) < 1e-9) return true;
    }
    return false;
  };
  DecimateOptions o;
  o.keep_borders = false;  // the sheet goes down to its two faces
  o.target_faces = 50;
  Mesh m = input;
  DecimateReport r = decimate(m, o);
  EXPECT_EQ(r.stop, StopReason::kTargetReached);
  EXPECT_LE(m.n_faces(), 50u);
  EXPECT_GT(r.parts_removed, 0u);
  EXPECT_EQ(r.part_faces_removed, 2 * r.parts_removed);
  EXPECT_TRUE(floating_kept(m));
  // Beyond what the tiles hold, it stops short with every tile gone but the square on its own and the sheet.
  m = input;
  o.target_faces = 2;
  r = decimate(m, o);
  EXPECT_EQ(r.stop, StopReason::kNoLegalCollapse);
  EXPECT_EQ(r.parts_removed, 50u);
  EXPECT_TRUE(floating_kept(m));
  EXPECT_EQ(m.n_faces(), 4u);
  // Off: it stops short with every part.
  for (int off = 0; off < 2; ++off) {
    m = input;
    o.target_faces = 50;
    o.remove_parts = off == 1;
    o.max_surface_distance = off == 1 ? 0 : 0.01;
    r = decimate(m, o);
    EXPECT_EQ(r.parts_removed, 0u);
    EXPECT_EQ(m.n_faces(), 2u + 2u * 51u);
  }
}

TEST(Decimate, BadOptionsAreRefused) {
  Mesh m = make_cube(shape_options(4)).mesh;
  DecimateOptions o;
  o.ratio = 0;
  EXPECT_THROW(decimate(m, o), OptionError);
  o.ratio = 1.5;
  EXPECT_THROW(decimate(m, o), OptionError);
  o.ratio = 0.5;
  o.max_error = -1;
  EXPECT_THROW(decimate(m, o), OptionError);
  o.max_error = 0.1;
  o.face_labels = {1, 2};
  EXPECT_THROW(decimate(m, o), OptionError);
  o.face_labels.clear();
  o.vertex_labels = {1};
  EXPECT_THROW(decimate(m, o), OptionError);
  o.vertex_labels.clear();
  o.feature_angle_deg = 200;
  EXPECT_THROW(decimate(m, o), OptionError);
  o.feature_angle_deg = 60;
  o.max_drift_angle_deg = 0;
  EXPECT_THROW(decimate(m, o), OptionError);
  o.max_drift_angle_deg = 45;
  for (double bad : {-0.01, 0.0005, 1.5, std::nan("")}) {
    o.max_surface_distance = bad;
    EXPECT_THROW(decimate(m, o), OptionError) << bad;
  }
  o.max_surface_distance = 0.01;
  o.threads = -1;
  EXPECT_THROW(decimate(m, o), OptionError);
  o.threads = 0;
  o.policy = BoundaryPolicy::kLock;
  EXPECT_THROW(decimate(m, o), OptionError) << "lock without labels";
  Mesh empty;
  EXPECT_THROW(decimate(empty, DecimateOptions{}), MeshError);
  // Coordinates that are not numbers would make costs NaN: refused. (A mesh of 1e200 is decimated at a scale
  // its squares fit: TinyAndHugeMeshesDecimateAsAtSizeOne.)
  for (double bad : {std::nan(""), std::numeric_limits<double>::infinity()}) {
    Mesh huge = make_cube(shape_options(4)).mesh;
    huge.set_point(*huge.vertices().begin(), Vec3(bad, 0, 0));
    EXPECT_THROW(decimate(huge, DecimateOptions{}), MeshError) << bad;
  }
  EXPECT_THROW(parse_boundary_policy("keep"), OptionError);
  EXPECT_THROW(parse_placement("best"), OptionError);
}

Mesh scaled(const Mesh& m, double by) {
  Mesh out = m;
  for (auto v : out.vertices()) out.set_point(v, out.point(v) * by);
  return out;
}

// A mesh far smaller or larger than 1 (squared distances of a sphere of radius 2^-700 are 0 in a double, of
// 2^700 infinite; the degeneracy test takes eighth powers) is decimated as the same mesh of size 1 is: the
// same collapses, its points the same scaled (the scale it is decimated at is a power of two, which rounds
// nothing), its error and diagonal in its own units. The same for a LOD chain, and under preserve; and a
// sphere of radius 1e-200 or 1e200 (no power of two) reaches the same face count with no degenerate face.
TEST(Decimate, TinyAndHugeMeshesDecimateAsAtSizeOne) {
  const Mesh unit = make_sphere(shape_options(10)).mesh;
  for (BoundaryPolicy policy : {BoundaryPolicy::kNone, BoundaryPolicy::kPreserve}) {
    DecimateOptions o;
    o.ratio = 0.2;
    o.policy = policy;
    if (policy == BoundaryPolicy::kPreserve) {
      for (auto f : unit.faces()) o.face_labels.push_back(unit.calc_face_centroid(f)[2] > 0.3 ? 1 : 0);
    }
    Mesh want = unit;
    const DecimateReport w = decimate(want, o);
    for (int e : {-700, 700}) {
      SCOPED_TRACE(std::string(to_string(policy)) + " at 2^" + std::to_string(e));
      Mesh got = scaled(unit, std::ldexp(1.0, e));
      const DecimateReport g = decimate(got, o);
      EXPECT_EQ(g.faces_after, w.faces_after);
      EXPECT_EQ(g.source_vertex, w.source_vertex);
      EXPECT_EQ(g.face_labels, w.face_labels);
      EXPECT_EQ(test::faces_of(got), test::faces_of(want));
      for (auto v : got.vertices()) EXPECT_EQ(got.point(v), want.point(v) * std::ldexp(1.0, e)) << v.idx();
      EXPECT_EQ(g.max_error, std::ldexp(w.max_error, e));
      EXPECT_EQ(g.diagonal, std::ldexp(w.diagonal, e));
      EXPECT_EQ(g.max_error_relative, w.max_error_relative);
      // A chain: each level the caller sees (in its own mesh, or a copy) is in the caller's units.
      std::vector<Mesh> unit_levels, levels;
      Mesh unit_out, out;
      decimate_chain(unit, unit_out, o, {400, 200}, nullptr,
                     [&](size_t, const Mesh& m, const DecimateReport&) { unit_levels.push_back(m); });
      const Mesh big = scaled(unit, std::ldexp(1.0, e));
      decimate_chain(big, out, o, {400, 200}, nullptr, [&](size_t, const Mesh& m, const DecimateReport& r) {
        levels.push_back(m);
        EXPECT_EQ(r.diagonal, g.diagonal);
      });
      ASSERT_EQ(levels.size(), 2u);
      for (size_t i = 0; i < 2; ++i) {
        EXPECT_EQ(test::faces_of(levels[i]), test::faces_of(unit_levels[i])) << "level " << i;
        for (auto v : levels[i].vertices())
          EXPECT_EQ(levels[i].point(v), unit_levels[i].point(v) * std::ldexp(1.0, e)) << "level " << i;
      }
      EXPECT_EQ(test::faces_of(out), test::faces_of(unit_out));
      for (auto v : out.vertices()) EXPECT_EQ(out.point(v), unit_out.point(v) * std::ldexp(1.0, e));
    }
    for (double by : {1e-200, 1e200}) {
      SCOPED_TRACE(std::string(to_string(policy)) + " at " + std::to_string(std::log10(by)));
      Mesh got = scaled(unit, by);
      const DecimateReport g = decimate(got, o);
      EXPECT_EQ(g.faces_after, w.faces_after);
      EXPECT_NEAR(g.diagonal / by, w.diagonal, 1e-12 * w.diagonal);
      EXPECT_NEAR(g.max_error_relative, w.max_error_relative, 0.2 * w.max_error_relative);
      const Mesh back = scaled(got, 1 / by);
      for (auto f : back.faces()) EXPECT_GT(face_area(back, f), 0) << "face " << f.idx();
    }
  }
}

// Lock keeps its early stop: a run whose locks leave it short of the target does not also take the collapses
// far from the surface that the doubled distance limit lets through on the way there. A coarse sphere cut into
// a region per band of faces (every band boundary locked) stops short at 5%, with every output face within
// the limit of the input surface, and its output is the run with the limit held.
TEST(Decimate, LockThatStopsShortStaysWithinTheDistanceLimit) {
  const Mesh sphere = make_sphere(shape_options(10)).mesh;
  DecimateOptions o;
  o.policy = BoundaryPolicy::kLock;
  o.ratio = 0.05;
  for (auto f : sphere.faces()) {
    const Vec3 c = (sphere.point(sphere.to_vertex_handle(sphere.halfedge_handle(f))) +
                    sphere.point(sphere.from_vertex_handle(sphere.halfedge_handle(f)))) / 2;
    o.face_labels.push_back(static_cast<int32_t>(std::floor((c[2] + 1.0) * 3)));
  }
  Mesh out = sphere;
  const DecimateReport r = decimate(out, o);
  ASSERT_EQ(r.stop, StopReason::kNoLegalCollapse);
  ASSERT_GT(r.faces_after, r.target_faces);
  const double limit = o.max_surface_distance * r.diagonal;
  const DistanceReport d = mesh_distance(sphere, out, SampleOptions{20000, 1});
  EXPECT_LE(d.backward.max * d.diagonal, 1.05 * limit) << "the output's surface is within the limit";
  // Without the limit held (the lock run that reaches as far as the doubling lets it), more faces go.
  DecimateOptions plain = o;
  plain.policy = BoundaryPolicy::kNone;
  plain.face_labels.clear();
  Mesh free = sphere;
  EXPECT_LE(decimate(free, plain).faces_after, r.target_faces);
}

// Vertex labels come back one per output vertex under preserve when it gives up its creases on the way (its
// relaxation steps get face and vertex labels from the stage before): they were dropped there.
TEST(Decimate, VertexLabelsSurvivePreservesRelaxation) {
  const Mesh cube = make_cube(shape_options(8)).mesh;
  const Segmentation s = segment(cube);
  bool relaxed = false;
  for (double ratio : {0.5, 0.2, 0.05}) {
    Mesh out = cube;
    DecimateOptions o;
    o.ratio = ratio;
    o.policy = BoundaryPolicy::kPreserve;
    o.vertex_labels = s.vertex_labels;
    const DecimateReport r = decimate(out, o);
    EXPECT_EQ(r.vertex_labels.size(), out.n_vertices()) << ratio << " relaxation " << to_string(r.relaxation);
    EXPECT_EQ(r.face_labels.size(), out.n_faces()) << ratio;
    relaxed = relaxed || r.relaxation != Relaxation::kNone;
  }
  EXPECT_TRUE(relaxed) << "a ratio where preserve gives something up";
}

// Without constraint too, a run that cannot reach its target does not take collapses beyond four times the
// distance limit on the way to stopping short: a 12-face cube asked for one face keeps its 12 faces and its
// shape instead of folding into a flat tetrahedron.
TEST(Decimate, PlainThatStopsShortStaysWithinFourTimesTheDistanceLimit) {
  const Mesh cube = make_shape("sparse-cube", ShapeOptions{}).mesh;
  ASSERT_EQ(cube.n_faces(), 12u);
  Mesh out = cube;
  DecimateOptions o;
  o.ratio = 0.1;
  const DecimateReport r = decimate(out, o);
  EXPECT_EQ(r.stop, StopReason::kNoLegalCollapse);
  EXPECT_GT(r.faces_after, r.target_faces);
  const DistanceReport d = mesh_distance(cube, out, SampleOptions{20000, 1});
  EXPECT_LE(d.hausdorff, 4.05 * o.max_surface_distance);
}

TEST(Decimate, CancelLeavesTheMeshUntouched) {
  Mesh m = make_sphere(shape_options(40)).mesh;
  const auto before = bytes(m);
  DecimateOptions o;
  o.ratio = 0.05;
  int calls = 0;
  o.progress = [&](double) { return ++calls < 2; };
  EXPECT_THROW(decimate(m, o), Cancelled);
  EXPECT_EQ(bytes(m), before);
}

TEST(Decimate, EndpointPlacementKeepsInputPositions) {
  const Shape s = make_torus(shape_options(24));
  Mesh m = s.mesh;
  DecimateOptions o;
  o.ratio = 0.1;
  o.placement = Placement::kEndpoint;
  const DecimateReport r = decimate(m, o);
  ASSERT_EQ(r.source_vertex.size(), m.n_vertices());
  for (auto v : m.vertices()) {
    ASSERT_EQ(m.point(v), s.mesh.point(s.mesh.vertex_handle(r.source_vertex[v.idx()])));
  }
}

TEST(Decimate, MaxErrorStopsFirst) {
  Mesh m = make_sphere(shape_options(30)).mesh;
  DecimateOptions o;
  o.ratio = 0.01;
  o.max_error = 1e-3;
  const DecimateReport r = decimate(m, o);
  EXPECT_EQ(r.stop, StopReason::kErrorBound);
  EXPECT_LE(r.max_error_relative, 1e-3);
  EXPECT_GT(r.faces_after, r.target_faces);
}

// ---- issue 3: the cube ----

TEST(Decimate, FineCubeWithPreserveEndsAsTheTwelveTriangleCube) {
  const Shape s = make_cube(shape_options(50));  // 30,000 faces, irregular
  DecimateOptions o;
  o.target_faces = 4;
  o.policy = BoundaryPolicy::kPreserve;
  o.face_labels = std::vector<int32_t>(s.face_patch.begin(), s.face_patch.end());  // the six sides
  Mesh m = s.mesh;
  const DecimateReport r = decimate(m, o);
  EXPECT_EQ(r.faces_after, 12u);
  EXPECT_EQ(r.vertices_after, 8u);
  EXPECT_EQ(r.stop, StopReason::kNoLegalCollapse);
  EXPECT_EQ(cube_corners(m), 8u);
  // With the default segmentation's labels the corners stay too (they turn the curves by 90 degrees); a few
  // three-region junctions one ring away from a corner stay with them.
  const Segmentation seg = segment(s.mesh);
  Mesh ms = s.mesh;
  DecimateOptions os = o;
  os.face_labels = seg.face_labels;
  const DecimateReport rs = decimate(ms, os);
  const size_t seg_corners = cube_corners(ms);
  EXPECT_EQ(seg_corners, 8u);
  std::printf("cube preserve with the segmentation's %zu regions: %zu faces, %zu of 8 corners\n",
              seg.region_count(), rs.faces_after, seg_corners);
  std::printf("cube preserve: %zu -> %zu faces in %.3f s, stop: %s\n", r.faces_before, r.faces_after, r.seconds(),
              to_string(r.stop));
  // The same target without the boundaries goes below the cube, and its corners move.
  Mesh n = s.mesh;
  DecimateOptions none = o;
  none.policy = BoundaryPolicy::kNone;
  const DecimateReport rn = decimate(n, none);
  const size_t corners = cube_corners(n);
  EXPECT_LT(corners, 8u) << rn.faces_after << " faces";
  EXPECT_LT(rn.faces_after, 12u);
  std::printf("cube none: %zu faces, %zu of 8 corners in place\n", rn.faces_after, corners);
}

// ---- preserve's curves against the output's vertices ----

/// An irregular sphere cut into four regions by the planes x = 0 and z = 0 (by face centroid): its region
/// boundaries zigzag along the edges, two great circles that need many vertices to stay within the tolerance.
Mesh quartered_sphere(std::vector<int32_t>& labels) {
  Mesh m = make_sphere(shape_options(24)).mesh;
  labels.clear();
  for (auto f : m.faces()) {
    Vec3 c(0, 0, 0);
    for (auto v : m.fv_range(f)) c += m.point(v);
    labels.push_back((c[0] > 0 ? 1 : 0) + (c[2] > 0 ? 2 : 0));
  }
  return m;
}

std::vector<double> positions_of(const Mesh& m) { return to_arrays(m).positions; }

TEST(Decimate, CurvesTheOutputCannotHoldWeighAsTheSurface) {
  std::vector<int32_t> labels;
  const Mesh sphere = quartered_sphere(labels);
  DecimateOptions o;
  o.policy = BoundaryPolicy::kPreserve;
  o.face_labels = labels;
  DecimateOptions full = o;  // the curves at their own weights, whatever they need
  full.curve_vertex_share = 1e9;
  DecimateOptions one = full;  // and at the surface's
  one.curve_weight = one.crease_weight = 1;
  for (const double ratio : {0.5, 0.02}) {
    o.ratio = full.ratio = one.ratio = ratio;
    Mesh out = sphere, out_full = sphere, out_one = sphere;
    const DecimateReport r = decimate(out, o);
    decimate(out_full, full);
    decimate(out_one, one);
    ASSERT_GT(r.curve_vertices_needed, 40u);
    const bool over = static_cast<double>(r.curve_vertices_needed) > o.curve_vertex_share * r.target_faces / 2;
    EXPECT_EQ(r.curve_weights_lowered, over) << ratio;
    EXPECT_EQ(over, ratio < 0.1) << "half the faces hold the two circles, 2% does not: " << r.curve_vertices_needed
                                 << " needed for " << r.target_faces << " faces";
    // Lowered: the run is the one at weight 1; else the one at the curves' own weights, bit for bit.
    EXPECT_EQ(positions_of(out), positions_of(over ? out_one : out_full)) << ratio;
    EXPECT_LE(r.faces_after, r.target_faces) << ratio;
    EXPECT_GE(r.faces_after + 2, r.target_faces) << ratio;
  }
  // The needs are the same however far the run goes, and 1e9 turns the rule off.
  o.curve_vertex_share = 1e9;
  Mesh off = sphere;
  const DecimateReport r = decimate(off, o);
  EXPECT_FALSE(r.curve_weights_lowered);
  EXPECT_EQ(r.curve_vertices_needed, 0u) << "not counted when the share cannot be exceeded";
}

// ---- issue 14: what preserve gave up, in the report ----

/// A flat nx-by-ny grid of unit squares, two triangles each, labelled 0 below the row of vertices at y = ny/2
/// and 1 above, with that row's middle vertex lifted `bump` out of the plane.
Mesh two_label_grid(int nx, int ny, double bump, std::vector<int32_t>& labels) {
  MeshArrays a;
  for (int y = 0; y <= ny; ++y) {
    for (int x = 0; x <= nx; ++x) {
      a.positions.insert(a.positions.end(), {double(x), double(y), x == nx / 2 && y == ny / 2 ? bump : 0.0});
    }
  }
  labels.clear();
  for (int y = 0; y < ny; ++y) {
    for (int x = 0; x < nx; ++x) {
      const int32_t v = y * (nx + 1) + x;
      a.triangles.insert(a.triangles.end(), {v, v + 1, v + nx + 2, v, v + nx + 2, v + nx + 1});
      labels.insert(labels.end(), 2, y < ny / 2 ? 0 : 1);
    }
  }
  return from_arrays(a);
}

/// The input vertices between faces of two labels that the output (its report's source_vertex) lacks.
size_t boundary_vertices_gone(const Mesh& in, const std::vector<int32_t>& labels, const DecimateReport& r) {
  const std::set<int32_t> kept(r.source_vertex.begin(), r.source_vertex.end());
  size_t gone = 0;
  for (auto v : in.vertices()) {
    std::set<int32_t> around;
    for (auto f : in.vf_range(v)) around.insert(labels[f.idx()]);
    gone += around.size() > 1 && !kept.count(v.idx());
  }
  return gone;
}

/// The largest distance of a removed input boundary vertex to the nearest output boundary edge anywhere
/// between the same two labels (no regions merged): a lower bound of DecimateReport::boundary_deviation, in
/// mesh units.
double nearest_boundary_distance(const Mesh& in, const std::vector<int32_t>& labels, const Mesh& out,
                                 const DecimateReport& r) {
  auto pair_of = [](int32_t a, int32_t b) { return std::make_pair(std::min(a, b), std::max(a, b)); };
  std::map<std::pair<int32_t, int32_t>, std::vector<std::pair<Vec3, Vec3>>> segments;
  for (auto e : out.edges()) {
    if (out.is_boundary(e)) continue;
    const auto h = out.halfedge_handle(e, 0);
    const int32_t a = r.face_labels[out.face_handle(h).idx()];
    const int32_t b = r.face_labels[out.opposite_face_handle(h).idx()];
    if (a == b) continue;
    segments[pair_of(a, b)].push_back(
        {out.point(out.from_vertex_handle(h)), out.point(out.to_vertex_handle(h))});
  }
  const std::set<int32_t> kept(r.source_vertex.begin(), r.source_vertex.end());
  double worst = 0;
  for (auto e : in.edges()) {
    if (in.is_boundary(e)) continue;
    const auto h = in.halfedge_handle(e, 0);
    const int32_t a = labels[in.face_handle(h).idx()], b = labels[in.opposite_face_handle(h).idx()];
    if (a == b) continue;
    for (auto v : {in.from_vertex_handle(h), in.to_vertex_handle(h)}) {
      if (kept.count(v.idx())) continue;
      double d = std::numeric_limits<double>::infinity();
      for (const auto& [p, q] : segments[pair_of(a, b)]) {
        const Vec3 pq = q - p;
        const double t = std::clamp(dot(in.point(v) - p, pq) / pq.sqrnorm(), 0.0, 1.0);
        d = std::min(d, (in.point(v) - (p + t * pq)).norm());
      }
      worst = std::max(worst, d);
    }
  }
  return worst;
}

// A straight boundary across a flat grid, but for one vertex lifted out of the plane: preserve at the fewest
// faces it can reach replaces the boundary by the one segment between its ends, so the boundary's deviation
// is exactly the lift, and the two regions are beyond the tolerance when the lift is.
TEST(Decimate, PreserveReportsTheBoundaryItSimplifiedBeyondTheTolerance) {
  for (const double bump : {0.05, 0.005, 0.0}) {
    std::vector<int32_t> labels;
    const Mesh in = two_label_grid(8, 4, bump, labels);
    DecimateOptions o;
    o.policy = BoundaryPolicy::kPreserve;
    o.face_labels = labels;
    o.keep_borders = false;
    o.target_faces = 4;  // the two halves' quads: their 4 corners and the boundary's 2 ends are corners
    Mesh m;
    const DecimateReport r = decimate(in, m, o);
    ASSERT_EQ(r.faces_after, 4u) << "bump " << bump;
    EXPECT_EQ(r.relaxation, Relaxation::kNone);
    EXPECT_EQ(r.boundary_vertices_removed, 7u) << "the row's 9 vertices less its ends";
    EXPECT_EQ(r.boundary_vertices_removed, boundary_vertices_gone(in, labels, r));
    EXPECT_EQ(r.corners_removed, 0u);
    EXPECT_NEAR(r.boundary_deviation * r.diagonal, bump, 1e-12)
        << "the lift, from the boundary's one segment";
    EXPECT_EQ(r.regions_beyond_tolerance,
              (bump / r.diagonal > o.curve_tolerance ? std::vector<int32_t>{0, 1} : std::vector<int32_t>{}))
        << "bump " << bump << " of a diagonal " << r.diagonal;
  }
  // Nothing collapsed, or no policy that keeps boundaries: nothing to report.
  std::vector<int32_t> labels;
  const Mesh in = two_label_grid(8, 4, 0.05, labels);
  for (BoundaryPolicy policy : {BoundaryPolicy::kPreserve, BoundaryPolicy::kNone, BoundaryPolicy::kLock}) {
    DecimateOptions o;
    o.policy = policy;
    o.face_labels = labels;
    o.ratio = policy == BoundaryPolicy::kPreserve ? 1.0 : 0.1;
    Mesh m;
    const DecimateReport r = decimate(in, m, o);
    EXPECT_EQ(r.boundary_vertices_removed, 0u) << to_string(policy);
    EXPECT_EQ(r.boundary_deviation, 0.0) << to_string(policy);
    EXPECT_TRUE(r.regions_beyond_tolerance.empty()) << to_string(policy);
  }
}

// The six patches of a sphere decimated far: their boundaries, arcs of great circles, become few chords, each
// further from its arc than the tolerance; at 20% they keep to it (the constraint's tolerance,
// curve_tolerance, is the report's). The report's measure is never below the distance to the nearest output
// boundary.
TEST(Decimate, PreserveReportsEveryRegionWhoseArcsBecameChords) {
  const Shape s = make_sphere(shape_options(20, true, true));
  const std::vector<int32_t> labels(s.face_patch.begin(), s.face_patch.end());
  for (const double ratio : {0.2, 0.005}) {
    DecimateOptions o;
    o.policy = BoundaryPolicy::kPreserve;
    o.face_labels = labels;
    o.ratio = ratio;
    Mesh m;
    const DecimateReport r = decimate(s.mesh, m, o);
    EXPECT_EQ(r.relaxation, Relaxation::kNone);
    EXPECT_EQ(r.boundary_vertices_removed, boundary_vertices_gone(s.mesh, labels, r));
    EXPECT_GT(r.boundary_vertices_removed, 0u);
    const double nearest = nearest_boundary_distance(s.mesh, labels, m, r);
    EXPECT_GE(r.boundary_deviation * r.diagonal, nearest - 1e-12);
    std::printf(
        "sphere patches at %.1f%%: %zu faces, %zu boundary vertices removed, deviation %.5f (nearest "
        "%.5f) of the diagonal, %zu regions beyond %.3f\n",
        ratio * 100, r.faces_after, r.boundary_vertices_removed, r.boundary_deviation, nearest / r.diagonal,
        r.regions_beyond_tolerance.size(), o.curve_tolerance);
    if (ratio == 0.2) {
      EXPECT_TRUE(r.regions_beyond_tolerance.empty());
      EXPECT_LE(r.boundary_deviation, o.curve_tolerance);
    } else {
      EXPECT_EQ(r.regions_beyond_tolerance, (std::vector<int32_t>{0, 1, 2, 3, 4, 5}));
      EXPECT_GT(r.boundary_deviation, o.curve_tolerance);
    }
  }
}

// A LOD chain's levels say what they gave up of the chain's input, not of the level before.
TEST(Decimate, PreserveChainLevelsReportWhatTheyGaveUpOfTheInput) {
  const Shape s = make_sphere(shape_options(20, true, true));
  const std::vector<int32_t> labels(s.face_patch.begin(), s.face_patch.end());
  DecimateOptions o;
  o.policy = BoundaryPolicy::kPreserve;
  o.face_labels = labels;
  Mesh m = s.mesh;
  std::vector<DecimateReport> levels;
  decimate_chain(m, o, {s.mesh.n_faces() / 4, s.mesh.n_faces() / 200},
                 [&](size_t, const Mesh&, const DecimateReport& r) { levels.push_back(r); });
  ASSERT_EQ(levels.size(), 2u);
  for (const DecimateReport& r : levels) {
    EXPECT_EQ(r.boundary_vertices_removed, boundary_vertices_gone(s.mesh, labels, r));
  }
  EXPECT_LT(levels[0].boundary_vertices_removed, levels[1].boundary_vertices_removed);
  EXPECT_LE(levels[0].boundary_deviation, levels[1].boundary_deviation);
  EXPECT_EQ(levels[1].regions_beyond_tolerance, (std::vector<int32_t>{0, 1, 2, 3, 4, 5}));
}

// Issue 14: preserve degrades gracefully. A region of less than 1% of the area (a few faces in the middle of
// one side) may not hold the cube above its 12 triangles: preserve merges it into the side and goes on, and
// says so. The six sides, each a sixth of the area, keep their boundaries.
TEST(Decimate, PreserveMergesRegionsUnderOnePercentToReachItsTarget) {
  const Shape s = make_cube(shape_options(16));
  std::vector<int32_t> labels(s.face_patch.begin(), s.face_patch.end());
  Mesh probe = s.mesh;
  size_t relabelled = 0;
  for (auto f : probe.faces()) {  // the faces of side 0 nearest its centre
    if (labels[f.idx()] != 0) continue;
    Vec3 c(0, 0, 0);
    for (auto v : probe.fv_range(f)) c += probe.point(v) / 3.0;
    Vec3 centre(0, 0, 0);
    int n = 0;
    for (auto g : probe.faces()) {
      if (labels[g.idx()] != 0) continue;
      for (auto v : probe.fv_range(g)) centre += probe.point(v), ++n;
    }
    centre /= n;
    if ((c - centre).norm() < 0.2) labels[f.idx()] = 7, ++relabelled;
  }
  ASSERT_GT(relabelled, 2u);
  ASSERT_LT(relabelled, probe.n_faces() / 100);
  DecimateOptions o;
  o.target_faces = 12;
  o.policy = BoundaryPolicy::kPreserve;
  o.face_labels = labels;
  Mesh m = s.mesh;
  const DecimateReport r = decimate(m, o);
  EXPECT_EQ(r.faces_after, 12u);
  EXPECT_EQ(r.relaxation, Relaxation::kSmallRegions);
  EXPECT_EQ(r.regions_merged, 1u);
  EXPECT_EQ(cube_corners(m), 8u);
  const std::set<int32_t> left(r.face_labels.begin(), r.face_labels.end());
  EXPECT_EQ(left.size(), 6u);
  // The small region's boundary went with it, uncounted by the deviation; the sides' boundaries are the
  // cube's straight edges, so what is left of them is where it was.
  EXPECT_EQ(r.boundary_vertices_removed, boundary_vertices_gone(s.mesh, labels, r));
  EXPECT_GT(r.boundary_vertices_removed, 0u);
  EXPECT_LT(r.boundary_deviation, 1e-9);
  EXPECT_TRUE(r.regions_beyond_tolerance.empty());
  // With corner values (one per corner, its vertex's height) each stage takes the values of the mesh it starts
  // from, and the run ends the same way.
  DecimateOptions vo = o;
  vo.corner_value_width = 1;
  for (auto f : s.mesh.faces()) {
    for (auto v : s.mesh.fv_range(f)) vo.corner_values.push_back(static_cast<float>(s.mesh.point(v)[2]));
  }
  Mesh mv = s.mesh;
  const DecimateReport rv = decimate(mv, vo);
  EXPECT_EQ(rv.faces_after, 12u);
  EXPECT_EQ(rv.relaxation, Relaxation::kSmallRegions);
  EXPECT_EQ(cube_corners(mv), 8u);
  // lock keeps its strict meaning: no merge, an early stop.
  Mesh l = s.mesh;
  DecimateOptions lo = o;
  lo.policy = BoundaryPolicy::kLock;
  const DecimateReport rl = decimate(l, lo);
  EXPECT_GT(rl.faces_after, 12u);
  EXPECT_EQ(rl.relaxation, Relaxation::kNone);
}

// ---- issue 3: labels that follow no crease (the six patches of a cube-sphere) ----

TEST(Decimate, SphereLabelBoundariesSurviveWithPreserve) {
  const Shape s = make_sphere(shape_options(40, true, true));  // 19,200 faces, six patches on great circles
  ASSERT_EQ(s.mesh.n_faces(), 19200u);
  const std::vector<int> labels = s.face_patch;
  const auto ref = label_boundary_segments(s.mesh, labels);
  const double diag = bbox_diagonal(s.mesh);
  double at5_none = 0;
  for (BoundaryPolicy policy : {BoundaryPolicy::kPreserve, BoundaryPolicy::kNone}) {
    for (double ratio : {0.05, 0.02}) {
      Mesh m = s.mesh;
      DecimateOptions o;
      o.ratio = ratio;
      o.policy = policy;
      o.face_labels = std::vector<int32_t>(labels.begin(), labels.end());
      const DecimateReport r = decimate(m, o);
      ASSERT_EQ(r.face_labels.size(), m.n_faces());
      const double k = kept(ref, label_boundary_segments(m, to_int(r.face_labels)), diag, 0.001);
      std::printf("sphere labels %s at %.0f%%: %zu faces, kept %.4f\n", to_string(policy), ratio * 100,
                  r.faces_after, k);
      if (policy == BoundaryPolicy::kPreserve) {
        EXPECT_GE(k, ratio == 0.05 ? 0.99 : 0.95) << "ratio " << ratio;
      } else if (ratio == 0.05) {
        at5_none = k;
      }
    }
  }
  EXPECT_LT(at5_none, 0.9) << "without the policy the label boundaries wander";
}

// ---- issue 3: geometric creases with the default segmentation ----

// The CLI's default for `basin decimate --preserve-boundaries`: segment, snap the boundaries onto creases and
// merge regions across smooth boundaries (crease_merge.hpp), decimate with preserve.
// Input edges sharper than 60 degrees, less the folds (over 170: two faces back to back, which the irregular
// generated shapes have in a few places; the decimator does not keep a fold of three edges as a crease).
std::vector<Segment3> creases_of(const Mesh& in) {
  const std::vector<Segment3> folds = sharp_edge_segments(in, 170.0);
  std::vector<Segment3> out;
  for (const Segment3& s : sharp_edge_segments(in, 60.0)) {
    bool fold = false;
    for (const Segment3& f : folds) fold = fold || (f.a == s.a && f.b == s.b);
    if (!fold) out.push_back(s);
  }
  return out;
}

double crease_kept(const Mesh& in, double ratio, double* faces_out = nullptr) {
  const Segmentation seg = segment(in);
  Mesh m = in;
  DecimateOptions o;
  o.ratio = ratio;
  o.policy = BoundaryPolicy::kPreserve;
  o.face_labels = merge_smooth_boundaries(in, seg.face_labels);
  const DecimateReport r = decimate(m, o);
  if (faces_out) *faces_out = static_cast<double>(r.faces_after);
  return kept(creases_of(in), mesh_edge_segments(m), bbox_diagonal(in), 0.001);
}

// A cylinder's rims are circles, creases between its caps and side: reduced until a rim has few vertices,
// `preserve` keeps as much of them within 0.1% of the diagonal as the unconstrained run and about its
// Hausdorff error. Before a crease edge's two ends could go to the quadric's minimiser together, a rim vertex
// only moved into its neighbour and every chord lay inside the circle: at 1% (146 faces) preserve kept 0.69 of
// the rims (plain 0.89) with 2.1x plain's Hausdorff error; now 0.97 with 0.61x.
TEST(Decimate, CurvedCreasesUnderPreserveStraddleTheirCurveAsPlainDoes) {
  const Mesh in = make_cylinder(shape_options(16, false)).mesh;
  Mesh plain = in;
  DecimateOptions o;
  o.ratio = 0.01;
  decimate(plain, o);
  const double k_plain = kept(creases_of(in), mesh_edge_segments(plain), bbox_diagonal(in), 0.001);
  double faces = 0;
  const double k_preserve = crease_kept(in, o.ratio, &faces);
  SampleOptions so;
  so.samples = 50000;
  const Segmentation seg = segment(in);
  Mesh m = in;
  o.policy = BoundaryPolicy::kPreserve;
  o.face_labels = merge_smooth_boundaries(in, seg.face_labels);
  decimate(m, o);
  const double h_plain = mesh_distance(in, plain, so).hausdorff, h = mesh_distance(in, m, so).hausdorff;
  std::printf("cylinder at 1%% (%.0f faces): crease kept %.4f (plain %.4f), Hausdorff %.5f (plain %.5f)\n",
              faces, k_preserve, k_plain, h, h_plain);
  EXPECT_GE(k_preserve, k_plain - 0.02);
  EXPECT_LE(h, 1.25 * h_plain);
}

// Issue 14: the constraints must not starve the surface. On a CAD part whose creases and small regions cannot
// all be held at the target, preserve's first stage used to go on until no legal collapse was left, moving
// crease vertices along their creases however far that took the surface (featuretype's chamfers folded into
// their corners: 1.84x plain's Hausdorff error at 10%; the box enclosure 1.73x) before the creases gave way.
// It now stops at the error a plain probe needs for the target, and the relaxed steps go on from there.
TEST(Decimate, PreserveGivesWayBeforeItCostsTheSurfaceMoreThanAPlainRun) {
  for (const char* name : {"featuretype.off", "cad/box.STL"}) {
    BASIN_REQUIRE_SHARED_MESH(path, name);
    const Mesh in = load_mesh(path).mesh;
    DecimateOptions o;
    o.ratio = 0.1;
    Mesh plain = in;
    decimate(plain, o);
    Mesh m = in;
    o.policy = BoundaryPolicy::kPreserve;
    o.face_labels = merge_smooth_boundaries(in, segment(in).face_labels);
    const DecimateReport r = decimate(m, o);
    SampleOptions so;
    so.samples = 50000;
    const double h_plain = mesh_distance(in, plain, so).hausdorff, h = mesh_distance(in, m, so).hausdorff;
    std::printf("%s at 10%%: preserve %zu faces (target %zu, relaxation: %s), Hausdorff %.5f, plain %.5f\n", name,
                r.faces_after, r.target_faces, to_string(r.relaxation), h, h_plain);
    EXPECT_NE(r.relaxation, Relaxation::kNone) << name;  // the case this guards: the first stage stops short
    EXPECT_LE(r.faces_after, r.target_faces + 2) << name;
    EXPECT_LE(h, 1.4 * h_plain) << name;
  }
}

// Issue 3 asks every sample on edges sharper than 60 degrees to stay within 0.1% of the diagonal of an output edge
// at 10%, and 96% of them on fandisk at 3%. The decimator's own feature edges (DecimateOptions::feature_angle_deg)
// keep creases the labels miss; the crease merge keeps region boundaries off smooth surface, where they cost the
// vertices the creases need (fandisk at 3%: 0.83 without it, 0.981 with it).
TEST(Decimate, FandiskCreasesSurviveAtTenPercent) {
  BASIN_REQUIRE_SHARED_MESH(path, "fandisk.obj");
  const LoadedMesh in = load_mesh(path);
  double faces = 0;
  const double k = crease_kept(in.mesh, 0.1, &faces);
  std::printf("fandisk preserve at 10%% (%.0f faces): crease kept %.5f\n", faces, k);
  EXPECT_GE(k, 1.0 - 1e-9);
}

TEST(Decimate, CadPartCreasesSurviveAtTenPercent) {
  const Shape s = make_cad_part(shape_options(40, true, true));
  double faces = 0;
  const double k = crease_kept(s.mesh, 0.1, &faces);
  std::printf("cad part (%zu faces) preserve at 10%%: %.0f faces, crease kept %.5f\n", s.mesh.n_faces(), faces, k);
  EXPECT_GE(k, 1.0 - 1e-9);
}

// Collapses inside a flat face cost nothing, so a budget goes to the curved parts first: at 10% of a CAD
// part (flat faces, a hole, fillets) the output keeps next to no vertex inside a flat face. Before the tie-break
// of flat collapses (short edges first) was made small beside any real error, it grew with the edges' length
// and outweighed the curved parts' small errors: half the output's vertices stayed inside flat faces, and the
// hole and fillets paid with several times the Hausdorff error (bench/README.md, the length bias).
TEST(Decimate, FlatFacesGiveTheirVerticesToTheCurvedParts) {
  const Mesh in = make_cad_part(shape_options(48, true, true)).mesh;
  Mesh m = in;
  DecimateOptions o;
  o.ratio = 0.1;
  decimate(m, o);
  m.update_face_normals();
  size_t flat = 0;
  for (auto v : m.vertices()) {
    const Vec3 n0 = m.normal(*m.vf_begin(v));
    bool coplanar = true;
    for (auto f : m.vf_range(v)) coplanar = coplanar && dot(m.normal(f), n0) > std::cos(0.01 * M_PI / 180);
    flat += coplanar;
  }
  std::printf("cad part at 10%%: %zu of %zu vertices inside a flat face\n", flat, m.n_vertices());
  EXPECT_LT(flat, m.n_vertices() / 20);
}

TEST(Decimate, FandiskCreasesSurviveAtThreePercent) {
  BASIN_REQUIRE_SHARED_MESH(path, "fandisk.obj");
  const LoadedMesh in = load_mesh(path);
  double faces = 0;
  const double k = crease_kept(in.mesh, 0.03, &faces);
  std::printf("fandisk preserve at 3%% (%.0f faces): crease kept %.4f\n", faces, k);
  EXPECT_GE(k, 0.96);
}

// ---- issue 3: lock ----

std::set<std::pair<int, int>> adjacent_labels(const Mesh& m, const std::vector<int32_t>& labels) {
  std::set<std::pair<int, int>> pairs;
  for (auto e : m.edges()) {
    if (m.is_boundary(e)) continue;
    const int a = labels[m.face_handle(m.halfedge_handle(e, 0)).idx()];
    const int b = labels[m.face_handle(m.halfedge_handle(e, 1)).idx()];
    if (a != b) pairs.insert({std::min(a, b), std::max(a, b)});
  }
  return pairs;
}

void check_lock(const Mesh& in, const char* name) {
  const Segmentation seg = segment(in);
  Mesh m = in;
  DecimateOptions o;
  o.target_faces = 20;
  o.policy = BoundaryPolicy::kLock;
  o.face_labels = seg.face_labels;
  const DecimateReport r = decimate(m, o);
  std::printf("%s lock: %zu regions, %zu -> %zu faces (%.1f%%), stop: %s, lock refused %zu\n", name,
              seg.region_count(), r.faces_before, r.faces_after, 100.0 * r.faces_after / r.faces_before,
              to_string(r.stop), r.refused.locked);
  EXPECT_EQ(r.stop, StopReason::kNoLegalCollapse) << name;
  EXPECT_GT(r.refused.locked, 0u) << name;
  EXPECT_GT(r.faces_after, 20u) << name;
  const auto before = adjacent_labels(in, seg.face_labels), after = adjacent_labels(m, r.face_labels);
  for (const auto& p : after) EXPECT_TRUE(before.count(p)) << name << ": regions " << p.first << "," << p.second;
  // Vertex labels: the paper's own rule, an edge whose endpoints differ never collapses.
  Mesh mv = in;
  DecimateOptions ov;
  ov.target_faces = 20;
  ov.policy = BoundaryPolicy::kLock;
  ov.vertex_labels = seg.vertex_labels;
  const DecimateReport rv = decimate(mv, ov);
  EXPECT_EQ(rv.stop, StopReason::kNoLegalCollapse) << name;
  std::set<std::pair<int, int>> vin, vout;
  for (auto e : in.edges()) {
    const auto h = in.halfedge_handle(e, 0);
    const int a = seg.vertex_labels[in.from_vertex_handle(h).idx()], b = seg.vertex_labels[in.to_vertex_handle(h).idx()];
    vin.insert({std::min(a, b), std::max(a, b)});
  }
  for (auto e : mv.edges()) {
    const auto h = mv.halfedge_handle(e, 0);
    const int a = rv.vertex_labels[mv.from_vertex_handle(h).idx()], b = rv.vertex_labels[mv.to_vertex_handle(h).idx()];
    EXPECT_TRUE(vin.count({std::min(a, b), std::max(a, b)})) << name;
  }
}

TEST(Decimate, LockStopsWhereLockedEdgesBlockEverything) {
  check_lock(make_cad_part(shape_options(24, true, true)).mesh, "cad part");
  BASIN_REQUIRE_SHARED_MESH(path, "fandisk.obj");
  check_lock(load_mesh(path).mesh, "fandisk");
}

// ---- invariants over every shape and shared mesh ----

void check_invariants(const Mesh& in, const std::string& name) {
  const long chi = euler(in);
  const bool in_manifold = manifold(in);
  std::vector<Segment3> border_in;
  for (auto e : in.edges()) {
    if (!in.is_boundary(e)) continue;
    const auto h = in.halfedge_handle(e, 0);
    border_in.push_back({in.point(in.from_vertex_handle(h)), in.point(in.to_vertex_handle(h))});
  }
  for (double ratio : {0.1, 0.01}) {
    Mesh m = in;
    DecimateOptions o;
    o.ratio = ratio;
    const DecimateReport r = decimate(m, o);
    EXPECT_EQ(euler(m), chi) << name << " at " << ratio;
    if (in_manifold) {
      EXPECT_TRUE(manifold(m)) << name;
    }
    // Closed meshes lose two faces a collapse, so an odd distance to the target ends one below it.
    if (r.stop == StopReason::kTargetReached) {
      EXPECT_GE(r.faces_after + 1, r.target_faces) << name;
    }
    if (ratio == 0.1) {
      if (in.n_faces() >= 200) {
        EXPECT_EQ(r.stop, StopReason::kTargetReached) << name;
      }
      if (m.n_faces() >= 100) {
        EXPECT_EQ(flipped_faces(in, m, r.source_vertex), 0u) << name;
      }
      // Kept borders: the same border edges, exactly.
      size_t border_out = 0;
      for (auto e : m.edges()) border_out += m.is_boundary(e);
      EXPECT_EQ(border_out, border_in.size()) << name;
      if (!border_in.empty()) {
        std::vector<Segment3> bo;
        for (auto e : m.edges()) {
          if (!m.is_boundary(e)) continue;
          const auto h = m.halfedge_handle(e, 0);
          bo.push_back({m.point(m.from_vertex_handle(h)), m.point(m.to_vertex_handle(h))});
        }
        EXPECT_EQ(boundary_keeping(border_in, bo, 1e-12, 1.0).kept_fraction, 1.0) << name;
      }
    }
  }
  // To 20 faces: no crash, still a valid mesh.
  Mesh m = in;
  DecimateOptions o;
  o.target_faces = 20;
  o.ratio = 1e-9;
  const DecimateReport r = decimate(m, o);
  EXPECT_EQ(euler(m), chi) << name << " to 20 faces";
  if (r.stop == StopReason::kTargetReached) {
    EXPECT_LE(r.faces_after, 20u) << name;
  }
}

TEST(Decimate, InvariantsOnGeneratedShapes) {
  for (const std::string& name : shape_names()) {
    check_invariants(make_shape(name, shape_options(16, true, true)).mesh, name);
  }
}

TEST(Decimate, InvariantsOnSharedMeshes) {
  BASIN_REQUIRE_SHARED_MESH(dir, "SOURCES.md");
  for (const char* name : {"fandisk.obj", "rocker-arm.obj", "featuretype.off", "chamfer-cube.off", "armadillo.obj",
                           "fertility.off", "camelhead.off", "stanford-bunny.obj", "nefertiti.obj"}) {
    const std::string path = test::shared_mesh(name);
    if (path.empty()) continue;
    check_invariants(load_mesh(path).mesh, name);
  }
}

TEST(Decimate, FaceTargetIsReachedExactly) {
  Mesh m = make_torus(shape_options(20)).mesh;
  DecimateOptions o;
  o.target_faces = 1000;
  o.ratio = 1e-9;
  const DecimateReport r = decimate(m, o);
  EXPECT_EQ(r.faces_after, 1000u);
  EXPECT_EQ(r.stop, StopReason::kTargetReached);
}

// Byte for byte the same output from run to run, and for any number of threads (costing is split across them).
TEST(Decimate, Deterministic) {
  const Shape s = make_cad_part(shape_options(36, true, true));
  ASSERT_GT(s.mesh.n_vertices(), 8192u);  // large enough that costing is split across threads
  const Segmentation seg = segment(s.mesh);
  for (BoundaryPolicy p : {BoundaryPolicy::kNone, BoundaryPolicy::kPreserve}) {
    DecimateOptions o;
    o.ratio = 0.05;
    o.policy = p;
    o.face_labels = seg.face_labels;
    Mesh a = s.mesh, b = s.mesh;
    o.threads = 1;
    const DecimateReport ra = decimate(a, o);
    o.threads = 3;
    const DecimateReport rb = decimate(b, o);
    EXPECT_EQ(bytes(a), bytes(b));
    EXPECT_EQ(ra.face_labels, rb.face_labels);
    EXPECT_EQ(ra.refused.total(), rb.refused.total());
  }
}

// A chain from a const input into the caller's meshes gives the levels the chain in place gives, builds each
// level where the caller keeps it, and leaves the input as it was; under preserve too.
TEST(Decimate, AChainIntoTheCallersMeshesIsTheChainInPlace) {
  const Shape s = make_cad_part(shape_options(12));
  const MeshArrays input = to_arrays(s.mesh);
  const std::vector<size_t> targets = {s.mesh.n_faces() / 2, s.mesh.n_faces() / 5, s.mesh.n_faces() / 20};
  for (BoundaryPolicy policy : {BoundaryPolicy::kNone, BoundaryPolicy::kPreserve}) {
    SCOPED_TRACE(static_cast<int>(policy));
    DecimateOptions o;
    o.policy = policy;
    if (policy == BoundaryPolicy::kPreserve) o.face_labels.assign(s.face_patch.begin(), s.face_patch.end());
    std::vector<MeshArrays> in_place;
    Mesh work = s.mesh;
    decimate_chain(work, o, targets,
                   [&](size_t, const Mesh& level, const DecimateReport&) { in_place.push_back(to_arrays(level)); });
    std::vector<Mesh> kept(targets.size() - 1);
    Mesh output;
    std::vector<MeshArrays> into(targets.size());
    std::vector<const Mesh*> handed(targets.size(), nullptr);
    decimate_chain(
        s.mesh, output, o, targets, [&](size_t i) -> Mesh& { return kept[i]; },
        [&](size_t i, const Mesh& level, const DecimateReport& r) {
          handed[i] = &level;
          into[i] = to_arrays(level);
          EXPECT_EQ(r.faces_after, level.n_faces());
        });
    ASSERT_EQ(in_place.size(), targets.size());
    for (size_t i = 0; i < targets.size(); ++i) {
      SCOPED_TRACE(i);
      EXPECT_EQ(handed[i], i + 1 < targets.size() ? &kept[i] : &output);
      EXPECT_EQ(into[i].positions, in_place[i].positions);
      EXPECT_EQ(into[i].triangles, in_place[i].triangles);
    }
    EXPECT_EQ(to_arrays(output).triangles, in_place.back().triangles);
    EXPECT_EQ(to_arrays(s.mesh).positions, input.positions);
    EXPECT_EQ(to_arrays(s.mesh).triangles, input.triangles);
  }
}

}  // namespace
}  // namespace basin
