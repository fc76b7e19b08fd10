// Segmentation of CAD exports (issue 15): the crease metrics, the graph auto picks for a part whose planar
// faces are triangulated from their outlines, and the figures on the CAD parts of ../shared/meshes/cad.
#include <gtest/gtest.h>

#include <cmath>

#include "basin/error.hpp"
#include "basin/io.hpp"
#include "basin/score.hpp"
#include "basin/segment.hpp"
#include "basin/shapes.hpp"
#include "basin/topology.hpp"
#include "test_helpers.hpp"

namespace basin {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A disc as a CAD program writes it: an n-gon side of `rings` + 1 rings of vertices, and two caps
// triangulated from their rims alone (fans from the first rim vertex), so the caps hold no vertex inside.
// Faces 0.. are the side, then the top cap, then the bottom cap (face_patch says which).
struct Disc {
  Mesh mesh;
  std::vector<int32_t> face_patch;  ///< 0 side, 1 top, 2 bottom
};

Disc make_disc(int n, int rings, double radius, double height) {
  MeshArrays a;
  for (int r = 0; r <= rings; ++r) {
    for (int k = 0; k < n; ++k) {
      const double t = 2 * kPi * k / n;
      a.positions.insert(a.positions.end(),
                         {radius * std::cos(t), radius * std::sin(t), height * r / rings - height / 2});
    }
  }
  Disc d;
  auto at = [n](int r, int k) { return r * n + (k % n); };
  for (int r = 0; r < rings; ++r) {
    for (int k = 0; k < n; ++k) {
      a.triangles.insert(a.triangles.end(), {at(r, k), at(r, k + 1), at(r + 1, k + 1)});
      a.triangles.insert(a.triangles.end(), {at(r, k), at(r + 1, k + 1), at(r + 1, k)});
      d.face_patch.insert(d.face_patch.end(), {0, 0});
    }
  }
  for (int k = 1; k + 1 < n; ++k) {  // top, facing +z
    a.triangles.insert(a.triangles.end(), {at(rings, 0), at(rings, k), at(rings, k + 1)});
    d.face_patch.push_back(1);
  }
  for (int k = 1; k + 1 < n; ++k) {  // bottom, facing -z
    a.triangles.insert(a.triangles.end(), {at(0, 0), at(0, k + 1), at(0, k)});
    d.face_patch.push_back(2);
  }
  d.mesh = from_arrays(a);
  return d;
}

TEST(CreaseAgreement, OnTheSidesOfACube) {
  const Shape s = make_sparse_cube();
  const Topology t = build_topology(s.mesh);
  double edge = 0;  // the cube's side length
  for (int32_t e = 0; e < t.edge_count; ++e) {
    if (t.edge_angle(e) > 1) edge = (t.position[t.edge_vertex[2 * e]] - t.position[t.edge_vertex[2 * e + 1]]).norm();
  }
  ASSERT_GT(edge, 0);

  const CreaseAgreement sides = crease_agreement(t, s.face_patch);
  EXPECT_DOUBLE_EQ(sides.crease_recall, 1.0);
  EXPECT_DOUBLE_EQ(sides.boundary_precision, 1.0);
  EXPECT_NEAR(sides.sharp_length, 12 * edge, 1e-9);
  EXPECT_NEAR(sides.boundary_length, 12 * edge, 1e-9);

  const CreaseAgreement one = crease_agreement(t, std::vector<int32_t>(t.face_count, 7));
  EXPECT_DOUBLE_EQ(one.crease_recall, 0.0);
  EXPECT_DOUBLE_EQ(one.boundary_precision, 1.0);  // no boundary crosses a flat face: there is none
  EXPECT_DOUBLE_EQ(one.boundary_length, 0.0);

  // One triangle of a side on its own: the side's diagonal (flat) becomes boundary too.
  std::vector<int32_t> split = s.face_patch;
  split[0] = 100;
  const CreaseAgreement c = crease_agreement(t, split);
  EXPECT_DOUBLE_EQ(c.crease_recall, 1.0);
  EXPECT_NEAR(c.boundary_precision, 12 / (12 + std::sqrt(2.0)), 1e-9);

  // At a sharp angle of 100 degrees no cube edge is sharp; at 89 every one is.
  EXPECT_DOUBLE_EQ(crease_agreement(t, s.face_patch, 100.0).sharp_length, 0.0);
  EXPECT_NEAR(crease_agreement(t, s.face_patch, 89.0).sharp_length, 12 * edge, 1e-9);
  EXPECT_THROW(crease_agreement(t, std::vector<int32_t>(3, 0)), OptionError);
  EXPECT_THROW(crease_agreement(t, s.face_patch, 200.0), OptionError);
}

// Most of the disc's vertices (the side rings) are away from every crease, so the share of vertices on
// creases does not call it sparse; but its caps, most of its area, are planar with no vertex inside, and no
// basin can form there on the vertex graph. auto picks the edge graph, which finds the three faces.
TEST(CadSegment, PlanarFacesWithoutInsideVerticesPickTheEdgeGraph) {
  const Disc d = make_disc(24, 6, 1.0, 0.5);
  const Segmentation seg = segment(d.mesh);
  EXPECT_EQ(seg.graph_kind, GraphKind::kEdge);
  EXPECT_EQ(seg.region_count(), 3u);
  const CreaseAgreement c = crease_agreement(*seg.topology, seg.face_labels);
  EXPECT_DOUBLE_EQ(c.crease_recall, 1.0);
  EXPECT_DOUBLE_EQ(c.boundary_precision, 1.0);
  for (int p = 0; p < 3; ++p) {
    std::vector<int32_t> l;
    for (size_t f = 0; f < d.face_patch.size(); ++f)
      if (d.face_patch[f] == p) l.push_back(seg.face_labels[f]);
    EXPECT_EQ(test::distinct(l), 1u) << "patch " << p;
  }
  // A tall cylinder of the same make: its side's columns are planar strips without a vertex inside as well,
  // and whichever graph auto picks, it comes out as side and caps.
  for (int rings : {1, 4, 24}) {
    const Disc tall = make_disc(24, rings, 1.0, 8.0);
    const Segmentation t = segment(tall.mesh);
    EXPECT_EQ(t.region_count(), 3u) << rings << " rings, graph " << to_string(t.graph_kind);
    EXPECT_DOUBLE_EQ(crease_agreement(*t.topology, t.face_labels).crease_recall, 1.0) << rings << " rings";
  }
}

// On the edge graph the default height is each edge's angle, on one scale for every mesh: a small pin whose
// curvature (angle per length) is far above the part's would otherwise set the scale and make the large
// creases shallow. Here the disc's faces stay apart whatever the size of a much smaller disc beside it.
TEST(CadSegment, EdgeAnglesDoNotDependOnTheSmallestFeature) {
  for (double small : {0.2, 0.02, 0.002}) {
    const Disc big = make_disc(24, 6, 1.0, 0.5), pin = make_disc(12, 2, small, small);
    MeshArrays a = to_arrays(big.mesh), b = to_arrays(pin.mesh);
    const int32_t offset = static_cast<int32_t>(a.vertex_count());
    for (size_t i = 0; i < b.positions.size(); ++i) a.positions.push_back(b.positions[i] + (i % 3 == 0 ? 3 : 0));
    for (int32_t v : b.triangles) a.triangles.push_back(v + offset);
    const Mesh both = from_arrays(a);
    const Segmentation seg = segment(both);
    ASSERT_EQ(seg.graph_kind, GraphKind::kEdge);
    const CreaseAgreement c = crease_agreement(*seg.topology, seg.face_labels);
    EXPECT_DOUBLE_EQ(c.crease_recall, 1.0) << "pin " << small;
    EXPECT_DOUBLE_EQ(c.boundary_precision, 1.0) << "pin " << small;
    EXPECT_EQ(seg.region_count(), 6u) << "pin " << small;
  }
}

// The CAD parts of ../shared/meshes/cad, as they come (STL, read with its cracks joined), at defaults:
// issue 15 asks for crease recall and boundary precision of at least 0.95 on every one.
TEST(CadSegment, CorpusPartsKeepTheirCreases) {
  BASIN_REQUIRE_SHARED_MESH(probe, "cad/box.STL");
  // busted.STL (a part with a broken-off, scan-like region) was the last below: a bevel one face wide on
  // its rim, between a boundary crease and a 60.6-degree edge, had no vertex inside (recall 0.929; 0.849
  // before the crease floor spared point defects, 0.789 before the boundary refinement). Its crease strip
  // is a region now (split_crease_strips, refine.hpp): 1.000 / 0.991.
  for (const char* name : {"20mm-xyz-cube.stl", "angle_block.STL", "box.STL", "busted.STL", "featuretype.STL",
                           "octagonal_pocket.stl", "round.stl", "torus.STL"}) {
    const std::string path = test::shared_mesh(std::string("cad/") + name);
    ASSERT_FALSE(path.empty()) << name;
    const LoadedMesh m = load_mesh(path);
    const Segmentation seg = segment(m.mesh);
    const CreaseAgreement c = crease_agreement(*seg.topology, seg.face_labels);
    EXPECT_GE(c.crease_recall, 0.95) << name;
    EXPECT_GE(c.boundary_precision, 0.95) << name;
  }
  // The same part welded exactly by hand and as the CAD program wrote it segment alike.
  BASIN_REQUIRE_SHARED_MESH(welded, "featuretype.off");
  const Segmentation a = segment(load_mesh(welded).mesh);
  const Segmentation b = segment(load_mesh(test::shared_mesh("cad/featuretype.STL")).mesh);
  EXPECT_EQ(a.region_count(), b.region_count());
}

// Dense meshes keep the vertex graph and its total-curvature height: fandisk keeps its sharp edges apart.
TEST(CadSegment, FandiskStaysOnTheVertexGraph) {
  BASIN_REQUIRE_SHARED_MESH(path, "fandisk.obj");
  const Segmentation seg = segment(load_mesh(path).mesh);
  EXPECT_EQ(seg.graph_kind, GraphKind::kVertex);
  const CreaseAgreement c = crease_agreement(*seg.topology, seg.face_labels);
  EXPECT_GE(c.crease_recall, 0.97);
  EXPECT_LE(seg.region_count(), 30u);
}

}  // namespace
}  // namespace basin
