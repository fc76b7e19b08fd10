#pragma once
// Helpers shared by the reader tests (obj_test, off_test, ply_test): load a text, the error a text gives, and
// the comparison of our reader against OpenMesh's on a valid file.
#include <gtest/gtest.h>

#include <string>

#include "basin/detail/openmesh_reader.hpp"
#include "basin/error.hpp"
#include "basin/io.hpp"
#include "test_helpers.hpp"

namespace basin::test {

/// Writes `text` to DIR/name and loads it.
inline LoadedMesh load_text(const TempDir& d, const std::string& name, const std::string& text) {
  write_text(d.file(name), text);
  return load_mesh(d.file(name));
}

/// The message of the IoError that loading `text` (written to DIR/name) gives; checks its kind and that the
/// message starts with the file's path.
inline std::string error_of(const TempDir& d, const std::string& name, const std::string& text,
                            IoError::Kind expected) {
  const std::string p = d.file(name);
  write_text(p, text);
  try {
    load_mesh(p);
  } catch (const IoError& e) {
    EXPECT_EQ(e.kind(), expected) << e.what();
    EXPECT_EQ(e.path(), p);
    EXPECT_EQ(std::string(e.what()).rfind(p + ": ", 0), 0u) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "loaded without error:\n" << text;
  return "";
}

inline bool has(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

/// OpenMesh's reader (the path before ours) against ours on a valid file: the same vertex order and faces,
/// the same counts, positions the same once ours are rounded to float (OpenMesh's precision).
inline void expect_same_as_openmesh(const std::string& path) {
  const LoadedMesh a = detail::load_mesh_with_openmesh(path), b = load_mesh(path);
  ASSERT_EQ(a.mesh.n_vertices(), b.mesh.n_vertices()) << path;
  ASSERT_EQ(a.mesh.n_faces(), b.mesh.n_faces()) << path;
  EXPECT_EQ(faces_of(a.mesh), faces_of(b.mesh)) << path;
  size_t differ = 0;
  for (auto v : a.mesh.vertices()) {
    const Vec3& p = a.mesh.point(v);
    const Vec3& q = b.mesh.point(v);
    for (int k = 0; k < 3; ++k) differ += static_cast<double>(static_cast<float>(q[k])) != p[k];
  }
  EXPECT_EQ(differ, 0u) << path;
  EXPECT_EQ(a.report.vertices_read, b.report.vertices_read) << path;
  EXPECT_EQ(a.report.faces_read, b.report.faces_read) << path;
  EXPECT_EQ(a.report.polygons_triangulated, b.report.polygons_triangulated) << path;
  EXPECT_EQ(a.report.degenerate_faces, b.report.degenerate_faces) << path;
  EXPECT_EQ(a.report.nonmanifold_faces, b.report.nonmanifold_faces) << path;
  EXPECT_EQ(a.report.isolated_vertices, b.report.isolated_vertices) << path;
  // Duplicates are counted on positions, which OpenMesh rounds to float: ours can only find fewer.
  EXPECT_LE(b.report.duplicate_vertices, a.report.duplicate_vertices) << path;
}

/// Saves `m` as `basin decimate` converts it to another format: its attributes, materials and base colour
/// textures (binary where the format has it).
inline void save_converted(const LoadedMesh& m, const std::string& path, bool binary = false) {
  const std::vector<EncodedImage> textures = base_color_textures(m);
  SaveOptions so;
  so.binary = binary;
  so.attributes = &m.attributes;
  so.face_labels = &m.face_materials;
  so.materials = &m.materials;
  so.base_color_textures = &textures;
  save_mesh(m.mesh, path, so);
}

/// Saves `m` with each face's material and part names (LoadedMesh::face_materials, face_names), no more.
inline void save_with_names(const LoadedMesh& m, const std::string& path) {
  SaveOptions so;
  so.face_labels = &m.face_materials;
  so.materials = &m.materials;
  so.face_names = &m.face_names;
  so.names = &m.names;
  save_mesh(m.mesh, path, so);
}

/// The bytes of `values` in the host's order, or reversed per value with `reverse` (big-endian on this host).
template <typename T>
std::string bytes_of(std::initializer_list<T> values, bool reverse = false) {
  std::string s;
  for (T v : values) {
    std::string b(reinterpret_cast<const char*>(&v), sizeof v);
    if (reverse) std::reverse(b.begin(), b.end());
    s += b;
  }
  return s;
}

}  // namespace basin::test
