#pragma once
// Not part of basin's API: the bounding-volume hierarchies behind the metrics (basin/metrics.hpp), reachable
// for the tests and benchmarks that check and time them on their own. May change or go at any time. The
// triangle hierarchy is the core's (the decimator uses it too); the segment one is the metrics' own.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "basin/internal/bvh.hpp"
#include "basin/mesh.hpp"
#include "basin/metrics.hpp"

namespace basin::detail {

/// The hierarchy of TriangleBvh over line segments (for distances to feature curves).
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

}  // namespace basin::detail
