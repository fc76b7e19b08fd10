// Costs and candidates: the quadrics and curvature (setup), the placements of one edge and their costs, then
// the candidate list costed in parallel passes.
#include "candidates.hpp"

#include <cmath>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "basin/internal/memory.hpp"

namespace basin::detail {

namespace {

/// The tie-break of collapses that cost nothing (inside a flat face), per squared edge length: short edges go
/// first there. It must stay below any error that moves the surface, since on a face of edge length L it costs
/// as much as a deviation of sqrt(kLengthBias) L. At 1e-6 (a thousandth of the edge) the flat faces of a finely
/// tessellated CAD part outranked its hole and fillets at 10%, which kept half the output's vertices inside
/// flat faces and gave several times OpenMesh's Hausdorff error; at 1e-10 (a hundred-thousandth) the budget
/// goes to the curved parts. Chosen on the corpus table (bench/README.md, the length bias): 1e-8 was in
/// between, and fandisk's order at 1e-8 happened to cut a crease (0.68% of the diagonal); from 3e-9 down to
/// 1e-12 fandisk's output is the same.
constexpr double kLengthBias = 1e-10;
/// Below this many vertices to cost, one thread does it (starting threads would cost more than it saves).
constexpr size_t kParallelMinVertices = 4096;
/// The same for the setup's loops over faces or vertices (normals, quadric sums), a fraction of a microsecond
/// an item: below this many the threads would save less than their workers then spend spinning (milliseconds
/// after each parallel loop, on the core that a LOD chain's level thread or a batch's other job needs).
constexpr size_t kParallelMinSetup = 20000;
/// Vertices a thread takes at a time when costing edges in parallel.
constexpr size_t kCostChunk = 1024;

/// How many threads a loop over `count` items should use.
int thread_count(const DecimateOptions& o, size_t count, size_t min_count = kParallelMinVertices) {
  if (count < min_count) return 1;
#ifdef _OPENMP
  return o.threads > 0 ? o.threads : std::max(1, omp_get_max_threads());
#else
  (void)o;
  return 1;
#endif
}

}  // namespace

// ---- costs ----

CollapseCosts::CollapseCosts(const CollapseMesh& mesh, const BoundaryCurves& curves,
                             const DecimateOptions& options, double curve_tolerance, InputNormals& normals)
    : mesh_(mesh), curves_(curves), o_(options), curve_tolerance_(curve_tolerance) {
  build_quadrics(normals);
  if (o_.cost == CostKind::kCurvatureWeighted) build_curvature();
}

// Garland-Heckbert quadrics (GH 1997, 4 and 5): per vertex, in the order of its face list (the faces' order),
// each face's plane weighted by its area, then the constraint planes of the face's edges at the vertex.
// Vertices are independent, so they are summed in parallel, and the sums do not depend on the number of
// threads.
void CollapseCosts::build_quadrics(InputNormals& normals) {
  const size_t nf = mesh_.face_count(), nv = mesh_.vertex_count();
  assign_large(quadric_, nv);
  assign_large(normals.face, nf, Vec3(0, 0, 0));
  assign_large(normals.vertex, nv, Vec3(0, 0, 0));
  std::vector<double> area2;  // twice each face's area
  assign_large(area2, nf);
  // Boundary curves move (along themselves) under preserve, and seams under any policy.
  const bool boundaries_move =
      o_.policy == BoundaryPolicy::kPreserve || !curves_.constraints().face_seam.empty();
  const bool curves_move = o_.curve_weight > 0 && (!o_.keep_borders || boundaries_move);
  const long nfl = static_cast<long>(nf), nvl = static_cast<long>(nv);
  // Creases that are not curves: their vertices move freely, held by constraint planes along them.
  const std::vector<uint8_t>& crease = curves_.constraints().face_crease;
  const bool crease_planes = !crease.empty() && o_.crease_plane_weight > 0;
  std::vector<Vec3>& face_normal = normals.face;
  std::vector<Vec3>& vertex_normal = normals.vertex;
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic, 4096) num_threads(thread_count(o_, nf, kParallelMinSetup))
#endif
  for (long f = 0; f < nfl; ++f) {
    const Vec3 n2 = mesh_.face_cross(static_cast<int32_t>(f));
    const double len = n2.norm();
    area2[f] = len;
    if (len > 0) face_normal[f] = n2 / len;
  }
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic, 4096) num_threads(thread_count(o_, nv, kParallelMinSetup))
#endif
  for (long vl = 0; vl < nvl; ++vl) {
    const int32_t v = static_cast<int32_t>(vl);
    Quadric& q = quadric_[v];
    for (int32_t f : mesh_.faces(v)) {
      const double len = area2[f];
      if (!(len > 0)) continue;
      const Vec3& n = face_normal[f];
      const int32_t* t = mesh_.corners(f);
      vertex_normal[v] += len * n;  // area-weighted
      q += Quadric::plane(n, mesh_.position(t[0]), 0.5 * len);
      if (crease_planes && crease[f]) {
        for (int k = 0; k < 3; ++k) {
          const int32_t u = t[k], w = t[(k + 1) % 3];
          if ((u != v && w != v) || !(crease[f] & mesh_.edge_bit(f, u, w))) continue;
          const Vec3 e = mesh_.position(w) - mesh_.position(u);
          const Vec3 m = cross(e, n);
          const double ml = m.norm();
          if (ml > 0) q += Quadric::plane(m / ml, mesh_.position(u), o_.crease_plane_weight * e.sqrnorm());
        }
      }
      if (!curves_move) continue;
      // Constraint planes along the curves that may move (GH 1997, 6.2): through the edge, perpendicular to
      // the face, so that sliding the curve sideways costs as much as lifting a face of the edge's size.
      for (int k = 0; k < 3; ++k) {
        const int32_t u = t[k], w = t[(k + 1) % 3];
        if (u != v && w != v) continue;
        const EdgeKind ek = curves_.quick_edge_kind(u, w);  // (most edges have an interior end)
        const bool curve = (ek == EdgeKind::kBorder && !o_.keep_borders) ||
                           (ek == EdgeKind::kBoundary && boundaries_move);
        if (!curve) continue;
        const Vec3 e = mesh_.position(w) - mesh_.position(u);
        const Vec3 m = cross(e, n);
        const double ml = m.norm();
        // A seam's planes take the seam's weight (DecimateOptions::seam_weight), every other curve's the
        // curve weight.
        const bool seam = ek == EdgeKind::kBoundary && curves_.is_seam_edge(u, w) && !curves_.is_feature_edge(u, w);
        const double weight = seam ? o_.seam_weight : o_.curve_weight;
        if (ml > 0) q += Quadric::plane(m / ml, mesh_.position(u), weight * e.sqrnorm());
      }
    }
  }
  if (o_.corner_value_width > 0 && !o_.corner_values.empty()) build_value_quadrics(area2);
}

// Hoppe 1999, 3 (memory-efficient form): a face interpolates each value linearly, s_j(x) = g_j.x + d_j with
// g_j in the face's plane; a vertex's quadric is the area-weighted sum over its faces of (s_j - s_j(x))^2 in
// (x, s). Only vertices whose corners hold one set of values get one (a seam's vertices keep their curve
// instead). The fields are functions of x - origin so that d_j does not grow with the distance from it.
void CollapseCosts::build_value_quadrics(const std::vector<double>& area2) {
  const size_t m = o_.corner_value_width, nv = mesh_.vertex_count();
  value_stride_ = 11 + 4 * m;
  Vec3 lo = mesh_.position(0), hi = lo;
  for (size_t v = 1; v < nv; ++v) {
    const Vec3& p = mesh_.position(static_cast<int32_t>(v));
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  }
  values_origin_ = 0.5 * (lo + hi);
  assign_large(values_, nv * value_stride_, 0.0);
  holds_values_.assign(nv, 0);
  const float* cv = o_.corner_values.data();
  const std::vector<uint8_t>& seam = curves_.constraints().face_seam;
  const long nvl = static_cast<long>(nv);
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic, 4096) num_threads(thread_count(o_, nv, kParallelMinSetup))
#endif
  for (long vl = 0; vl < nvl; ++vl) {
    const int32_t v = static_cast<int32_t>(vl);
    const float* first = nullptr;
    bool holds = true;
    for (int32_t f : mesh_.faces(v)) {
      const int32_t* t = mesh_.corners(f);
      const int k = t[0] == v ? 0 : t[1] == v ? 1 : 2;
      if (!seam.empty() &&
          (seam[f] & (mesh_.edge_bit(f, v, t[(k + 1) % 3]) | mesh_.edge_bit(f, t[(k + 2) % 3], v)))) {
        holds = false;
        break;
      }
      const float* c = cv + (3 * static_cast<size_t>(f) + k) * m;
      if (!first) {
        first = c;
      } else if (!std::equal(c, c + m, first)) {
        holds = false;
        break;
      }
    }
    if (!holds || !first) continue;
    holds_values_[v] = 1;
    double* q = &values_[static_cast<size_t>(v) * value_stride_];
    for (int32_t f : mesh_.faces(v)) {
      if (!(area2[f] > 0)) continue;
      const double area = 0.5 * area2[f];
      const int32_t* t = mesh_.corners(f);
      const Vec3 p0 = mesh_.position(t[0]) - values_origin_;
      const Vec3 e1 = mesh_.position(t[1]) - mesh_.position(t[0]);
      const Vec3 e2 = mesh_.position(t[2]) - mesh_.position(t[0]);
      const double g11 = dot(e1, e1), g12 = dot(e1, e2), g22 = dot(e2, e2);
      const double det = g11 * g22 - g12 * g12;
      if (!(det > 1e-12 * g11 * g22)) continue;  // a sliver: its gradients are noise
      q[10] += area;
      const float* c = cv + 3 * static_cast<size_t>(f) * m;
      const double inv = 1.0 / det;
      for (size_t j = 0; j < m; ++j) {
        const double s0 = c[j], d1 = c[m + j] - s0, d2 = c[2 * m + j] - s0;
        // The gradient in the plane: g.e1 = d1, g.e2 = d2.
        const double x = (g22 * d1 - g12 * d2) * inv, y = (g11 * d2 - g12 * d1) * inv;
        const Vec3 g = x * e1 + y * e2;
        const double d = s0 - dot(g, p0);
        q[0] += area * g[0] * g[0], q[1] += area * g[0] * g[1], q[2] += area * g[0] * g[2];
        q[3] += area * g[1] * g[1], q[4] += area * g[1] * g[2], q[5] += area * g[2] * g[2];
        q[6] += area * d * g[0], q[7] += area * d * g[1], q[8] += area * d * g[2];
        q[9] += area * d * d;
        double* gd = q + 11 + 4 * j;
        gd[0] += area * g[0], gd[1] += area * g[1], gd[2] += area * g[2], gd[3] += area * d;
      }
    }
  }
}

// The sum of a's and b's value quadrics with each value at its best for the point (s_j = (G_j.x + D_j) / area),
// which leaves a quadric in x alone: A - sum G G' / area, b - sum G D / area, c - sum D^2 / area.
bool CollapseCosts::value_quadric(int32_t a, int32_t b, Quadric& out) const {
  const bool ha = holds_values_[a] != 0, hb = holds_values_[b] != 0;
  if (!ha && !hb) return false;
  const double* q = &values_[static_cast<size_t>(ha ? a : b) * value_stride_];
  double sum[kMaxValueStride];
  if (ha && hb) {  // one loop the compiler vectorises
    const double* r = &values_[static_cast<size_t>(b) * value_stride_];
    for (size_t i = 0; i < value_stride_; ++i) sum[i] = q[i] + r[i];
    q = sum;
  }
  const double area = q[10];
  if (!(area > 0)) return false;
  const double inv = 1.0 / area;
  double a00 = q[0], a01 = q[1], a02 = q[2], a11 = q[3], a12 = q[4], a22 = q[5];
  double b0 = q[6], b1 = q[7], b2 = q[8], c = q[9];
  for (const double* g = q + 11; g < q + value_stride_; g += 4) {
    const double h0 = g[0] * inv, h1 = g[1] * inv, h2 = g[2] * inv, d = g[3];
    a00 -= g[0] * h0, a01 -= g[0] * h1, a02 -= g[0] * h2;
    a11 -= g[1] * h1, a12 -= g[1] * h2, a22 -= g[2] * h2;
    b0 -= d * h0, b1 -= d * h1, b2 -= d * h2;
    c -= d * d * inv;
  }
  out.a00 = a00, out.a01 = a01, out.a02 = a02, out.a11 = a11, out.a12 = a12, out.a22 = a22;
  out.b0 = b0, out.b1 = b1, out.b2 = b2, out.c = c;
  out.weight = area;
  return true;
}

// Largest angle between two face normals around each vertex, over pi (CostKind::kCurvatureWeighted).
void CollapseCosts::build_curvature() {
  curvature_.assign(mesh_.vertex_count(), 0.0f);
  std::vector<Vec3> normals;
  for (size_t v = 0; v < mesh_.vertex_count(); ++v) {
    normals.clear();
    for (int32_t f : mesh_.faces(static_cast<int32_t>(v))) {
      const Vec3 n = mesh_.face_cross(f);
      const double l = n.norm();
      if (l > 0) normals.push_back(n / l);
    }
    double lowest = 1;
    for (size_t i = 0; i < normals.size(); ++i) {
      for (size_t j = i + 1; j < normals.size(); ++j) lowest = std::min(lowest, dot(normals[i], normals[j]));
    }
    curvature_[v] = static_cast<float>(std::acos(std::clamp(lowest, -1.0, 1.0)) / kPi);
  }
}

// Out of line: placements() runs for every candidate, this only for moves along a curve, and inlined here it
// made the common path slower (bench/README.md, Textured assets).
double CollapseCosts::weighted_curve_deviation(int32_t moving, int32_t target, EdgeKind ek) const {
  return weighed(curves_.curve_deviation(moving, target, ek), moving, target);
}

double CollapseCosts::weighted_free_deviation(int32_t a, int32_t b, const Vec3& p, EdgeKind ek) const {
  return weighed(curves_.free_deviation(a, b, p, ek), a, b);
}

double CollapseCosts::weighed(double raw, int32_t moving, int32_t target) const {
  // A label boundary's deviation within the tolerance counts as it is; beyond, with its weight.
  const double weight = curves_.is_feature_edge(moving, target) ? o_.crease_weight
                        : curves_.is_seam_edge(moving, target)  ? o_.seam_weight
                        : raw <= curve_tolerance_               ? std::min(1.0, o_.curve_weight)
                                                                : o_.curve_weight;
  return weight * raw;
}

int CollapseCosts::placements(int32_t a, int32_t b, CollapseOption* out, EdgeKind* kind_out, bool all) const {
  // Two instances, so that a mesh without corner values runs the code it ran before they existed.
  return values_.empty() ? place<false>(a, b, out, kind_out, all) : place<true>(a, b, out, kind_out, all);
}

template <bool kValues>
int CollapseCosts::place(int32_t a, int32_t b, CollapseOption* out, EdgeKind* kind_out, bool all) const {
  const VertexKind ka = curves_.kind(a), kb = curves_.kind(b);
  const EdgeKind ek = curves_.quick_edge_kind(a, b);
  if (kind_out) *kind_out = ek;
  const Vec3 &pa = mesh_.position(a), &pb = mesh_.position(b);
  const Quadric q = quadric_[a] + quadric_[b];
  const double inv_w = q.weight > 0 ? 1.0 / q.weight : 1.0;
  const double curve_factor = o_.cost == CostKind::kCurvatureWeighted
                                  ? 1.0 + o_.curvature_weight * 0.5 * (curvature_[a] + curvature_[b])
                                  : 1.0;
  // Where the error is zero (flat parts) every collapse would tie; a small term in the squared edge length
  // makes short edges go first there, which keeps triangles well shaped and valences low.
  const double bias = kLengthBias * (pa - pb).sqrnorm();
  // Collapses are ranked by the summed error (mean times the area the two quadrics hold), as Garland and
  // Heckbert rank them: ranked by the mean, a vertex that has gathered a large area would spread a deviation
  // over it and move cheaply however far that put a small part of it. The mean stays the reported error.
  const double scale = q.weight > 0 ? q.weight : 1.0;
  // With corner values, their error joins the distance in the cost (not in the error, which stays a
  // distance), and the minimiser is the combined quadric's.
  Quadric vq;
  const bool values = kValues && value_quadric(a, b, vq);
  int n = 0;
  auto add = [&](Move m, const Vec3& p) {
    const double e = q.error(p) * inv_w;
    const double ev = kValues && values ? vq.error(p - values_origin_) * inv_w : 0.0;
    out[n++] = CollapseOption{((e + ev) * curve_factor + bias) * scale, e, ev, m, p};
  };
  // Along a curve the surface error alone is a mean over the faces around the vertex; the curve's own
  // deviation (how far the input curve ends from the new chord) is what keeps borders and boundaries true.
  // The curve's own deviation, where larger, is the error of the option added last.
  auto raise_to = [&](double dev) {
    CollapseOption& opt = out[n - 1];
    if (dev * dev > opt.error) {
      opt.error = dev * dev;
      opt.cost = ((opt.error + opt.attribute_error) * curve_factor + bias) * scale;
    }
  };
  auto add_curve_move = [&](Move m, int32_t moving, int32_t target) {
    add(m, mesh_.position(target));
    if (ek == EdgeKind::kInner || o_.curve_weight <= 0) return;
    raise_to(weighted_curve_deviation(moving, target, ek));
  };
  const bool free = o_.placement == Placement::kOptimal && can_merge_freely(ka, kb, ek);
  Vec3 p;
  const Vec3 mid = 0.5 * (pa + pb);
  bool solved = false;
  if (free) {
    if (kValues && values) {
      // vq is a quadric in y = x - o; in x its matrix is the same and its linear part b - A o.
      const Vec3& o = values_origin_;
      Quadric placing = q;
      placing.a00 += vq.a00, placing.a01 += vq.a01, placing.a02 += vq.a02;
      placing.a11 += vq.a11, placing.a12 += vq.a12, placing.a22 += vq.a22;
      placing.b0 += vq.b0 - (vq.a00 * o[0] + vq.a01 * o[1] + vq.a02 * o[2]);
      placing.b1 += vq.b1 - (vq.a01 * o[0] + vq.a11 * o[1] + vq.a12 * o[2]);
      placing.b2 += vq.b2 - (vq.a02 * o[0] + vq.a12 * o[1] + vq.a22 * o[2]);
      solved = placing.minimiser(p);
    } else {
      solved = q.minimiser(p);
    }
  }
  // The minimiser of an ill-conditioned system can land far away; keep it only near the edge.
  const bool minimiser = solved && (p - mid).sqrnorm() <= 4 * (pa - pb).sqrnorm();
  if (minimiser && !all) {
    add(Move::kFree, p);
    return n;
  }
  if (can_move(ka, kb, ek)) add_curve_move(Move::kAToB, a, b);
  if (can_move(kb, ka, ek)) add_curve_move(Move::kBToA, b, a);
  // The two ends of a crease edge may both go to the quadric's minimiser (the two sides' planes hold it to the
  // crease), so that a curved crease's chords straddle it as an unconstrained run's do instead of all lying
  // inside; the crease's deviation, from every input vertex it replaces, joins the error.
  if (!kValues && o_.placement == Placement::kOptimal && o_.curve_weight > 0 &&
      curves_.can_merge_along(a, b, ek)) {
    Vec3 c;
    if (q.minimiser(c) && (c - mid).sqrnorm() <= (pa - pb).sqrnorm()) {
      const double dev = weighted_free_deviation(a, b, c, ek);
      if (std::isfinite(dev)) {
        add(Move::kFree, c);
        raise_to(dev);
      }
    }
  }
  if (free) {
    if (minimiser) add(Move::kFree, p);
    add(Move::kFree, mid);
  }
  for (int i = 1; i < n; ++i) {  // at most three: an insertion sort, cheapest first, ties by move
    for (int j = i; j > 0 && (out[j].cost < out[j - 1].cost ||
                              (out[j].cost == out[j - 1].cost && out[j].move < out[j - 1].move));
         --j) {
      std::swap(out[j], out[j - 1]);
    }
  }
  return n;
}

// ---- candidates ----

CandidateList::CandidateList(const CollapseMesh& mesh, const BoundaryCurves& curves,
                             const CollapseCosts& costs, const DecimateOptions& options)
    : mesh_(mesh), curves_(curves), costs_(costs), o_(options) {
  pass_lock_.assign(mesh.vertex_count(), 0);
}

// Which constraint forbade every placement of an edge.
void CandidateList::count_constraint_refusal(int32_t a, int32_t b, EdgeKind ek, Refusals& refused) const {
  const VertexKind ka = curves_.kind(a), kb = curves_.kind(b);
  auto on_border = [](VertexKind k) { return k == VertexKind::kBorder; };
  if (ek == EdgeKind::kBoundary && curves_.constraints().lock_vertex_labels) {
    ++refused.locked;
  } else if (o_.policy == BoundaryPolicy::kLock) {
    // Under lock every locked vertex not on a mesh border is a region-boundary vertex.
    ++refused.locked;
  } else if (o_.policy == BoundaryPolicy::kPreserve &&
             (ka == VertexKind::kBoundary || ka == VertexKind::kCorner || kb == VertexKind::kBoundary ||
              kb == VertexKind::kCorner)) {
    ++refused.boundary;
  } else if (on_border(ka) || on_border(kb) || ka == VertexKind::kLocked || kb == VertexKind::kLocked) {
    ++refused.border;
  } else {
    ++refused.boundary;
  }
}

/// Costs edge (v, n) and adds it to the lane if the constraints let it collapse within the error bound.
void CandidateList::add_candidate(int32_t v, int32_t n, double max_error_sq, Lane& lane) const {
  CollapseOption opt[4];
  EdgeKind ek;
  const int32_t a = std::min(v, n), b = std::max(v, n);
  if (costs_.placements(a, b, opt, &ek) == 0) {
    count_constraint_refusal(a, b, ek, lane.refused);
  } else if (opt[0].error > max_error_sq) {
    lane.error_stopped = true;
  } else {
    lane.out->push_back(Candidate{opt[0].cost, a, b});
  }
}

/// What costing v's edges reads of its neighbours.
void CandidateList::prefetch_neighbours(int32_t v, const uint32_t* mark) const {
  for (int32_t f : mesh_.faces(v)) {
    const int32_t* t = mesh_.corners(f);
    for (int k = 0; k < 3; ++k) {
      const int32_t n = t[k];
      prefetch(&mark[n]);
      prefetch(&pass_lock_[n]);
      costs_.prefetch_quadric(n);
      prefetch(&mesh_.position(n));
    }
  }
}

/// Costs the edges (v, n) of the `count` vertices v of `list` (all vertices if null) for which keep(v, n),
/// and appends them to cand_. Costing is read-only, so threads take chunks of the vertices as they come free
/// (a thread slowed by other work on its core takes fewer), each into its own buffer. The buffers' order
/// varies from run to run, and does not matter: a pass takes its window by cost, ties by the endpoints, so
/// the same candidates give the same collapses in any order and with any number of threads.
template <class Keep>
void CandidateList::cost_edges(size_t count, const int32_t* list, Keep keep, double max_error_sq,
                               Refusals& refused, bool& error_stopped) {
  const int lanes = thread_count(o_, count);
  if (lanes_.size() < static_cast<size_t>(lanes)) lanes_.resize(static_cast<size_t>(lanes));
  for (int t = 0; t < lanes; ++t) {
    Lane& lane = lanes_[static_cast<size_t>(t)];
    if (lane.mark.size() != mesh_.vertex_count()) {
      lane.mark.assign(mesh_.vertex_count(), 0);
      lane.epoch = 0;
    }
    lane.out = lanes == 1 ? &cand_ : &lane.buffer;
    lane.buffer.clear();
    lane.refused = Refusals{};
    lane.error_stopped = false;
  }
  auto work = [&](Lane& lane, size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) {
      if (list) {  // the touched vertices are sparse: fetch ahead as the collapse loop does
        if (i + kPrefetchVertex < end) prefetch_vertex(list[i + kPrefetchVertex]);
        if (i + kPrefetchList < end) mesh_.prefetch_list(list[i + kPrefetchList]);
        if (i + kPrefetchFaces < end) {
          for (int32_t f : mesh_.faces(list[i + kPrefetchFaces])) mesh_.prefetch_corners(f);
        }
        if (i + 1 < end) prefetch_neighbours(list[i + 1], lane.mark.data());
      }
      const int32_t v = list ? list[i] : static_cast<int32_t>(i);
      if (!mesh_.vertex_alive(v)) continue;
      if (++lane.epoch == 0) {  // wrapped: clear the marks once every 4 billion uses
        std::fill(lane.mark.begin(), lane.mark.end(), 0u);
        lane.epoch = 1;
      }
      lane.mark[v] = lane.epoch;
      for (int32_t f : mesh_.faces(v)) {  // each neighbour once, in the order of v's face list
        const int32_t* t = mesh_.corners(f);
        for (int k = 0; k < 3; ++k) {
          const int32_t n = t[k];
          if (lane.mark[n] == lane.epoch) continue;
          lane.mark[n] = lane.epoch;
          if (keep(v, n)) add_candidate(v, n, max_error_sq, lane);
        }
      }
    }
  };
  if (lanes == 1) {
    work(lanes_[0], 0, count);
  } else {
#ifdef _OPENMP
    const long chunks = static_cast<long>((count + kCostChunk - 1) / kCostChunk);
#pragma omp parallel num_threads(lanes)
    {
      Lane& lane = lanes_[static_cast<size_t>(omp_get_thread_num())];
#pragma omp for schedule(dynamic, 1)
      for (long c = 0; c < chunks; ++c) {
        const size_t begin = static_cast<size_t>(c) * kCostChunk;
        work(lane, begin, std::min(count, begin + kCostChunk));
      }
    }
#endif
  }
  for (int t = 0; t < lanes; ++t) {
    Lane& lane = lanes_[static_cast<size_t>(t)];
    if (lane.out != &cand_) cand_.insert(cand_.end(), lane.buffer.begin(), lane.buffer.end());
    refused += lane.refused;
    error_stopped = error_stopped || lane.error_stopped;
  }
}

void CandidateList::collect(double max_error_sq, Refusals& refused, bool& error_stopped) {
  // At most one candidate per edge: 3/2 per face on a closed mesh, the rest on borders.
  const size_t edges = 3 * mesh_.face_count() / 2 + mesh_.vertex_count();
  reserve_large(cand_, edges);
  cost_edges(
      mesh_.vertex_count(), nullptr, [](int32_t v, int32_t n) { return n > v; }, max_error_sq, refused,
      error_stopped);
}

// An edge between two vertices the pass did not touch is the same edge with the same cost (its quadrics,
// positions and curve are unchanged), so only the edges of touched_ are costed again.
void CandidateList::update(uint32_t pass, double max_error_sq, Refusals& refused, bool& error_stopped) {
  size_t w = 0;
  for (const Candidate& c : cand_) {
    if (ready(c, pass)) cand_[w++] = c;
  }
  cand_.resize(w);
  // Touched in cost order, the vertices lie all over the mesh, and costing them in that order is a cache miss
  // per neighbour; in index order neighbours share cache lines. (The candidates' order does not matter: the
  // window is chosen by cost, ties by the endpoints.)
  std::sort(touched_.begin(), touched_.end());
  // An edge between two touched vertices is added from its smaller end.
  cost_edges(
      touched_.size(), touched_.data(), [&](int32_t t, int32_t n) { return pass_lock_[n] != pass || n > t; },
      max_error_sq, refused, error_stopped);
  touched_.clear();
}

void CandidateList::sort_window(size_t window) {
  if (window < cand_.size()) {
    std::nth_element(cand_.begin(), cand_.begin() + static_cast<long>(window), cand_.end(), cheaper);
  }
  std::sort(cand_.begin(), cand_.begin() + static_cast<long>(window), cheaper);
}

}  // namespace basin::detail
