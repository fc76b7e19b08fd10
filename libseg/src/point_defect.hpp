#pragma once
// The size below which a set of sharp edges is a point defect rather than a line of the shape, shared by the
// crease floor of the heights (curvature.cpp) and the crease strips of the face labels (refine.cpp).
#include <cstdint>

namespace basin::detail {

// A crease of the shape is a line of sharp edges. Sharp edges whose connected set (joined at shared vertices)
// has fewer vertices than this are a point defect instead: a sliver or folded triangle on a smooth surface
// (its normal tilted by the curvature across its short side), or a scan's noise. Their angle over the
// distance between two face centroids is then no curvature of the surface, and at 10-50 times the curvature
// around them a few such vertices (1% of a jittered torus's) set the 99.9th-percentile scale of
// normalise_height and press the real field into a few percent of it. Two triangles with all their edges
// sharp have 4 vertices; the creases of the generated shapes and of fandisk have tens and more.
constexpr int32_t kMinCreaseVertices = 5;

}  // namespace basin::detail
