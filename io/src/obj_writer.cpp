// Wavefront OBJ writer: every coordinate in its shortest form that reads back to the same double
// (std::to_chars), so a mesh written and read back is the same mesh; OpenMesh's writer rounds to float first.
#include <charconv>

#include "io_internal.hpp"

namespace basin::detail {

std::string obj_text(const Mesh& mesh) {
  std::string out;
  out.reserve(mesh.n_vertices() * 60 + mesh.n_faces() * 24 + 64);
  out += "# " + std::to_string(mesh.n_vertices()) + " vertices, " + std::to_string(mesh.n_faces()) + " faces\n";
  // Deleted elements are skipped and the rest numbered densely, in order.
  std::vector<int64_t> number(mesh.n_vertices(), 0);
  int64_t next = 0;
  char buf[64];
  for (auto v : mesh.vertices()) {
    number[v.idx()] = ++next;
    const Vec3& p = mesh.point(v);
    out += 'v';
    for (int k = 0; k < 3; ++k) {
      buf[0] = ' ';
      const auto r = std::to_chars(buf + 1, buf + sizeof buf, p[k] == 0 ? 0.0 : p[k]);  // no "-0"
      out.append(buf, r.ptr);
    }
    out += '\n';
  }
  for (auto f : mesh.faces()) {
    out += 'f';
    for (auto v : mesh.fv_range(f)) {
      buf[0] = ' ';
      const auto r = std::to_chars(buf + 1, buf + sizeof buf, number[v.idx()]);
      out.append(buf, r.ptr);
    }
    out += '\n';
  }
  return out;
}

}  // namespace basin::detail
