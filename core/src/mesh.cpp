#include "basin/mesh.hpp"

#include <OpenMesh/Core/System/omstream.hh>

#include <cmath>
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

double bbox_diagonal(const Mesh& mesh) {
  if (mesh.n_vertices() == 0) return 0.0;
  Vec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
  for (auto v : mesh.vertices()) {
    lo.minimize(mesh.point(v));
    hi.maximize(mesh.point(v));
  }
  return (hi - lo).norm();
}

double face_area(const Mesh& mesh, Mesh::FaceHandle f) {
  auto h = mesh.halfedge_handle(f);
  const Vec3& a = mesh.point(mesh.from_vertex_handle(h));
  const Vec3& b = mesh.point(mesh.to_vertex_handle(h));
  const Vec3& c = mesh.point(mesh.to_vertex_handle(mesh.next_halfedge_handle(h)));
  return 0.5 * OpenMesh::cross(b - a, c - a).norm();
}

}  // namespace basin
