#pragma once
// The decimator's first stage: the mesh as compact arrays (positions, triangle corners, and every vertex's
// list of faces in one pool) and the edge collapse on them. It decides nothing; the other stages read it, and
// only CollapseMesh::collapse changes it. Conversion from basin::Mesh at the start and back at the end.
#include <cstdint>
#include <vector>

#include "basin/decimate.hpp"
#include "basin/mesh.hpp"

namespace basin::detail {

inline constexpr double kPi = 3.14159265358979323846;

inline Vec3 cross(const Vec3& u, const Vec3& v) {
  return Vec3(u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]);
}
inline double dot(const Vec3& u, const Vec3& v) {
  return u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
}
inline Vec3 sub(const Vec3& u, const Vec3& v) {
  return Vec3(u[0] - v[0], u[1] - v[1], u[2] - v[2]);
}

/// A hint only: what it fetches may change before it is used.
template <class T>
inline void prefetch(const T* p) {
#if defined(__GNUC__) || defined(__clang__)
  __builtin_prefetch(p);
#else
  (void)p;
#endif
}

/// How a collapse of edge (a, b), a < b, places the survivor.
enum class Move : uint8_t {
  kAToB,  ///< a is removed, b stays where it is
  kBToA,  ///< b is removed, a stays
  kFree,  ///< b is removed, a moves to a new point (both endpoints interior)
};

/// A vertex's live faces, in the order they joined its list.
struct FaceRange {
  const int32_t* b;
  const int32_t* e;
  const int32_t* begin() const { return b; }
  const int32_t* end() const { return e; }
};

class CollapseMesh {
 public:
  explicit CollapseMesh(const Mesh& mesh);

  size_t vertex_count() const { return pos_.size(); }
  size_t face_count() const { return face_alive_.size(); }  ///< live or not: face indices stay the input's
  size_t live_faces() const { return live_faces_; }
  bool face_alive(int32_t f) const { return face_alive_[f] != 0; }
  bool vertex_alive(int32_t v) const { return vertex_alive_[v] != 0; }
  const Vec3& position(int32_t v) const { return pos_[v]; }
  /// The three corners of face f (of a dead face, the corners it had when it died).
  const int32_t* corners(int32_t f) const { return &tri_[3 * f]; }
  FaceRange faces(int32_t v) const {
    const int32_t* p = pool_.data() + list_begin_[v];
    return {p, p + list_size_[v]};
  }

  bool has_vertex(int32_t f, int32_t v) const {
    return tri_[3 * f] == v || tri_[3 * f + 1] == v || tri_[3 * f + 2] == v;
  }
  /// Face f's corner that is neither u nor v.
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
  /// The bit of edge (u, v) in a per-face edge mask: bit k for corners k and k + 1 (0 if f does not hold it).
  uint8_t edge_bit(int32_t f, int32_t u, int32_t v) const {
    for (int k = 0; k < 3; ++k) {
      const int32_t p = tri_[3 * f + k], q = tri_[3 * f + (k + 1) % 3];
      if ((p == u && q == v) || (p == v && q == u)) return static_cast<uint8_t>(1u << k);
    }
    return 0;
  }
  /// Twice the area times the unit normal of face f.
  Vec3 face_cross(int32_t f) const {
    const Vec3& p0 = pos_[tri_[3 * f]];
    return cross(sub(pos_[tri_[3 * f + 1]], p0), sub(pos_[tri_[3 * f + 2]], p0));
  }

  /// `gone` disappears into `keep`, which moves to p: the faces on the edge die, gone's others take keep.
  void collapse(int32_t gone, int32_t keep, const Vec3& p);
  /// Live face f dies on its own (a whole separate part goes); a corner left with no face dies with it.
  void remove_face(int32_t f);

  /// Writes the live part to `mesh` (survivors in input order), with what travels along into `r`
  /// (source_vertex, source_face, face_labels, vertex_labels, seam_edges: `face_seam` per input face, in this
  /// mesh's corner order, rewritten to the output faces' own corner order).
  void write(Mesh& mesh, const std::vector<int32_t>& face_label, const std::vector<int32_t>& vertex_label,
             const std::vector<uint8_t>& face_seam, DecimateReport& r) const;

  /// The live part as write() takes it, copied out so that building the mesh (the slow half of write) can
  /// run elsewhere while the collapses go on.
  struct Snapshot {
    MeshArrays arrays;
    std::vector<int32_t> source_vertex, source_face, face_labels, vertex_labels;
    std::vector<uint8_t> face_seam;  ///< per output face, in the snapshot's corner order
  };
  Snapshot take(const std::vector<int32_t>& face_label, const std::vector<int32_t>& vertex_label,
                const std::vector<uint8_t>& face_seam) const;
  /// The mesh of a snapshot, with what travels along into `r`.
  static void build(Snapshot&& snap, Mesh& mesh, DecimateReport& r);

  void prefetch_vertex(int32_t v) const {
    prefetch(&list_begin_[v]);
    prefetch(&list_size_[v]);
    prefetch(&pos_[v]);
  }
  void prefetch_list(int32_t v) const { prefetch(pool_.data() + list_begin_[v]); }
  void prefetch_corners(int32_t f) const { prefetch(&tri_[3 * f]); }

 private:
  void remove_from_list(int32_t v, int32_t f);

  std::vector<Vec3> pos_;
  std::vector<int32_t> tri_;
  std::vector<uint8_t> face_alive_, vertex_alive_;
  size_t live_faces_ = 0;
  /// Vertex -> faces lists in one pool; a list that outgrows its capacity moves to the end of the pool.
  std::vector<int32_t> pool_;
  std::vector<uint32_t> list_begin_, list_size_, list_cap_;
};

}  // namespace basin::detail
