#pragma once
// The least-squares quadric of a vertex's 2-ring, shared by the total-curvature and concavity heights: the
// per-vertex work of the default segmentation, so it is written for speed (a 1M-face mesh has 500k of them).
#include <cstdint>
#include <vector>

#include "basin/topology.hpp"

namespace basin::detail {

/// Mean and Gaussian curvature of the fitted surface at the vertex, in units of the fit's length scale:
/// multiply a curvature by `inv_scale` (K by its square) for mesh units. Signs follow the frame's normal: with
/// the normal pointing out of a convex cap, H < 0 there.
struct RingCurvature {
  double H = 0, K = 0, inv_scale = 0;
};

/// Fits z = a x^2 + b xy + c y^2 + d x + e y to the 2-ring of a vertex in a frame whose z axis is a given unit
/// normal. The linear terms absorb the error of that normal; H and K follow from the fundamental forms of the
/// graph surface. One object per thread: it keeps a per-vertex stamp array.
class RingQuadricFit {
 public:
  /// `feature` marks crease vertices (see feature_vertices): from a vertex off a crease the 2-ring does not
  /// reach past a crease vertex, so a band between two creases looks flat from inside.
  RingQuadricFit(const Topology& t, const std::vector<char>& feature);

  /// False when the ring has fewer than 5 points or spans no quadric (a pivot of the normal equations
  /// vanishes against its diagonal: collinear or coincident points); `out` is then untouched.
  bool fit(int32_t v, const Vec3& normal, RingCurvature& out);

 private:
  const Topology& t_;
  const std::vector<char>& feature_;
  std::vector<int32_t> stamp_, ring_;
  std::vector<double> local_;
};

}  // namespace basin::detail
