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

/// Fits z = a x^2 + b xy + c y^2 + d x + e y to the 2-ring of a vertex in a frame whose z axis is a given
/// unit normal. The linear terms absorb the error of that normal; H and K follow from the fundamental forms
/// of the graph surface. One object per thread: it keeps a per-vertex stamp array.
class RingQuadricFit {
 public:
  /// `feature` marks crease vertices (see feature_vertices): from a vertex off a crease the 2-ring does not
  /// reach past a crease vertex, so a band between two creases looks flat from inside.
  RingQuadricFit(const Topology& t, const std::vector<char>& feature);

  /// Fits the quadric of every vertex in [begin, end) and calls use(v, curvature) for each vertex that gets
  /// one; `normal(v)` gives the frame's normal, any length (a zero normal: no fit). A vertex gets no fit when
  /// its ring has fewer than 5 points or spans no quadric (a pivot of the normal equations vanishes against
  /// its diagonal: collinear or coincident points).
  template <class Normal, class Use>
  void fit_range(int32_t begin, int32_t end, const Normal& normal, const Use& use) {
    int32_t vertex[kBatch];
    for (int32_t lo = begin; lo < end; lo += kBatch) {
      const int32_t hi = std::min(end, lo + kBatch);
      int count = 0;
      for (int32_t v = lo; v < hi; ++v) {
        const Vec3 n = normal(v);
        const double len = n.norm();
        if (len > 0 && gather_sums(v, n / len, count)) vertex[count++] = v;
      }
      RingCurvature c[kBatch];
      bool ok[kBatch];
      solve_batch(count, c, ok);
      for (int i = 0; i < count; ++i) {
        if (ok[i]) use(vertex[i], c[i]);
      }
    }
  }

 private:
  /// The solves of a batch run side by side: each is a chain of dependent divisions, and interleaved the
  /// chains overlap (and take two lanes at a time) instead of waiting on each other.
  static constexpr int kBatch = 8;
  /// The normal equations' sums of vertex v into slot `slot` of the batch; false when there is no fit.
  bool gather_sums(int32_t v, const Vec3& normal, int slot);
  void solve_batch(int count, RingCurvature* out, bool* ok);

  const Topology& t_;
  const std::vector<char>& feature_;
  std::vector<int32_t> stamp_, ring_;
  std::vector<double> local_;
  /// Per slot: the 12 distinct monomial sums of the normal matrix, then the 5 of the right-hand side.
  double sums_[17][kBatch];
  double inv_scale_[kBatch];
};

}  // namespace basin::detail
