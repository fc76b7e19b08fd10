#include "basin/constraints.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "basin/error.hpp"
#include "basin/internal/disjoint_sets.hpp"
#include "basin/internal/threads.hpp"

namespace basin {

namespace {

// A face's label when only vertex labels are given: the label two or three corners share, else the smallest.
int32_t face_label_from_vertices(int32_t a, int32_t b, int32_t c) {
  if (a == b || a == c) return a;
  if (b == c) return b;
  return std::min({a, b, c});
}

EdgeKind edge_kind(const Mesh& mesh, Mesh::EdgeHandle e, const Constraints& c, const std::vector<uint8_t>& sharp) {
  const auto h0 = mesh.halfedge_handle(e, 0), h1 = mesh.halfedge_handle(e, 1);
  if (c.lock_vertex_labels &&
      c.vertex_label[mesh.from_vertex_handle(h0).idx()] != c.vertex_label[mesh.to_vertex_handle(h0).idx()]) {
    return EdgeKind::kBoundary;
  }
  if (mesh.is_boundary(e)) return EdgeKind::kBorder;
  if (c.face_boundaries &&
      c.face_label[mesh.face_handle(h0).idx()] != c.face_label[mesh.face_handle(h1).idx()]) {
    return EdgeKind::kBoundary;
  }
  if (!sharp.empty() && sharp[e.idx()]) return EdgeKind::kBoundary;
  return EdgeKind::kInner;
}

/// What OpenMesh's is_boundary(v), valence(v) and is_manifold(v) tell, in one walk around the outgoing
/// halfedges with the kernel's inline accessors (the library calls were a large part of classify(); see
/// bench/README.md, Decimation).
struct Fan {
  int valence = 0;
  bool first_border = true;   ///< the vertex's halfedge is a border halfedge, or there is none (is_boundary)
  bool more_borders = false;  ///< another outgoing halfedge is on a border too: two gaps, non-manifold
};

Fan fan_of(const Mesh& mesh, Mesh::VertexHandle v) {
  Fan fan;
  const auto h0 = mesh.halfedge_handle(v);
  if (!h0.is_valid()) return fan;
  fan.first_border = mesh.is_boundary(h0);
  auto h = h0;
  do {
    ++fan.valence;
    if (h != h0 && mesh.is_boundary(h)) fan.more_borders = true;
    h = mesh.next_halfedge_handle(mesh.opposite_halfedge_handle(h));
  } while (h != h0 && fan.valence <= static_cast<int>(mesh.n_halfedges()));
  return fan;
}

// Whether the polyline prev -> v -> next turns by more than the angle whose cosine is cos_max.
bool sharp_turn(const Vec3& prev, const Vec3& v, const Vec3& next, double cos_max) {
  const Vec3 a = v - prev, b = next - v;
  const double la = a.norm(), lb = b.norm();
  return la > 0 && lb > 0 && (a | b) < cos_max * la * lb;
}

using VH = OpenMesh::VertexHandle;

/// How many curve edges each way the turn of a boundary curve is measured over under preserve.
constexpr int kTurnSpan = 3;

/// The point kTurnSpan steps from v along its curve, away from `first` (v's neighbour on that side), or the
/// nearer corner or junction where the curve ends first.
Vec3 along_curve(const Mesh& mesh, const std::vector<std::array<int32_t, 2>>& along,
                 const std::vector<VertexKind>& kind, int32_t v, int32_t first) {
  int32_t prev = v, cur = first;
  for (int step = 1; step < kTurnSpan && kind[cur] == VertexKind::kBoundary; ++step) {
    const std::array<int32_t, 2>& n = along[cur];
    const int32_t next = n[0] == prev ? n[1] : n[0];
    if (next < 0 || next == v) break;
    prev = cur;
    cur = next;
  }
  return mesh.point(VH(cur));
}

/// Under preserve, a boundary vertex is a corner where its curve turns sharply over kTurnSpan edges each way,
/// and turns there more than at its two neighbours: a region boundary follows mesh edges, and on an irregular
/// triangulation it zigzags by 60 degrees and more from vertex to vertex where the curve itself runs straight.
/// The neighbours' turns are read before any vertex changes kind.
void mark_turning_corners(const Mesh& mesh, const std::vector<std::array<int32_t, 2>>& along,
                          const std::vector<double>& cos_corner, std::vector<VertexKind>& kind) {
  const size_t nv = along.size();
  std::vector<double> turn(nv, 2.0);  // cosine of the turn; 2: not a boundary vertex
  for (size_t i = 0; i < nv; ++i) {
    if (kind[i] != VertexKind::kBoundary) continue;
    const int32_t v = static_cast<int32_t>(i);
    const Vec3 p = mesh.point(VH(v));
    const Vec3 a = p - along_curve(mesh, along, kind, v, along[i][0]);
    const Vec3 b = along_curve(mesh, along, kind, v, along[i][1]) - p;
    const double la = a.norm(), lb = b.norm();
    turn[i] = la > 0 && lb > 0 ? (a | b) / (la * lb) : 1.0;
  }
  for (size_t i = 0; i < nv; ++i) {
    if (kind[i] != VertexKind::kBoundary || !(turn[i] < cos_corner[i])) continue;
    const double t0 = turn[static_cast<size_t>(along[i][0])], t1 = turn[static_cast<size_t>(along[i][1])];
    // Sharper than both neighbours (ties go to the smaller index, so a symmetric corner keeps one vertex).
    const bool beats0 = turn[i] < t0 || (turn[i] == t0 && static_cast<int32_t>(i) < along[i][0]);
    const bool beats1 = turn[i] < t1 || (turn[i] == t1 && static_cast<int32_t>(i) < along[i][1]);
    if (beats0 && beats1) kind[i] = VertexKind::kCorner;
  }
}

/// Sets of sharp edges, connected through shared vertices, with fewer edges than this are not creases.
/// The corpus (bench/results/quality.md): preserve / best peer 1.114 with every sharp edge a curve, 1.024 with
/// 4, 1.016 with 8; 4 keeps a CAD part's small isolated rims (a hexagonal hole's six edges) as creases.
constexpr uint32_t kMinFeatureEdges = 4;

/// A crease is a chain of sharp edges; an edge sharp on its own, or with one or two others, is noise (a scan's
/// spike, a fold of the input), and as a curve it would pin its vertices as corners. Clears the sharp edges of
/// every set of them, connected through shared vertices, with fewer than kMinFeatureEdges edges. Joining sharp
/// edges through edges bent half as much (hysteresis) was tried: it joins a scan's noise too (preserve / best
/// peer 1.040 against 1.024). Returns whether any sharp edge is left.
bool drop_short_features(const Mesh& mesh, std::vector<uint8_t>& sharp) {
  const size_t nv = mesh.n_vertices();
  detail::DisjointSets sets(nv);
  for (auto e : mesh.edges()) {
    if (!sharp[e.idx()]) continue;
    const auto h = mesh.halfedge_handle(e, 0);
    sets.join(mesh.from_vertex_handle(h).idx(), mesh.to_vertex_handle(h).idx());
  }
  std::vector<uint32_t> edges(nv, 0);  // per set (its root): sharp edges
  for (auto e : mesh.edges()) {
    if (sharp[e.idx()]) ++edges[sets.find(mesh.from_vertex_handle(mesh.halfedge_handle(e, 0)).idx())];
  }
  bool any = false;
  for (auto e : mesh.edges()) {
    if (!sharp[e.idx()]) continue;
    if (edges[sets.find(mesh.from_vertex_handle(mesh.halfedge_handle(e, 0)).idx())] < kMinFeatureEdges) {
      sharp[e.idx()] = 0;
    } else {
      any = true;
    }
  }
  return any;
}

/// The bit of halfedge h's edge in face f's mask: bit j for the edge from its j-th corner (face-vertex order)
/// to its (j + 1)-th, found by the halfedge's from-vertex.
uint8_t bit_of(const Mesh& mesh, Mesh::FaceHandle f, Mesh::HalfedgeHandle h) {
  const auto from = mesh.from_vertex_handle(h);
  int j = 0;
  for (auto v : mesh.fv_range(f)) {
    if (v == from) return static_cast<uint8_t>(1u << j);
    ++j;
  }
  return 0;
}

/// Per face, the bits of its edges that `on` (per mesh edge) marks.
std::vector<uint8_t> face_bits(const Mesh& mesh, const std::vector<uint8_t>& on) {
  std::vector<uint8_t> bits(mesh.n_faces(), 0);
  for (auto f : mesh.faces()) {
    for (auto h : mesh.fh_range(f)) {
      if (on[mesh.edge_handle(h).idx()]) bits[f.idx()] |= bit_of(mesh, f, h);
    }
  }
  return bits;
}

}  // namespace

size_t Constraints::count(VertexKind k) const {
  return static_cast<size_t>(std::count(vertex_kind.begin(), vertex_kind.end(), k));
}

std::vector<int32_t> face_labels_from_vertices(const Mesh& mesh, const std::vector<int32_t>& vertex_labels) {
  if (vertex_labels.size() != mesh.n_vertices()) {
    throw OptionError("vertex labels: " + std::to_string(vertex_labels.size()) + " labels for " +
                      std::to_string(mesh.n_vertices()) + " vertices");
  }
  std::vector<int32_t> out(mesh.n_faces());
  for (auto f : mesh.faces()) {
    auto fv = mesh.cfv_iter(f);
    const int32_t a = vertex_labels[fv->idx()], b = vertex_labels[(++fv)->idx()], d = vertex_labels[(++fv)->idx()];
    out[f.idx()] = face_label_from_vertices(a, b, d);
  }
  return out;
}

Constraints classify(const Mesh& mesh, const ConstraintOptions& o) {
  const size_t nv = mesh.n_vertices(), nf = mesh.n_faces();
  if (!o.face_labels.empty() && o.face_labels.size() != nf) {
    throw OptionError("face labels: " + std::to_string(o.face_labels.size()) + " labels for " + std::to_string(nf) +
                      " faces");
  }
  if (!o.vertex_labels.empty() && o.vertex_labels.size() != nv) {
    throw OptionError("vertex labels: " + std::to_string(o.vertex_labels.size()) + " labels for " +
                      std::to_string(nv) + " vertices");
  }
  const bool labelled = !o.face_labels.empty() || !o.vertex_labels.empty();
  if (o.policy != BoundaryPolicy::kNone && !labelled) {
    throw OptionError(std::string("boundary policy '") + to_string(o.policy) + "' needs face or vertex labels");
  }
  Constraints c;
  if (!o.face_labels.empty()) {
    c.face_label = o.face_labels;
    // Given too (a relaxation step of preserve gets both from the stage before), vertex labels travel with
    // the vertices; the face labels decide.
    c.vertex_label = o.vertex_labels;
  } else if (!o.vertex_labels.empty()) {
    c.vertex_label = o.vertex_labels;
    c.face_label = face_labels_from_vertices(mesh, o.vertex_labels);
    // The paper's rule works on the vertex labels themselves; preserve works on the faces they induce.
    c.lock_vertex_labels = o.policy == BoundaryPolicy::kLock;
  }
  const bool face_policy = o.policy == BoundaryPolicy::kPreserve ||
                           (o.policy == BoundaryPolicy::kLock && !c.lock_vertex_labels);
  c.face_boundaries = face_policy;

  // Feature edges (preserve): sharper than the feature angle, between two faces of non-zero area.
  std::vector<uint8_t> sharp;
  const bool feature_curves = o.policy == BoundaryPolicy::kPreserve && o.feature_angle_deg < 180;
  // Both passes below run on every decimation (creases hold their vertices under every policy), over every
  // face and edge: on the cores the options give, as the quadrics' sums do (classify() on the 1M-face sphere:
  // 12 ms without them, 46 ms with them on one core, 18 ms on two).
  [[maybe_unused]] const int threads = detail::team_size(nf, o.threads);  // (OpenMP pragmas only)
  std::vector<Vec3> normals;
  auto face_normals = [&] {
    if (!normals.empty()) return;
    normals.resize(nf);
    const long nfl = static_cast<long>(nf);
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(threads)
#endif
    for (long fl = 0; fl < nfl; ++fl) {
      const auto h = mesh.halfedge_handle(Mesh::FaceHandle(static_cast<int>(fl)));
      // The corners in face-vertex order (as cfv_iter gives them), so the normal is the same to the bit.
      const Vec3 p0 = mesh.point(mesh.to_vertex_handle(h));
      const Vec3 p1 = mesh.point(mesh.to_vertex_handle(mesh.next_halfedge_handle(h)));
      const Vec3 p2 = mesh.point(mesh.from_vertex_handle(h));
      const Vec3 n = (p1 - p0) % (p2 - p0);
      const double l = n.norm();
      normals[fl] = l > 0 ? n / l : Vec3(0, 0, 0);
    }
  };
  // Edges sharper than `angle`, chains too short to be creases dropped; empty if none is left.
  auto sharp_edges = [&](double angle) {
    face_normals();
    const double cos_angle = std::cos(angle * 3.14159265358979323846 / 180.0);
    std::vector<uint8_t> out(mesh.n_edges(), 0);
    const long nel = static_cast<long>(mesh.n_edges());
    int any = 0;
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(threads) reduction(| : any)
#endif
    for (long el = 0; el < nel; ++el) {
      const Mesh::EdgeHandle e(static_cast<int>(el));
      const auto h0 = mesh.halfedge_handle(e, 0), h1 = mesh.halfedge_handle(e, 1);
      const auto f0 = mesh.face_handle(h0), f1 = mesh.face_handle(h1);
      if (!f0.is_valid() || !f1.is_valid()) continue;  // a mesh border
      const Vec3& n0 = normals[f0.idx()];
      const Vec3& n1 = normals[f1.idx()];
      if (n0.sqrnorm() > 0 && n1.sqrnorm() > 0 && (n0 | n1) < cos_angle) {
        out[el] = 1;
        any = 1;
      }
    }
    if (any && !drop_short_features(mesh, out)) any = 0;
    if (!any) out.clear();
    return out;
  };
  if (feature_curves) {
    sharp = sharp_edges(o.feature_angle_deg);
    if (!sharp.empty()) c.face_feature = face_bits(mesh, sharp);
  }
  // Seams (any policy): curves like the feature edges, but never dropped as short or relaxed away.
  bool seams = false;
  std::vector<uint8_t> seam;  // per edge; once joined to the sharp edges, the seams that are not creases
  if (!o.seam_edges.empty()) {
    if (o.seam_edges.size() != nf) {
      throw OptionError("seam edges: " + std::to_string(o.seam_edges.size()) + " face masks for " +
                        std::to_string(nf) + " faces");
    }
    seam.assign(mesh.n_edges(), 0);
    for (auto f : mesh.faces()) {
      const uint8_t bits = o.seam_edges[f.idx()];
      if (!bits) continue;
      for (auto h : mesh.fh_range(f)) {
        if ((bits & bit_of(mesh, f, h)) && !mesh.is_boundary(mesh.edge_handle(h))) {
          seam[mesh.edge_handle(h).idx()] = 1;
          seams = true;
        }
      }
    }
    if (seams) {
      c.face_seam = face_bits(mesh, seam);
      if (sharp.empty()) {
        sharp = seam;
      } else {
        for (size_t e = 0; e < sharp.size(); ++e) {
          if (sharp[e]) seam[e] = 0;
          sharp[e] |= seam[e];
        }
      }
    }
  }
  // Creases that are not curves (every policy): sharp edges that are neither feature curves nor seams (`sharp`
  // holds both by now).
  if (o.crease_angle_deg < 180) {
    std::vector<uint8_t> crease =
        feature_curves && o.crease_angle_deg == o.feature_angle_deg ? std::vector<uint8_t>{}
                                                                    : sharp_edges(o.crease_angle_deg);
    bool any = false;
    for (size_t e = 0; e < crease.size(); ++e) {
      if (!sharp.empty() && sharp[e]) crease[e] = 0;
      any = any || crease[e];
    }
    if (any) c.face_crease = face_bits(mesh, crease);
  }

  // Whether any vertex can be on a curve other than a mesh border.
  const bool curves = face_policy || seams;

  const double cos_corner = std::cos(o.corner_angle_deg * 3.14159265358979323846 / 180.0);
  const double cos_seam_corner = std::cos(o.seam_corner_angle_deg * 3.14159265358979323846 / 180.0);
  c.vertex_kind.assign(nv, VertexKind::kInterior);
  std::vector<int32_t> labels;
  // Per boundary vertex, its two neighbours along the curve (for the turn over a span, below).
  std::vector<std::array<int32_t, 2>> along;
  if ((face_policy && o.policy == BoundaryPolicy::kPreserve) || seams) along.assign(nv, {-1, -1});
  // Per vertex, the turn beyond which it is a corner: seam_corner_angle_deg where every curve edge at it is a
  // seam and nothing else (no region boundary, no crease), corner_angle_deg elsewhere.
  std::vector<double> cos_turn(along.empty() ? 0 : nv, cos_corner);
  for (auto v : mesh.vertices()) {
    VertexKind& kind = c.vertex_kind[v.idx()];
    const Fan fan = fan_of(mesh, v);
    const bool border = fan.first_border;
    if (fan.valence == 0 || fan.more_borders) {  // isolated, or non-manifold (two gaps or more in its fan)
      kind = VertexKind::kLocked;
      continue;
    }
    kind = border ? (o.keep_borders ? VertexKind::kLocked : VertexKind::kBorder) : VertexKind::kInterior;
    if (!curves) continue;
    size_t distinct = 1;
    if (face_policy) {
      labels.clear();
      for (auto f : mesh.vf_range(v)) labels.push_back(c.face_label[f.idx()]);
      std::sort(labels.begin(), labels.end());
      distinct = static_cast<size_t>(std::unique(labels.begin(), labels.end()) - labels.begin());
    }
    bool on_feature = false;
    if (!sharp.empty()) {
      for (auto e : mesh.ve_range(v)) on_feature = on_feature || sharp[e.idx()];
    }
    if (distinct < 2 && !on_feature) continue;
    // Lock holds region boundaries still; a seam away from them moves along itself, as under any policy.
    if (o.policy == BoundaryPolicy::kLock && face_policy && distinct >= 2) {
      kind = VertexKind::kLocked;
      continue;
    }
    int boundary_edges = 0;
    int32_t ends[2] = {-1, -1};
    bool seam_only = seams;
    for (auto h : mesh.voh_range(v)) {
      const auto e = mesh.edge_handle(h);
      if (mesh.is_boundary(e)) continue;  // a mesh border edge: no face across it
      const bool parts = face_policy && c.face_label[mesh.face_handle(h).idx()] !=
                                            c.face_label[mesh.opposite_face_handle(h).idx()];
      if (parts || (!sharp.empty() && sharp[e.idx()])) {
        if (boundary_edges < 2) ends[boundary_edges] = mesh.to_vertex_handle(h).idx();
        ++boundary_edges;
        seam_only = seam_only && !parts && seam[e.idx()];
      }
    }
    if (seam_only) cos_turn[v.idx()] = cos_seam_corner;
    // One curve passes through: at most two labels, two curve edges (region boundary or feature), off the mesh
    // border. Anything else (three regions, a curve touching itself or ending, a curve meeting the border) is a
    // corner.
    kind = (distinct <= 2 && boundary_edges == 2 && !border) ? VertexKind::kBoundary : VertexKind::kCorner;
    if (kind == VertexKind::kBoundary) {
      if (!along.empty()) {
        along[v.idx()] = {ends[0], ends[1]};
      } else if (sharp_turn(mesh.point(VH(ends[0])), mesh.point(v), mesh.point(VH(ends[1])), cos_corner)) {
        kind = VertexKind::kCorner;
      }
    }
  }
  if (!along.empty()) mark_turning_corners(mesh, along, cos_turn, c.vertex_kind);
  if (!o.keep_borders) {
    for (auto v : mesh.vertices()) {
      if (c.vertex_kind[v.idx()] != VertexKind::kBorder) continue;
      const auto h = mesh.halfedge_handle(v);  // the outgoing border halfedge of a border vertex
      const Vec3 next = mesh.point(mesh.to_vertex_handle(h));
      const Vec3 prev = mesh.point(mesh.from_vertex_handle(mesh.prev_halfedge_handle(h)));
      if (sharp_turn(prev, mesh.point(v), next, cos_corner)) c.vertex_kind[v.idx()] = VertexKind::kCorner;
    }
  }

  if (!o.edge_rules) return c;
  c.edge_rule.assign(mesh.n_edges(), 0);
  for (auto e : mesh.edges()) {
    const auto h = mesh.halfedge_handle(e, 0);
    const VertexKind a = c.vertex_kind[mesh.from_vertex_handle(h).idx()];
    const VertexKind b = c.vertex_kind[mesh.to_vertex_handle(h).idx()];
    const EdgeKind k = edge_kind(mesh, e, c, sharp);
    c.edge_rule[e.idx()] = static_cast<uint8_t>((can_move(a, b, k) ? kMoveFromTo : 0) |
                                                (can_move(b, a, k) ? kMoveToFrom : 0) |
                                                (can_merge_freely(a, b, k) ? kMoveBoth : 0));
  }
  return c;
}

const char* to_string(BoundaryPolicy p) {
  switch (p) {
    case BoundaryPolicy::kNone: return "none";
    case BoundaryPolicy::kLock: return "lock";
    case BoundaryPolicy::kPreserve: return "preserve";
  }
  return "?";
}

const char* to_string(VertexKind k) {
  switch (k) {
    case VertexKind::kInterior: return "interior";
    case VertexKind::kBorder: return "border";
    case VertexKind::kBoundary: return "boundary";
    case VertexKind::kCorner: return "corner";
    case VertexKind::kLocked: return "locked";
  }
  return "?";
}

BoundaryPolicy parse_boundary_policy(const std::string& s) {
  if (s == "none") return BoundaryPolicy::kNone;
  if (s == "lock") return BoundaryPolicy::kLock;
  if (s == "preserve") return BoundaryPolicy::kPreserve;
  throw OptionError("unknown boundary policy '" + s + "' (none, lock, preserve)");
}

}  // namespace basin
