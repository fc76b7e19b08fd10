// Seams from per-corner attributes, and the output's attributes from the input surface, one side of every
// seam at a time.
#include "basin/attribute_transfer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <future>
#include <map>
#include <memory>

#include "basin/error.hpp"
#include "basin/internal/disjoint_sets.hpp"
#include "basin/internal/threads.hpp"
#include "progress.hpp"
#include "working_scale.hpp"

namespace basin {

namespace {

constexpr double kSameDirection = 0.99985;  // cos 1 degree
constexpr double kFlatDirection = 0.9994;  // cos 2 degrees
constexpr double kCloseDirection = 0.9986;  // cos 3 degrees
/// How far apart a flat-shaded face's corner normals may be (flat_faces): a quarter of the angle to its
/// neighbours, at least a hundredth of a degree.
constexpr double kFlatSpread = 0.25;
constexpr double kFlatSpreadFloor = 0.01 * 3.14159265358979323846 / 180;
constexpr double kSameTexcoord = 1e-5;
constexpr double kSameColor = 1.0 / 512;

void check_fits(const Mesh& mesh, const CornerAttributes& a, const char* what) {
  if (a.corners.size() != 3 * mesh.n_faces()) {
    throw OptionError(std::string(what) + ": " + std::to_string(a.corners.size()) + " corner wedges for " +
                      std::to_string(mesh.n_faces()) + " faces (3 each)");
  }
  if (a.stride <= 0 || a.values.size() % static_cast<size_t>(a.stride) != 0) {
    throw OptionError(std::string(what) + ": " + std::to_string(a.values.size()) +
                      " values are not whole wedges of " + std::to_string(a.stride));
  }
  const size_t wedges = a.wedge_count();
  for (int32_t w : a.corners) {
    if (w < 0 || static_cast<size_t>(w) >= wedges) {
      throw OptionError(std::string(what) + ": wedge " + std::to_string(w) + " out of range (" +
                        std::to_string(wedges) + " wedges)");
    }
  }
}

/// Face f's corner k (face-vertex order) and its vertex.
struct FaceCorners {
  int32_t v[3];
};

std::vector<FaceCorners> corners_of(const Mesh& mesh) {
  std::vector<FaceCorners> out(mesh.n_faces());
  for (auto f : mesh.faces()) {
    int k = 0;
    for (auto v : mesh.fv_range(f)) out[f.idx()].v[k++] = v.idx();
  }
  return out;
}

int corner_of(const FaceCorners& c, int32_t v) {
  for (int k = 0; k < 3; ++k) {
    if (c.v[k] == v) return k;
  }
  return -1;
}

/// Whether wedges w0 and w1 hold the same values of channel c up to what an exporter's rounding leaves
/// between the copies of a vertex on either side of another channel's seam: normals and tangents within about
/// a degree, texture coordinates within 1e-5 of the texture, colours within half a step of 8 bits.
bool same_channel(const CornerAttributes& a, const AttributeChannel& c, int32_t w0, int32_t w1) {
  if (w0 == w1) return true;
  const float *p = a.wedge(w0) + c.offset, *q = a.wedge(w1) + c.offset;
  switch (c.kind) {
    case AttributeKind::kNormal:
    case AttributeKind::kTangent: {
      double d = 0, lp = 0, lq = 0;
      for (int i = 0; i < std::min(c.width, 3); ++i) d += p[i] * q[i], lp += p[i] * p[i], lq += q[i] * q[i];
      if (d < kSameDirection * std::sqrt(lp * lq)) return false;
      return !(c.width == 4 && (p[3] < 0) != (q[3] < 0));
    }
    case AttributeKind::kTexcoord:
      for (int i = 0; i < c.width; ++i) {
        if (!(std::fabs(p[i] - q[i]) <= kSameTexcoord)) return false;
      }
      return true;
    case AttributeKind::kColor:
      for (int i = 0; i < c.width; ++i) {
        if (!(std::fabs(p[i] - q[i]) <= kSameColor)) return false;
      }
      return true;
    case AttributeKind::kOther: break;
  }
  return std::memcmp(p, q, sizeof(float) * static_cast<size_t>(c.width)) == 0;
}

/// The seam bit of halfedge h's edge in its face's corner order (0 if h has no face).
uint8_t bit_of(const Mesh& mesh, const std::vector<FaceCorners>& fc, Mesh::HalfedgeHandle h) {
  const auto f = mesh.face_handle(h);
  if (!f.is_valid()) return 0;
  const int k = corner_of(fc[f.idx()], mesh.from_vertex_handle(h).idx());
  return k < 0 ? 0 : static_cast<uint8_t>(1u << k);
}

bool is_seam(const Mesh& mesh, const std::vector<FaceCorners>& fc, const std::vector<uint8_t>& seams,
             Mesh::EdgeHandle e) {
  if (seams.empty() || mesh.is_boundary(e)) return false;
  const auto h0 = mesh.halfedge_handle(e, 0), h1 = mesh.halfedge_handle(e, 1);
  return (seams[mesh.face_handle(h0).idx()] & bit_of(mesh, fc, h0)) ||
         (seams[mesh.face_handle(h1).idx()] & bit_of(mesh, fc, h1));
}

/// The closest point of triangle (a, b, c) to p as barycentric weights, and its squared distance (the
/// Voronoi regions of the vertices, then the edges, then the face).
double closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, double w[3]) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab | ap, d2 = ac | ap;
  auto at = [&](double u, double v, double t) {
    w[0] = u, w[1] = v, w[2] = t;
    return (p - (u * a + v * b + t * c)).sqrnorm();
  };
  if (d1 <= 0 && d2 <= 0) return at(1, 0, 0);
  const Vec3 bp = p - b;
  const double d3 = ab | bp, d4 = ac | bp;
  if (d3 >= 0 && d4 <= d3) return at(0, 1, 0);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double t = d1 / (d1 - d3);
    return at(1 - t, t, 0);
  }
  const Vec3 cp = p - c;
  const double d5 = ab | cp, d6 = ac | cp;
  if (d6 >= 0 && d5 <= d6) return at(0, 0, 1);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double t = d2 / (d2 - d6);
    return at(1 - t, 0, t);
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return at(0, 1 - t, t);
  }
  const double den = va + vb + vc;
  if (!(den > 0)) return at(1, 0, 0);  // a degenerate triangle: its first corner
  const double v = vb / den, t = vc / den;
  return at(1 - v - t, v, t);
}

Vec3 face_normal(const Mesh& mesh, const FaceCorners& c);

/// The input faces and, per face, its three neighbours across edges that are neither seams nor borders (-1
/// where none): the graph a corner's search walks on, with the way each face faces. Built once per input,
/// read by every search.
struct SideGraph {
  SideGraph(const Mesh& m, const std::vector<FaceCorners>& corners, const std::vector<uint8_t>& seams,
            const CornerAttributes& attributes)
      : mesh(m), fc(corners), across(3 * m.n_faces(), -1), normal(m.n_faces()) {
    for (const AttributeChannel& c : attributes.channels) {
      if (c.kind != AttributeKind::kNormal || c.width < 3 || shading) continue;
      shading = &attributes;
      shading_offset = c.offset;
    }
    Vec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
    for (auto v : m.vertices()) lo.minimize(m.point(v)), hi.maximize(m.point(v));
    // Squared distances closer than this (a millionth of the diagonal, squared) are one distance: the
    // rounding of two faces' closest points to one vertex or edge of both.
    if (m.n_vertices() > 0) same_distance = 1e-12 * (hi - lo).sqrnorm();
    for (auto f : m.faces()) {
      normal[f.idx()] = face_normal(m, fc[f.idx()]);
      for (auto h : m.fh_range(f)) {
        const int k = corner_of(fc[f.idx()], m.from_vertex_handle(h).idx());
        const auto e = m.edge_handle(h);
        if (k < 0 || m.is_boundary(e) || is_seam(m, fc, seams, e)) continue;
        across[3 * f.idx() + k] = m.opposite_face_handle(h).idx();
      }
    }
  }
  double distance(const Vec3& p, int32_t f, double w[3]) const {
    const FaceCorners& c = fc[f];
    using VH = Mesh::VertexHandle;
    return closest_on_triangle(p, mesh.point(VH(c.v[0])), mesh.point(VH(c.v[1])), mesh.point(VH(c.v[2])), w);
  }
  /// How far the input surface at weights w of face f faces along `facing` (a unit vector): the component
  /// of f's normal, or of the shading normal there where that is less (the input's first NORMAL channel,
  /// where it has one).
  double along(int32_t f, const double w[3], const Vec3& facing) const {
    double a = normal[f] | facing;
    if (!shading || !(a > 0)) return a;
    double n[3] = {0, 0, 0};
    for (int k = 0; k < 3; ++k) {
      const float* x = shading->wedge(shading->corners[3 * static_cast<size_t>(f) + static_cast<size_t>(k)]);
      for (int i = 0; i < 3; ++i) n[i] += w[k] * x[shading_offset + i];
    }
    const double l = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    return l > 0 ? std::min(a, (n[0] * facing[0] + n[1] * facing[1] + n[2] * facing[2]) / l) : a;
  }
  const Mesh& mesh;
  const std::vector<FaceCorners>& fc;
  std::vector<int32_t> across;
  std::vector<Vec3> normal;  ///< unit face normals (zero for a degenerate face)
  double same_distance = 0;
  const CornerAttributes* shading = nullptr;
  int shading_offset = 0;
};

/// Best-first search over the input faces reachable from a start face without crossing a seam, nearest
/// first, for the closest point to a query. One per thread (its marks and heap are its own).
class SideSearch {
 public:
  explicit SideSearch(const SideGraph& g) : g_(g), mark_(g.mesh.n_faces(), 0) {}

  /// The closest face to p reachable from `start`, with p's barycentric weights on it, among the faces that
  /// face the way of `facing` (the unit normal of the output face whose corner p is; zero: any face). Where a
  /// surface is thin or folds back (a plate's two sides, a shell's rim, the faces around a hard edge) the
  /// closest point of all may lie on a face turned away from the output face, whose values are another
  /// side's: a facing face within `reach` (a squared distance, the output face's extent) is taken first.
  /// Faces at one distance (around a vertex or an edge they share) go to the one nearest to facing.
  int32_t closest(const Vec3& p, int32_t start, double w[3], const Vec3& facing, double reach) {
    const bool oriented = facing.sqrnorm() > 0;
    // Most corners lie on the face they start from (a vertex that did not move, on its own face).
    if (g_.distance(p, start, w) == 0 && (!oriented || g_.along(start, w, facing) > 0)) return start;
    if (++epoch_ == 0) {
      std::fill(mark_.begin(), mark_.end(), 0);
      epoch_ = 1;
    }
    heap_.clear();
    auto push = [&](int32_t f) {
      if (f < 0 || mark_[f] == epoch_) return;
      mark_[f] = epoch_;
      double tw[3];
      heap_.emplace_back(g_.distance(p, f, tw), f);
      std::push_heap(heap_.begin(), heap_.end(), std::greater<Item>());
    };
    push(start);
    Best any, along_facing;
    int popped = 0;
    while (!heap_.empty()) {
      std::pop_heap(heap_.begin(), heap_.end(), std::greater<Item>());
      const auto [d, f] = heap_.back();
      heap_.pop_back();
      // The faces left are all further than the closest point found by more than its own distance: the
      // surface around it has been seen. Until a face turned the corner's way is found, the search goes on
      // to the output face's extent. (A cap bounds the search on a mesh of slivers.)
      const double bound = along_facing.face >= 0 ? along_facing.d
                           : oriented             ? std::max(any.d, reach / 4)
                                                  : any.d;
      if (d > 4 * bound + g_.same_distance + 1e-30 || ++popped > kMaxFaces) break;
      // (How a face faces matters only to one that may be the closest of some kind.)
      if (d <= any.d + g_.same_distance || (oriented && d <= along_facing.d + g_.same_distance)) {
        double tw[3];
        g_.distance(p, f, tw);
        const double along = g_.along(f, tw, facing);
        any.offer(d, along, f, g_.same_distance);
        if (oriented && along > 0) along_facing.offer(d, along, f, g_.same_distance);
      }
      for (int k = 0; k < 3; ++k) push(g_.across[3 * f + k]);
    }
    const int32_t best_face = along_facing.face >= 0 ? along_facing.face : any.face >= 0 ? any.face : start;
    g_.distance(p, best_face, w);
    return best_face;
  }

 private:
  /// The closest face found so far, and how far the surface there faces along the output face: of faces at
  /// one distance (SideGraph::same_distance), the one turned nearest to the output face's direction.
  struct Best {
    double d = std::numeric_limits<double>::infinity(), along = -2;
    int32_t face = -1;
    void offer(double d_new, double along_new, int32_t f, double tie) {
      if (d_new < d - tie || (d_new <= d + tie && along_new > along)) {
        d = std::min(d, d_new), along = along_new, face = f;
      }
    }
  };
  static constexpr int kMaxFaces = 4096;
  using Item = std::pair<double, int32_t>;
  const SideGraph& g_;
  std::vector<uint32_t> mark_;
  uint32_t epoch_ = 0;
  std::vector<Item> heap_;
};

/// Whether two corners' transferred values are one value (for sharing a wedge): within ten times what
/// same_channel allows, for the rounding of two interpolations at one point.
bool close_values(const std::vector<AttributeChannel>& channels, const float* p, const float* q) {
  for (const AttributeChannel& c : channels) {
    const float *x = p + c.offset, *y = q + c.offset;
    if (c.kind == AttributeKind::kNormal || c.kind == AttributeKind::kTangent) {
      double d = 0, lx = 0, ly = 0;
      for (int i = 0; i < std::min(c.width, 3); ++i) d += x[i] * y[i], lx += x[i] * x[i], ly += y[i] * y[i];
      if (d < kCloseDirection * std::sqrt(lx * ly)) return false;
      continue;
    }
    const double tol = c.kind == AttributeKind::kColor ? 10 * kSameColor : 10 * kSameTexcoord;
    for (int i = 0; i < c.width; ++i) {
      if (!(std::fabs(x[i] - y[i]) <= tol)) return false;
    }
  }
  return true;
}

void normalise(float* x, int n) {
  double l = 0;
  for (int i = 0; i < n; ++i) l += static_cast<double>(x[i]) * x[i];
  l = std::sqrt(l);
  if (l > 0) {
    for (int i = 0; i < n; ++i) x[i] = static_cast<float>(x[i] / l);
  }
}

Vec3 face_normal(const Mesh& mesh, const FaceCorners& c) {
  using VH = Mesh::VertexHandle;
  const Vec3 a = mesh.point(VH(c.v[0])), b = mesh.point(VH(c.v[1])), d = mesh.point(VH(c.v[2]));
  Vec3 n = (b - a) % (d - a);
  const double l = n.norm();
  return l > 0 ? n / l : Vec3(0, 0, 0);
}

/// Per face: whether it is flat-shaded: every corner's normal (the first NORMAL channel) its own face's
/// normal within a couple of degrees, and the three one normal, far closer to each other than the face is
/// to its neighbours. Between two flat faces a normal difference is the faceting of a flat-shaded mesh, not a
/// hard edge to keep: the output's flat faces get their own face normals again. A smooth-shaded face of a
/// fine tessellation has its corners within a couple of degrees of its normal too, but they turn with the
/// surface, about as far apart as the face is from its neighbours; a flat-shaded face's differ by the
/// exporter's rounding alone (at most kFlatSpread of the angle to its neighbours, or kFlatSpreadFloor where
/// the surface is flat and so is either shading). Empty when there is no normal channel.
std::vector<uint8_t> flat_faces(const Mesh& mesh, const std::vector<FaceCorners>& fc, const CornerAttributes& a,
                                int threads) {
  const AttributeChannel* nc = nullptr;
  for (const AttributeChannel& c : a.channels) {
    if (c.kind == AttributeKind::kNormal && c.width >= 3 && !nc) nc = &c;
  }
  if (!nc) return {};
  const size_t nf = mesh.n_faces();
  const long nfl = static_cast<long>(nf);
  std::vector<Vec3> normal(nf);
  std::vector<uint8_t> flat(nf, 0);
#ifdef _OPENMP
  const int team = detail::team_size(nf, threads);
#pragma omp parallel num_threads(team)
#else
  (void)threads;
#endif
  {
#ifdef _OPENMP
#pragma omp for schedule(static)
#endif
    for (long fl = 0; fl < nfl; ++fl) normal[static_cast<size_t>(fl)] = face_normal(mesh, fc[static_cast<size_t>(fl)]);
#ifdef _OPENMP
#pragma omp for schedule(dynamic, 8192)
#endif
    for (long fl = 0; fl < nfl; ++fl) {
      const size_t f = static_cast<size_t>(fl);
      const Vec3& n = normal[f];
      if (n.sqrnorm() == 0) continue;
      bool all = true;
      Vec3 corner[3];
      for (int k = 0; k < 3 && all; ++k) {
        const float* x = a.wedge(a.corners[3 * f + static_cast<size_t>(k)]) + nc->offset;
        const double l = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
        all = l > 0 && (n[0] * x[0] + n[1] * x[1] + n[2] * x[2]) >= kFlatDirection * l;
        if (all) corner[k] = Vec3(x[0], x[1], x[2]) / l;
      }
      if (!all) continue;
      const double spread =
          std::acos(std::min(1.0, std::min({corner[0] | corner[1], corner[0] | corner[2], corner[1] | corner[2]})));
      double nearest = 1;  // the cosine of the largest angle to a neighbour
      for (auto h : mesh.fh_range(Mesh::FaceHandle(static_cast<int>(f)))) {
        const auto g = mesh.opposite_face_handle(h);
        if (!g.is_valid()) continue;
        const Vec3& m = normal[static_cast<size_t>(g.idx())];
        if (m.sqrnorm() > 0) nearest = std::min(nearest, n | m);
      }
      const double turn = std::acos(std::clamp(nearest, -1.0, 1.0));
      flat[f] = spread <= std::max(kFlatSpreadFloor, kFlatSpread * turn);
    }
  }
  return flat;
}

}  // namespace

namespace {

/// What the seams and the transfers read of one input's faces: their corners, and which are flat-shaded.
struct InputFaces {
  std::vector<FaceCorners> fc;
  std::vector<uint8_t> flat;
};

/// Throws OptionError for attributes that do not fit the mesh; `threads` as DecimateOptions::threads.
InputFaces input_faces(const Mesh& mesh, const CornerAttributes& a, int threads) {
  check_fits(mesh, a, "attributes");
  InputFaces faces;
  faces.fc = corners_of(mesh);
  faces.flat = flat_faces(mesh, faces.fc, a, threads);
  return faces;
}

/// seam_edges_of, with or without the seams of the normals and tangents (hard edges), from the input's
/// faces; `threads` as DecimateOptions::threads.
std::vector<uint8_t> seams_of(const Mesh& mesh, const CornerAttributes& a, const InputFaces& faces, bool hard_edges,
                              int threads) {
  const std::vector<FaceCorners>& fc = faces.fc;
  const std::vector<uint8_t>& flat = faces.flat;
  std::vector<uint8_t> seams(mesh.n_faces(), 0);
  // Per channel and vertex: whether its corners hold two values or more (it is split), each against the
  // vertex's first corner in face order. Channels are independent: one a thread.
  const size_t nc = a.channels.size(), nv = mesh.n_vertices(), nf = mesh.n_faces();
  std::vector<uint8_t> split(nc * nv, 0);
  const long ncl = static_cast<long>(nc);
#ifdef _OPENMP
  const int team = detail::team_size(nf, threads);
#pragma omp parallel num_threads(team)
#else
  (void)threads;
#endif
  {
    std::vector<int32_t> first;
#ifdef _OPENMP
#pragma omp for schedule(dynamic, 1)
#endif
    for (long cl = 0; cl < ncl; ++cl) {
      const size_t c = static_cast<size_t>(cl);
      first.assign(nv, -1);
      uint8_t* split_c = split.data() + c * nv;
      for (size_t f = 0; f < nf; ++f) {
        for (int k = 0; k < 3; ++k) {
          const int32_t v = fc[f].v[k], w = a.corners[3 * f + k];
          if (first[v] < 0) {
            first[v] = w;
          } else if (!same_channel(a, a.channels[c], first[v], w)) {
            split_c[v] = 1;
          }
        }
      }
    }
  }
  // Per edge, whether it is a seam (edges are independent); the faces' bits are set after.
  const long nel = static_cast<long>(mesh.n_edges());
  std::vector<uint8_t> seam_edge(mesh.n_edges(), 0);
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic, 8192) num_threads(team)
#endif
  for (long el = 0; el < nel; ++el) {
    const Mesh::EdgeHandle e(static_cast<int>(el));
    if (mesh.is_boundary(e)) continue;
    const auto h0 = mesh.halfedge_handle(e, 0), h1 = mesh.halfedge_handle(e, 1);
    const int32_t f0 = mesh.face_handle(h0).idx(), f1 = mesh.face_handle(h1).idx();
    const int32_t u = mesh.from_vertex_handle(h0).idx(), v = mesh.to_vertex_handle(h0).idx();
    // Texture coordinates and colours part an edge where either end differs and both ends are split: a
    // vertex whose corners all agree (the tip of a cut that ends inside the surface, the ring around a pole
    // whose corners differ face by face) is not held as a seam's end, and the corners keep their values
    // apart in transfer_attributes wherever they differ. Normals and tangents part where both ends differ,
    // a hard edge (a split at one vertex only, a cone's tip, is not a curve).
    const int32_t wu0 = a.corners[3 * f0 + corner_of(fc[f0], u)], wu1 = a.corners[3 * f1 + corner_of(fc[f1], u)];
    const int32_t wv0 = a.corners[3 * f0 + corner_of(fc[f0], v)], wv1 = a.corners[3 * f1 + corner_of(fc[f1], v)];
    const bool faceted = !flat.empty() && flat[f0] && flat[f1];
    for (size_t ci = 0; ci < nc; ++ci) {
      const AttributeChannel& c = a.channels[ci];
      if ((faceted || !hard_edges) && (c.kind == AttributeKind::kNormal || c.kind == AttributeKind::kTangent)) {
        continue;
      }
      const bool at_u = !same_channel(a, c, wu0, wu1), at_v = !same_channel(a, c, wv0, wv1);
      const bool directional = c.kind == AttributeKind::kNormal || c.kind == AttributeKind::kTangent;
      const bool both_split = split[ci * nv + static_cast<size_t>(u)] && split[ci * nv + static_cast<size_t>(v)];
      if (directional ? (at_u && at_v) : ((at_u || at_v) && both_split)) {
        seam_edge[static_cast<size_t>(el)] = 1;
        break;
      }
    }
  }
  for (auto e : mesh.edges()) {
    if (!seam_edge[static_cast<size_t>(e.idx())]) continue;
    const auto h0 = mesh.halfedge_handle(e, 0), h1 = mesh.halfedge_handle(e, 1);
    seams[mesh.face_handle(h0).idx()] |= bit_of(mesh, fc, h0);
    seams[mesh.face_handle(h1).idx()] |= bit_of(mesh, fc, h1);
  }
  return seams;
}

/// The seams of `attributes` (with or without the hard edges) joined with the caller's own seam bits; throws
/// OptionError for the caller's bits or attributes not fitting the mesh.
std::vector<uint8_t> seams_with_given(const Mesh& mesh, const CornerAttributes& attributes, const InputFaces& faces,
                                      const DecimateOptions& options, bool hard_edges) {
  if (!options.seam_edges.empty() && options.seam_edges.size() != mesh.n_faces()) {
    throw OptionError("seam edges: " + std::to_string(options.seam_edges.size()) + " face masks for " +
                      std::to_string(mesh.n_faces()) + " faces");
  }
  std::vector<uint8_t> seams = seams_of(mesh, attributes, faces, hard_edges, options.threads);
  for (size_t f = 0; f < options.seam_edges.size(); ++f) seams[f] |= options.seam_edges[f];
  return seams;
}

}  // namespace

size_t seam_edge_count(const std::vector<uint8_t>& seams) {
  size_t n = 0;
  for (uint8_t b : seams) n += (b & 1u) + ((b >> 1) & 1u) + ((b >> 2) & 1u);
  return n / 2;
}

std::vector<uint8_t> seam_edges_of(const Mesh& mesh, const CornerAttributes& a) {
  return seams_of(mesh, a, input_faces(mesh, a, 0), true, 0);
}

namespace {

/// What every transfer from one input reads: its corners, its flat-shaded faces (both in `faces`, which must
/// outlive it) and its side graph.
struct InputSide {
  InputSide(const Mesh& input, const CornerAttributes& in, const InputFaces& input_faces,
            const std::vector<uint8_t>& seams)
      : mesh(input), attributes(in), faces(input_faces), graph(input, faces.fc, seams, in) {}
  const Mesh& mesh;
  const CornerAttributes& attributes;
  const InputFaces& faces;
  SideGraph graph;
};

/// InputSide(input, in, faces, seams) built on a thread of its own, to run beside the collapses (which use one
/// core). The four must stay as they are until the future's result is taken.
std::future<std::unique_ptr<InputSide>> build_side_beside(const Mesh& input, const CornerAttributes& in,
                                                          const InputFaces& faces,
                                                          const std::vector<uint8_t>& seams) {
  return std::async(std::launch::async, [&input, &in, &faces, &seams]() {
    return std::make_unique<InputSide>(input, in, faces, seams);
  });
}

/// transfer_attributes from a prepared input; `threads` as DecimateOptions::threads.
CornerAttributes transfer_from(const InputSide& side, const Mesh& output, const DecimateReport& report,
                               int threads = 0) {
  const Mesh& input = side.mesh;
  const CornerAttributes& in = side.attributes;
  if (report.source_face.size() != output.n_faces()) {
    throw OptionError("transfer_attributes: the report's source faces do not match the output mesh");
  }
  for (int32_t g : report.source_face) {
    if (g < 0 || static_cast<size_t>(g) >= input.n_faces()) {
      throw OptionError("transfer_attributes: source face " + std::to_string(g) + " is not an input face");
    }
  }
  const std::vector<FaceCorners> out_fc = corners_of(output);
  const int stride = in.stride;
  const size_t nf = output.n_faces();
  // An output face is flat-shaded where the input face it was is: its normals are its own face normal.
  std::vector<uint8_t> flat;
  if (!side.faces.flat.empty()) {
    flat.assign(nf, 0);
    for (size_t f = 0; f < nf; ++f) flat[f] = side.faces.flat[static_cast<size_t>(report.source_face[f])];
  }

  // Each output corner's values at its point of the input surface, on its own side of the seams. Corners are
  // independent: threads take blocks of faces, each with its own search state.
  std::vector<float> corner_values(3 * nf * static_cast<size_t>(stride), 0.0f);
  const long nfl = static_cast<long>(nf);
  // A vertex on no seam and no flat face has one value for all its corners: searched once, from its first
  // face (which also keeps its corners from landing on two sides of a seam nearby).
  const size_t nv = output.n_vertices();
  std::vector<uint8_t> per_corner(nv, 0);
  std::vector<int32_t> first_face(nv, -1);
  for (size_t f = 0; f < nf; ++f) {
    const uint8_t bits = report.seam_edges.empty() ? 0 : report.seam_edges[f];
    for (int k = 0; k < 3; ++k) {
      const int32_t v = out_fc[f].v[k];
      if (first_face[v] < 0) first_face[v] = static_cast<int32_t>(f);
      if ((!flat.empty() && flat[f]) || (bits & (1u << k)) || (bits & (1u << ((k + 2) % 3)))) per_corner[v] = 1;
    }
  }
  // Per output face: its unit normal, the way its corners' input faces should face, and its longest edge
  // squared, how far a corner may look for one.
  std::vector<Vec3> facing(nf);
  std::vector<double> reach(nf, 0.0);
  for (size_t f = 0; f < nf; ++f) {
    facing[f] = face_normal(output, out_fc[f]);
    for (int k = 0; k < 3; ++k) {
      const Vec3 e = output.point(Mesh::VertexHandle(out_fc[f].v[k])) -
                     output.point(Mesh::VertexHandle(out_fc[f].v[(k + 1) % 3]));
      reach[f] = std::max(reach[f], e.sqrnorm());
    }
  }
  std::vector<float> vertex_values(nv * static_cast<size_t>(stride), 0.0f);
  // Where a vertex's values came from: the input face, and the weights on it.
  std::vector<int32_t> vertex_source(nv, -1);
  std::vector<double> vertex_weights(3 * nv, 0.0);
  auto interpolate = [&](SideSearch& search, const Vec3& p, int32_t start, size_t f, float* out, double* w) {
    const int32_t g = search.closest(p, start, w, facing[f], reach[f]);
    for (int j = 0; j < 3; ++j) {
      const float* src = in.wedge(in.corners[3 * static_cast<size_t>(g) + static_cast<size_t>(j)]);
      for (int i = 0; i < stride; ++i) out[i] += static_cast<float>(w[j] * src[i]);
    }
    return g;
  };
  const long nvl = static_cast<long>(nv);
#ifdef _OPENMP
  const int team = detail::team_size(nf, threads);
#pragma omp parallel num_threads(team)
#else
  (void)threads;
#endif
  {
    SideSearch search(side.graph);
#ifdef _OPENMP
#pragma omp for schedule(dynamic, 1024)
#endif
    for (long vl = 0; vl < nvl; ++vl) {
      const size_t v = static_cast<size_t>(vl);
      if (per_corner[v] || first_face[v] < 0) continue;
      const size_t f = static_cast<size_t>(first_face[v]);
      vertex_source[v] =
          interpolate(search, output.point(Mesh::VertexHandle(static_cast<int>(v))), report.source_face[f], f,
                      vertex_values.data() + v * static_cast<size_t>(stride), vertex_weights.data() + 3 * v);
    }
#ifdef _OPENMP
#pragma omp for schedule(dynamic, 1024)
#endif
    for (long fl = 0; fl < nfl; ++fl) {
      const size_t f = static_cast<size_t>(fl);
      const int32_t start = report.source_face[f];
      for (int k = 0; k < 3; ++k) {
        const int32_t v = out_fc[f].v[k];
        float* out = corner_values.data() + (3 * f + static_cast<size_t>(k)) * static_cast<size_t>(stride);
        // A vertex's values serve the corners of faces turned the way of the input surface they came from;
        // a face turned the other way (across a thin part's rim, a fold) looks on its own side.
        if (per_corner[v] || (facing[f].sqrnorm() > 0 &&
                              side.graph.along(vertex_source[v], &vertex_weights[3 * v], facing[f]) <= 0)) {
          double w[3];
          interpolate(search, output.point(Mesh::VertexHandle(v)), start, f, out, w);
        } else {
          std::copy_n(vertex_values.data() + static_cast<size_t>(v) * static_cast<size_t>(stride), stride, out);
        }
      }
      if (!flat.empty() && flat[f]) {
        const Vec3 n = face_normal(output, out_fc[f]);
        for (const AttributeChannel& ch : in.channels) {
          if (ch.kind != AttributeKind::kNormal || ch.width < 3) continue;
          for (int k = 0; k < 3; ++k) {
            float* x = corner_values.data() + (3 * f + static_cast<size_t>(k)) * static_cast<size_t>(stride) +
                       ch.offset;
            x[0] = static_cast<float>(n[0]), x[1] = static_cast<float>(n[1]), x[2] = static_cast<float>(n[2]);
          }
        }
      }
    }
  }

  // The corners around a vertex between the same seams (faces joined across edges that are no seam) share
  // one wedge: their mean.
  CornerAttributes out;
  out.channels = in.channels;
  out.stride = stride;
  out.corners.assign(3 * nf, -1);
  std::vector<int32_t> group;       // per corner of the fan: its union-find parent (an index into fan)
  std::vector<int32_t> fan_corner;  // the fan's corners (3 * face + k)
  std::vector<double> sum(static_cast<size_t>(stride));
  for (auto v : output.vertices()) {
    fan_corner.clear();
    for (auto f : output.vf_range(v)) {
      fan_corner.push_back(3 * f.idx() + corner_of(out_fc[f.idx()], v.idx()));
    }
    const size_t n = fan_corner.size();
    if (n == 0) continue;
    group.resize(n);
    for (size_t i = 0; i < n; ++i) group[i] = static_cast<int32_t>(i);
    auto find = [&group](int32_t x) {
      while (group[x] != x) x = group[x] = group[group[x]];
      return x;
    };
    auto index_of = [&](int32_t face) {
      for (size_t i = 0; i < n; ++i) {
        if (fan_corner[i] / 3 == face) return static_cast<int32_t>(i);
      }
      return -1;
    };
    for (auto h : output.voh_range(v)) {
      const auto e = output.edge_handle(h);
      if (output.is_boundary(e) || is_seam(output, out_fc, report.seam_edges, e)) continue;
      const int32_t fa = output.face_handle(h).idx(), fb = output.opposite_face_handle(h).idx();
      const int32_t a = index_of(fa), b = index_of(fb);
      if (a < 0 || b < 0) continue;
      // A flat-shaded face shares its corners only with a neighbour of the same normal.
      if (!flat.empty() && (flat[fa] || flat[fb])) {
        const Vec3 na = face_normal(output, out_fc[fa]), nb = face_normal(output, out_fc[fb]);
        if ((na | nb) < kSameDirection) continue;
      }
      // Nor across an edge where the two corners' values differ (a split the seams do not hold, such as a
      // pole's corners).
      if (!close_values(in.channels, corner_values.data() + static_cast<size_t>(fan_corner[a]) * stride,
                        corner_values.data() + static_cast<size_t>(fan_corner[b]) * stride)) {
        continue;
      }
      const int32_t ra = find(a), rb = find(b);
      if (ra != rb) group[std::max(ra, rb)] = std::min(ra, rb);
    }
    for (size_t i = 0; i < n; ++i) {
      if (find(static_cast<int32_t>(i)) != static_cast<int32_t>(i)) continue;
      std::fill(sum.begin(), sum.end(), 0.0);
      int members = 0;
      for (size_t j = 0; j < n; ++j) {
        if (find(static_cast<int32_t>(j)) != static_cast<int32_t>(i)) continue;
        const float* x = corner_values.data() + static_cast<size_t>(fan_corner[j]) * static_cast<size_t>(stride);
        for (int c = 0; c < stride; ++c) sum[c] += x[c];
        ++members;
      }
      const int32_t wedge = static_cast<int32_t>(out.wedge_count());
      for (int c = 0; c < stride; ++c) out.values.push_back(static_cast<float>(sum[c] / members));
      float* row = out.values.data() + static_cast<size_t>(wedge) * static_cast<size_t>(stride);
      for (const AttributeChannel& ch : out.channels) {
        if (ch.kind == AttributeKind::kNormal) {
          normalise(row + ch.offset, std::min(ch.width, 3));
          if (ch.width >= 3 && row[ch.offset] == 0 && row[ch.offset + 1] == 0 && row[ch.offset + 2] == 0) {
            // No direction to make unit (an input of zero normals, or opposite ones averaged): the faces'
            // own, as a viewer that computes normals would have it; a glTF NORMAL must be unit length.
            Vec3 d(0, 0, 0);
            for (size_t j = 0; j < n; ++j) {
              if (find(static_cast<int32_t>(j)) == static_cast<int32_t>(i)) d += facing[static_cast<size_t>(fan_corner[j] / 3)];
            }
            if (!(d.sqrnorm() > 0)) d = Vec3(0, 0, 1);
            d.normalize();
            row[ch.offset] = static_cast<float>(d[0]), row[ch.offset + 1] = static_cast<float>(d[1]);
            row[ch.offset + 2] = static_cast<float>(d[2]);
          }
        }
        if (ch.kind == AttributeKind::kTangent) {
          normalise(row + ch.offset, std::min(ch.width, 3));
          if (ch.width == 4) row[ch.offset + 3] = row[ch.offset + 3] < 0 ? -1.0f : 1.0f;
        }
      }
      for (size_t j = 0; j < n; ++j) {
        if (find(static_cast<int32_t>(j)) == static_cast<int32_t>(i)) out.corners[fan_corner[j]] = wedge;
      }
    }
  }
  return out;
}

// A run that stops short of its target with every hard normal edge kept (a mesh whose normals part at most
// of its edges pins most of its vertices as the seams' corners) runs again from the input with the texture
// seams alone; the normals across the hard edges it gave up are then interpolated like any others. So does a
// run that reaches its target at a large error (kHardEdgeErrorFloor), which keeps the second run only if the
// hard edges cost the shape: on a VR controller of six primitives (12,483 faces at 10%) the hard edges' corners
// and seams left so little free that a part folded in, 14.7% of the diagonal against 1.2% with the texture
// seams alone (bench/README.md, Textured assets).

/// The largest collapse error (of the diagonal) above which a run with hard edges is tried without them.
constexpr double kHardEdgeErrorFloor = 0.005;

bool stopped_short(const DecimateReport& r) {
  return r.stop == StopReason::kNoLegalCollapse && r.faces_after > r.target_faces;
}

/// Whether `mesh` is in two pieces or more (faces joined by no vertex): only then can a run remove parts.
bool in_pieces(const Mesh& mesh) {
  detail::DisjointSets sets(mesh.n_vertices());
  for (auto f : mesh.faces()) {
    const int32_t first = mesh.fv_range(f).begin()->idx();
    for (auto v : mesh.fv_range(f)) sets.join(first, v.idx());
  }
  int32_t root = -1;
  for (auto f : mesh.faces()) {
    const int32_t r = sets.find(mesh.fv_range(f).begin()->idx());
    if (root < 0) root = r;
    if (r != root) return true;
  }
  return false;
}

/// Whether `without` (the same run with fewer seams) is worth the seams it gives up: it reaches the target
/// too and its largest error is under half of `with`'s.
bool seams_cost_the_shape(const DecimateReport& with, const DecimateReport& without) {
  return !stopped_short(without) && without.max_error_relative < 0.5 * with.max_error_relative;
}

// A run that, with the texture seams alone, still needs a collapse of an error above half the diagonal
// (kSeamErrorFloor) has folded a part in to reach its target: a controller of 17 separate parts, its charts
// a few faces each, lost its trigger at 10% (5.4% of the diagonal against 1.5% positions-only). Its texture
// was lost with it: at the output's samples over the sunken surface the input nearest is another part, and
// the UV error's 95th percentile was 0.74 texture widths. The run is tried again with no seam of the
// attributes kept (the caller's own seam edges still are), their values in the cost alone, and kept when the
// seams cost the shape; the transfer still knows the seams' sides, so a face on one side takes that side's
// values (that controller: 1.5% and 0.028; bench/README.md, Textured assets).

/// The largest collapse error (of the diagonal) above which a run with the texture seams is tried without.
constexpr double kSeamErrorFloor = 0.5;
}  // namespace

namespace {

/// The corner values that join the cost (DecimateOptions::corner_values): the texture coordinates, normals
/// and colours of `a`, each times its weight and the bounding-box diagonal, after the options' own. Tangents
/// follow the normals and UVs and are left out.
void add_cost_values(const Mesh& mesh, const CornerAttributes& a, DecimateOptions& o) {
  struct Pick {
    int offset, width;
    double scale;
  };
  const double diagonal = bbox_diagonal(mesh);
  std::vector<Pick> picks;
  size_t width = 0;
  for (const AttributeChannel& c : a.channels) {
    const double w = c.kind == AttributeKind::kTexcoord ? o.uv_weight
                     : c.kind == AttributeKind::kNormal ? o.normal_weight
                     : c.kind == AttributeKind::kColor  ? o.color_weight
                                                        : 0.0;
    if (!(w > 0)) continue;
    picks.push_back(Pick{c.offset, c.width, w * diagonal});
    width += static_cast<size_t>(c.width);
  }
  if (width == 0 || !(diagonal > 0)) return;
  const size_t given = o.corner_values.empty() ? 0 : o.corner_value_width;
  if (given + width > kMaxCornerValues) {
    throw OptionError("the attributes that join the cost (texture coordinates with uv_weight, normals with "
                      "normal_weight, colours with color_weight above 0" +
                      std::string(given ? ", after the corner values given" : "") + ") make " +
                      std::to_string(given + width) + " values a corner, at most " +
                      std::to_string(kMaxCornerValues) + ": set the weight of a kind to 0 to leave it out");
  }
  const size_t corners = 3 * mesh.n_faces(), stride = given + width;
  std::vector<float> values(corners * stride);
  const long n = static_cast<long>(corners);
#ifdef _OPENMP
#pragma omp parallel for schedule(static) if (n > 3 * kParallelMinElements)
#endif
  for (long cl = 0; cl < n; ++cl) {
    const size_t c = static_cast<size_t>(cl);
    float* out = values.data() + c * stride;
    if (given > 0) std::copy_n(o.corner_values.data() + c * given, given, out);
    out += given;
    const float* row = a.wedge(a.corners[c]);
    for (const Pick& p : picks) {
      for (int k = 0; k < p.width; ++k) *out++ = static_cast<float>(p.scale * row[p.offset + k]);
    }
  }
  o.corner_values = std::move(values);
  o.corner_value_width = stride;
}

}  // namespace

CornerAttributes transfer_attributes(const Mesh& input, const CornerAttributes& in,
                                     const std::vector<uint8_t>& input_seams, const Mesh& output,
                                     const DecimateReport& report) {
  const InputFaces faces = input_faces(input, in, 0);
  const InputSide side(input, in, faces, input_seams);
  return transfer_from(side, output, report);
}

DecimateReport decimate(Mesh& mesh, CornerAttributes& attributes, const DecimateOptions& options) {
  if (attributes.empty()) return decimate(mesh, options);
  // A mesh far from size 1 at a scale the quadrics hold (working_scale.hpp), the transfer's distances too.
  if (const int e = detail::working_scale_exponent(mesh); e != 0) {
    Mesh scaled = detail::scaled_copy(mesh, e);
    DecimateReport r = decimate(scaled, attributes, detail::scaled_options(options, e));
    detail::scale_points(scaled, -e);
    detail::unscale_report(r, e);
    mesh = std::move(scaled);
    return r;
  }
  // The input stays as it is until the end: the transfer reads it, and so does a run again without hard edges.
  // The runs made again hold the caller's progress where the first left it, short of 1, said at the end.
  const detail::CallProgress progress(options.progress, true);
  DecimateOptions o = options;
  o.progress = progress.span(0, 1);
  o.remove_parts = false;  // the last resort: after the hard edges, below
  const InputFaces faces = input_faces(mesh, attributes, options.threads);
  o.seam_edges = seams_with_given(mesh, attributes, faces, options, true);
  add_cost_values(mesh, attributes, o);
  std::future<std::unique_ptr<InputSide>> building = build_side_beside(mesh, attributes, faces, o.seam_edges);
  Mesh out;
  DecimateReport r = decimate(mesh, out, o);
  std::unique_ptr<InputSide> side = building.get();  // (before o changes: it reads o.seam_edges)
  const bool short_of_target = stopped_short(r);
  if (short_of_target || r.max_error_relative > kHardEdgeErrorFloor) {
    std::vector<uint8_t> texture_seams = seams_with_given(mesh, attributes, faces, options, false);
    const size_t given_up = seam_edge_count(o.seam_edges) - seam_edge_count(texture_seams);
    if (given_up > 0) {
      Mesh again;
      DecimateOptions t = o;
      t.seam_edges = std::move(texture_seams);
      DecimateReport rt = decimate(mesh, again, t);
      if (short_of_target || seams_cost_the_shape(r, rt)) {
        out = std::move(again);
        o = std::move(t);
        r = std::move(rt);
        r.hard_edges_given_up = given_up;
        side = std::make_unique<InputSide>(mesh, attributes, faces, o.seam_edges);  // the sides of the seams kept
      }
    }
  }
  if (r.max_error_relative > kSeamErrorFloor) {
    const size_t given = seam_edge_count(options.seam_edges);
    if (seam_edge_count(o.seam_edges) > given) {
      Mesh again;
      DecimateOptions t = o;
      t.seam_edges = options.seam_edges;
      DecimateReport rt = decimate(mesh, again, t);
      if (seams_cost_the_shape(r, rt)) {
        out = std::move(again);
        o = std::move(t);
        const size_t all = seam_edge_count(seams_with_given(mesh, attributes, faces, options, true));
        const size_t texture = seam_edge_count(seams_with_given(mesh, attributes, faces, options, false));
        r = std::move(rt);
        r.hard_edges_given_up = all - texture;
        r.texture_seams_given_up = texture - given;  // (`side` keeps the seams' sides for the transfer)
      }
    }
  }
  // Still short: the same run again, removing separate parts where it stops (its collapses are the same).
  if (stopped_short(r) && options.remove_parts && in_pieces(out)) {
    DecimateOptions p = o;
    p.remove_parts = true;
    Mesh again;
    DecimateReport rp = decimate(mesh, again, p);
    if (rp.parts_removed > 0) {
      rp.hard_edges_given_up = r.hard_edges_given_up;
      rp.texture_seams_given_up = r.texture_seams_given_up;
      out = std::move(again);
      r = std::move(rp);
    }
  }
  CornerAttributes carried = transfer_from(*side, out, r, options.threads);  // (they fit: seams_with_given checked)
  side.reset();
  progress.finish();  // (a cancel leaves the caller's mesh and attributes as they were)
  attributes = std::move(carried);
  mesh = std::move(out);
  return r;
}

std::vector<Lod> decimate_lods(const Mesh& mesh, const CornerAttributes& attributes, const DecimateOptions& options,
                               const std::vector<double>& ratios) {
  if (const int e = detail::working_scale_exponent(mesh); e != 0) {
    Mesh scaled = detail::scaled_copy(mesh, e);
    std::vector<Lod> lods = decimate_lods(scaled, attributes, detail::scaled_options(options, e), ratios);
    for (Lod& lod : lods) {
      detail::scale_points(lod.mesh, -e);
      detail::unscale_report(lod.report, e);
    }
    return lods;
  }
  if (ratios.empty()) throw OptionError("LODs: no ratio given");
  std::vector<size_t> targets;
  for (size_t i = 0; i < ratios.size(); ++i) {
    if (!(ratios[i] > 0 && ratios[i] < 1) || (i > 0 && !(ratios[i] < ratios[i - 1]))) {
      throw OptionError("LODs: ratios must be decreasing, each in (0, 1)");
    }
    targets.push_back(std::max<size_t>(
        1, static_cast<size_t>(std::ceil(ratios[i] * static_cast<double>(mesh.n_faces())))));
  }
  for (size_t i = 1; i < targets.size(); ++i) {
    if (targets[i] >= targets[i - 1]) throw OptionError("LODs: two ratios give the same face count");
  }
  const bool attributed = !attributes.empty();
  // One 0 -> 1 over the whole call: with attributes the chain may run again, or probe, after its first run
  // (below), and those hold the caller's progress short of 1, said at the end.
  const detail::CallProgress progress(options.progress, attributed);
  DecimateOptions o = options;
  o.progress = progress.span(0, 1);
  InputFaces faces;
  if (attributed) {
    o.remove_parts = false;  // the last resort: after the hard edges, below
    faces = input_faces(mesh, attributes, options.threads);
    o.seam_edges = seams_with_given(mesh, attributes, faces, options, true);
    add_cost_values(mesh, attributes, o);
  }
  std::vector<Lod> out;
  // The seams whose sides the transfers know: the run's own, but for a run that gave every seam up.
  const std::vector<uint8_t>* side_seams = &o.seam_edges;
  // Each level is built into its place in `out`, and its attributes are carried in its callback, which runs
  // beside the collapses of the next level.
  auto run = [&]() {
    out.clear();
    out.resize(targets.size());
    // What the transfers read of the input is built beside the collapses to the first level; the callbacks
    // run one at a time, the first takes it.
    std::future<std::unique_ptr<InputSide>> building;
    if (attributed) building = build_side_beside(mesh, attributes, faces, *side_seams);
    std::unique_ptr<InputSide> side;
    // Each level's transfer runs on a thread of its own, so that the next level is built, and the collapses
    // go on, beside it; the transfers only read the input side and write their own level.
    std::vector<std::future<void>> transfers;
    decimate_chain(
        mesh, out.back().mesh, o, targets, [&](size_t i) -> Mesh& { return out[i].mesh; },
        [&](size_t i, const Mesh&, const DecimateReport& r) {
          Lod& lod = out[i];
          lod.report = r;
          if (!attributed) return;
          if (!side) side = building.get();
          transfers.push_back(std::async(std::launch::async, [&lod, &side, &options]() {
            lod.attributes = transfer_from(*side, lod.mesh, lod.report, options.threads);
          }));
        });
    for (std::future<void>& t : transfers) t.get();  // rethrows what a transfer threw
  };
  run();
  // As decimate() with attributes: short of the deepest target with every hard edge kept, or there at a large
  // error, the whole chain runs again with the texture seams alone (kept if the hard edges cost the shape).
  const DecimateReport last = out.back().report;
  const bool short_of_target = stopped_short(last);
  if (attributed && (short_of_target || last.max_error_relative > kHardEdgeErrorFloor)) {
    std::vector<uint8_t> texture_seams = seams_with_given(mesh, attributes, faces, options, false);
    const size_t given_up = seam_edge_count(o.seam_edges) - seam_edge_count(texture_seams);
    // Short of the target the chain runs again; at a large error first the deepest level alone (the
    // collapses without the levels' transfers) says whether the hard edges cost the shape.
    bool again = short_of_target;
    if (!again && given_up > 0) {
      DecimateOptions t = o;
      t.seam_edges = texture_seams;
      t.target_faces = targets.back();
      Mesh probe;
      again = seams_cost_the_shape(last, decimate(mesh, probe, t));
    }
    if (again && given_up > 0) {
      o.seam_edges = std::move(texture_seams);
      run();
      for (Lod& lod : out) lod.report.hard_edges_given_up = given_up;
    }
  }
  // As decimate() with attributes: there at a collapse error above half the diagonal with the texture seams,
  // the deepest level alone without them says whether the chain runs again so.
  std::vector<uint8_t> kept_sides;
  const size_t given = seam_edge_count(options.seam_edges);
  if (attributed && out.back().report.max_error_relative > kSeamErrorFloor && seam_edge_count(o.seam_edges) > given) {
    DecimateOptions t = o;
    t.seam_edges = options.seam_edges;
    t.target_faces = targets.back();
    Mesh probe;
    if (seams_cost_the_shape(out.back().report, decimate(mesh, probe, t))) {
      const size_t all = seam_edge_count(seams_with_given(mesh, attributes, faces, options, true));
      const size_t texture = seam_edge_count(seams_with_given(mesh, attributes, faces, options, false));
      kept_sides = std::move(o.seam_edges);
      side_seams = &kept_sides;
      o.seam_edges = options.seam_edges;
      run();
      for (Lod& lod : out) {
        lod.report.hard_edges_given_up = all - texture;
        lod.report.texture_seams_given_up = texture - given;
      }
    }
  }
  // Still short: the chain again, removing separate parts at each level it cannot reach otherwise.
  if (attributed && options.remove_parts && stopped_short(out.back().report) && in_pieces(out.back().mesh)) {
    const size_t given_up = out.back().report.hard_edges_given_up;
    const size_t seams_given_up = out.back().report.texture_seams_given_up;
    o.remove_parts = true;
    run();
    for (Lod& lod : out) {
      lod.report.hard_edges_given_up = given_up;
      lod.report.texture_seams_given_up = seams_given_up;
    }
  }
  progress.finish();
  return out;
}

}  // namespace basin
