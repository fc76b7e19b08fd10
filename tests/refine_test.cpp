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
