#pragma once
// The least-squares quadric of a vertex's 2-ring, shared by the total-curvature and concavity heights: the
// per-vertex work of the default segmentation, so it is written for speed (a 1M-face mesh has 500k of them).
#include <algorithm>
#include <cstdint>
#include <vector>

#include "basin/topology.hpp"
#include "basin/internal/threads.hpp"

namespace basin::detail {

/// A fit costs many times a light per-element pass (bench/README.md), so it pays to share the vertices among
/// threads from far fewer of them than those passes need (kParallelMinElements).
constexpr int32_t kParallelMinFits = 2048;

/// Vertices per chunk dealt to a free thread: small enough that a small mesh still splits evenly, large
/// enough that taking a chunk costs nothing beside fitting it.
inline int32_t fit_chunk(int32_t vertex_count) {
  return std::clamp(vertex_count / 16, 256, 2048);
}

/// Sum of the face normals around v weighted by area (not normalised), each face's normal flipped where
/// `sign` (per face, +1 or -1) says so: the frame normal of the fits.
inline Vec3 area_weighted_normal(const Topology& t, int32_t v, const int8_t* sign = nullptr) {
  Vec3 n(0, 0, 0);
  for (int32_t i = t.vf_offset[v]; i < t.vf_offset[v + 1]; ++i) {
    const int32_t f = t.vf[i];
    n += t.face_normal[f] * (sign ? t.face_area[f] * sign[f] : t.face_area[f]);
  }
  return n;
}

/// Mean and Gaussian curvature of the fitted surface at the vertex, in units of the fit's length scale:
/// multiply a curvature by `inv_scale` (K by its square) for mesh units. Signs follow the frame's normal:
/// with the normal pointing out of a convex cap, H < 0 there.
struct RingCurvature {
  double H = 0, K = 0, inv_scale = 0;
};

/// Fits z = a x^2 + b xy + c y^2 + d x + e y + (f x^3 + g x^2 y + h x y^2 + i y^3) to the 2-ring of a vertex in
/// a frame whose z axis is a given unit normal. The linear terms absorb the error of that normal; H and K
/// follow from the fundamental forms of the graph surface. The cubic terms are not used for H and K: they
/// keep the surface's third-order shape out of the quadratic coefficients. With the quadric alone that shape
/// biases them wherever the ring is not symmetric about the vertex, an error that falls only as fast as the
/// edge length (Cazals and Pouget 2003: a degree-n fit's curvature error is of order h^(n-1)); on irregular
/// tessellations it was the estimator's noise (docs/segmentation.md). The quadric alone is fitted where the
/// ring has fewer than kMinCubicPoints points or spans no cubic. One object per thread: it keeps a per-vertex
/// stamp array.
class RingQuadricFit {
 public:
  /// `feature` marks crease vertices (see feature_vertices): from a vertex off a crease the 2-ring does not
  /// reach past a crease vertex, so a band between two creases looks flat from inside.
  RingQuadricFit(const Topology& t, const std::vector<char>& feature);

  /// Fits every vertex in [begin, end) and calls use(v, curvature) for each vertex that gets
  /// one; `normal(v)` gives the frame's normal, any length (a zero normal: no fit). A flat ring (kFlatRing)
  /// gets H = K = 0 without a fit. A vertex gets no fit when its ring has fewer than 5 points or spans no
  /// quadric (a pivot of the normal equations vanishes against its diagonal: collinear or coincident points).
  template <class Normal, class Use>
  void fit_range(int32_t begin, int32_t end, const Normal& normal, const Use& use) {
    int32_t vertex[kBatch];
    int count = 0;
    auto solve = [&] {
      RingCurvature c[kBatch];
      bool ok[kBatch];
      solve_batch(count, c, ok);
      for (int i = 0; i < count; ++i) {
        if (ok[i]) use(vertex[i], c[i]);
      }
      count = 0;
    };
    for (int32_t v = begin; v < end; ++v) {
      const Vec3 n = normal(v);
      const double len = n.norm();
      if (!(len > 0)) continue;
      const Gathered g = gather_sums(v, n / len, count);
      if (g == Gathered::kFlat) use(v, RingCurvature{0, 0, 1});
      if (g != Gathered::kQueued) continue;
      vertex[count++] = v;
      if (count == kBatch) solve();
    }
    if (count > 0) solve();
  }

 private:
  /// The solves of a batch run side by side: each is a chain of dependent divisions, and interleaved the
  /// chains overlap (and take two lanes at a time) instead of waiting on each other.
  static constexpr int kBatch = 8;
  /// Ring points a cubic fit needs (nine unknowns): a third more than the unknowns, so that one point does
  /// not decide a coefficient.
  static constexpr int kMinCubicPoints = 12;
  /// The monomial sums x^a y^b, 2 <= a + b <= 6 (25), then the right-hand sides (9).
  static constexpr int kSums = 34;
  /// A ring whose points all lie within this distance of the frame's plane, in units of its 1-ring's RMS
  /// radius, is flat: H = K = 0 without a fit (a planar face of a CAD part; the fit would give rounding noise,
  /// a turn of about 1e-16 per ring). At 1e-9 a curved surface would have to turn less than about 1e-8 radians
  /// across the ring to count.
  static constexpr double kFlatRing = 1e-9;
  enum class Gathered { kNoFit, kFlat, kQueued };
  /// The normal equations' sums of vertex v into slot `slot` of the batch (kQueued), or kFlat (see kFlatRing),
  /// or kNoFit.
  Gathered gather_sums(int32_t v, const Vec3& normal, int slot);
  void solve_batch(int count, RingCurvature* out, bool* ok);

  const Topology& t_;
  const std::vector<char>& feature_;
  std::vector<int32_t> stamp_, ring_;
  std::vector<double> local_;
  /// Per slot: the monomial sums of the normal matrix, then those of the right-hand side (see kSums).
  double sums_[kSums][kBatch];
  double inv_scale_[kBatch];
  int points_[kBatch];  ///< ring points of the slot's fit
};

}  // namespace basin::detail
