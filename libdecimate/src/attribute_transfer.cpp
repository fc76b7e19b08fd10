// Seams from per-corner attributes, and the output's attributes from the input surface, one side of every
// seam at a time.
#include "basin/attribute_transfer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <queue>

#include "basin/error.hpp"

namespace basin {

namespace {

constexpr double kSameDirection = 0.99985;  // cos 1 degree
constexpr double kFlatDirection = 0.9994;  // cos 2 degrees
constexpr double kCloseDirection = 0.9986;  // cos 3 degrees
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

/// Best-first search over the input faces reachable from a start face without crossing a seam, nearest
/// first, for the closest point to a query.
class SideSearch {
 public:
  SideSearch(const Mesh& mesh, const std::vector<FaceCorners>& fc, const std::vector<uint8_t>& seams)
      : mesh_(mesh), fc_(fc), mark_(mesh.n_faces(), 0) {
    // Per face, its three neighbours across edges that are neither seams nor borders (-1 where none).
    across_.assign(3 * mesh.n_faces(), -1);
    for (auto f : mesh.faces()) {
      for (auto h : mesh.fh_range(f)) {
        const int k = corner_of(fc[f.idx()], mesh.from_vertex_handle(h).idx());
        const auto e = mesh.edge_handle(h);
        if (k < 0 || mesh.is_boundary(e) || is_seam(mesh, fc, seams, e)) continue;
        across_[3 * f.idx() + k] = mesh.opposite_face_handle(h).idx();
      }
    }
  }

  /// The closest face to p reachable from `start`, with p's barycentric weights on it.
  int32_t closest(const Vec3& p, int32_t start, double w[3]) {
    if (++epoch_ == 0) {
      std::fill(mark_.begin(), mark_.end(), 0);
      epoch_ = 1;
    }
    using Item = std::pair<double, int32_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
    auto push = [&](int32_t f) {
      if (f < 0 || mark_[f] == epoch_) return;
      mark_[f] = epoch_;
      double tw[3];
      queue.emplace(distance(p, f, tw), f);
    };
    push(start);
    double best = std::numeric_limits<double>::infinity();
    int32_t best_face = start;
    int popped = 0;
    while (!queue.empty()) {
      const auto [d, f] = queue.top();
      queue.pop();
      // The faces left are all further than the closest point found by more than its own distance: the
      // surface around it has been seen. (A cap bounds the search on a mesh of slivers.)
      if (d > 4 * best + 1e-30 || ++popped > kMaxFaces) break;
      if (d < best) {
        best = d;
        best_face = f;
      }
      for (int k = 0; k < 3; ++k) push(across_[3 * f + k]);
    }
    distance(p, best_face, w);
    return best_face;
  }

 private:
  static constexpr int kMaxFaces = 4096;

  double distance(const Vec3& p, int32_t f, double w[3]) const {
    const FaceCorners& c = fc_[f];
    using VH = Mesh::VertexHandle;
    return closest_on_triangle(p, mesh_.point(VH(c.v[0])), mesh_.point(VH(c.v[1])), mesh_.point(VH(c.v[2])), w);
  }

  const Mesh& mesh_;
  const std::vector<FaceCorners>& fc_;
  std::vector<int32_t> across_;
  std::vector<uint32_t> mark_;
  uint32_t epoch_ = 0;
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

/// Per face: whether it is flat-shaded, every corner's normal (the first NORMAL channel) its own face's
/// normal within a couple of degrees. Between two flat faces a normal difference is the faceting of a
/// flat-shaded mesh, not a hard edge to keep: the output's flat faces get their own face normals again.
/// Empty when there is no normal channel.
std::vector<uint8_t> flat_faces(const Mesh& mesh, const std::vector<FaceCorners>& fc, const CornerAttributes& a) {
  const AttributeChannel* nc = nullptr;
  for (const AttributeChannel& c : a.channels) {
    if (c.kind == AttributeKind::kNormal && c.width >= 3 && !nc) nc = &c;
  }
  if (!nc) return {};
  std::vector<uint8_t> flat(mesh.n_faces(), 0);
  for (auto f : mesh.faces()) {
    const Vec3 n = face_normal(mesh, fc[f.idx()]);
    if (n.sqrnorm() == 0) continue;
    bool all = true;
    for (int k = 0; k < 3 && all; ++k) {
      const float* x = a.wedge(a.corners[3 * f.idx() + k]) + nc->offset;
      const double l = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
      all = l > 0 && (n[0] * x[0] + n[1] * x[1] + n[2] * x[2]) >= kFlatDirection * l;
    }
    flat[f.idx()] = all;
  }
  return flat;
}

}  // namespace

namespace {

/// seam_edges_of, with or without the seams of the normals and tangents (hard edges).
std::vector<uint8_t> seams_of(const Mesh& mesh, const CornerAttributes& a, bool hard_edges) {
  check_fits(mesh, a, "attributes");
  const std::vector<FaceCorners> fc = corners_of(mesh);
  std::vector<uint8_t> seams(mesh.n_faces(), 0);
  const std::vector<uint8_t> flat = flat_faces(mesh, fc, a);
  // Per channel and vertex: whether its corners hold two values or more (it is split).
  const size_t nc = a.channels.size(), nv = mesh.n_vertices();
  std::vector<uint8_t> split(nc * nv, 0);
  std::vector<int32_t> first(nv, -1);
  for (size_t c = 0; c < nc; ++c) {
    std::fill(first.begin(), first.end(), -1);
    for (size_t f = 0; f < mesh.n_faces(); ++f) {
      for (int k = 0; k < 3; ++k) {
        const int32_t v = fc[f].v[k], w = a.corners[3 * f + k];
        if (first[v] < 0) {
          first[v] = w;
        } else if (!same_channel(a, a.channels[c], first[v], w)) {
          split[c * nv + static_cast<size_t>(v)] = 1;
        }
      }
    }
  }
  for (auto e : mesh.edges()) {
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
    bool seam = false;
    const bool faceted = !flat.empty() && flat[f0] && flat[f1];
    for (size_t ci = 0; ci < nc; ++ci) {
      const AttributeChannel& c = a.channels[ci];
      if ((faceted || !hard_edges) && (c.kind == AttributeKind::kNormal || c.kind == AttributeKind::kTangent)) {
        continue;
      }
      const bool at_u = !same_channel(a, c, wu0, wu1), at_v = !same_channel(a, c, wv0, wv1);
      const bool directional = c.kind == AttributeKind::kNormal || c.kind == AttributeKind::kTangent;
      const bool both_split = split[ci * nv + static_cast<size_t>(u)] && split[ci * nv + static_cast<size_t>(v)];
      if (directional ? (at_u && at_v) : ((at_u || at_v) && both_split)) seam = true;
    }
    if (!seam) continue;
    seams[f0] |= bit_of(mesh, fc, h0);
    seams[f1] |= bit_of(mesh, fc, h1);
  }
  return seams;
}

size_t edges_of(const std::vector<uint8_t>& seams) {
  size_t n = 0;
  for (uint8_t b : seams) n += (b & 1u) + ((b >> 1) & 1u) + ((b >> 2) & 1u);
  return n / 2;  // each seam edge is seen from both its faces
}

}  // namespace

std::vector<uint8_t> seam_edges_of(const Mesh& mesh, const CornerAttributes& a) { return seams_of(mesh, a, true); }

CornerAttributes transfer_attributes(const Mesh& input, const CornerAttributes& in,
                                     const std::vector<uint8_t>& input_seams, const Mesh& output,
                                     const DecimateReport& report) {
  check_fits(input, in, "attributes");
  if (report.source_face.size() != output.n_faces()) {
    throw OptionError("transfer_attributes: the report's source faces do not match the output mesh");
  }
  const std::vector<FaceCorners> in_fc = corners_of(input), out_fc = corners_of(output);
  SideSearch search(input, in_fc, input_seams);
  const int stride = in.stride;
  const size_t nf = output.n_faces();
  // An output face is flat-shaded where the input face it was is: its normals are its own face normal.
  const std::vector<uint8_t> in_flat = flat_faces(input, in_fc, in);
  std::vector<uint8_t> flat;
  if (!in_flat.empty()) {
    flat.assign(nf, 0);
    for (size_t f = 0; f < nf; ++f) {
      const int32_t g = report.source_face[f];
      if (g >= 0 && static_cast<size_t>(g) < in_flat.size()) flat[f] = in_flat[static_cast<size_t>(g)];
    }
  }

  // Each output corner's values at its point of the input surface, on its own side of the seams.
  std::vector<float> corner_values(3 * nf * static_cast<size_t>(stride), 0.0f);
  for (auto f : output.faces()) {
    const int32_t start = report.source_face[f.idx()];
    if (start < 0 || static_cast<size_t>(start) >= input.n_faces()) {
      throw OptionError("transfer_attributes: source face " + std::to_string(start) + " is not an input face");
    }
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = output.point(Mesh::VertexHandle(out_fc[f.idx()].v[k]));
      double w[3];
      const int32_t g = search.closest(p, start, w);
      float* out = corner_values.data() + (3 * static_cast<size_t>(f.idx()) + k) * static_cast<size_t>(stride);
      for (int j = 0; j < 3; ++j) {
        const float* src = in.wedge(in.corners[3 * g + j]);
        for (int i = 0; i < stride; ++i) out[i] += static_cast<float>(w[j] * src[i]);
      }
    }
    if (!flat.empty() && flat[f.idx()]) {
      const Vec3 n = face_normal(output, out_fc[f.idx()]);
      for (const AttributeChannel& ch : in.channels) {
        if (ch.kind != AttributeKind::kNormal || ch.width < 3) continue;
        for (int k = 0; k < 3; ++k) {
          float* x = corner_values.data() + (3 * static_cast<size_t>(f.idx()) + k) * static_cast<size_t>(stride) +
                     ch.offset;
          x[0] = static_cast<float>(n[0]), x[1] = static_cast<float>(n[1]), x[2] = static_cast<float>(n[2]);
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
        if (ch.kind == AttributeKind::kNormal) normalise(row + ch.offset, std::min(ch.width, 3));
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
// seams alone; the normals across the hard edges it gave up are then interpolated like any others.
DecimateReport decimate(Mesh& mesh, CornerAttributes& attributes, const DecimateOptions& options) {
  if (attributes.empty()) return decimate(mesh, options);
  if (!options.seam_edges.empty() && options.seam_edges.size() != mesh.n_faces()) {
    throw OptionError("seam edges: " + std::to_string(options.seam_edges.size()) + " face masks for " +
                      std::to_string(mesh.n_faces()) + " faces");
  }
  auto with_given = [&options](std::vector<uint8_t> seams) {
    for (size_t f = 0; f < options.seam_edges.size(); ++f) seams[f] |= options.seam_edges[f];
    return seams;
  };
  const Mesh input = mesh;
  DecimateOptions o = options;
  o.seam_edges = with_given(seam_edges_of(mesh, attributes));
  DecimateReport r = decimate(mesh, o);
  if (r.stop == StopReason::kNoLegalCollapse && r.faces_after > r.target_faces) {
    std::vector<uint8_t> texture_seams = with_given(seams_of(input, attributes, false));
    const size_t given_up = edges_of(o.seam_edges) - edges_of(texture_seams);
    if (given_up > 0) {
      mesh = input;
      o.seam_edges = std::move(texture_seams);
      r = decimate(mesh, o);
      r.hard_edges_given_up = given_up;
    }
  }
  attributes = transfer_attributes(input, attributes, o.seam_edges, mesh, r);
  return r;
}

}  // namespace basin
