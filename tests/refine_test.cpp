// The boundary refinement (refine.hpp): exact results on cubes, and its invariants on random labellings.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include "basin/decimate.hpp"
#include "basin/error.hpp"
#include "basin/refine.hpp"
#include "basin/score.hpp"
#include "basin/segment.hpp"
#include "basin/shapes.hpp"
#include "basin/topology.hpp"
#include "test_helpers.hpp"

namespace basin {
namespace {

using test::irregular;

// Whether `labels` is `patch` up to renaming: a one-to-one map between the two sets of labels.
bool same_partition(const std::vector<int32_t>& labels, const std::vector<int>& patch) {
  std::map<int32_t, int> forward;
  std::map<int, int32_t> backward;
  for (size_t f = 0; f < labels.size(); ++f) {
    if (forward.emplace(labels[f], patch[f]).first->second != patch[f]) return false;
    if (backward.emplace(patch[f], labels[f]).first->second != labels[f]) return false;
  }
  return true;
}

// The number of edge-connected pieces of each label.
std::map<int32_t, int> pieces(const Topology& t, const std::vector<int32_t>& labels) {
  std::vector<char> seen(t.face_count, 0);
  std::map<int32_t, int> out;
  std::vector<int32_t> stack;
  for (int32_t s = 0; s < t.face_count; ++s) {
    if (seen[s]) continue;
    ++out[labels[s]];
    seen[s] = 1;
    stack.assign(1, s);
    while (!stack.empty()) {
      const int32_t f = stack.back();
      stack.pop_back();
      for (int k = 0; k < 3; ++k) {
        const int32_t e = t.face_edge[3 * f + k];
        const int32_t g = t.edge_face[2 * e] == f ? t.edge_face[2 * e + 1] : t.edge_face[2 * e];
        if (g >= 0 && !seen[g] && labels[g] == labels[f]) seen[g] = 1, stack.push_back(g);
      }
    }
  }
  return out;
}

// The weighted boundary length the refinement lowers: length x max(0, cos(angle)) over the boundary edges.
double weighted_boundary(const Topology& t, const std::vector<int32_t>& labels) {
  double sum = 0;
  for (int32_t e = 0; e < t.edge_count; ++e) {
    const int32_t f0 = t.edge_face[2 * e], f1 = t.edge_face[2 * e + 1];
    if (f0 < 0 || f1 < 0 || labels[f0] == labels[f1]) continue;
    const double length = (t.position[t.edge_vertex[2 * e]] - t.position[t.edge_vertex[2 * e + 1]]).norm();
    sum += length * std::max(0.0, std::cos(t.edge_angle(e)));
  }
  return sum;
}

// Issue 15, the hidden cube: on irregular, rotated cubes the face at each corner has all three corners on the
// cube's edges, and the lowest-vertex rule gave it the region of a ridge vertex, often the side across a
// crease; 97-98% of the boundary length then lay on the cube's edges and 9-10 vertices met three regions.
// After the refinement the regions are the six sides exactly, and the decimator, keeping them, reaches the
// 12-triangle cube.
TEST(RefineBoundaries, IrregularCubesSegmentIntoTheirSidesExactly) {
  for (int density : {16, 24, 40}) {
    for (uint32_t seed : {1u, 2u, 3u, 7u}) {
      const Shape s = make_cube(irregular(density, seed));
      const Segmentation seg = segment(s.mesh);
      ASSERT_EQ(seg.region_count(), 6u) << "density " << density << " seed " << seed;
      EXPECT_TRUE(same_partition(seg.face_labels, s.face_patch)) << "density " << density << " seed " << seed;
      const CreaseAgreement c = crease_agreement(*seg.topology, seg.face_labels);
      EXPECT_DOUBLE_EQ(c.crease_recall, 1.0) << "density " << density << " seed " << seed;
      EXPECT_DOUBLE_EQ(c.boundary_precision, 1.0) << "density " << density << " seed " << seed;

      // Preserve keeps every boundary vertex on its boundary and every vertex where three regions meet.
      DecimateOptions keep_sides;
      keep_sides.policy = BoundaryPolicy::kPreserve;
      keep_sides.face_labels = seg.face_labels;
      keep_sides.target_faces = 12;
      Mesh out;
      const DecimateReport r = decimate(s.mesh, out, keep_sides);
      EXPECT_EQ(r.faces_after, 12u) << "density " << density << " seed " << seed;
      EXPECT_EQ(r.vertices_after, 8u) << "density " << density << " seed " << seed;
    }
  }
}

// On a regular cube labelled by its sides, any one face given any other side's label goes back to its own.
TEST(RefineBoundaries, AnyWrongFaceOfACubeGoesBackToItsSide) {
  ShapeOptions so;
  so.density = 3;
  const Shape s = make_cube(so);
  const Topology t = build_topology(s.mesh);
  const std::vector<int32_t> sides(s.face_patch.begin(), s.face_patch.end());
  for (int32_t f = 0; f < t.face_count; ++f) {
    for (int32_t wrong = 0; wrong < 6; ++wrong) {
      if (wrong == sides[f]) continue;
      std::vector<int32_t> labels = sides;
      labels[f] = wrong;
      const RefineReport r = refine_boundaries(t, t.edge_angles, labels);
      EXPECT_EQ(labels, sides) << "face " << f << " labelled " << wrong;
      EXPECT_EQ(r.moved, 1u) << "face " << f << " labelled " << wrong;
    }
  }
  // The sides themselves are left alone: every boundary edge is already a crease.
  std::vector<int32_t> labels = sides;
  EXPECT_EQ(refine_boundaries(t, t.edge_angles, labels).moved, 0u);
}

// With no edge sharper than another (a plane), no boundary has a sharper place to go, and nothing moves;
// nor is a region of one face removed.
TEST(RefineBoundaries, FlatBoundariesStay) {
  const int n = 12;
  MeshArrays a;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      const bool inner = i > 0 && i < n && j > 0 && j < n;
      a.positions.insert(a.positions.end(),
                         {i + (inner ? jitter(rng) : 0), j + (inner ? jitter(rng) : 0), 0.0});
    }
  }
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int v = j * (n + 1) + i, r = v + 1, u = v + n + 1, ur = u + 1;
      if (rng() % 2) {
        a.triangles.insert(a.triangles.end(), {v, r, ur, v, ur, u});
      } else {
        a.triangles.insert(a.triangles.end(), {v, r, u, r, ur, u});
      }
    }
  }
  const Topology t = build_topology(from_arrays(a));
  std::vector<int32_t> labels(t.face_count);
  for (int32_t f = 0; f < t.face_count; ++f) {
    const Vec3 c =
        (t.position[t.tri[3 * f]] + t.position[t.tri[3 * f + 1]] + t.position[t.tri[3 * f + 2]]) / 3.0;
    labels[f] = c[0] + 0.3 * c[1] > 6 ? 1 : 0;
  }
  labels[40] = 2;  // a region of one face
  const std::vector<int32_t> before = labels;
  EXPECT_EQ(refine_boundaries(t, t.edge_angles, labels).moved, 0u);
  EXPECT_EQ(labels, before);
}

// Random connected labellings of an irregular cube, grown from random seeds across creases and sides alike:
// every region stays, stays connected, and the weighted boundary length does not rise.
TEST(RefineBoundaries, RegionsStayConnectedAndNoneIsLost) {
  for (uint32_t seed = 1; seed <= 6; ++seed) {
    const Shape s = make_cube(irregular(10, seed));
    const Topology t = build_topology(s.mesh);
    std::mt19937 rng(seed);
    // Breadth-first growth from 8 seed faces in turn: each label's faces are connected.
    std::vector<int32_t> labels(t.face_count, -1), front;
    for (int32_t k = 0; k < 8; ++k) {
      int32_t f = static_cast<int32_t>(rng() % t.face_count);
      while (labels[f] >= 0) f = (f + 1) % t.face_count;
      labels[f] = k;
      front.push_back(f);
    }
    for (size_t i = 0; i < front.size(); ++i) {
      const int32_t f = front[i];
      for (int k = 0; k < 3; ++k) {
        const int32_t e = t.face_edge[3 * f + k];
        const int32_t g = t.edge_face[2 * e] == f ? t.edge_face[2 * e + 1] : t.edge_face[2 * e];
        if (g >= 0 && labels[g] < 0) labels[g] = labels[f], front.push_back(g);
      }
    }
    const std::map<int32_t, int> before = pieces(t, labels);
    const double weight = weighted_boundary(t, labels);
    const RefineReport r = refine_boundaries(t, t.edge_angles, labels);
    EXPECT_GT(r.moved, 0u) << "seed " << seed;
    EXPECT_EQ(pieces(t, labels), before) << "seed " << seed;
    EXPECT_LE(weighted_boundary(t, labels), weight) << "seed " << seed;
    // A second run finds nothing left to do.
    EXPECT_EQ(refine_boundaries(t, t.edge_angles, labels).moved, 0u) << "seed " << seed;
  }
}

// A prism along z over a trapezoid: the bottom A-B (patch 0), the slanted sides B-C (1) and D-A (3), a narrow
// top C-D one cell wide (2, the bevel), and the two caps (4, 5). Every vertex of the bevel lies on one of its
// two creases, so the vertex graph has no node inside it: busted.STL's rim (issue 15) drawn on purpose. The
// height `h` of the section sets the bevel's creases: 65.8 degrees at h = 2, 45 at h = 0.9 (a marching-cubes
// bevel of a right angle). Rows along z are jittered by `jitter` of a row, and each quad takes a random
// diagonal.
struct BevelPrism {
  Mesh mesh;
  std::vector<int> patch;
};

BevelPrism make_bevel_prism(double h, int n, uint32_t seed, double jitter) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> shift(-jitter, jitter);
  const double length = 4;
  // The section's outline, counter-clockwise, and the patch of the side from each point to the next.
  std::vector<std::array<double, 2>> loop;
  std::vector<int> side;
  auto segment_of = [&](double x0, double y0, double x1, double y1, int cells, int patch) {
    for (int i = 0; i < cells; ++i) {
      const double t = static_cast<double>(i) / cells;
      loop.push_back({x0 + t * (x1 - x0), y0 + t * (y1 - y0)});
      side.push_back(patch);
    }
  };
  segment_of(-1, 0, 1, 0, n, 0);
  segment_of(1, 0, 0.1, h, n, 1);
  segment_of(0.1, h, -0.1, h, 1, 2);
  segment_of(-0.1, h, -1, 0, n, 3);
  const int m = static_cast<int>(loop.size()), rows = 2 * n;
  MeshArrays a;
  BevelPrism out;
  auto vertex = [&](double x, double y, double z) {
    a.positions.insert(a.positions.end(), {x, y, z});
    return static_cast<int32_t>(a.positions.size() / 3 - 1);
  };
  auto triangle = [&](int32_t p, int32_t q, int32_t r, int patch) {
    a.triangles.insert(a.triangles.end(), {p, q, r});
    out.patch.push_back(patch);
  };
  std::vector<std::vector<int32_t>> ring(rows + 1, std::vector<int32_t>(m));
  for (int j = 0; j <= rows; ++j) {
    const double z = length * (j + (j > 0 && j < rows ? shift(rng) : 0.0)) / rows;
    for (int i = 0; i < m; ++i) ring[j][i] = vertex(loop[i][0], loop[i][1], z);
  }
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < m; ++i) {
      const int32_t v00 = ring[j][i], v10 = ring[j][(i + 1) % m], v01 = ring[j + 1][i],
                    v11 = ring[j + 1][(i + 1) % m];
      if (rng() % 2) {
        triangle(v00, v10, v11, side[i]);
        triangle(v00, v11, v01, side[i]);
      } else {
        triangle(v00, v10, v01, side[i]);
        triangle(v10, v11, v01, side[i]);
      }
    }
  }
  // Each cap: the outline shrunk towards its centroid in three rings, then a fan.
  double cx = 0, cy = 0;
  for (const auto& p : loop) cx += p[0] / m, cy += p[1] / m;
  for (int cap = 0; cap < 2; ++cap) {
    const double z = cap ? length : 0;
    std::vector<int32_t> outer = ring[cap ? rows : 0], inner(m);
    for (int level = 1; level <= 3; ++level) {
      const double f = 1.0 - level / 4.0;
      for (int i = 0; i < m; ++i)
        inner[i] = vertex(cx + f * (loop[i][0] - cx), cy + f * (loop[i][1] - cy), z);
      for (int i = 0; i < m; ++i) {
        const int i1 = (i + 1) % m;
        if (cap) {
          triangle(outer[i], outer[i1], inner[i1], 4 + cap);
          triangle(outer[i], inner[i1], inner[i], 4 + cap);
        } else {
          triangle(outer[i], inner[i1], outer[i1], 4 + cap);
          triangle(outer[i], inner[i], inner[i1], 4 + cap);
        }
      }
      outer = inner;
    }
    const int32_t centre = vertex(cx, cy, z);
    for (int i = 0; i < m; ++i) {
      if (cap) {
        triangle(outer[i], outer[(i + 1) % m], centre, 4 + cap);
      } else {
        triangle(outer[i], centre, outer[(i + 1) % m], 4 + cap);
      }
    }
  }
  BuildReport report;
  out.mesh = from_arrays(a, &report);
  EXPECT_EQ(report.faces_added, out.patch.size());
  return out;
}

// Issue 15, busted.STL: a bevel one face wide between a crease the watershed found and a crease beside it
// has no vertex inside, so no basin: its faces went to the regions around it and one of the two creases
// lay inside a region (busted 0.929 of its sharp length between regions, this prism 0.83-0.86 for seeds
// 1-4). It is a region of its own now: the prism's six patches exactly.
TEST(CreaseStrips, ABevelBetweenTwoCreasesIsARegionOfItsOwn) {
  for (int n : {6, 12, 20}) {
    for (uint32_t seed : {1u, 2u, 3u, 4u}) {
      for (double jitter : {0.0, 0.3}) {
        const BevelPrism p = make_bevel_prism(2.0, n, seed, jitter);
        const Segmentation seg = segment(p.mesh);
        const std::string at =
            "n " + std::to_string(n) + " seed " + std::to_string(seed) + " jitter " + std::to_string(jitter);
        ASSERT_EQ(seg.graph_kind, GraphKind::kVertex) << at;
        EXPECT_EQ(seg.refinement.strips, 1u) << at;
        ASSERT_EQ(seg.region_count(), 6u) << at;
        EXPECT_TRUE(same_partition(seg.face_labels, p.patch)) << at;
        const CreaseAgreement c = crease_agreement(*seg.topology, seg.face_labels);
        EXPECT_DOUBLE_EQ(c.crease_recall, 1.0) << at;
        EXPECT_DOUBLE_EQ(c.boundary_precision, 1.0) << at;
      }
    }
  }
}

// The labels the watershed gives such a bevel, by hand: all of it in the region on one side, or in pieces
// on both sides. Either way split_crease_strips gives back the bevel as one region; the sides lose nothing
// else.
TEST(CreaseStrips, TheBevelComesBackWholeFromEitherSide) {
  const BevelPrism p = make_bevel_prism(2.0, 8, 1, 0.0);
  const Topology t = build_topology(p.mesh);
  const std::vector<int32_t> truth(p.patch.begin(), p.patch.end());
  for (int pieces_every : {0, 1, 3}) {
    // The bevel's faces in region 3 (the side D-A), or alternating between 1 and 3 in runs.
    std::vector<int32_t> labels = truth;
    int k = 0;
    for (int32_t f = 0; f < t.face_count; ++f) {
      if (truth[f] != 2) continue;
      labels[f] = pieces_every > 0 && (k++ / (2 * pieces_every)) % 2 ? 1 : 3;
    }
    const std::vector<int32_t> parents =
        split_crease_strips(t, t.edge_angles, kStripCreaseDeg * M_PI / 180, labels);
    ASSERT_EQ(parents.size(), 1u) << "pieces every " << pieces_every;
    EXPECT_TRUE(parents[0] == 1 || parents[0] == 3) << "pieces every " << pieces_every;
    for (int32_t f = 0; f < t.face_count; ++f) {
      EXPECT_EQ(labels[f], truth[f] == 2 ? 6 : truth[f]) << "face " << f << ", pieces every " << pieces_every;
    }
  }
  // The true patches have no bevel left inside a region: nothing to split.
  std::vector<int32_t> labels = truth;
  EXPECT_TRUE(split_crease_strips(t, t.edge_angles, kStripCreaseDeg * M_PI / 180, labels).empty());
  EXPECT_EQ(labels, truth);
  EXPECT_THROW(split_crease_strips(t, t.edge_angles, -1.0, labels), OptionError);
  EXPECT_THROW(split_crease_strips(t, std::vector<double>(3, 0.0), 1.0, labels), OptionError);
}

// A bevel of two 45-degree edges is how a marching-cubes surface draws a right-angled edge: one crease, no
// face of the shape. It stays with the sides (five regions); and a region count asked for is kept.
TEST(CreaseStrips, MarchingCubesBevelsAndRegionCountsAreLeftAlone) {
  for (uint32_t seed : {1u, 2u, 3u, 4u}) {
    const Segmentation seg = segment(make_bevel_prism(0.9, 12, seed, 0.3).mesh);
    EXPECT_EQ(seg.refinement.strips, 0u) << "seed " << seed;
    EXPECT_EQ(seg.region_count(), 5u) << "seed " << seed;
  }
  SegmentOptions five;
  five.regions = 5;
  const Segmentation seg = segment(make_bevel_prism(2.0, 12, 1, 0.3).mesh, five);
  EXPECT_EQ(seg.refinement.strips, 0u);
  EXPECT_EQ(seg.region_count(), 5u);
}

TEST(RefineBoundaries, BadInputIsRefused) {
  const Shape s = make_sparse_cube();
  const Topology t = build_topology(s.mesh);
  std::vector<int32_t> labels(s.face_patch.begin(), s.face_patch.end());
  EXPECT_THROW(refine_boundaries(t, std::vector<double>(3, 0.0), labels), OptionError);
  std::vector<int32_t> few(3, 0);
  EXPECT_THROW(refine_boundaries(t, t.edge_angles, few), OptionError);
  labels[0] = -1;
  EXPECT_THROW(refine_boundaries(t, t.edge_angles, labels), OptionError);
}

}  // namespace
}  // namespace basin
