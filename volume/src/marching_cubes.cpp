// Marching cubes with a case table derived in code and the asymptotic decider on ambiguous faces (see
// extract_isosurface in volume.hpp for the contract and why this gives closed, manifold meshes).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "basin/error.hpp"
#include "basin/volume.hpp"

namespace basin {

namespace {

// Cube conventions. Corner c sits at offset (c & 1, (c >> 1) & 1, (c >> 2) & 1). Edge a * 4 + (bu | bv << 1)
// runs along axis a from the corner with bit a clear and bits u = (a+1)%3, v = (a+2)%3 set to bu, bv. Face 2a
// + s is the side where bit a equals s.
constexpr int kCases = 256;
constexpr int kDecisions = 64;  // one bit per face: 1 = the inside corners of an ambiguous face are connected

int edge_between(int p, int q) {
  const int diff = p ^ q;
  const int a = diff == 1 ? 0 : diff == 2 ? 1 : 2;
  const int low = p & q;
  const int u = (a + 1) % 3, v = (a + 2) % 3;
  return a * 4 + (((low >> u) & 1) | (((low >> v) & 1) << 1));
}

// The face's corners counter-clockwise seen from outside the cube: (u, v) = (0,0), (1,0), (1,1), (0,1) is
// counter-clockwise seen from +a because u x v = a for the cyclic order; the s = 0 side looks from -a.
std::array<int, 4> face_corners(int face) {
  const int a = face / 2, s = face % 2, u = (a + 1) % 3, v = (a + 2) % 3;
  const int uv[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  std::array<int, 4> c{};
  for (int k = 0; k < 4; ++k) c[k] = (s << a) | (uv[k][0] << u) | (uv[k][1] << v);
  if (s == 0) std::swap(c[1], c[3]);
  return c;
}

bool face_ambiguous(int cube_case, const std::array<int, 4>& c) {
  const bool i0 = (cube_case >> c[0]) & 1, i1 = (cube_case >> c[1]) & 1;
  const bool i2 = (cube_case >> c[2]) & 1, i3 = (cube_case >> c[3]) & 1;
  return i0 == i2 && i1 == i3 && i0 != i1;
}

struct CaseTable {
  std::array<uint8_t, kCases> ambiguous_faces{};  // bit f: face f is ambiguous in this case
  std::vector<uint32_t> offset;                   // (case * 64 + decisions) -> its first loop record
  // Loop records: length n, 1 if fanned from a centroid vertex (else from its first vertex), n cube edges
  // counter-clockwise around the inside seen from outside the cube.
  std::vector<int8_t> loops;

  // Traces the inside/outside boundary on each face as directed segments exit -> entry (walking the face
  // counter-clockwise from outside, "exit" is where an inside corner is followed by an outside one); the
  // inside then lies on the segment's left. Every crossed cube edge is an exit on one of its two faces and an
  // entry on the other, so the segments form disjoint loops. The cell across a face sees the same segments
  // reversed, which is what makes neighbouring triangles agree on orientation.
  void add_entry(int cube_case, int decisions) {
    std::array<int, 12> next;
    next.fill(-1);
    for (int f = 0; f < 6; ++f) {
      const std::array<int, 4> c = face_corners(f);
      bool in[4];
      for (int k = 0; k < 4; ++k) in[k] = (cube_case >> c[k]) & 1;
      int crossings = 0;
      for (int k = 0; k < 4; ++k) crossings += in[k] != in[(k + 1) % 4];
      for (int k = 0; k < 4; ++k) {
        if (!in[k] || in[(k + 1) % 4]) continue;  // k is an exit: edge (c[k], c[k+1]) goes inside -> outside
        const int exit_edge = edge_between(c[k], c[(k + 1) % 4]);
        int entry;  // index k' of the entry edge (c[k'], c[k'+1])
        if (crossings == 2) {
          entry = 0;
          for (int m = 0; m < 4; ++m) {
            if (!in[m] && in[(m + 1) % 4]) entry = m;
          }
        } else {
          // Ambiguous face: separated inside corners pair the exit with the entry just before it (cutting off
          // the inside corner c[k]); connected ones with the entry just after it (cutting off outside
          // c[k+1]).
          entry = ((decisions >> f) & 1) ? (k + 1) % 4 : (k + 3) % 4;
        }
        next[exit_edge] = edge_between(c[entry], c[(entry + 1) % 4]);
      }
    }
    // A loop that runs through both segments of one ambiguous face must not be fanned: a fan chord between
    // two of that face's four vertices could be the very chord the neighbouring cell draws across the same
    // face, and that edge would then have four triangles. Such loops get a vertex at their centroid instead,
    // fanned from there, so every triangle edge is a loop segment or runs to a vertex of this cell alone.
    std::array<int, 12> face_of_segment_a{}, face_of_segment_b{};  // the two faces of each cube edge
    for (int e = 0; e < 12; ++e) {
      const int a = e / 4, u = (a + 1) % 3, v = (a + 2) % 3;
      face_of_segment_a[e] = 2 * u + (e & 1);
      face_of_segment_b[e] = 2 * v + ((e >> 1) & 1);
    }
    std::array<bool, 12> used{};
    for (int start = 0; start < 12; ++start) {
      if (next[start] < 0 || used[start]) continue;
      std::vector<int> loop;
      for (int e = start; !used[e]; e = next[e]) {
        used[e] = true;
        loop.push_back(e);
      }
      std::array<int, 6> segments_on_face{};
      for (int e : loop) {
        // The segment e -> next[e] lies on the face both edges belong to.
        const int n = next[e];
        const int f =
            (face_of_segment_a[e] == face_of_segment_a[n] || face_of_segment_a[e] == face_of_segment_b[n])
                ? face_of_segment_a[e]
                : face_of_segment_b[e];
        ++segments_on_face[f];
      }
      const bool centroid = *std::max_element(segments_on_face.begin(), segments_on_face.end()) > 1;
      loops.push_back(static_cast<int8_t>(loop.size()));
      loops.push_back(centroid ? 1 : 0);
      for (int e : loop) loops.push_back(static_cast<int8_t>(e));
    }
  }

  CaseTable() {
    offset.assign(kCases * kDecisions + 1, 0);
    for (int cc = 0; cc < kCases; ++cc) {
      for (int f = 0; f < 6; ++f) {
        if (face_ambiguous(cc, face_corners(f))) ambiguous_faces[cc] |= static_cast<uint8_t>(1 << f);
      }
      for (int d = 0; d < kDecisions; ++d) {
        offset[cc * kDecisions + d] = static_cast<uint32_t>(loops.size());
        if ((d & ~ambiguous_faces[cc]) == 0) add_entry(cc, d);  // other decision bits never occur
      }
    }
    offset[kCases * kDecisions] = static_cast<uint32_t>(loops.size());
  }
};

const CaseTable& case_table() {
  static const CaseTable table;
  return table;
}

struct EdgeInfo {
  int axis, dx, dy, dz;  // axis and offset of the edge's low corner
};

std::array<EdgeInfo, 12> edge_infos() {
  std::array<EdgeInfo, 12> info{};
  for (int e = 0; e < 12; ++e) {
    const int a = e / 4, u = (a + 1) % 3, v = (a + 2) % 3;
    int d[3] = {0, 0, 0};
    d[u] = e & 1;
    d[v] = (e >> 1) & 1;
    info[e] = {a, d[0], d[1], d[2]};
  }
  return info;
}

// The grid seen with one layer of virtual outside samples around it (extended index = real index + 1), so a
// solid touching the border is capped and the surface stays closed.
class Extractor {
 public:
  Extractor(const Volume& v, const IsosurfaceOptions& o)
      : vol_(v),
        iso_(o.iso),
        sign_(o.inside == Inside::kAbove ? 1.0 : -1.0),
        nx_(v.dims[0] + 2),
        ny_(v.dims[1] + 2),
        nz_(v.dims[2] + 2) {}

  Isosurface run() {
    const CaseTable& table = case_table();
    const std::array<EdgeInfo, 12> info = edge_infos();
    const size_t layer = static_cast<size_t>(nx_) * ny_;
    std::vector<uint8_t> inside[2] = {std::vector<uint8_t>(layer), std::vector<uint8_t>(layer)};
    std::vector<int32_t> xe[2] = {std::vector<int32_t>(layer), std::vector<int32_t>(layer)};
    std::vector<int32_t> ye[2] = {std::vector<int32_t>(layer), std::vector<int32_t>(layer)};
    std::vector<int32_t> ze(layer);
    fill_inside(0, inside[0]);
    std::fill(xe[0].begin(), xe[0].end(), -1);
    std::fill(ye[0].begin(), ye[0].end(), -1);
    for (int k = 0; k + 1 < nz_; ++k) {
      const int lo = k & 1, hi = lo ^ 1;
      fill_inside(k + 1, inside[hi]);
      std::fill(xe[hi].begin(), xe[hi].end(), -1);
      std::fill(ye[hi].begin(), ye[hi].end(), -1);
      std::fill(ze.begin(), ze.end(), -1);
      for (int j = 0; j + 1 < ny_; ++j) {
        for (int i = 0; i + 1 < nx_; ++i) {
          const size_t p = static_cast<size_t>(i) + static_cast<size_t>(nx_) * j;
          const int cc = inside[lo][p] | inside[lo][p + 1] << 1 | inside[lo][p + nx_] << 2 |
                         inside[lo][p + nx_ + 1] << 3 | inside[hi][p] << 4 | inside[hi][p + 1] << 5 |
                         inside[hi][p + nx_] << 6 | inside[hi][p + nx_ + 1] << 7;
          if (cc == 0 || cc == 255) continue;
          int decisions = 0;
          const int amb = table.ambiguous_faces[cc];
          if (amb) decisions = decide(amb, i, j, k);
          const uint32_t b = table.offset[cc * kDecisions + decisions],
                         e = table.offset[cc * kDecisions + decisions + 1];
          for (uint32_t t = b; t < e;) {
            const int n = table.loops[t], centroid = table.loops[t + 1];
            t += 2;
            int32_t ids[12];
            for (int m = 0; m < n; ++m, ++t) {
              const EdgeInfo& ei = info[table.loops[t]];
              const int ci = i + ei.dx, cj = j + ei.dy, ck = k + ei.dz;
              const size_t q = static_cast<size_t>(ci) + static_cast<size_t>(nx_) * cj;
              int32_t& id = ei.axis == 0 ? xe[ck & 1][q] : ei.axis == 1 ? ye[ck & 1][q] : ze[q];
              if (id < 0) id = add_vertex(ci, cj, ck, ei.axis);
              ids[m] = id;
            }
            emit_loop(ids, n, centroid != 0);
          }
        }
      }
    }
    return std::move(out_);
  }

 private:
  // The loop runs counter-clockwise around the inside as seen from outside the cube, so a fan in loop order
  // faces the inside; it is emitted reversed, with normals pointing out of the solid.
  void emit_loop(const int32_t* ids, int n, bool centroid) {
    std::vector<int32_t>& tri = out_.arrays.triangles;
    if (!centroid) {
      for (int m = 1; m + 1 < n; ++m) tri.insert(tri.end(), {ids[0], ids[m + 1], ids[m]});
      return;
    }
    std::vector<double>& pos = out_.arrays.positions;
    double c[3] = {0, 0, 0};
    for (int m = 0; m < n; ++m)
      for (int a = 0; a < 3; ++a) c[a] += pos[3 * static_cast<size_t>(ids[m]) + a] / n;
    const auto centre = static_cast<int32_t>(pos.size() / 3);
    pos.insert(pos.end(), {c[0], c[1], c[2]});
    for (int m = 0; m < n; ++m) tri.insert(tri.end(), {centre, ids[(m + 1) % n], ids[m]});
  }
  bool is_virtual(int i, int j, int k) const {
    return i == 0 || j == 0 || k == 0 || i == nx_ - 1 || j == ny_ - 1 || k == nz_ - 1;
  }
  // Signed distance-like value: > 0 inside the solid.
  double f(int i, int j, int k) const {
    if (is_virtual(i, j, k)) return -1.0;
    return sign_ * (static_cast<double>(vol_.at(i - 1, j - 1, k - 1)) - iso_);
  }
  void fill_inside(int k, std::vector<uint8_t>& in) const {
    for (int j = 0; j < ny_; ++j) {
      for (int i = 0; i < nx_; ++i)
        in[static_cast<size_t>(i) + static_cast<size_t>(nx_) * j] = f(i, j, k) > 0;
    }
  }
  // Asymptotic decider on each ambiguous face of cell (i, j, k): the bilinear interpolant's saddle is inside
  // iff fa fc > fb fd (a, c the inside diagonal). It reads only the face's four samples, so both cells that
  // share a face decide alike; products commute, so the corner order each cell lists does not matter.
  int decide(int amb, int i, int j, int k) const {
    int d = 0;
    for (int face = 0; face < 6; ++face) {
      if (!((amb >> face) & 1)) continue;
      const std::array<int, 4> c = face_corners(face);
      double v[4];
      for (int m = 0; m < 4; ++m) v[m] = f(i + (c[m] & 1), j + ((c[m] >> 1) & 1), k + ((c[m] >> 2) & 1));
      const bool first_inside = v[0] > 0;
      const double in_prod = first_inside ? v[0] * v[2] : v[1] * v[3];
      const double out_prod = first_inside ? v[1] * v[3] : v[0] * v[2];
      if (in_prod > out_prod) d |= 1 << face;
    }
    return d;
  }
  int32_t add_vertex(int i, int j, int k, int axis) {
    int hi[3] = {i, j, k};
    ++hi[axis];
    double t = 0.5;  // a cap vertex: half a spacing outside the grid
    if (is_virtual(i, j, k) || is_virtual(hi[0], hi[1], hi[2])) {
      ++out_.border_vertices;
    } else {
      const double f0 = f(i, j, k), f1 = f(hi[0], hi[1], hi[2]);
      t = f0 / (f0 - f1);  // signs differ, so t is in [0, 1] unless a sample is NaN
      t = std::isfinite(t) ? std::min(std::max(t, kMinT), 1.0 - kMinT) : 0.5;  // NaN samples: the midpoint
    }
    const int idx[3] = {i - 1, j - 1, k - 1};
    for (int a = 0; a < 3; ++a) {
      out_.arrays.positions.push_back(vol_.origin[a] + vol_.spacing[a] * (idx[a] + (a == axis ? t : 0.0)));
    }
    return static_cast<int32_t>(out_.arrays.positions.size() / 3 - 1);
  }

  static constexpr double kMinT = 1e-3;
  const Volume& vol_;
  double iso_, sign_;
  int nx_, ny_, nz_;
  Isosurface out_;
};

}  // namespace

Isosurface extract_isosurface(const Volume& volume, const IsosurfaceOptions& options) {
  for (int a = 0; a < 3; ++a) {
    if (volume.dims[a] < 2) throw OptionError("volume must have at least 2 samples along every axis");
  }
  if (volume.values.size() != volume.size()) throw OptionError("volume holds the wrong number of samples");
  if (!std::isfinite(options.iso)) throw OptionError("iso-value must be finite");
  return Extractor(volume, options).run();
}

}  // namespace basin
