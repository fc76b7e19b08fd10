// Quadric edge-collapse decimation on compact arrays. Pipeline order: options, conversion in, quadrics, the
// candidate passes, legality checks, the collapse itself, the loop, conversion out; the entry point is at the
// bottom.
#include "basin/decimate.hpp"
#include "basin/decimate_options.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <unordered_map>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "basin/error.hpp"
#include "basin/quadric.hpp"
#include "basin/topology.hpp"

namespace basin {

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kPi = 3.14159265358979323846;
constexpr double kLengthBias = 1e-6;
/// Below this many vertices to cost, one thread does it (starting threads would cost more than it saves).
constexpr size_t kParallelMinVertices = 4096;
/// How many candidates ahead the collapse loop fetches a candidate's vertices, their face lists and the faces.
constexpr size_t kPrefetchVertex = 12, kPrefetchList = 6, kPrefetchFaces = 3;
/// Spare slots in each vertex's face list.
constexpr uint32_t kListSlack = 2;
/// Vertices a thread takes at a time when costing edges in parallel.
constexpr size_t kCostChunk = 1024;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// How many threads a loop over `count` items should use.
int thread_count(const DecimateOptions& o, size_t count) {
  if (count < kParallelMinVertices) return 1;
#ifdef _OPENMP
  return o.threads > 0 ? o.threads : std::max(1, omp_get_max_threads());
#else
  (void)o;
  return 1;
#endif
}

/// How a candidate collapse places the survivor. The pair (a, b) of a candidate always has a < b.
enum class Move : uint8_t {
  kAToB,  ///< a is removed, b stays where it is
  kBToA,  ///< b is removed, a stays
  kFree,  ///< b is removed, a moves to a new point (both endpoints interior)
};

struct Option {
  double cost;
  double error;  ///< squared RMS distance (quadric error over weight), without the curvature weighting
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

enum class Verdict { kOk, kTopology, kCurve, kFlip, kDegenerate, kQuality };

inline Vec3 cross(const Vec3& u, const Vec3& v) {
  return Vec3(u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]);
}
inline double dot(const Vec3& u, const Vec3& v) { return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]; }
inline Vec3 sub(const Vec3& u, const Vec3& v) { return Vec3(u[0] - v[0], u[1] - v[1], u[2] - v[2]); }

/// The stateful worker: the mesh as arrays, its constraints, and the loop over them.
class Decimator {
 public:
  Decimator(const Mesh& mesh, const DecimateOptions& options, Constraints constraints)
      : o_(options), c_(std::move(constraints)) {
    load(mesh);
    cos_max_angle_ = std::cos(o_.max_normal_angle_deg * kPi / 180.0);
    cos_max_angle_sq_ = cos_max_angle_ * cos_max_angle_;
    build_quadrics();
    if (o_.cost == CostKind::kCurvatureWeighted) build_curvature();
  }

  void run(size_t target, double max_error, DecimateReport& r);
  /// The curve tolerance in the mesh's units (DecimateOptions::curve_tolerance times the diagonal).
  void set_curve_tolerance(double t) { curve_tolerance_ = t; }
  void write(Mesh& mesh, DecimateReport& r) const;
  size_t live_faces() const { return live_faces_; }
  size_t sweeps() const { return sweeps_; }

 private:
  // ---- conversion in ----
  void load(const Mesh& mesh) {
    const size_t nv = mesh.n_vertices(), nf = mesh.n_faces();
    // The large arrays get 2 MB pages: at 1M faces 4 KB page faults on fresh memory cost a tenth of the run.
    assign_large(pos_, nv, Vec3(0, 0, 0));
    for (auto v : mesh.vertices()) pos_[v.idx()] = mesh.point(v);
    assign_large(tri_, 3 * nf);
    for (auto f : mesh.faces()) {
      int k = 0;
      for (auto v : mesh.fv_range(f)) tri_[3 * f.idx() + k++] = v.idx();
    }
    face_alive_.assign(nf, 1);
    live_faces_ = nf;
    // Vertex -> faces lists in one pool; a list that outgrows its capacity moves to the end of the pool.
    list_begin_.assign(nv, 0);
    list_size_.assign(nv, 0);
    list_cap_.assign(nv, 0);
    for (int32_t v : tri_) ++list_size_[v];
    uint32_t at = 0;
    // Two spare slots a list: a vertex that takes in a neighbour's faces usually loses two on the edge, so most
    // lists then never move (with none spare, 40% of the collapses of a 1M-face sphere moved a list). Room for
    // the moves is reserved up front, so the pool never reallocates on the way.
    for (size_t v = 0; v < nv; ++v) {
      list_begin_[v] = at;
      list_cap_[v] = list_size_[v] + kListSlack;
      at += list_cap_[v];
      list_size_[v] = 0;
    }
    reserve_large(pool_, 2 * static_cast<size_t>(at));
    pool_.assign(at, -1);
    for (size_t f = 0; f < nf; ++f) {
      for (int k = 0; k < 3; ++k) {
        const int32_t v = tri_[3 * f + k];
        pool_[list_begin_[v] + list_size_[v]++] = static_cast<int32_t>(f);
      }
    }
    vertex_alive_.assign(nv, 1);
    pass_lock_.assign(nv, 0);
    mark_.assign(nv, 0);
  }

  // ---- quadrics ----
  Vec3 face_cross(int32_t f) const {
    const Vec3& p0 = pos_[tri_[3 * f]];
    return cross(sub(pos_[tri_[3 * f + 1]], p0), sub(pos_[tri_[3 * f + 2]], p0));
  }

  // Per vertex, in the order of its face list (the faces' order): each face's plane, then the constraint
  // planes of the face's edges at the vertex. Vertices are independent, so they are summed in parallel, and
  // the sums do not depend on the number of threads.
  void build_quadrics() {
    const size_t nf = tri_.size() / 3, nv = pos_.size();
    assign_large(quadric_, nv);
    assign_large(input_normal_, nf, Vec3(0, 0, 0));
    assign_large(vertex_normal_, nv, Vec3(0, 0, 0));
    std::vector<double> area2;  // twice each face's area
    assign_large(area2, nf);
    const bool curves_move = o_.curve_weight > 0 && (!o_.keep_borders || o_.policy == BoundaryPolicy::kPreserve);
    const long nfl = static_cast<long>(nf), nvl = static_cast<long>(nv);
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic, 4096) num_threads(thread_count(o_, nf))
#endif
    for (long f = 0; f < nfl; ++f) {
      const Vec3 n2 = face_cross(static_cast<int32_t>(f));
      const double len = n2.norm();
      area2[f] = len;
      if (len > 0) input_normal_[f] = n2 / len;
    }
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic, 4096) num_threads(thread_count(o_, nv))
#endif
    for (long vl = 0; vl < nvl; ++vl) {
      const int32_t v = static_cast<int32_t>(vl);
      Quadric& q = quadric_[v];
      for (int32_t f : faces(v)) {
        const double len = area2[f];
        if (!(len > 0)) continue;
        const Vec3& n = input_normal_[f];
        vertex_normal_[v] += len * n;  // area-weighted
        q += Quadric::plane(n, pos_[tri_[3 * f]], 0.5 * len);
        if (!curves_move) continue;
        // Constraint planes along the curves that may move (GH 1997, 6.2): through the edge, perpendicular to
        // the face, so that sliding the curve sideways costs as much as lifting a face of the edge's size.
        for (int k = 0; k < 3; ++k) {
          const int32_t u = tri_[3 * f + k], w = tri_[3 * f + (k + 1) % 3];
          if (u != v && w != v) continue;
          const EdgeKind ek = edge_kind(u, w);
          const bool curve = (ek == EdgeKind::kBorder && !o_.keep_borders) ||
                             (ek == EdgeKind::kBoundary && o_.policy == BoundaryPolicy::kPreserve);
          if (!curve) continue;
          const Vec3 e = pos_[w] - pos_[u];
          const Vec3 m = cross(e, n);
          const double ml = m.norm();
          if (ml > 0) q += Quadric::plane(m / ml, pos_[u], o_.curve_weight * e.sqrnorm());
        }
      }
    }
  }

  // Largest angle between two face normals around each vertex, over pi (CostKind::kCurvatureWeighted).
  void build_curvature() {
    curvature_.assign(pos_.size(), 0.0f);
    std::vector<Vec3> normals;
    for (size_t v = 0; v < pos_.size(); ++v) {
      normals.clear();
      for (int32_t f : faces(static_cast<int32_t>(v))) {
        const Vec3 n = face_cross(f);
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

  // ---- adjacency ----
  struct Range {
    const int32_t* b;
    const int32_t* e;
    const int32_t* begin() const { return b; }
    const int32_t* end() const { return e; }
  };
  Range faces(int32_t v) const {
    const int32_t* p = pool_.data() + list_begin_[v];
    return {p, p + list_size_[v]};
  }
  bool has_vertex(int32_t f, int32_t v) const {
    return tri_[3 * f] == v || tri_[3 * f + 1] == v || tri_[3 * f + 2] == v;
  }
  int32_t third(int32_t f, int32_t u, int32_t v) const {
    for (int k = 0; k < 3; ++k) {
      const int32_t w = tri_[3 * f + k];
      if (w != u && w != v) return w;
    }
    return -1;
  }
  /// The (at most two) live faces holding edge (u, v); returns how many there are (3 means "more than two").
  int edge_faces(int32_t u, int32_t v, int32_t* out) const {
    int n = 0;
    for (int32_t f : faces(u)) {
      if (!has_vertex(f, v)) continue;
      if (n == 2) return 3;
      out[n++] = f;
    }
    return n;
  }
  EdgeKind edge_kind(int32_t u, int32_t v) const {
    if (c_.lock_vertex_labels && c_.vertex_label[u] != c_.vertex_label[v]) return EdgeKind::kBoundary;
    int32_t f[2];
    const int n = edge_faces(u, v, f);
    if (n == 1) return EdgeKind::kBorder;
    if (n == 2 && c_.face_boundaries && c_.face_label[f[0]] != c_.face_label[f[1]]) return EdgeKind::kBoundary;
    if (n == 2 && !c_.face_feature.empty() && (c_.face_feature[f[0]] & edge_bit(f[0], u, v))) {
      return EdgeKind::kBoundary;
    }
    return EdgeKind::kInner;
  }
  /// edge_kind without looking for the faces where it can: a border, boundary or feature edge has curve, corner
  /// or locked vertices at both ends (classify() makes it so, and collapses keep it: an interior vertex's edges
  /// lie between faces of one label and carry no feature bit), so an edge with an interior end is inner unless
  /// vertex labels lock it.
  EdgeKind quick_edge_kind(int32_t u, int32_t v) const {
    if (c_.vertex_kind[u] != VertexKind::kInterior && c_.vertex_kind[v] != VertexKind::kInterior) {
      return edge_kind(u, v);
    }
    return c_.lock_vertex_labels && c_.vertex_label[u] != c_.vertex_label[v] ? EdgeKind::kBoundary
                                                                              : EdgeKind::kInner;
  }
  /// Whether edge (u, v) is a feature edge (sharper than feature_angle_deg under preserve).
  bool is_feature_edge(int32_t u, int32_t v) const {
    if (c_.face_feature.empty()) return false;
    for (int32_t f : faces(u)) {
      if (has_vertex(f, v)) return (c_.face_feature[f] & edge_bit(f, u, v)) != 0;
    }
    return false;
  }
  /// The bit of edge (u, v) in face f's feature mask (0 if f does not hold the edge).
  uint8_t edge_bit(int32_t f, int32_t u, int32_t v) const {
    for (int k = 0; k < 3; ++k) {
      const int32_t p = tri_[3 * f + k], q = tri_[3 * f + (k + 1) % 3];
      if ((p == u && q == v) || (p == v && q == u)) return static_cast<uint8_t>(1u << k);
    }
    return 0;
  }
  /// Sets or clears edge (u, v)'s feature bit in the face across it from `not_f`.
  void set_feature_across(int32_t u, int32_t v, int32_t not_f, bool on) {
    for (int32_t g : faces(u)) {
      if (g == not_f || !has_vertex(g, v)) continue;
      const uint8_t bit = edge_bit(g, u, v);
      c_.face_feature[g] = static_cast<uint8_t>(on ? c_.face_feature[g] | bit : c_.face_feature[g] & ~bit);
    }
  }
  uint32_t next_epoch() {
    if (++epoch_ == 0) {  // wrapped: clear the marks once every 4 billion uses
      std::fill(mark_.begin(), mark_.end(), 0u);
      epoch_ = 1;
    }
    return epoch_;
  }

  // ---- curves ----
  /// v's other neighbour along the curve of kind `ek` through v and w (-1 if none).
  int32_t other_curve_neighbour(int32_t v, int32_t w, EdgeKind ek) const {
    for (int32_t f : faces(v)) {
      for (int k = 0; k < 3; ++k) {
        const int32_t n = tri_[3 * f + k];
        if (n != v && n != w && edge_kind(v, n) == ek) return n;
      }
    }
    return -1;
  }
  static double segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
    const Vec3 ab = b - a;
    const double l = ab.sqrnorm();
    const double t = l > 0 ? std::clamp(dot(p - a, ab) / l, 0.0, 1.0) : 0.0;
    return (p - (a + t * ab)).norm();
  }
  static uint64_t segment_key(int32_t u, int32_t v) {
    return (static_cast<uint64_t>(std::min(u, v)) << 32) | static_cast<uint32_t>(std::max(u, v));
  }
  /// The input curve vertices removed from between curve neighbours u and v (empty if none).
  const std::vector<int32_t>* removed_between(int32_t u, int32_t v) const {
    const auto it = removed_.find(segment_key(u, v));
    return it == removed_.end() ? nullptr : &it->second;
  }
  /// How far the input curve through v ends from the chord w-x that replaces v's two segments when v moves into
  /// w (x: v's other curve neighbour): exactly, the largest distance of the input vertices between x and w to
  /// the chord. Curve vertices never move, so the input curve there is the polyline through them, and a point's
  /// distance to a segment is convex along a straight piece of that polyline, largest at its vertices.
  double curve_deviation(int32_t v, int32_t w, int32_t x) const {
    if (x < 0) return 0;
    double dev = segment_distance(pos_[v], pos_[w], pos_[x]);
    for (const int32_t u : {x, w}) {
      if (const auto* r = removed_between(v, u)) {
        for (int32_t p : *r) dev = std::max(dev, segment_distance(pos_[p], pos_[w], pos_[x]));
      }
    }
    return dev;
  }
  double curve_deviation(int32_t v, int32_t w, EdgeKind ek) const {
    return curve_deviation(v, w, other_curve_neighbour(v, w, ek));
  }
  /// v moved into w along the curve x - v - w: the new segment x-w stands for all the input vertices between.
  void record_curve_collapse(int32_t v, int32_t w, int32_t x) {
    if (x < 0) return;
    std::vector<int32_t> between;
    for (const int32_t u : {x, w}) {
      const auto it = removed_.find(segment_key(v, u));
      if (it == removed_.end()) continue;
      between.insert(between.end(), it->second.begin(), it->second.end());
      removed_.erase(it);
    }
    between.push_back(v);
    removed_[segment_key(x, w)] = std::move(between);
  }

  // ---- candidates ----
  /// The placements the constraints allow for edge (a, b), a < b, cheapest first; returns how many. With
  /// `all` false, an edge whose quadric has a minimiser near it gets that one option only: it is the cheapest
  /// (the global minimum of a positive definite quadric, and every option of an inner edge shares the bias and
  /// curvature factor), and the fallbacks are costed only if its collapse is refused.
  int options(int32_t a, int32_t b, Option* out, EdgeKind* kind_out, bool all = false) const {
    const VertexKind ka = c_.vertex_kind[a], kb = c_.vertex_kind[b];
    const EdgeKind ek = quick_edge_kind(a, b);
    if (kind_out) *kind_out = ek;
    const Quadric q = quadric_[a] + quadric_[b];
    const double inv_w = q.weight > 0 ? 1.0 / q.weight : 1.0;
    const double curve_factor =
        o_.cost == CostKind::kCurvatureWeighted
            ? 1.0 + o_.curvature_weight * 0.5 * (curvature_[a] + curvature_[b])
            : 1.0;
    // Where the error is zero (flat parts) every collapse would tie; a small term in the squared edge length
    // makes short edges go first there, which keeps triangles well shaped and valences low.
    const double bias = kLengthBias * (pos_[a] - pos_[b]).sqrnorm();
    // Collapses are ranked by the summed error (mean times the area the two quadrics hold), as Garland and
    // Heckbert rank them: ranked by the mean, a vertex that has gathered a large area would spread a deviation
    // over it and move cheaply however far that put a small part of it. The mean stays the reported error.
    const double scale = q.weight > 0 ? q.weight : 1.0;
    int n = 0;
    auto add = [&](Move m, const Vec3& p) {
      const double e = q.error(p) * inv_w;
      out[n++] = Option{(e * curve_factor + bias) * scale, e, m, p};
    };
    // Along a curve the surface error alone is a mean over the faces around the vertex; the curve's own
    // deviation (how far the input curve ends from the new chord) is what keeps borders and boundaries true.
    auto add_curve_move = [&](Move m, int32_t moving, int32_t target) {
      add(m, pos_[target]);
      if (ek == EdgeKind::kInner || o_.curve_weight <= 0) return;
      const double raw = curve_deviation(moving, target, ek);
      // A label boundary's deviation within the tolerance counts as it is; beyond, with its weight.
      const double weight = is_feature_edge(moving, target) ? o_.crease_weight
                            : raw <= curve_tolerance_   ? std::min(1.0, o_.curve_weight)
                                                        : o_.curve_weight;
      const double dev = weight * raw;
      Option& opt = out[n - 1];
      if (dev * dev > opt.error) {
        opt.error = dev * dev;
        opt.cost = (opt.error * curve_factor + bias) * scale;
      }
    };
    const bool free = o_.placement == Placement::kOptimal && can_merge_freely(ka, kb, ek);
    Vec3 p;
    const Vec3 mid = 0.5 * (pos_[a] + pos_[b]);
    // The minimiser of an ill-conditioned system can land far away; keep it only near the edge.
    const bool minimiser = free && q.minimiser(p) && (p - mid).sqrnorm() <= 4 * (pos_[a] - pos_[b]).sqrnorm();
    if (minimiser && !all) {
      add(Move::kFree, p);
      return n;
    }
    if (can_move(ka, kb, ek)) add_curve_move(Move::kAToB, a, b);
    if (can_move(kb, ka, ek)) add_curve_move(Move::kBToA, b, a);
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

  // Which constraint forbade every placement of an edge.
  void count_constraint_refusal(int32_t a, int32_t b, EdgeKind ek, Refusals& refused) const {
    const VertexKind ka = c_.vertex_kind[a], kb = c_.vertex_kind[b];
    auto on_border = [](VertexKind k) { return k == VertexKind::kBorder; };
    if (ek == EdgeKind::kBoundary && c_.lock_vertex_labels) {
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

  /// One thread's share of costing edges: its candidates, refusals and marks.
  struct Lane {
    std::vector<Candidate> buffer;
    std::vector<Candidate>* out = nullptr;  ///< cand_ itself when one lane costs alone, else buffer
    Refusals refused;
    bool error_stopped = false;
    std::vector<uint32_t> mark;
    uint32_t epoch = 0;
  };

  /// Costs edge (v, n) and adds it to the lane if the constraints let it collapse within the error bound.
  void add_candidate(int32_t v, int32_t n, double max_error_sq, Lane& lane) const {
    Option opt[4];
    EdgeKind ek;
    const int32_t a = std::min(v, n), b = std::max(v, n);
    if (options(a, b, opt, &ek) == 0) {
      count_constraint_refusal(a, b, ek, lane.refused);
    } else if (opt[0].error > max_error_sq) {
      lane.error_stopped = true;
    } else {
      lane.out->push_back(Candidate{opt[0].cost, a, b});
    }
  }

  /// Costs the edges (v, n) of the `count` vertices v of `list` (all vertices if null) for which keep(v, n),
  /// and appends them to cand_. Costing is read-only, so threads take chunks of the vertices as they come free
  /// (a thread slowed by other work on its core takes fewer), each into its own buffer. The buffers' order
  /// varies from run to run, and does not matter: a pass takes its window by cost, ties by the endpoints, so
  /// the same candidates give the same collapses in any order and with any number of threads.
  template <class Keep>
  void cost_edges(size_t count, const int32_t* list, Keep keep, double max_error_sq, bool& error_stopped) {
    const int lanes = thread_count(o_, count);
    if (lanes_.size() < static_cast<size_t>(lanes)) lanes_.resize(static_cast<size_t>(lanes));
    for (int t = 0; t < lanes; ++t) {
      Lane& lane = lanes_[static_cast<size_t>(t)];
      if (lane.mark.size() != pos_.size()) {
        lane.mark.assign(pos_.size(), 0);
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
          if (i + kPrefetchList < end) prefetch_list(list[i + kPrefetchList]);
          if (i + kPrefetchFaces < end) prefetch_faces(list[i + kPrefetchFaces]);
          if (i + 1 < end) prefetch_neighbours(list[i + 1], lane.mark.data());
        }
        const int32_t v = list ? list[i] : static_cast<int32_t>(i);
        if (!vertex_alive_[v]) continue;
        if (++lane.epoch == 0) {  // wrapped: clear the marks once every 4 billion uses
          std::fill(lane.mark.begin(), lane.mark.end(), 0u);
          lane.epoch = 1;
        }
        lane.mark[v] = lane.epoch;
        for (int32_t f : faces(v)) {  // each neighbour once, in the order of v's face list
          for (int k = 0; k < 3; ++k) {
            const int32_t n = tri_[3 * f + k];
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
      add(*refusals_, lane.refused);
      error_stopped = error_stopped || lane.error_stopped;
    }
  }
  static void add(Refusals& r, const Refusals& o) {
    r.locked += o.locked, r.boundary += o.boundary, r.border += o.border, r.topology += o.topology;
    r.normal_flip += o.normal_flip, r.degenerate += o.degenerate, r.quality += o.quality, r.curve += o.curve;
  }

  /// Every live edge the constraints let collapse within the error bound, with its cheapest cost, into cand_.
  void collect_candidates(double max_error_sq, bool& error_stopped) {
    // At most one candidate per edge: 3/2 per face on a closed mesh, the rest on borders.
    const size_t edges = tri_.size() / 2 + pos_.size();
    reserve_large(cand_, edges);
    cost_edges(
        pos_.size(), nullptr, [](int32_t v, int32_t n) { return n > v; }, max_error_sq, error_stopped);
  }

  /// After pass `pass`: an edge between two vertices the pass did not touch is the same edge with the same cost
  /// (its quadrics, positions and curve are unchanged), so only the edges of touched_ are costed again.
  void update_candidates(uint32_t pass, double max_error_sq, bool& error_stopped) {
    size_t w = 0;
    for (const Candidate& c : cand_) {
      if (vertex_alive_[c.a] && vertex_alive_[c.b] && pass_lock_[c.a] != pass && pass_lock_[c.b] != pass) {
        cand_[w++] = c;
      }
    }
    cand_.resize(w);
    // Touched in cost order, the vertices lie all over the mesh, and costing them in that order is a cache miss
    // per neighbour; in index order neighbours share cache lines. (The candidates' order does not matter: the
    // window is chosen by cost, ties by the endpoints.)
    std::sort(touched_.begin(), touched_.end());
    // An edge between two touched vertices is added from its smaller end.
    cost_edges(
        touched_.size(), touched_.data(),
        [&](int32_t t, int32_t n) { return pass_lock_[n] != pass || n > t; }, max_error_sq, error_stopped);
    touched_.clear();
  }

  // ---- prefetching (hints only: any index they read is in range, and what they fetch may change before use)
  template <class T>
  static void prefetch(const T* p) {
#if defined(__GNUC__) || defined(__clang__)
    __builtin_prefetch(p);
#else
    (void)p;
#endif
  }
  void prefetch_vertex(int32_t v) const {
    prefetch(&list_begin_[v]);
    prefetch(&list_size_[v]);
    prefetch(&quadric_[v]);
    prefetch(reinterpret_cast<const char*>(&quadric_[v]) + 64);
    prefetch(&pos_[v]);
    prefetch(&pass_lock_[v]);
  }
  void prefetch_list(int32_t v) const { prefetch(pool_.data() + list_begin_[v]); }
  void prefetch_faces(int32_t v) const {
    for (int32_t f : faces(v)) prefetch(&tri_[3 * f]);
  }
  /// What costing v's edges reads of its neighbours.
  void prefetch_neighbours(int32_t v, const uint32_t* mark) const {
    for (int32_t f : faces(v)) {
      for (int k = 0; k < 3; ++k) {
        const int32_t n = tri_[3 * f + k];
        prefetch(&mark[n]);
        prefetch(&pass_lock_[n]);
        prefetch(&quadric_[n]);
        prefetch(&pos_[n]);
      }
    }
  }
  void prefetch_vertices(const Candidate& c) const {
    prefetch_vertex(c.a);
    prefetch_vertex(c.b);
  }
  void prefetch_lists(const Candidate& c) const {
    prefetch_list(c.a);
    prefetch_list(c.b);
  }
  /// The faces of a candidate's ends, and the input normals the face check compares them with.
  void prefetch_faces(const Candidate& c) const {
    for (const int32_t v : {c.a, c.b}) {
      for (int32_t f : faces(v)) {
        prefetch(&tri_[3 * f]);
        prefetch(&input_normal_[f]);
      }
    }
  }

  void touch(int32_t v, uint32_t pass) {
    if (pass_lock_[v] == pass) return;
    pass_lock_[v] = pass;
    touched_.push_back(v);
  }

  // ---- legality ----
  /// Whether the face f, with vertex `moved` put at p, stays a proper triangle: no normal turning more than
  /// the limit, no zero area, no quality loss below the floor.
  Verdict check_face(int32_t f, int32_t moved, const Vec3& p, int32_t moved2, const Vec3& p2,
                     int32_t survivor) const {
    Vec3 o[3], q[3];
    int32_t id[3];
    for (int k = 0; k < 3; ++k) {
      const int32_t v = tri_[3 * f + k];
      o[k] = pos_[v];
      q[k] = v == moved ? p : v == moved2 ? p2 : o[k];
      id[k] = v == moved || v == moved2 ? survivor : v;
    }
    // Squared lengths throughout: no square root on the common path (this runs for every face around every
    // collapse).
    const Vec3 e1 = sub(q[1], q[0]), e2 = sub(q[2], q[0]), e3 = sub(q[2], q[1]);
    const Vec3 n_new = cross(e1, e2);
    const double nn = dot(n_new, n_new);
    const double sq_new = dot(e1, e1) + dot(e2, e2) + dot(e3, e3);
    // Quality 2 sqrt(3) |n| / sum of squared edges (1 for an equilateral triangle) below 1e-10: degenerate.
    if (!(sq_new > 0) || 12 * nn < 1e-20 * sq_new * sq_new) return Verdict::kDegenerate;
    const Vec3 n_old = cross(sub(o[1], o[0]), sub(o[2], o[0]));
    const double oo = dot(n_old, n_old);
    if (oo > 0) {
      // The angle between the normals exceeds the limit: dot < cos |n_old| |n_new|, squared by the sign of cos.
      const double d = dot(n_old, n_new), rhs = cos_max_angle_sq_ * oo * nn;
      if (cos_max_angle_ >= 0 ? (d < 0 || d * d < rhs) : (d < 0 && d * d > rhs)) return Verdict::kFlip;
    }
    // Turns of up to the limit could add up to a fold over many collapses: never more than 90 degrees from the
    // face's input orientation either.
    if (dot(input_normal_[f], n_new) < 0) return Verdict::kFlip;
    // Nor may it face away from the input surface at all three of its corners (a fold across a crease that
    // each single collapse made only a little worse).
    if (dot(vertex_normal_[id[0]], n_new) < 0 && dot(vertex_normal_[id[1]], n_new) < 0 &&
        dot(vertex_normal_[id[2]], n_new) < 0) {
      return Verdict::kFlip;
    }
    if (o_.min_quality > 0) {
      const double quality_new = 2 * std::sqrt(3.0) * std::sqrt(nn) / sq_new;
      if (quality_new < o_.min_quality) {
        // A face already below the floor may get better, never worse.
        const double sq_old =
            sub(o[1], o[0]).sqrnorm() + sub(o[2], o[1]).sqrnorm() + sub(o[0], o[2]).sqrnorm();
        const double quality_old = sq_old > 0 ? 2 * std::sqrt(3.0) * std::sqrt(oo) / sq_old : 0;
        if (quality_new < quality_old) return Verdict::kQuality;
      }
    }
    return Verdict::kOk;
  }

  /// Every check of collapsing edge (a, b) with option `opt`.
  Verdict check(int32_t a, int32_t b, const Option& opt) {
    // Link condition (Dey et al.; OpenMesh's is_collapse_ok): the vertices adjacent to both ends are exactly the
    // apexes of the faces on the edge, so the collapse keeps the surface a 2-manifold.
    // One walk over a's faces marks its neighbours and finds the faces on the edge; one over b's looks for a
    // common neighbour that is no apex, and for a face of b holding both apexes.
    int32_t shared[2];
    int ns = 0;
    const uint32_t epoch = next_epoch();
    for (int32_t f : faces(a)) {
      const int32_t* t = &tri_[3 * f];
      mark_[t[0]] = mark_[t[1]] = mark_[t[2]] = epoch;
      if (t[0] == b || t[1] == b || t[2] == b) {
        if (ns == 2) return Verdict::kTopology;
        shared[ns++] = f;
      }
    }
    if (ns == 0) return Verdict::kTopology;
    const int32_t apex[2] = {third(shared[0], a, b), ns == 2 ? third(shared[1], a, b) : -1};
    if (ns == 2 && apex[0] == apex[1]) return Verdict::kTopology;
    bool b_holds_apexes = false;
    for (int32_t f : faces(b)) {
      const int32_t* t = &tri_[3 * f];
      bool has_a = false;
      int apexes = 0;
      for (int k = 0; k < 3; ++k) {
        const int32_t n = t[k];
        if (n == a) {
          has_a = true;
        } else if (n == apex[0] || n == apex[1]) {
          ++apexes;
        } else if (n != b && mark_[n] == epoch) {
          return Verdict::kTopology;
        }
      }
      if (!has_a && apexes == 2) b_holds_apexes = true;
    }
    if (b_holds_apexes) {
      // A tetrahedron (or a tetrahedral cap) would fold into two coincident faces.
      for (int32_t f : faces(a)) {
        if (!has_vertex(f, b) && has_vertex(f, apex[0]) && has_vertex(f, apex[1])) return Verdict::kTopology;
      }
    }
    // Each face removed takes two of its edges, (a, c) and (b, c), into one. If both are on a curve (border or
    // region boundary), the merged edge would join two curve pieces into one or drop a curve: refuse. If at most
    // one is, the merged edge keeps that one's status, so every curve keeps its course.
    for (int i = 0; i < ns; ++i) {
      if (quick_edge_kind(a, apex[i]) != EdgeKind::kInner && quick_edge_kind(b, apex[i]) != EdgeKind::kInner) {
        return Verdict::kCurve;
      }
    }
    // Geometry of every face that survives and moves.
    const int32_t moved = opt.move == Move::kBToA ? b : a;
    const int32_t other = opt.move == Move::kBToA ? a : b;
    const Vec3 p = opt.move == Move::kFree ? opt.point : pos_[other];
    const int32_t moved2 = opt.move == Move::kFree ? b : -1;
    const int32_t survivor = opt.move == Move::kFree ? a : other;
    for (int32_t f : faces(moved)) {
      if (has_vertex(f, other)) continue;
      const Verdict v = check_face(f, moved, p, moved2, p, survivor);
      if (v != Verdict::kOk) return v;
    }
    if (moved2 >= 0) {
      for (int32_t f : faces(moved2)) {
        if (has_vertex(f, moved)) continue;
        const Verdict v = check_face(f, moved, p, moved2, p, survivor);
        if (v != Verdict::kOk) return v;
      }
    }
    return Verdict::kOk;
  }

  // ---- the collapse ----
  void remove_from_list(int32_t v, int32_t f) {
    int32_t* p = pool_.data() + list_begin_[v];
    uint32_t& n = list_size_[v];
    for (uint32_t i = 0; i < n; ++i) {
      if (p[i] == f) {
        std::copy(p + i + 1, p + n, p + i);  // keeps the order: the output must not depend on swaps
        --n;
        return;
      }
    }
  }

  /// `gone` disappears into `keep`, which moves to p.
  void collapse(int32_t gone, int32_t keep, const Vec3& p) {
    pos_[keep] = p;
    quadric_[keep] += quadric_[gone];
    if (!curvature_.empty()) curvature_[keep] = std::max(curvature_[keep], curvature_[gone]);
    // Faces on the edge die (and leave their apex's list); the others of `gone` now use `keep`.
    const uint32_t gb = list_begin_[gone], gn = list_size_[gone];
    if (!c_.face_feature.empty()) {
      // A dying face (gone, keep, c) merges its edges (gone, c) and (keep, c) into one: the faces across them
      // become neighbours, and the merged edge is a feature if either was (check() allows at most one curve).
      for (uint32_t i = 0; i < gn; ++i) {
        const int32_t f = pool_[gb + i];
        if (!has_vertex(f, keep)) continue;
        const int32_t c = third(f, gone, keep);
        const bool on = (c_.face_feature[f] & (edge_bit(f, gone, c) | edge_bit(f, keep, c))) != 0;
        set_feature_across(gone, c, f, on);
        set_feature_across(keep, c, f, on);
      }
    }
    for (uint32_t i = 0; i < gn; ++i) {
      const int32_t f = pool_[gb + i];
      if (has_vertex(f, keep)) {
        face_alive_[f] = 0;
        --live_faces_;
        remove_from_list(third(f, gone, keep), f);
        remove_from_list(keep, f);
      } else {
        for (int k = 0; k < 3; ++k) {
          if (tri_[3 * f + k] == gone) tri_[3 * f + k] = keep;
        }
      }
    }
    // Append gone's surviving faces to keep's list, moving keep's list to the end of the pool if it is full.
    uint32_t need = list_size_[keep];
    for (uint32_t i = 0; i < gn; ++i) need += face_alive_[pool_[gb + i]];
    if (need > list_cap_[keep]) {
      const uint32_t at = static_cast<uint32_t>(pool_.size());
      pool_.resize(at + 2 * need);
      std::copy(pool_.begin() + list_begin_[keep], pool_.begin() + list_begin_[keep] + list_size_[keep],
                pool_.begin() + at);
      list_begin_[keep] = at;
      list_cap_[keep] = 2 * need;
    }
    uint32_t& kn = list_size_[keep];
    for (uint32_t i = 0; i < gn; ++i) {
      const int32_t f = pool_[gb + i];
      if (face_alive_[f]) pool_[list_begin_[keep] + kn++] = f;
    }
    list_size_[gone] = 0;
    vertex_alive_[gone] = 0;
  }

  void count(Verdict v) {
    switch (v) {
      case Verdict::kTopology: ++refusals_->topology; break;
      case Verdict::kCurve: ++refusals_->curve; break;
      case Verdict::kFlip: ++refusals_->normal_flip; break;
      case Verdict::kDegenerate: ++refusals_->degenerate; break;
      case Verdict::kQuality: ++refusals_->quality; break;
      case Verdict::kOk: break;
    }
  }

  const DecimateOptions& o_;
  Constraints c_;
  double cos_max_angle_ = 0.5;
  double cos_max_angle_sq_ = 0.25;
  double curve_tolerance_ = 0;
  std::vector<Vec3> pos_;
  std::vector<Vec3> input_normal_;  ///< per face, unit (zero for a zero-area input face)
  std::vector<Vec3> vertex_normal_;  ///< per vertex, the input's area-weighted normal (not normalised)
  std::vector<int32_t> tri_;
  std::vector<uint8_t> face_alive_, vertex_alive_;
  size_t live_faces_ = 0;
  std::vector<int32_t> pool_;
  std::vector<uint32_t> list_begin_, list_size_, list_cap_;
  std::vector<uint32_t> mark_;
  std::vector<uint32_t> pass_lock_;  ///< the pass in which a vertex's quadric or curve last changed
  uint32_t epoch_ = 0;
  std::vector<Quadric> quadric_;
  std::vector<float> curvature_;
  /// Per curve segment (segment_key of its ends): the input curve vertices collapsed away between its ends.
  std::unordered_map<uint64_t, std::vector<int32_t>> removed_;
  std::vector<Candidate> cand_;
  std::vector<int32_t> touched_;
  std::vector<Lane> lanes_;
  size_t sweeps_ = 0;
  Refusals* refusals_ = nullptr;
};

// Collapses run in passes (as meshoptimizer's do): the candidate edges are costed, the cheapest collapsed in cost
// order, and a vertex whose quadric or curve changed in this pass waits for the next one, so every collapse made
// is costed exactly and the order stays close to a greedy heap's without a heap's churn. The window of a pass is
// the cheapest `needed` edges (each collapse removes at most two faces), so late passes, which need few
// collapses, are nearly greedy.
void Decimator::run(size_t target, double max_error, DecimateReport& r) {
  refusals_ = &r.refused;
  const double max_error_sq = max_error * max_error;
  const size_t faces0 = live_faces_;
  const size_t planned = faces0 > target ? faces0 - target : 1;
  bool error_stopped = false;
  size_t window_scale = 1;  // grows while whole windows are refused
  uint32_t pass = 0;
  size_t next_progress = 4096;
  collect_candidates(max_error_sq, error_stopped);
  while (live_faces_ > target) {
    if (pass > 0) update_candidates(pass, max_error_sq, error_stopped);
    if (cand_.empty()) break;
    ++pass;
    ++sweeps_;
    const size_t needed = std::max<size_t>(1, (live_faces_ - target) / 2);
    // At most a sixteenth of the edges a pass: the cheap edges collapses create (flat parts) wait at most a pass
    // behind dearer ones, which keeps the order near a greedy heap's.
    const size_t window = std::min(cand_.size(), std::min(needed, cand_.size() / 16 + 1) * window_scale);
    if (window < cand_.size()) {
      std::nth_element(cand_.begin(), cand_.begin() + static_cast<long>(window), cand_.end(), cheaper);
    }
    std::sort(cand_.begin(), cand_.begin() + static_cast<long>(window), cheaper);
    size_t made = 0;
    for (size_t i = 0; i < window && live_faces_ > target; ++i) {
      // In cost order the candidates lie all over the mesh: each would wait on a chain of cache misses (the
      // vertex, its face list, the faces, their corners). Fetch those ahead, a link of the chain at a time.
      if (i + kPrefetchVertex < window) prefetch_vertices(cand_[i + kPrefetchVertex]);
      if (i + kPrefetchList < window) prefetch_lists(cand_[i + kPrefetchList]);
      if (i + kPrefetchFaces < window) prefetch_faces(cand_[i + kPrefetchFaces]);
      Candidate& cand = cand_[i];
      // A dearer fallback placement waits for its turn in cost order: tried now only if no candidate of this
      // window costs less, else the edge keeps that cost for the next pass.
      const double next_cost = i + 1 < window ? cand_[i + 1].cost : std::numeric_limits<double>::infinity();
      if (!vertex_alive_[cand.a] || !vertex_alive_[cand.b] || pass_lock_[cand.a] == pass ||
          pass_lock_[cand.b] == pass) {
        continue;
      }
      Option opt[4];
      EdgeKind ek;
      int n = options(cand.a, cand.b, opt, &ek);
      // A lone free option is the minimiser without its fallbacks (the full list always has the midpoint too).
      bool lazy = n == 1 && opt[0].move == Move::kFree;
      bool retried = false;
      Vec3 tried(0, 0, 0);
      const Option* chosen = nullptr;
      for (int k = 0; k < n && !chosen; ++k) {
        if (k > 0 && opt[k].cost > next_cost) {
          cand.cost = opt[k].cost;
          break;
        }
        if (opt[k].error > max_error_sq) {
          error_stopped = true;
          continue;  // (a refused minimiser's fallbacks cost more still)
        }
        if (retried && opt[k].move == Move::kFree && opt[k].point == tried) continue;  // refused already
        const Verdict v = check(cand.a, cand.b, opt[k]);
        if (v == Verdict::kOk) {
          chosen = &opt[k];
        } else {
          count(v);
          if (lazy) {  // the minimiser was refused: cost the fallbacks and go on in cost order
            lazy = false;
            retried = true;
            tried = opt[0].point;
            n = options(cand.a, cand.b, opt, &ek, true);
            k = -1;
          }
        }
      }
      if (!chosen) continue;
      const int32_t gone = chosen->move == Move::kBToA ? cand.b : cand.a;
      const int32_t keep = chosen->move == Move::kBToA ? cand.a : cand.b;
      // kFree keeps a (the smaller index) and moves it; the half-edge moves keep the target where it is.
      if (chosen->move == Move::kFree) {
        collapse(cand.b, cand.a, chosen->point);
        touch(cand.a, pass);
      } else {
        if (ek != EdgeKind::kInner && o_.curve_weight > 0) {
          // Along a curve: gone's other curve neighbour's segment changes too.
          const int32_t curve_next = other_curve_neighbour(gone, keep, ek);
          record_curve_collapse(gone, keep, curve_next);
          if (curve_next >= 0) touch(curve_next, pass);
        }
        collapse(gone, keep, pos_[keep]);
        touch(keep, pass);
      }
      ++made;
      ++r.collapses;
      r.max_error = std::max(r.max_error, std::sqrt(chosen->error));
      if (o_.progress && r.collapses >= next_progress) {
        next_progress += 4096;
        if (!o_.progress(std::min(1.0, static_cast<double>(faces0 - live_faces_) / static_cast<double>(planned)))) {
          throw Cancelled();
        }
      }
    }
    if (made > 0) {
      window_scale = 1;
    } else if (window == cand_.size()) {
      break;  // every candidate was tried on the current mesh: none is legal
    } else {
      window_scale *= 4;
    }
  }
  if (live_faces_ <= target) {
    r.stop = StopReason::kTargetReached;
  } else {
    r.stop = error_stopped ? StopReason::kErrorBound : StopReason::kNoLegalCollapse;
  }
  if (o_.progress && !o_.progress(1.0)) throw Cancelled();
}

void Decimator::write(Mesh& mesh, DecimateReport& r) const {
  MeshArrays out;
  std::vector<int32_t> index(pos_.size(), -1);
  for (size_t v = 0; v < pos_.size(); ++v) {
    if (!vertex_alive_[v]) continue;
    index[v] = static_cast<int32_t>(r.source_vertex.size());
    r.source_vertex.push_back(static_cast<int32_t>(v));
    for (int k = 0; k < 3; ++k) out.positions.push_back(pos_[v][k]);
  }
  const size_t nf = tri_.size() / 3;
  r.face_labels.clear();
  for (size_t f = 0; f < nf; ++f) {
    if (!face_alive_[f]) continue;
    for (int k = 0; k < 3; ++k) out.triangles.push_back(index[tri_[3 * f + k]]);
    if (!c_.face_label.empty()) r.face_labels.push_back(c_.face_label[f]);
  }
  if (!c_.vertex_label.empty()) {
    r.vertex_labels.clear();
    for (int32_t v : r.source_vertex) r.vertex_labels.push_back(c_.vertex_label[v]);
  }
  BuildReport build;
  Mesh result = from_arrays(out, &build);
  if (build.faces_added != build.faces_in) {
    // The legality checks exist so that this cannot happen; say so loudly rather than shift the labels.
    throw MeshError("decimate: internal error: " + std::to_string(build.faces_in - build.faces_added) +
                    " output faces were refused as non-manifold or degenerate");
  }
  result.update_face_normals();
  mesh = std::move(result);
}

}  // namespace

DecimateReport decimate(Mesh& mesh, const DecimateOptions& options) {
  const auto t0 = Clock::now();
  validate(options);
  if (mesh.n_faces() == 0) throw MeshError("decimate: the mesh has no faces");
  // Beyond about 1e154 squared distances overflow: costs would be infinite or NaN, and the cost order (a strict
  // weak order only over numbers) undefined. segment() refuses the same range.
  for (auto v : mesh.vertices()) {
    const Vec3& p = mesh.point(v);
    for (int k = 0; k < 3; ++k) {
      if (!(std::fabs(p[k]) <= 1e150)) {
        throw MeshError("decimate: vertex " + std::to_string(v.idx()) +
                        " has a coordinate that is not a number or beyond 1e150 in magnitude");
      }
    }
  }
  ConstraintOptions co;
  co.policy = options.policy;
  co.face_labels = options.face_labels;
  co.vertex_labels = options.vertex_labels;
  co.keep_borders = options.keep_borders;
  co.corner_angle_deg = options.corner_angle_deg;
  co.feature_angle_deg = options.feature_angle_deg;
  co.edge_rules = false;
  Constraints constraints = classify(mesh, co);

  DecimateReport r;
  r.faces_before = mesh.n_faces();
  r.vertices_before = mesh.n_vertices();
  r.diagonal = bbox_diagonal(mesh);
  for (VertexKind k : constraints.vertex_kind) ++r.vertex_kinds[static_cast<int>(k)];
  const double by_ratio = std::ceil(options.ratio * static_cast<double>(r.faces_before));
  r.target_faces = options.target_faces > 0 ? options.target_faces : static_cast<size_t>(by_ratio);
  const double max_error =
      options.max_error_absolute ? options.max_error : options.max_error * r.diagonal;

  Decimator d(mesh, options, std::move(constraints));
  d.set_curve_tolerance(options.curve_tolerance * r.diagonal);
  r.seconds_setup = seconds_since(t0);
  const auto t1 = Clock::now();
  d.run(r.target_faces, max_error, r);
  r.seconds_collapse = seconds_since(t1);
  r.sweeps = d.sweeps();
  const auto t2 = Clock::now();
  d.write(mesh, r);
  r.faces_after = mesh.n_faces();
  r.vertices_after = mesh.n_vertices();
  r.max_error_relative = r.diagonal > 0 ? r.max_error / r.diagonal : 0;
  r.seconds_output = seconds_since(t2);
  return r;
}

const char* to_string(StopReason s) {
  switch (s) {
    case StopReason::kTargetReached: return "target reached";
    case StopReason::kErrorBound: return "error bound reached";
    case StopReason::kNoLegalCollapse: return "no legal collapse left";
  }
  return "?";
}

const char* to_string(Placement p) { return p == Placement::kOptimal ? "optimal" : "endpoint"; }

Placement parse_placement(const std::string& s) {
  if (s == "optimal") return Placement::kOptimal;
  if (s == "endpoint") return Placement::kEndpoint;
  throw OptionError("unknown placement '" + s + "' (optimal, endpoint)");
}

}  // namespace basin
