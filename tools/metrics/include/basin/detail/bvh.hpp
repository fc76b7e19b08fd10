#pragma once
// Not part of basin's API: the bounding-volume hierarchies behind the metrics (basin/metrics.hpp), reachable
// for the tests and benchmarks that check and time them on their own. May change or go at any time.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "basin/mesh.hpp"
#include "basin/metrics.hpp"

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
  size_t size() const { return ids_.size(); }

 private:
  std::vector<BvhNode> nodes_;
  std::vector<double> corners_;  ///< 9 doubles per triangle, in leaf order
  std::vector<int32_t> ids_;     ///< face handle index per triangle, in leaf order
};

/// The same hierarchy over line segments (for distances to feature curves).
class SegmentBvh {
 public:
  /// Throws MeshError for an empty set of segments.
  explicit SegmentBvh(const std::vector<Segment3>& segments);
  /// Closest point on any segment; `index` is the position in the vector given to the constructor.
  ClosestPoint closest(const Vec3& p) const;
  /// As TriangleBvh::closest_within.
  ClosestPoint closest_within(const Vec3& p, double bound) const;
  size_t size() const { return ids_.size(); }

 private:
  std::vector<BvhNode> nodes_;
  std::vector<double> ends_;  ///< 6 doubles per segment, in leaf order
  std::vector<int32_t> ids_;
};

/// Exact closest point on triangle (a, b, c) to p (degenerate triangles fall back to their edges).
Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);
/// Exact closest point on segment (a, b) to p.
Vec3 closest_point_on_segment(const Vec3& p, const Vec3& a, const Vec3& b);

}  // namespace basin::detail
