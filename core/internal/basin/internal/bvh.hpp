#pragma once
// Private to the libraries: a bounding-volume hierarchy over a mesh's triangles for exact closest-point
// queries, and the pieces of it other hierarchies reuse (the metrics' segment tree); its exact closest point
// on a triangle serves the decimator's surface distance check too. Written here rather than taken from Embree
// or CGAL: Embree's point queries work in single precision and leave the primitive distance to a callback, so
// the exact part would be ours anyway, and CGAL's AABB tree would pull CGAL (a large header-only dependency
// with its own kernel types) into libraries that need one query type. A median-split tree over flat arrays in
// double precision is about 150 lines.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "basin/mesh.hpp"

namespace basin::detail {

/// A node of a bounding-volume hierarchy over flat arrays: the box, and either two children (stored next to
/// each other) or a run of primitives.
struct BvhNode {
  double lo[3], hi[3];
  int32_t
      first;  ///< leaf: first primitive (in leaf order); inner: index of the left child (right = first + 1)
  int32_t count;  ///< leaf: number of primitives; inner: 0
};

/// Result of a closest-point query.
struct ClosestPoint {
  double distance = 0;  ///< Euclidean distance from the query point
  int32_t index =
      -1;  ///< the primitive hit: a face handle index (TriangleBvh) or a segment index (SegmentBvh)
  Vec3 point{0, 0, 0};  ///< the closest point on that primitive
};

/// Bounding-volume hierarchy over a mesh's triangles for exact closest-point queries. Built once (O(n log n),
/// median splits along the longest axis of the centroids' box, up to 4 triangles a leaf), queried many times;
/// queries are const and may run concurrently.
class TriangleBvh {
 public:
  /// Takes every non-deleted face of `mesh` (copies the positions; the mesh may change afterwards). Throws
  /// MeshError when the mesh has no face.
  explicit TriangleBvh(const Mesh& mesh);
  /// The closest point of the surface to `p`. Exact (up to floating-point rounding).
  ClosestPoint closest(const Vec3& p) const;
  /// As closest(), but only looks for hits nearer than `bound`; index -1 and distance `bound` when there is
  /// none. A known upper bound (for example from a nearby query) prunes most of the tree.
  ClosestPoint closest_within(const Vec3& p, double bound) const;
  /// As closest(), among the triangles whose normal is within the angle of cosine `min_cos` of `normal` (unit
  /// length): the surface facing the way a point's own surface faces. Index -1 where no triangle does.
  ClosestPoint closest_facing(const Vec3& p, const Vec3& normal, double min_cos) const;
  size_t size() const { return ids_.size(); }

 private:
  std::vector<BvhNode> nodes_;
  std::vector<double> corners_;  ///< 9 doubles per triangle, in leaf order
  std::vector<int32_t> ids_;     ///< face handle index per triangle, in leaf order
};

/// Exact closest point on triangle (a, b, c) to p (degenerate triangles fall back to their edges).
Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);
/// Exact closest point on segment (a, b) to p.
Vec3 closest_point_on_segment(const Vec3& p, const Vec3& a, const Vec3& b);

/// A mesh's faces as flat arrays.
struct FlatTriangles {
  std::vector<double> corners;  // 9 per face
  std::vector<int32_t> ids;     // face handle index
};

FlatTriangles flatten(const Mesh& mesh);

/// Builds the hierarchy over primitives given by `per` corner points each (3 doubles a point, `per` points a
/// primitive in `points`), and permutes `points` and `ids` into leaf order.
std::vector<BvhNode> build_hierarchy(std::vector<double>& points, std::vector<int32_t>& ids, int per);

inline Vec3 load3(const double* v) {
  return Vec3(v[0], v[1], v[2]);
}

inline double box_distance_sq(const BvhNode& n, const Vec3& p) {
  double d2 = 0;
  for (int k = 0; k < 3; ++k) {
    const double d = p[k] < n.lo[k] ? n.lo[k] - p[k] : (p[k] > n.hi[k] ? p[k] - n.hi[k] : 0.0);
    d2 += d * d;
  }
  return d2;
}

// Closest primitive to p among those nearer than sqrt(best_d2). `prim(i, p)` returns the closest point on
// primitive i (leaf order). Children are visited nearer box first; a subtree is skipped when its box is no
// nearer than the best hit so far, tested again when it is popped since the best may have shrunk meanwhile.
template <typename ClosestOnPrimitive>
ClosestPoint traverse(const std::vector<BvhNode>& nodes, const std::vector<int32_t>& ids, const Vec3& p,
                      double best_d2, ClosestOnPrimitive prim) {
  ClosestPoint best;
  best.distance = std::sqrt(best_d2);
  if (nodes.empty()) return best;
  struct Entry {
    int32_t node;
    double d2;
  };
  Entry stack[128];  // median splits: depth <= 31, at most one pending sibling per level
  int top = 0;
  stack[top++] = {0, box_distance_sq(nodes[0], p)};
  while (top > 0) {
    const Entry e = stack[--top];
    if (e.d2 >= best_d2) continue;
    const BvhNode& n = nodes[e.node];
    if (n.count > 0) {
      for (int32_t i = n.first; i < n.first + n.count; ++i) {
        const Vec3 q = prim(i, p);
        const double d2 = (q - p).sqrnorm();
        if (d2 < best_d2) {
          best_d2 = d2;
          best.index = ids[i];
          best.point = q;
        }
      }
      continue;
    }
    const double dl = box_distance_sq(nodes[n.first], p), dr = box_distance_sq(nodes[n.first + 1], p);
    // The farther child goes on the stack first, so the nearer one is opened next.
    if (dl <= dr) {
      if (dr < best_d2) stack[top++] = {n.first + 1, dr};
      if (dl < best_d2) stack[top++] = {n.first, dl};
    } else {
      if (dl < best_d2) stack[top++] = {n.first, dl};
      if (dr < best_d2) stack[top++] = {n.first + 1, dr};
    }
  }
  if (best.index >= 0) best.distance = std::sqrt(best_d2);
  return best;
}

}  // namespace basin::detail
