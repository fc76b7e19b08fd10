#include "basin/mesh.hpp"

#include <OpenMesh/Core/System/omstream.hh>

#include <array>
#include <cmath>
#include <map>
#include <set>
#include <string>

#include "basin/error.hpp"

namespace basin {

namespace {
// OpenMesh reports refused faces on its error stream; libraries never print, so it is muted while we build
// and the refusals are counted instead.
struct MuteOpenMesh {
  bool was_enabled;
  MuteOpenMesh() : was_enabled(omerr().is_enabled()) { omerr().disable(); }
  ~MuteOpenMesh() {
    if (was_enabled) omerr().enable();
  }
};
}  // namespace

Mesh from_arrays(const MeshArrays& arrays, BuildReport* report) {
  if (arrays.positions.size() % 3 != 0) throw MeshError("positions length is not a multiple of 3");
  if (arrays.triangles.size() % 3 != 0) throw MeshError("triangle index count is not a multiple of 3");
  const size_t nv = arrays.vertex_count();
  for (size_t i = 0; i < arrays.positions.size(); ++i) {
    if (!std::isfinite(arrays.positions[i])) {
      throw MeshError("vertex " + std::to_string(i / 3) + " has a NaN or infinite coordinate");
    }
  }
  for (size_t i = 0; i < arrays.triangles.size(); ++i) {
    const int32_t v = arrays.triangles[i];
    if (v < 0 || static_cast<size_t>(v) >= nv) {
      throw MeshError("face " + std::to_string(i / 3) + " uses vertex index " + std::to_string(v) + ", out of range 0.." +
                      std::to_string(nv == 0 ? 0 : nv - 1));
    }
  }
  BuildReport local;
  BuildReport& r = report ? *report : local;
  r = BuildReport{};
  r.faces_in = arrays.face_count();

  Mesh mesh;
  mesh.reserve(nv, nv + arrays.face_count(), arrays.face_count());
  for (size_t i = 0; i < nv; ++i) {
    mesh.add_vertex(Vec3(arrays.positions[3 * i], arrays.positions[3 * i + 1], arrays.positions[3 * i + 2]));
  }
  MuteOpenMesh mute;
  for (size_t f = 0; f < arrays.face_count(); ++f) {
    const int32_t a = arrays.triangles[3 * f], b = arrays.triangles[3 * f + 1], c = arrays.triangles[3 * f + 2];
    if (a == b || b == c || a == c) {
      ++r.degenerate_faces;
      r.skipped_faces.push_back(static_cast<int32_t>(f));
      continue;
    }
    const auto fh = mesh.add_face(Mesh::VertexHandle(a), Mesh::VertexHandle(b), Mesh::VertexHandle(c));
    if (!fh.is_valid()) {
      ++r.nonmanifold_faces;
      r.skipped_faces.push_back(static_cast<int32_t>(f));
      continue;
    }
    ++r.faces_added;
  }
  mesh.update_face_normals();
  return mesh;
}

Mesh from_arrays_with_faces(const MeshArrays& arrays, BuildReport& report) {
  Mesh mesh = from_arrays(arrays, &report);
  if (mesh.n_faces() == 0) {
    throw MeshError("no face is left: all " + std::to_string(report.faces_in) +
                    " faces have a repeated index or are non-manifold");
  }
  return mesh;
}

std::vector<int32_t> values_of_added_faces(const std::vector<int32_t>& input_face_values, const BuildReport& report) {
  if (input_face_values.size() != report.faces_in) {
    throw MeshError(std::to_string(input_face_values.size()) + " per-face values for " +
                    std::to_string(report.faces_in) + " faces");
  }
  std::vector<int32_t> out;
  out.reserve(report.faces_added);
  size_t next = 0;  // skipped_faces is ascending
  for (size_t f = 0; f < input_face_values.size(); ++f) {
    if (next < report.skipped_faces.size() && static_cast<size_t>(report.skipped_faces[next]) == f) {
      ++next;
    } else {
      out.push_back(input_face_values[f]);
    }
  }
  return out;
}

std::vector<int32_t> values_of_input_faces(const std::vector<int32_t>& mesh_face_values, const BuildReport& report,
                                           int32_t skipped) {
  if (mesh_face_values.size() != report.faces_added) {
    throw MeshError(std::to_string(mesh_face_values.size()) + " per-face values for a mesh of " +
                    std::to_string(report.faces_added) + " faces");
  }
  std::vector<int32_t> out(report.faces_in, skipped);
  size_t next = 0, k = 0;
  for (size_t f = 0; f < out.size(); ++f) {
    if (next < report.skipped_faces.size() && static_cast<size_t>(report.skipped_faces[next]) == f) {
      ++next;
    } else {
      out[f] = mesh_face_values[k++];
    }
  }
  return out;
}

MeshArrays to_arrays(const Mesh& mesh) {
  MeshArrays a;
  a.positions.reserve(3 * mesh.n_vertices());
  for (auto v : mesh.vertices()) {
    const Vec3& p = mesh.point(v);
    a.positions.insert(a.positions.end(), {p[0], p[1], p[2]});
  }
  a.triangles.reserve(3 * mesh.n_faces());
  for (auto f : mesh.faces()) {
    for (auto v : mesh.fv_range(f)) a.triangles.push_back(static_cast<int32_t>(v.idx()));
  }
  return a;
}

namespace {
/// The bounding box's extent per axis (0 for an empty mesh).
Vec3 bbox_sides(const Mesh& mesh) {
  if (mesh.n_vertices() == 0) return Vec3(0.0);
  Vec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
  for (auto v : mesh.vertices()) {
    lo.minimize(mesh.point(v));
    hi.maximize(mesh.point(v));
  }
  return hi - lo;
}
}  // namespace

double bbox_diagonal(const Mesh& mesh) {
  return bbox_sides(mesh).norm();
}

double bbox_largest_side(const Mesh& mesh) {
  return bbox_sides(mesh).max();
}

double face_area(const Mesh& mesh, Mesh::FaceHandle f) {
  auto h = mesh.halfedge_handle(f);
  const Vec3& a = mesh.point(mesh.from_vertex_handle(h));
  const Vec3& b = mesh.point(mesh.to_vertex_handle(h));
  const Vec3& c = mesh.point(mesh.to_vertex_handle(mesh.next_halfedge_handle(h)));
  return 0.5 * OpenMesh::cross(b - a, c - a).norm();
}

// The faces OpenMesh refused, kept on copies of their vertices (mesh.hpp): a few layers of copies shared by the
// faces still refused, so that a strip of them stays one piece, then a vertex of its own for every corner left.
size_t keep_refused_faces(MeshArrays& arrays, Mesh& mesh, BuildReport& build, size_t& duplicates,
                          std::vector<int32_t>* copy_list) {
  const size_t given = arrays.vertex_count();
  if (copy_list) copy_list->clear();
  duplicates = 0;
  if (build.nonmanifold_faces == 0) return 0;
  const size_t nf = arrays.face_count();
  auto key = [&](size_t f) {
    const int32_t* t = &arrays.triangles[3 * f];
    const int r = t[0] <= t[1] && t[0] <= t[2] ? 0 : t[1] <= t[2] ? 1 : 2;
    return std::array<int32_t, 3>{t[r], t[(r + 1) % 3], t[(r + 2) % 3]};
  };
  std::vector<uint8_t> duplicate(nf, 0);
  {
    std::set<std::array<int32_t, 3>> seen;
    for (size_t f = 0; f < nf; ++f) {
      const int32_t* t = &arrays.triangles[3 * f];
      if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
      if (!seen.insert(key(f)).second) duplicate[f] = 1;
    }
  }
  std::vector<int32_t> origin(arrays.vertex_count());  // the file's vertex each vertex copies
  for (size_t v = 0; v < origin.size(); ++v) origin[v] = static_cast<int32_t>(v);
  auto refused = [&]() {
    std::vector<int32_t> out;
    for (int32_t f : build.skipped_faces) {
      const int32_t* t = &arrays.triangles[3 * static_cast<size_t>(f)];
      if (t[0] != t[1] && t[1] != t[2] && t[0] != t[2] && !duplicate[static_cast<size_t>(f)]) out.push_back(f);
    }
    return out;
  };
  auto copy_of = [&](int32_t v) {
    const size_t o = static_cast<size_t>(origin[static_cast<size_t>(v)]);
    arrays.positions.insert(arrays.positions.end(),
                            {arrays.positions[3 * o], arrays.positions[3 * o + 1], arrays.positions[3 * o + 2]});
    origin.push_back(static_cast<int32_t>(o));
    return static_cast<int32_t>(origin.size() - 1);
  };
  std::vector<int32_t> left = refused();
  const size_t kept_apart = left.size();
  // A few layers of copies, each shared by the faces still refused, so that a strip of them stays one piece;
  // then a vertex of its own for every corner of whatever is left, which always joins.
  constexpr int kLayers = 3;
  for (int layer = 0; layer <= kLayers && !left.empty(); ++layer) {
    std::map<int32_t, int32_t> copies;
    for (int32_t f : left) {
      for (int k = 0; k < 3; ++k) {
        int32_t& v = arrays.triangles[3 * static_cast<size_t>(f) + static_cast<size_t>(k)];
        const int32_t o = origin[static_cast<size_t>(v)];
        if (layer == kLayers) {
          v = copy_of(v);
        } else {
          auto it = copies.find(o);
          if (it == copies.end()) {
            // A vertex whose faces were all refused is free: the first layer takes it as it is.
            const bool unused = layer == 0 && mesh.is_isolated(Mesh::VertexHandle(o));
            it = copies.emplace(o, unused ? o : copy_of(v)).first;
          }
          v = it->second;
        }
      }
    }
    mesh = from_arrays(arrays, &build);
    left = refused();
  }
  for (int32_t f : build.skipped_faces) duplicates += duplicate[static_cast<size_t>(f)];
  if (copy_list) copy_list->assign(origin.begin() + static_cast<long>(given), origin.end());
  return kept_apart;
}

Mesh from_arrays_keeping_faces(MeshArrays& arrays, BuildReport& report, std::vector<int32_t>* copy_of) {
  Mesh mesh = from_arrays(arrays, &report);
  size_t duplicates = 0;
  report.faces_kept_apart = keep_refused_faces(arrays, mesh, report, duplicates, copy_of);
  report.duplicate_faces = duplicates;
  if (mesh.n_faces() == 0) {
    // As from_arrays_with_faces says it.
    BuildReport again;
    from_arrays_with_faces(arrays, again);
  }
  return mesh;
}

}  // namespace basin
