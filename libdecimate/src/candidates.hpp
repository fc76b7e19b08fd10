#pragma once
// The decimator's cost stage, in two parts. CollapseCosts: what collapsing an edge costs and where the
// survivor may go (Garland-Heckbert quadrics, the placements the constraints allow, a curve's own deviation).
// CandidateList: which edges wait to collapse, costed in parallel passes, and which vertices a pass changed.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "basin/decimate.hpp"
#include "basin/quadric.hpp"
#include "boundary_curves.hpp"
#include "collapse_mesh.hpp"
#include "legality.hpp"

namespace basin::detail {

/// How many candidates ahead a loop over them fetches a candidate's vertices, their face lists and the faces.
constexpr size_t kPrefetchVertex = 12, kPrefetchList = 6, kPrefetchFaces = 3;

/// One way to collapse an edge: who goes, where the survivor lands, and what it costs.
struct CollapseOption {
  double cost;
  double error;  ///< squared RMS distance (quadric error over weight), without the curvature weighting
  double attribute_error;  ///< the corner values' error over the same weight (0 without corner values)
  Move move;
  Vec3 point;
};

/// An edge (a < b) and the cost of its cheapest placement when the pass began.
struct Candidate {
  double cost;
  int32_t a, b;
};

// Cost order; ties broken by the endpoints so that the order never depends on how the candidates were found.
inline bool cheaper(const Candidate& x, const Candidate& y) {
  if (x.cost != y.cost) return x.cost < y.cost;
  if (x.a != y.a) return x.a < y.a;
  return x.b < y.b;
}

/// Corner values a vertex's value quadric may hold (DecimateOptions::corner_value_width at most this).
constexpr size_t kMaxValues = kMaxCornerValues;
constexpr size_t kMaxValueStride = 11 + 4 * kMaxValues;

class CollapseCosts {
 public:
  /// Sums every vertex's quadric and, in the same pass over the faces, the input normals legality compares
  /// with. `curve_tolerance` is in the mesh's units (DecimateOptions::curve_tolerance times the diagonal).
  CollapseCosts(const CollapseMesh& mesh, const BoundaryCurves& curves, const DecimateOptions& options,
                double curve_tolerance, InputNormals& normals);

  /// The placements the constraints allow for edge (a, b), a < b, cheapest first; returns how many (at most
  /// four). With `all` false, an edge whose quadric has a minimiser near it gets that one option only: it is
  /// the cheapest (the global minimum of a positive definite quadric, and every option of an inner edge
  /// shares the bias and curvature factor), and the fallbacks are costed only if its collapse is refused.
  int placements(int32_t a, int32_t b, CollapseOption* out, EdgeKind* kind_out, bool all = false) const;
  /// The deviation of a move along a curve of kind `ek`, times the weight of its kind of curve.
#if defined(__GNUC__) || defined(__clang__)
  __attribute__((noinline))
#endif
  double weighted_curve_deviation(int32_t moving, int32_t target, EdgeKind ek) const;
  /// The same for a and b both going to p along their curve (BoundaryCurves::free_deviation).
  double weighted_free_deviation(int32_t a, int32_t b, const Vec3& p, EdgeKind ek) const;

  /// `gone` collapses into `keep`: keep's quadric takes gone's planes, its curvature the larger.
  void merge(int32_t gone, int32_t keep) {
    quadric_[keep] += quadric_[gone];
    if (!curvature_.empty()) curvature_[keep] = std::max(curvature_[keep], curvature_[gone]);
    if (!holds_values_.empty() && holds_values_[keep]) {
      // A vertex on a seam holds no value quadric (its sides' values differ): what gone gathered stays out.
      double* k = &values_[static_cast<size_t>(keep) * value_stride_];
      const double* g = &values_[static_cast<size_t>(gone) * value_stride_];
      for (size_t i = 0; i < value_stride_; ++i) k[i] += g[i];
    }
  }

  void prefetch_vertex(int32_t v) const {
    prefetch(&quadric_[v]);
    prefetch(reinterpret_cast<const char*>(&quadric_[v]) + 64);
    prefetch_values(v);
  }
  void prefetch_quadric(int32_t v) const {
    prefetch(&quadric_[v]);
    prefetch_values(v);
  }
  /// v's value quadric, when there are corner values.
  void prefetch_values(int32_t v) const {
    if (value_stride_ == 0) return;
    const char* p = reinterpret_cast<const char*>(&values_[static_cast<size_t>(v) * value_stride_]);
    for (size_t off = 0; off < value_stride_ * sizeof(double); off += 64) prefetch(p + off);
  }

 private:
  void build_quadrics(InputNormals& normals);
  void build_curvature();
  void build_value_quadrics(const std::vector<double>& area2);
  template <bool kValues>
  int place(int32_t a, int32_t b, CollapseOption* out, EdgeKind* kind_out, bool all) const;
  /// A raw curve deviation weighed by the kind of curve edge (moving, target) and the curve tolerance.
  double weighed(double raw, int32_t moving, int32_t target) const;
  /// The value quadric of a and b together, its best value eliminated: the 3D quadric `out` in coordinates
  /// from values_origin_. Returns false where neither holds one.
  bool value_quadric(int32_t a, int32_t b, Quadric& out) const;

  const CollapseMesh& mesh_;
  const BoundaryCurves& curves_;
  const DecimateOptions& o_;
  double curve_tolerance_ = 0;
  std::vector<Quadric> quadric_;  ///< per vertex
  std::vector<float> curvature_;  ///< per vertex, with CostKind::kCurvatureWeighted (else empty)
  // With corner values (DecimateOptions::corner_values), per vertex, Hoppe's memory-efficient form for m
  // values: sum over faces of area * (s_j - g_j.x - d_j)^2 for every value j, kept as the quadric in x of
  // sum(g g', d g, d^2) (ten numbers), the area, and per value sum(area g) and sum(area d): 11 + 4m numbers.
  size_t value_stride_ = 0;  ///< 11 + 4 * DecimateOptions::corner_value_width
  std::vector<double> values_;        ///< per vertex, value_stride_ numbers (empty without corner values)
  std::vector<uint8_t> holds_values_; ///< per vertex: 1 where it holds a value quadric (off every seam)
  Vec3 values_origin_{0, 0, 0};       ///< the value fields are functions of x - origin (the bounding box's centre)
};

class CandidateList {
 public:
  CandidateList(const CollapseMesh& mesh, const BoundaryCurves& curves, const CollapseCosts& costs,
                const DecimateOptions& options);

  /// Every live edge the constraints let collapse within the error bound, with its cheapest cost. Edges no
  /// placement may collapse count in `refused`; one beyond the bound sets `error_stopped`.
  void collect(double max_error_sq, Refusals& refused, bool& error_stopped);
  /// After pass `pass`: drops the candidates the pass made stale and costs the edges of the vertices it
  /// touched.
  void update(uint32_t pass, double max_error_sq, Refusals& refused, bool& error_stopped);

  bool empty() const { return cand_.empty(); }
  size_t size() const { return cand_.size(); }
  Candidate& operator[](size_t i) { return cand_[i]; }
  /// Puts the cheapest `window` candidates first, in cost order.
  void sort_window(size_t window);

  /// Whether both ends are alive and unchanged in pass `pass` (else the cost is stale: it waits for the
  /// next).
  bool ready(const Candidate& c, uint32_t pass) const {
    return mesh_.vertex_alive(c.a) && mesh_.vertex_alive(c.b) && pass_lock_[c.a] != pass &&
           pass_lock_[c.b] != pass;
  }
  /// v's quadric, position or curve changed in pass `pass`: its edges are costed again after it.
  void touch(int32_t v, uint32_t pass) {
    if (pass_lock_[v] == pass) return;
    pass_lock_[v] = pass;
    touched_.push_back(v);
  }

  /// What costing or collapsing an edge at v reads of v first.
  void prefetch_vertex(int32_t v) const {
    mesh_.prefetch_vertex(v);
    costs_.prefetch_vertex(v);
    prefetch(&pass_lock_[v]);
  }

 private:
  /// One thread's share of costing edges: its candidates, refusals and marks.
  struct Lane {
    std::vector<Candidate> buffer;
    std::vector<Candidate>* out = nullptr;  ///< cand_ itself when one lane costs alone, else buffer
    Refusals refused;
    bool error_stopped = false;
    std::vector<uint32_t> mark;
    uint32_t epoch = 0;
  };
  template <class Keep>
  void cost_edges(size_t count, const int32_t* list, Keep keep, double max_error_sq, Refusals& refused,
                  bool& error_stopped);
  void add_candidate(int32_t v, int32_t n, double max_error_sq, Lane& lane) const;
  void count_constraint_refusal(int32_t a, int32_t b, EdgeKind ek, Refusals& refused) const;
  void prefetch_neighbours(int32_t v, const uint32_t* mark) const;

  const CollapseMesh& mesh_;
  const BoundaryCurves& curves_;
  const CollapseCosts& costs_;
  const DecimateOptions& o_;
  std::vector<Candidate> cand_;
  std::vector<uint32_t> pass_lock_;  ///< the pass in which a vertex's quadric or curve last changed
  std::vector<int32_t> touched_;
  std::vector<Lane> lanes_;
};

}  // namespace basin::detail
