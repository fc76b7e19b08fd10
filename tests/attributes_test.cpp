// Per-corner attributes through decimation: seams found where corners differ, kept as curves under every
// policy, and the output's attributes taken from the input surface on each corner's own side of every seam.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "basin/attribute_transfer.hpp"
#include "basin/compare.hpp"
#include "basin/decimate.hpp"
#include "basin/error.hpp"
#include "basin/io.hpp"
#include "basin/metrics.hpp"
#include "basin/render.hpp"
#include "test_helpers.hpp"

namespace basin {
namespace {

// A height field over the unit square, n x n cells, z = a gentle bump, with texture coordinates (x, y) on
// the faces left of x = 1/2 and (x + 10, y) on those right of it: the grid line x = 1/2 is a seam.
struct Textured {
  Mesh mesh;
  CornerAttributes attributes;
};

double height(double x, double y) { return 0.08 * std::sin(3.0 * x) * std::cos(2.0 * y); }

Textured seamed_sheet(int n) {
  MeshArrays a;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      const double x = static_cast<double>(i) / n, y = static_cast<double>(j) / n;
      a.positions.insert(a.positions.end(), {x, y, height(x, y)});
    }
  }
  auto id = [n](int i, int j) { return static_cast<int32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      a.triangles.insert(a.triangles.end(), {id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      a.triangles.insert(a.triangles.end(), {id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  Textured t;
  t.mesh = from_arrays(a);
  t.attributes.add_channel("TEXCOORD_0", AttributeKind::kTexcoord, 2);
  // Wedges: one per vertex for each side (the seam's vertices have both).
  const size_t nv = t.mesh.n_vertices();
  for (int side = 0; side < 2; ++side) {
    for (size_t v = 0; v < nv; ++v) {
      const Vec3 p = t.mesh.point(Mesh::VertexHandle(static_cast<int>(v)));
      t.attributes.values.push_back(static_cast<float>(p[0] + 10.0 * side));
      t.attributes.values.push_back(static_cast<float>(p[1]));
    }
  }
  for (auto f : t.mesh.faces()) {
    double cx = 0;
    for (auto v : t.mesh.fv_range(f)) cx += t.mesh.point(v)[0] / 3;
    const int side = cx > 0.5 ? 1 : 0;
    for (auto v : t.mesh.fv_range(f)) {
      t.attributes.corners.push_back(static_cast<int32_t>(side * nv + static_cast<size_t>(v.idx())));
    }
  }
  return t;
}

const float* uv_of(const CornerAttributes& a, size_t face, int k) {
  return a.wedge(a.corners[3 * face + static_cast<size_t>(k)]);
}

TEST(Attributes, SeamsAreTheEdgesWhereCornersDiffer) {
  const Textured t = seamed_sheet(8);
  const std::vector<uint8_t> seams = seam_edges_of(t.mesh, t.attributes);
  size_t sides = 0;
  for (auto f : t.mesh.faces()) {
    int k = 0;
    Vec3 p[3];
    for (auto v : t.mesh.fv_range(f)) p[k++] = t.mesh.point(v);
    for (int j = 0; j < 3; ++j) {
      if (!(seams[f.idx()] & (1u << j))) continue;
      ++sides;
      EXPECT_NEAR(p[j][0], 0.5, 1e-12);
      EXPECT_NEAR(p[(j + 1) % 3][0], 0.5, 1e-12);
    }
  }
  EXPECT_EQ(sides, 2u * 8u);  // 8 seam edges, seen from both faces
  CornerAttributes bad = t.attributes;
  bad.corners.pop_back();
  EXPECT_THROW(seam_edges_of(t.mesh, bad), OptionError);
  bad = t.attributes;
  bad.corners[0] = static_cast<int32_t>(bad.wedge_count());
  EXPECT_THROW(seam_edges_of(t.mesh, bad), OptionError);
}

// Each output corner's texture coordinates are those of its own side at its position, the seam stays a
// straight line with both sides on it, and no face holds coordinates of both sides (a tear).
void expect_seam_kept(const Mesh& out, const CornerAttributes& a) {
  for (auto f : out.faces()) {
    int k = 0;
    double cx = 0;
    int right = 0;
    for (auto v : out.fv_range(f)) {
      const Vec3 p = out.point(v);
      cx += p[0] / 3;
      const float* uv = uv_of(a, static_cast<size_t>(f.idx()), k++);
      const int side = uv[0] > 5 ? 1 : 0;
      right += side;
      EXPECT_NEAR(uv[0] - 10.0 * side, p[0], 2e-3) << "face " << f.idx();
      EXPECT_NEAR(uv[1], p[1], 2e-3) << "face " << f.idx();
    }
    EXPECT_TRUE(right == 0 || right == 3) << "face " << f.idx() << " holds both sides of the seam";
    EXPECT_EQ(right == 3, cx > 0.5) << "face " << f.idx();
  }
}

TEST(Attributes, DecimationKeepsSeamsWholeUnderEveryPolicy) {
  for (BoundaryPolicy policy : {BoundaryPolicy::kNone, BoundaryPolicy::kPreserve}) {
    Textured t = seamed_sheet(32);
    DecimateOptions o;
    o.ratio = 0.05;
    o.policy = policy;
    if (policy != BoundaryPolicy::kNone) o.face_labels.assign(t.mesh.n_faces(), 0);
    o.keep_borders = false;
    const DecimateReport r = decimate(t.mesh, t.attributes, o);
    SCOPED_TRACE(to_string(policy));
    EXPECT_EQ(r.stop, StopReason::kTargetReached);
    EXPECT_LE(r.faces_after, r.target_faces);
    ASSERT_EQ(t.attributes.corners.size(), 3 * t.mesh.n_faces());
    expect_seam_kept(t.mesh, t.attributes);
    // Every output vertex on x = 1/2 has two wedges (one per side), every other vertex one.
    std::map<int, std::set<int32_t>> wedges;
    size_t k = 0;
    for (auto f : t.mesh.faces()) {
      for (auto v : t.mesh.fv_range(f)) wedges[v.idx()].insert(t.attributes.corners[k++]);
    }
    for (const auto& [v, w] : wedges) {
      const bool on_seam = std::fabs(t.mesh.point(Mesh::VertexHandle(v))[0] - 0.5) < 1e-9;
      EXPECT_EQ(w.size(), on_seam ? 2u : 1u) << "vertex " << v;
    }
  }
}

// A textured sheet of side 2^-700 (its squared distances would be 0 in a double) decimates, its attributes
// carried, as the sheet of side 1 does: the same faces and wedges, its points the same scaled. So does a LOD
// chain of it.
TEST(Attributes, ATinySheetDecimatesAsAtSizeOne) {
  const Textured unit = seamed_sheet(16);
  Textured tiny = unit;
  for (auto v : tiny.mesh.vertices()) {
    const Vec3 p = tiny.mesh.point(v);
    tiny.mesh.set_point(v, Vec3(std::ldexp(p[0], -700), std::ldexp(p[1], -700), std::ldexp(p[2], -700)));
  }
  DecimateOptions o;
  o.ratio = 0.2;
  Textured want = unit;
  const DecimateReport w = decimate(want.mesh, want.attributes, o);
  Textured got = tiny;
  const DecimateReport g = decimate(got.mesh, got.attributes, o);
  EXPECT_EQ(g.faces_after, w.faces_after);
  EXPECT_EQ(test::faces_of(got.mesh), test::faces_of(want.mesh));
  EXPECT_EQ(got.attributes.values, want.attributes.values);
  EXPECT_EQ(got.attributes.corners, want.attributes.corners);
  for (auto v : got.mesh.vertices()) {
    const Vec3 p = want.mesh.point(v);
    EXPECT_EQ(got.mesh.point(v),
              Vec3(std::ldexp(p[0], -700), std::ldexp(p[1], -700), std::ldexp(p[2], -700)));
  }
  EXPECT_EQ(g.max_error, std::ldexp(w.max_error, -700));
  const std::vector<Lod> a = decimate_lods(unit.mesh, unit.attributes, o, {0.5, 0.2});
  const std::vector<Lod> b = decimate_lods(tiny.mesh, tiny.attributes, o, {0.5, 0.2});
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(test::faces_of(b[i].mesh), test::faces_of(a[i].mesh)) << "level " << i;
    EXPECT_EQ(b[i].attributes.values, a[i].attributes.values) << "level " << i;
    EXPECT_EQ(b[i].report.diagonal, std::ldexp(a[i].report.diagonal, -700)) << "level " << i;
  }
}

TEST(Attributes, WithoutAttributesDecimationIsUnchanged) {
  const Textured t = seamed_sheet(16);
  Mesh plain = t.mesh, with_empty = t.mesh;
  DecimateOptions o;
  o.ratio = 0.2;
  CornerAttributes none;
  const DecimateReport a = decimate(plain, o);
  const DecimateReport b = decimate(with_empty, none, o);
  EXPECT_EQ(test::faces_of(plain), test::faces_of(with_empty));
  EXPECT_EQ(a.source_vertex, b.source_vertex);
  EXPECT_TRUE(none.empty());
}

TEST(Attributes, SeamEdgesAloneKeepACurveInPlainMode) {
  // The seam bits without attributes: the decimator keeps the line x = 1/2 as a curve.
  Textured t = seamed_sheet(24);
  DecimateOptions o;
  o.ratio = 0.05;
  o.seam_edges = seam_edges_of(t.mesh, t.attributes);
  const DecimateReport r = decimate(t.mesh, o);
  ASSERT_EQ(r.seam_edges.size(), t.mesh.n_faces());
  size_t sides = 0;
  for (auto f : t.mesh.faces()) {
    Vec3 p[3];
    int k = 0;
    for (auto v : t.mesh.fv_range(f)) p[k++] = t.mesh.point(v);
    for (int j = 0; j < 3; ++j) {
      if (!(r.seam_edges[f.idx()] & (1u << j))) continue;
      ++sides;
      EXPECT_NEAR(p[j][0], 0.5, 1e-12);
      EXPECT_NEAR(p[(j + 1) % 3][0], 0.5, 1e-12);
    }
  }
  EXPECT_GE(sides, 2u);
  EXPECT_EQ(sides % 2, 0u);
  EXPECT_EQ(r.source_face.size(), t.mesh.n_faces());
  std::vector<uint8_t> wrong(3, 0);
  Mesh m = seamed_sheet(4).mesh;
  o.seam_edges = wrong;
  EXPECT_THROW(decimate(m, o), OptionError);
}

// A sphere with radial (smooth) normals at every vertex, one wedge each.
Textured smooth_sphere(int density) {
  ShapeOptions so;
  so.density = density;
  Textured t{make_sphere(so).mesh, {}};
  CornerAttributes& a = t.attributes;
  a.add_channel("NORMAL", AttributeKind::kNormal, 3);
  for (auto v : t.mesh.vertices()) {
    Vec3 n = t.mesh.point(v);
    n.normalize();
    a.values.insert(a.values.end(), {static_cast<float>(n[0]), static_cast<float>(n[1]), static_cast<float>(n[2])});
  }
  for (auto f : t.mesh.faces()) {
    for (auto v : t.mesh.fv_range(f)) a.corners.push_back(v.idx());
  }
  return t;
}

// Smooth shading stays smooth, on a coarse sphere and on one so fine that every corner's normal lies within
// a couple of degrees of its face's (as a flat-shaded face's do): the corners differ as the surface turns.
TEST(Attributes, NormalsStayUnitAndFollowTheSurface) {
  for (int density : {24, 160}) {
    SCOPED_TRACE("density " + std::to_string(density));
    Textured t = smooth_sphere(density);
    Mesh& sphere = t.mesh;
    CornerAttributes& a = t.attributes;
    EXPECT_EQ(seam_edges_of(sphere, a), std::vector<uint8_t>(sphere.n_faces(), 0));
    DecimateOptions o;
    o.ratio = 0.1;
    decimate(sphere, a, o);
    size_t k = 0;
    for (auto f : sphere.faces()) {
      for (auto v : sphere.fv_range(f)) {
        const float* n = a.wedge(a.corners[k++]);
        const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        EXPECT_NEAR(len, 1.0, 1e-5);
        Vec3 radial = sphere.point(v);
        radial.normalize();
        EXPECT_GT(radial[0] * n[0] + radial[1] * n[1] + radial[2] * n[2], 0.99);
      }
    }
    // Corners around a vertex with no seam share one wedge.
    EXPECT_EQ(a.wedge_count(), sphere.n_vertices());
  }
}

// A flat-shaded sphere (every corner its face's normal) stays flat-shaded: its faceting is no hard edge to
// keep, so it reaches its target, and each output face's corners carry its own normal.
TEST(Attributes, AFlatShadedMeshStaysFlatShaded) {
  for (int density : {24, 160}) {
    SCOPED_TRACE("density " + std::to_string(density));
    ShapeOptions so;
    so.density = density;
    Mesh sphere = make_sphere(so).mesh;
    CornerAttributes a;
    a.add_channel("NORMAL", AttributeKind::kNormal, 3);
    for (auto f : sphere.faces()) {
      const Vec3 n = sphere.calc_face_normal(f);
      for (int k = 0; k < 3; ++k) {
        a.corners.push_back(static_cast<int32_t>(a.wedge_count()));
        a.values.insert(a.values.end(),
                        {static_cast<float>(n[0]), static_cast<float>(n[1]), static_cast<float>(n[2])});
      }
    }
    DecimateOptions o;
    o.ratio = 0.1;
    const DecimateReport r = decimate(sphere, a, o);
    EXPECT_LE(sphere.n_faces(), r.target_faces + 2);
    EXPECT_EQ(r.hard_edges_given_up, 0u);
    size_t k = 0;
    for (auto f : sphere.faces()) {
      const Vec3 face = sphere.calc_face_normal(f);
      for (int c = 0; c < 3; ++c) {
        const float* n = a.wedge(a.corners[k++]);
        EXPECT_GT(face[0] * n[0] + face[1] * n[1] + face[2] * n[2], 0.999);  // (faces within a degree share a wedge)
      }
    }
  }
}

// With attributes, separate parts go too, after the hard edges (there are none here), and the attributes
// follow the faces that stay.
TEST(Attributes, SeparatePartsGoWithTheirAttributes) {
  Mesh m = test::tiled_sheet(50);
  CornerAttributes a;
  a.add_channel("NORMAL", AttributeKind::kNormal, 3);
  a.values = {0.0f, 0.0f, 1.0f};
  a.corners.assign(3 * m.n_faces(), 0);
  DecimateOptions o;
  o.target_faces = 50;
  o.keep_borders = false;
  const DecimateReport r = decimate(m, a, o);
  EXPECT_EQ(r.stop, StopReason::kTargetReached);
  EXPECT_LE(m.n_faces(), 50u);
  EXPECT_GT(r.parts_removed, 0u);
  ASSERT_EQ(a.corners.size(), 3 * m.n_faces());
  for (int32_t w : a.corners) EXPECT_NEAR(a.wedge(w)[2], 1.0f, 1e-5);
}

// A thin plate's two sides joined round one edge: a sheet over a bumpy height field folded back on itself at
// x = 1 (a half round a thousandth thick), open at x = 0. Its normals are smooth, turning round the fold, and
// its texture is one chart, u = x / 2 above and 1 - x / 2 below, so no seam parts the two sides.
struct FoldedPlate {
  Mesh mesh;
  CornerAttributes attributes;
  static constexpr double kThickness = 0.001;
  static double mid(double x, double y) { return 0.3 * std::sin(3.0 * x) * std::cos(2.0 * y); }
};

FoldedPlate folded_plate(int n) {
  // Columns across x: the upper side left to right, the fold, the lower side right to left; each is (x,
  // offset from the mid surface, u, angle of the normal from the upper side's).
  struct Column {
    double x, offset, u, angle;
  };
  const double h = FoldedPlate::kThickness / 2;
  std::vector<Column> columns;
  for (int i = 0; i <= n; ++i) columns.push_back({static_cast<double>(i) / n, h, 0.5 * i / n, 0});
  for (int k = 1; k < 4; ++k) {
    const double a = M_PI * k / 4;
    columns.push_back({1 + h * std::sin(a), h * std::cos(a), 0.5, a});
  }
  for (int i = n; i >= 0; --i) columns.push_back({static_cast<double>(i) / n, -h, 1 - 0.5 * i / n, M_PI});
  FoldedPlate p;
  MeshArrays a;
  p.attributes.add_channel("NORMAL", AttributeKind::kNormal, 3);
  p.attributes.add_channel("TEXCOORD_0", AttributeKind::kTexcoord, 2);
  for (const Column& c : columns) {
    for (int j = 0; j <= n; ++j) {
      const double y = static_cast<double>(j) / n, x = std::min(c.x, 1.0), e = 1e-6;
      a.positions.insert(a.positions.end(), {c.x, y, FoldedPlate::mid(x, y) + c.offset});
      Vec3 up(-(FoldedPlate::mid(x + e, y) - FoldedPlate::mid(x - e, y)) / (2 * e),
              -(FoldedPlate::mid(x, y + e) - FoldedPlate::mid(x, y - e)) / (2 * e), 1);
      up.normalize();
      const Vec3 nv = (std::cos(c.angle) * up + std::sin(c.angle) * Vec3(1, 0, 0)).normalized();
      p.attributes.values.insert(p.attributes.values.end(),
                                 {static_cast<float>(nv[0]), static_cast<float>(nv[1]),
                                  static_cast<float>(nv[2]), static_cast<float>(c.u), static_cast<float>(y)});
    }
  }
  auto id = [n](size_t c, int j) {
    return static_cast<int32_t>(c * static_cast<size_t>(n + 1) + static_cast<size_t>(j));
  };
  for (size_t c = 0; c + 1 < columns.size(); ++c) {
    for (int j = 0; j < n; ++j) {
      a.triangles.insert(a.triangles.end(), {id(c, j), id(c + 1, j), id(c + 1, j + 1)});
      a.triangles.insert(a.triangles.end(), {id(c, j), id(c + 1, j + 1), id(c, j + 1)});
    }
  }
  p.mesh = from_arrays(a);
  for (auto f : p.mesh.faces()) {
    for (auto v : p.mesh.fv_range(f)) p.attributes.corners.push_back(v.idx());
  }
  return p;
}

// Decimated, many corners of the plate lie nearer its other side than their own, and next to the fold the
// other side is reachable without crossing a seam. Each corner still takes its own side's values: a normal
// along its face's winding, and its side's texture coordinate.
TEST(Attributes, CornersOfAThinPlateTakeTheValuesOfTheirOwnSide) {
  FoldedPlate p = folded_plate(24);
  EXPECT_EQ(seam_edges_of(p.mesh, p.attributes), std::vector<uint8_t>(p.mesh.n_faces(), 0));
  DecimateOptions o;
  o.ratio = 0.1;
  decimate(p.mesh, p.attributes, o);
  const AttributeChannel* uv = p.attributes.channel("TEXCOORD_0");
  ASSERT_NE(uv, nullptr);
  size_t nearer_the_other_side = 0, against = 0, sided = 0;
  double worst_u = 0;
  for (auto f : p.mesh.faces()) {
    Vec3 q[3];
    int k = 0;
    for (auto v : p.mesh.fv_range(f)) q[k++] = p.mesh.point(v);
    const Vec3 n = ((q[1] - q[0]) % (q[2] - q[0])).normalized();
    for (k = 0; k < 3; ++k) {
      const float* x = p.attributes.wedge(p.attributes.corners[3 * f.idx() + k]);
      if (n[0] * x[0] + n[1] * x[1] + n[2] * x[2] <= 0) ++against;
      if (std::fabs(n[2]) < 0.5) continue;  // a face round the fold
      ++sided;
      const bool upper = n[2] > 0;
      const double px = std::min(q[k][0], 1.0);
      if ((q[k][2] > FoldedPlate::mid(px, q[k][1])) != upper) ++nearer_the_other_side;
      worst_u = std::max(worst_u, std::fabs(x[uv->offset] - (upper ? px / 2 : 1 - px / 2)));
    }
  }
  EXPECT_GT(nearer_the_other_side, sided / 10);
  EXPECT_EQ(against, 0u);
  EXPECT_LT(worst_u, 0.01);
}

TEST(Attributes, AttributeErrorMeasuresTheTextureMapping) {
  Textured t = seamed_sheet(16);
  const Textured input = seamed_sheet(16);
  SampleOptions so;
  so.samples = 20000;
  const AttributeError same = attribute_error(input.mesh, input.attributes, t.mesh, t.attributes, "TEXCOORD_0", so);
  EXPECT_LT(same.p95, 1e-6);
  DecimateOptions o;
  o.ratio = 0.1;
  decimate(t.mesh, t.attributes, o);
  const AttributeError e = attribute_error(input.mesh, input.attributes, t.mesh, t.attributes, "TEXCOORD_0", so);
  EXPECT_LT(e.p95, 0.01);
  EXPECT_GT(e.samples, 0u);
  // Coordinates shifted by 0.1 show as an error of 0.1.
  CornerAttributes shifted = t.attributes;
  for (size_t i = 0; i < shifted.values.size(); i += 2) shifted.values[i] += 0.1f;
  const AttributeError s = attribute_error(input.mesh, input.attributes, t.mesh, shifted, "TEXCOORD_0", so);
  EXPECT_NEAR(s.p95, 0.1, 0.02);
  EXPECT_THROW(attribute_error(input.mesh, input.attributes, t.mesh, t.attributes, "NORMAL", so), OptionError);
}

// At a seam the input has two values for one point; the difference is to the nearer, where the output is as
// far from the input as the seam moved. A seam moved on the surface, or a face whose corners take both
// sides' values (a tear), is an error.
TEST(Attributes, AttributeErrorAtASeamIsToTheNearerSide) {
  const Textured input = seamed_sheet(16);
  SampleOptions so;
  so.samples = 20000;
  // The seam one column over: those faces hold the other side's coordinates, 10 texture widths away.
  auto moved = [&](double seam_x, double lift) {
    Textured t = seamed_sheet(16);
    for (auto v : t.mesh.vertices()) t.mesh.set_point(v, t.mesh.point(v) + Vec3(0, 0, lift));
    size_t k = 0;
    const size_t nv = t.mesh.n_vertices();
    for (auto f : t.mesh.faces()) {
      double cx = 0;
      for (auto v : t.mesh.fv_range(f)) cx += t.mesh.point(v)[0] / 3;
      for (auto v : t.mesh.fv_range(f)) {
        t.attributes.corners[k++] = static_cast<int32_t>((cx > seam_x ? nv : 0) + static_cast<size_t>(v.idx()));
      }
    }
    return attribute_error(input.mesh, input.attributes, t.mesh, t.attributes, "TEXCOORD_0", so);
  };
  EXPECT_LT(moved(0.5, 0.0).max, 1e-6);
  EXPECT_GT(moved(0.5 + 1.0 / 16, 0.0).p95, 5.0);  // 1/16 of the area, on the surface
  // Lifted by more than the column is wide, the output's seam is within its own error of the input's.
  EXPECT_LT(moved(0.5 + 1.0 / 16, 0.1).p95, 0.2);
  // A tear: the faces along the seam take their corners' own sides, so their coordinates run from one side
  // to the other across them.
  Textured torn = seamed_sheet(16);
  size_t k = 0;
  for (auto f : torn.mesh.faces()) {
    for (auto v : torn.mesh.fv_range(f)) {
      const bool right = torn.mesh.point(v)[0] > 0.5 + 1e-9;
      torn.attributes.corners[k++] = static_cast<int32_t>((right ? torn.mesh.n_vertices() : 0) + v.idx());
    }
  }
  const AttributeError e = attribute_error(input.mesh, input.attributes, torn.mesh, torn.attributes, "TEXCOORD_0", so);
  EXPECT_GT(e.max, 2.0);
  EXPECT_GT(e.mean, 0.1);
}

// The closest point of the input is not always on the surface a sample came from: an output moved off its
// input by its error can be nearer another part (a button beside the casing, a wall standing on a plate).
// A plate (u = x / 2) with a separate wall standing on it at x = 1/2 (u = 1/2 + z), the plate lifted by 0.06
// and nothing else changed: its samples within 0.06 of the wall are nearer the wall than the plate, and were
// measured against the wall's coordinates (a 95th percentile of 0.3 texture widths for a mapping that did
// not change). The input facing the sample's way is searched too.
TEST(Attributes, AttributeErrorFollowsTheSurfaceTheSampleFaces) {
  const int n = 32;
  MeshArrays a;
  std::vector<float> uv;
  auto grid = [&](auto point, auto coords) {
    const int32_t first = static_cast<int32_t>(a.vertex_count());
    for (int j = 0; j <= n; ++j) {
      for (int i = 0; i <= n; ++i) {
        const Vec3 q = point(static_cast<double>(i) / n, static_cast<double>(j) / n);
        a.positions.insert(a.positions.end(), {q[0], q[1], q[2]});
        const std::array<double, 2> t = coords(q);
        uv.insert(uv.end(), {static_cast<float>(t[0]), static_cast<float>(t[1])});
      }
    }
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        const int32_t v = first + j * (n + 1) + i;
        a.triangles.insert(a.triangles.end(), {v, v + 1, v + n + 2, v, v + n + 2, v + n + 1});
      }
    }
  };
  grid([](double s, double t) { return Vec3(s, t, 0); },
       [](const Vec3& q) { return std::array<double, 2>{q[0] / 2, q[1]}; });
  grid([](double s, double t) { return Vec3(0.5, s, 0.3 * t); },
       [](const Vec3& q) { return std::array<double, 2>{0.5 + q[2], q[1]}; });
  const Mesh input = from_arrays(a);
  ASSERT_EQ(input.n_faces(), 4u * n * n);
  CornerAttributes attributes;
  attributes.add_channel("TEXCOORD_0", AttributeKind::kTexcoord, 2);
  attributes.values = uv;
  for (auto f : input.faces()) {
    for (auto v : input.fv_range(f)) attributes.corners.push_back(v.idx());
  }
  Mesh lifted = input;
  for (auto v : lifted.vertices()) {
    if (v.idx() < (n + 1) * (n + 1)) lifted.set_point(v, lifted.point(v) + Vec3(0, 0, 0.06));
  }
  SampleOptions so;
  so.samples = 20000;
  const AttributeError e = attribute_error(input, attributes, lifted, attributes, "TEXCOORD_0", so);
  EXPECT_LT(e.p95, 1e-6);
  // A shifted mapping is an error all the same.
  CornerAttributes shifted = attributes;
  for (size_t i = 0; i < shifted.values.size(); i += 2) shifted.values[i] += 0.1f;
  EXPECT_NEAR(attribute_error(input, attributes, lifted, shifted, "TEXCOORD_0", so).p95, 0.1, 0.02);
}

// An input whose normals are zero (a glTF exporter's, BoxBadNormals) had them written out as they came: a glTF
// NORMAL must be unit length, and a viewer shades a zero one black. The output's take the faces' direction.
TEST(Attributes, ZeroNormalsComeOutUnitLengthAlongTheFaces) {
  Textured t = smooth_sphere(8);
  std::fill(t.attributes.values.begin(), t.attributes.values.end(), 0.0f);
  DecimateOptions o;
  o.ratio = 0.5;
  decimate(t.mesh, t.attributes, o);
  ASSERT_FALSE(t.attributes.empty());
  for (auto f : t.mesh.faces()) {
    int k = 0;
    for (auto v : t.mesh.fv_range(f)) {
      const float* n = t.attributes.wedge(t.attributes.corners[3 * f.idx() + k++]);
      const Vec3 normal(n[0], n[1], n[2]);
      EXPECT_NEAR(normal.norm(), 1.0, 1e-5);
      EXPECT_GT(dot(normal, t.mesh.point(v)), 0.0) << "outward, as the sphere's faces";
    }
  }
}

// A flat square whose texture mapping is stretched near x = 1/2 (u = x + 0.1 tanh((x - 1/2) / 0.05)): the
// surface gives every collapse the same cost, so only the texture coordinates' error (Hoppe's appearance
// quadric, DecimateOptions::uv_weight) can keep the vertices where the mapping bends.
TEST(Attributes, TheUvWeightKeepsVerticesWhereTheMappingBends) {
  const int n = 48;
  MeshArrays a;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      a.positions.insert(a.positions.end(), {static_cast<double>(i) / n, static_cast<double>(j) / n, 0.0});
    }
  }
  auto id = [n](int i, int j) { return static_cast<int32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      a.triangles.insert(a.triangles.end(), {id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      a.triangles.insert(a.triangles.end(), {id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  const Mesh mesh = from_arrays(a);
  CornerAttributes uv;
  uv.add_channel("TEXCOORD_0", AttributeKind::kTexcoord, 2);
  for (auto v : mesh.vertices()) {
    const Vec3 p = mesh.point(v);
    uv.values.push_back(static_cast<float>(p[0] + 0.1 * std::tanh((p[0] - 0.5) / 0.05)));
    uv.values.push_back(static_cast<float>(p[1]));
  }
  for (auto f : mesh.faces()) {
    for (auto v : mesh.fv_range(f)) uv.corners.push_back(v.idx());
  }
  SampleOptions so;
  so.samples = 20000;
  auto uv_error = [&](double weight) {
    Mesh m = mesh;
    CornerAttributes out = uv;
    DecimateOptions o;
    o.ratio = 0.1;
    o.keep_borders = false;
    o.uv_weight = weight;
    const DecimateReport r = decimate(m, out, o);
    EXPECT_EQ(r.stop, StopReason::kTargetReached);
    return attribute_error(mesh, uv, m, out, "TEXCOORD_0", so).mean;
  };
  const double without = uv_error(0.0), with = uv_error(1.0);
  EXPECT_LT(with, 0.25 * without) << "UV error " << with << " with the weight, " << without << " without";
}

TEST(Attributes, CornerValuesThatDoNotFitAreRefused) {
  Textured t = seamed_sheet(4);
  DecimateOptions o;
  o.corner_value_width = 2;
  o.corner_values.assign(3 * t.mesh.n_faces() * 2 - 1, 0.0f);
  Mesh m = t.mesh;
  EXPECT_THROW(decimate(m, o), OptionError);
  o.corner_values.assign(3 * t.mesh.n_faces() * 2, 0.0f);
  o.corner_values[5] = std::nanf("");
  EXPECT_THROW(decimate(m, o), OptionError);
  o.corner_value_width = 17;
  o.corner_values.assign(3 * t.mesh.n_faces() * 17, 0.0f);
  EXPECT_THROW(decimate(m, o), OptionError);
  DecimateOptions w;
  w.uv_weight = -1;
  EXPECT_THROW(decimate(m, t.attributes, w), OptionError);
}

TEST(Attributes, ALodChainIsNestedAndCarriesTheAttributesToEveryLevel) {
  const Textured t = seamed_sheet(40);
  DecimateOptions o;
  o.keep_borders = false;
  const std::vector<Lod> lods = decimate_lods(t.mesh, t.attributes, o, {0.5, 0.25, 0.1});
  ASSERT_EQ(lods.size(), 3u);
  const size_t n = t.mesh.n_faces();
  const size_t want[3] = {n / 2, n / 4, n / 10};
  for (size_t i = 0; i < 3; ++i) {
    SCOPED_TRACE(i);
    EXPECT_LE(lods[i].mesh.n_faces(), want[i]);
    EXPECT_GE(lods[i].mesh.n_faces() + 2, want[i]);
    ASSERT_EQ(lods[i].attributes.corners.size(), 3 * lods[i].mesh.n_faces());
    expect_seam_kept(lods[i].mesh, lods[i].attributes);
    EXPECT_EQ(lods[i].report.source_face.size(), lods[i].mesh.n_faces());
    if (i == 0) continue;
    // Nested: every vertex of a level is a vertex of the level before (the same input vertex).
    std::set<int32_t> before(lods[i - 1].report.source_vertex.begin(), lods[i - 1].report.source_vertex.end());
    for (int32_t v : lods[i].report.source_vertex) EXPECT_TRUE(before.count(v)) << v;
  }
  // Without attributes the levels are the same chain.
  const std::vector<Lod> plain = decimate_lods(t.mesh, CornerAttributes{}, o, {0.5, 0.25, 0.1});
  ASSERT_EQ(plain.size(), 3u);
  EXPECT_TRUE(plain[2].attributes.empty());
  EXPECT_THROW(decimate_lods(t.mesh, t.attributes, o, {0.25, 0.5}), OptionError);
  EXPECT_THROW(decimate_lods(t.mesh, t.attributes, o, {1.0}), OptionError);
  EXPECT_THROW(decimate_lods(t.mesh, t.attributes, o, {}), OptionError);
}

TEST(Attributes, ALodChainUnderPreserveKeepsItsRegions) {
  Textured t = seamed_sheet(32);
  DecimateOptions o;
  o.policy = BoundaryPolicy::kPreserve;
  o.keep_borders = false;
  o.face_labels.resize(t.mesh.n_faces());
  for (auto f : t.mesh.faces()) {
    double cy = 0;
    for (auto v : t.mesh.fv_range(f)) cy += t.mesh.point(v)[1] / 3;
    o.face_labels[f.idx()] = cy > 0.5 ? 1 : 0;
  }
  const std::vector<Lod> lods = decimate_lods(t.mesh, t.attributes, o, {0.4, 0.1});
  ASSERT_EQ(lods.size(), 2u);
  for (const Lod& lod : lods) {
    EXPECT_EQ(lod.report.stop, StopReason::kTargetReached);
    ASSERT_EQ(lod.report.face_labels.size(), lod.mesh.n_faces());
    expect_seam_kept(lod.mesh, lod.attributes);
    for (auto f : lod.mesh.faces()) {
      double cy = 0;
      for (auto v : lod.mesh.fv_range(f)) cy += lod.mesh.point(v)[1] / 3;
      EXPECT_EQ(lod.report.face_labels[f.idx()], cy > 0.5 ? 1 : 0);
    }
  }
}

TEST(Attributes, CompareMeasuresTheAttributesOfEveryMethod) {
  const Textured t = seamed_sheet(24);
  CompareOptions co;
  co.ratios = {0.2};
  co.samples.samples = 20000;
  co.face_labels.resize(t.mesh.n_faces());
  for (auto f : t.mesh.faces()) {
    double cy = 0;
    for (auto v : t.mesh.fv_range(f)) cy += t.mesh.point(v)[1] / 3;
    co.face_labels[f.idx()] = cy > 0.5 ? 1 : 0;
  }
  co.attributes = &t.attributes;
  const Comparison c = compare_decimations(t.mesh, co);
  ASSERT_EQ(c.runs.size(), 1u);
  for (const MethodResult& m : c.runs[0].methods) {
    SCOPED_TRACE(to_string(m.policy));
    EXPECT_TRUE(m.has_uv_error);
    EXPECT_FALSE(m.has_normal_error);
    EXPECT_LT(m.uv_error.p95, 0.01);
    ASSERT_EQ(m.attributes.corners.size(), 3 * m.mesh.n_faces());
    expect_seam_kept(m.mesh, m.attributes);
  }
  const std::string md = comparison_markdown(c, "sheet");
  EXPECT_NE(md.find("| method | UV error |"), std::string::npos);
  EXPECT_NE(comparison_json(c, "sheet").find("\"uv_error\""), std::string::npos);
}

// ---- Real assets (../shared/assets) ----

// Open tubes (an asset of separate parts, as a VR controller's): nu x nv cells round the z axis, radius r,
// height h, from z0; their texture in charts of `chart` x `chart` cells, each chart its own square of the
// texture (chart 0: one chart, no seam). A part's grid points are its vertices; its wedges one per chart
// and grid point.
void add_tube(Mesh& m, CornerAttributes& a, int nu, int nv, int chart, double r, double h, double z0) {
  const float first_chart = static_cast<float>(a.wedge_count());  // keeps each part's charts apart in u
  std::vector<Mesh::VertexHandle> v;
  for (int j = 0; j <= nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      const double phi = 2 * 3.14159265358979 * i / nu;
      v.push_back(m.add_vertex(Vec3(r * std::cos(phi), r * std::sin(phi), z0 + h * j / nv)));
    }
  }
  std::map<std::array<int, 4>, int32_t> wedge_of;  // (chart u, chart v, i, j) -> wedge
  auto wedge = [&](int ci, int cj, int i, int j) {
    auto [it, added] = wedge_of.try_emplace({ci, cj, i, j}, static_cast<int32_t>(a.wedge_count()));
    if (added) {
      const double size = chart > 0 ? chart : std::max(nu, nv);
      a.values.push_back(first_chart + static_cast<float>(ci + (i - ci * size) / size * 0.9));
      a.values.push_back(static_cast<float>(cj + (j - cj * size) / size * 0.9));
    }
    return it->second;
  };
  for (int j = 0; j < nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      const int ci = chart > 0 ? i / chart : 0, cj = chart > 0 ? j / chart : 0;
      const std::array<std::array<int, 2>, 4> q = {{{i, j}, {i + 1, j}, {i + 1, j + 1}, {i, j + 1}}};
      for (const std::array<int, 3>& t : {std::array<int, 3>{0, 1, 2}, std::array<int, 3>{0, 2, 3}}) {
        std::vector<Mesh::VertexHandle> f;
        for (int k : t) {
          f.push_back(v[static_cast<size_t>(q[k][1] * nu + q[k][0] % nu)]);
          a.corners.push_back(wedge(ci, cj, q[k][0], q[k][1]));
        }
        m.add_face(f);
      }
    }
  }
}

// Where the run reaches its target only by folding a part in (a collapse error above half the diagonal),
// even with the texture seams alone, it gives the seams up: two tubes in charts of 2 x 2 cells and a
// seamless one between them, to a fifth of their faces. The run with the seams takes a collapse of more
// than half the diagonal to get there; the one without them none that large, and its shape is the nearer.
TEST(Attributes, SeamsThatWouldFoldAPartInAreGivenUp) {
  Mesh m;
  CornerAttributes a;
  a.add_channel("TEXCOORD_0", AttributeKind::kTexcoord, 2);
  add_tube(m, a, 40, 10, 2, 1.0, 1.0, 0.0);
  add_tube(m, a, 16, 8, 0, 0.5, 1.0, 1.0);
  add_tube(m, a, 12, 4, 2, 0.1, 0.2, 1.0);
  ASSERT_EQ(a.corners.size(), 3 * m.n_faces());
  DecimateOptions o;
  o.ratio = 0.2;
  o.keep_borders = false;
  // The run with the texture seams, as decimate() with attributes makes it first.
  Mesh seamed = m;
  DecimateOptions with = o;
  with.seam_edges = seam_edges_of(m, a);
  const DecimateReport rs = decimate(m, seamed, with);
  ASSERT_EQ(rs.stop, StopReason::kTargetReached);
  ASSERT_GT(rs.max_error_relative, 0.5);

  Mesh out = m;
  CornerAttributes oa = a;
  const DecimateReport r = decimate(out, oa, o);
  EXPECT_EQ(r.stop, StopReason::kTargetReached);
  EXPECT_LE(out.n_faces(), r.target_faces);
  EXPECT_EQ(r.texture_seams_given_up, seam_edge_count(with.seam_edges));
  EXPECT_LT(r.max_error_relative, 0.5 * rs.max_error_relative);
  ASSERT_EQ(oa.corners.size(), 3 * out.n_faces());
  SampleOptions so;
  so.samples = 20000;
  EXPECT_LT(mesh_distance(m, out, so).hausdorff, mesh_distance(m, seamed, so).hausdorff);
  // A run that reaches its target without folding keeps its seams.
  Mesh kept = m;
  CornerAttributes ka = a;
  DecimateOptions half = o;
  half.ratio = 0.5;
  EXPECT_EQ(decimate(kept, ka, half).texture_seams_given_up, 0u);
}

std::string shared_asset(const std::string& name) {
  const std::filesystem::path p = std::filesystem::path(BASIN_SHARED_MESHES).parent_path() / "assets" / name;
  return std::filesystem::exists(p) ? p.string() : "";
}

TEST(Attributes, TheDuckKeepsItsTextureAtATenth) {
  const std::string duck = shared_asset("Duck.glb");
  if (duck.empty()) GTEST_SKIP() << "../shared/assets/Duck.glb not found; skipped";
  test::TempDir d;
  const std::string out = d.file("duck.glb");
  const std::string cmd = std::string(BASIN_CLI) + " decimate '" + duck + "' '" + out + "' --ratio 0.1 -q";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const LoadedMesh in = load_mesh(duck), low = load_mesh(out);
  EXPECT_LE(low.mesh.n_faces(), in.mesh.n_faces() * 15 / 100);
  ASSERT_NE(low.attributes.channel("TEXCOORD_0"), nullptr);
  ASSERT_NE(low.attributes.channel("NORMAL"), nullptr);
  ASSERT_TRUE(low.gltf_assets != nullptr);
  EXPECT_EQ(low.materials.size(), in.materials.size());
  SampleOptions so;
  so.samples = 50000;
  const AttributeError uv = attribute_error(in.mesh, in.attributes, low.mesh, low.attributes, "TEXCOORD_0", so);
  EXPECT_LE(uv.p95, 0.01);
  // Positions only, the seams welded away: the shape any decimator can reach at this count.
  Mesh welded = in.mesh;
  DecimateOptions o;
  o.target_faces = low.mesh.n_faces();
  decimate(welded, o);
  const double h = mesh_distance(in.mesh, low.mesh, so).hausdorff;
  const double h_welded = mesh_distance(in.mesh, welded, so).hausdorff;
  EXPECT_LE(h, 1.5 * h_welded) << "textured " << h << ", positions only " << h_welded;
}

// basin render draws a textured asset with its texture: JPEG through an OBJ's library (a file name with a
// space), PNG inside a glTF. Most of the picture's surface is then far from the untextured grey.
TEST(Attributes, RenderDrawsTheBaseColourTexture) {
  for (const char* name : {"fuze.obj", "Duck.glb"}) {
    const std::string asset = shared_asset(name);
    if (asset.empty()) GTEST_SKIP() << "../shared/assets/" << name << " not found; skipped";
    test::TempDir d;
    for (const char* flag : {"", " --untextured"}) {
      const std::string png = d.file(std::string("r") + (*flag ? "u" : "t") + ".png");
      const std::string cmd = std::string(BASIN_CLI) + " render '" + asset + "' '" + png + "' -q --size 200x150" + flag;
      ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
      const Image img = read_png(png);
      size_t coloured = 0, surface = 0;
      for (int y = 0; y < img.height; ++y) {
        for (int x = 0; x < img.width; ++x) {
          const Rgb c = img.at(x, y);
          if (c == Rgb{255, 255, 255}) continue;
          ++surface;
          const int spread = std::max({c[0], c[1], c[2]}) - std::min({c[0], c[1], c[2]});
          coloured += spread > 40;
        }
      }
      SCOPED_TRACE(std::string(name) + flag);
      ASSERT_GT(surface, 1000u);
      if (*flag) {
        EXPECT_EQ(coloured, 0u);
      } else {
        EXPECT_GT(coloured, surface / 2);
      }
    }
  }
}

TEST(Attributes, TheDucksLodChainWritesThreeLevels) {
  const std::string duck = shared_asset("Duck.glb");
  if (duck.empty()) GTEST_SKIP() << "../shared/assets/Duck.glb not found; skipped";
  test::TempDir d;
  const std::string cmd = std::string(BASIN_CLI) + " decimate '" + duck + "' '" + d.file("duck.glb") +
                          "' --lods 0.5,0.25,0.1 -q --json '" + d.file("duck.json") + "'";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  EXPECT_FALSE(std::filesystem::exists(d.file("duck.glb")));
  const double ratio[3] = {0.5, 0.25, 0.1};
  for (int i = 0; i < 3; ++i) {
    const LoadedMesh lod = load_mesh(d.file("duck_LOD" + std::to_string(i + 1) + ".glb"));
    EXPECT_NEAR(static_cast<double>(lod.mesh.n_faces()), ratio[i] * 4212, 0.1 * ratio[i] * 4212);
    EXPECT_NE(lod.attributes.channel("TEXCOORD_0"), nullptr);
    EXPECT_TRUE(lod.gltf_assets != nullptr);
  }
  const std::string bad = std::string(BASIN_CLI) + " decimate '" + duck + "' '" + d.file("x.glb") +
                          "' --lods 0.25,0.5 -q 2>/dev/null";
  EXPECT_NE(std::system(bad.c_str()), 0);
}

}  // namespace
}  // namespace basin
