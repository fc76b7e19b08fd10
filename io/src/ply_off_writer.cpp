// PLY and OFF writers: the layout OpenMesh's writers give (the same bytes for a mesh of 32-bit float
// coordinates), but positions exact. OpenMesh rounds every coordinate to a float; here a PLY of coordinates no
// float holds declares them double, and an OFF (text) writes them in full, so a mesh written and read back has
// the positions it had. Binary OFF is float32 by its definition; with face colours it is written as Geomview
// defines it (big-endian, a colour count per face), which OpenMesh's "COFF BINARY" was not.
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "io_internal.hpp"

namespace basin {

bool float_exact(const Mesh& mesh) {
  for (auto v : mesh.vertices()) {
    const Vec3& p = mesh.point(v);
    for (int k = 0; k < 3; ++k) {
      if (static_cast<double>(static_cast<float>(p[k])) != p[k]) return false;
    }
  }
  return true;
}

namespace detail {

namespace {

/// Appends `x` as text in 17 significant digits (as OpenMesh's writers at precision 17 do): enough to read back
/// the same double.
void put_text(std::string& out, double x) {
  char buf[32];
  const int n = std::snprintf(buf, sizeof buf, "%.17g", x);
  out.append(buf, static_cast<size_t>(n));
}

void put_int_text(std::string& out, long long i) {
  char buf[24];
  const int n = std::snprintf(buf, sizeof buf, "%lld", i);
  out.append(buf, static_cast<size_t>(n));
}

/// Appends the bytes of `x` in this machine's order, or reversed (`swap`).
template <class T>
void put_binary(std::string& out, T x, bool swap = false) {
  char b[sizeof(T)];
  std::memcpy(b, &x, sizeof(T));
  if (swap) {
    for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  }
  out.append(b, sizeof(T));
}

bool little_endian() {
  const uint16_t one = 1;
  unsigned char first = 0;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

}  // namespace

std::string ply_bytes(const Mesh& mesh, const WrittenProperties& w) {
  const bool binary = w.binary, normals = w.vertex_normals, texcoords = w.vertex_texcoords;
  const bool vertex_colours = w.vertex_colours, face_colours = w.face_colours;
  const bool as_float = !w.exact_coordinates || float_exact(mesh);
  const bool swap = binary && !little_endian();  // binary PLY is written little-endian
  std::string out = "ply\nformat ";
  out += binary ? "binary_little_endian 1.0\n" : "ascii 1.0\n";
  if (!w.texture_file.empty()) out += "comment TextureFile " + w.texture_file + "\n";
  out += "element vertex " + std::to_string(mesh.n_vertices()) + "\n";
  for (const char* axis : {"x", "y", "z"}) out += std::string("property ") + (as_float ? "float " : "double ") + axis + "\n";
  if (normals) out += "property float nx\nproperty float ny\nproperty float nz\n";
  if (texcoords) out += "property float u\nproperty float v\n";
  if (vertex_colours) out += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  out += "element face " + std::to_string(mesh.n_faces()) + "\nproperty list uchar int vertex_indices\n";
  if (face_colours) out += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  out += "end_header\n";
  // Attributes are floats (the header says so): written as the float they are.
  auto put_float = [&](double x, bool first) {
    const float f = static_cast<float>(x);
    if (binary) return put_binary(out, f, swap);
    if (!first) out += ' ';
    put_text(out, static_cast<double>(f));
  };
  auto put_byte = [&](unsigned char c) {
    if (binary) return put_binary(out, c);
    out += ' ';
    put_int_text(out, c);
  };
  for (auto v : mesh.vertices()) {
    const Vec3& p = mesh.point(v);
    for (int k = 0; k < 3; ++k) {
      if (as_float) {
        put_float(p[k], k == 0);
      } else if (binary) {
        put_binary(out, p[k], swap);
      } else {
        if (k > 0) out += ' ';
        put_text(out, p[k]);
      }
    }
    if (normals) {
      const auto n = mesh.normal(v);
      for (int k = 0; k < 3; ++k) put_float(n[k], false);
    }
    if (texcoords) {
      const auto t = mesh.texcoord2D(v);
      for (int k = 0; k < 2; ++k) put_float(t[k], false);
    }
    if (vertex_colours) {
      const auto c = mesh.color(v);
      for (int k = 0; k < 3; ++k) put_byte(c[k]);
    }
    if (!binary) out += '\n';
  }
  for (auto f : mesh.faces()) {
    if (binary) {
      put_binary(out, static_cast<unsigned char>(mesh.valence(f)));
    } else {
      put_int_text(out, static_cast<long long>(mesh.valence(f)));
    }
    for (auto v : mesh.fv_range(f)) {
      if (binary) {
        put_binary(out, static_cast<int32_t>(v.idx()), swap);
      } else {
        out += ' ';
        put_int_text(out, v.idx());
      }
    }
    if (face_colours) {
      const auto c = mesh.color(f);
      for (int k = 0; k < 3; ++k) put_byte(c[k]);
    }
    if (!binary) out += '\n';
  }
  return out;
}

std::string off_bytes(const Mesh& mesh, const WrittenProperties& w) {
  const bool binary = w.binary, face_colours = w.face_colours;
  std::string out;
  if (binary) {
    // Without colours, little-endian as OpenMesh writes it (and basin reads); with them, Geomview's big-endian
    // layout with a colour count and float components per face, the only binary OFF that holds them.
    const bool swap = face_colours == little_endian();
    out = "OFF BINARY\n";
    for (size_t n : {mesh.n_vertices(), mesh.n_faces(), size_t{0}}) put_binary(out, static_cast<int32_t>(n), swap);
    for (auto v : mesh.vertices()) {
      const Vec3& p = mesh.point(v);
      for (int k = 0; k < 3; ++k) put_binary(out, static_cast<float>(p[k]), swap);
    }
    for (auto f : mesh.faces()) {
      put_binary(out, static_cast<int32_t>(mesh.valence(f)), swap);
      for (auto v : mesh.fv_range(f)) put_binary(out, static_cast<int32_t>(v.idx()), swap);
      if (!face_colours) continue;
      const auto c = mesh.color(f);
      put_binary(out, int32_t{3}, swap);
      for (int k = 0; k < 3; ++k) put_binary(out, static_cast<float>(c[k]) / 255.0f, swap);
    }
    return out;
  }
  // OpenMesh's header for face colours (COFF), which readers take leniently.
  out = face_colours ? "COFF\n" : "OFF\n";
  out += std::to_string(mesh.n_vertices()) + " " + std::to_string(mesh.n_faces()) + " 0\n";
  for (auto v : mesh.vertices()) {
    const Vec3& p = mesh.point(v);
    for (int k = 0; k < 3; ++k) {
      if (k > 0) out += ' ';
      put_text(out, w.exact_coordinates ? p[k] : static_cast<double>(static_cast<float>(p[k])));
    }
    out += '\n';
  }
  for (auto f : mesh.faces()) {
    put_int_text(out, static_cast<long long>(mesh.valence(f)));
    for (auto v : mesh.fv_range(f)) {
      out += ' ';
      put_int_text(out, v.idx());
    }
    if (face_colours) {
      const auto c = mesh.color(f);
      for (int k = 0; k < 3; ++k) {
        out += ' ';
        put_int_text(out, c[k]);
      }
    }
    out += '\n';
  }
  return out;
}

}  // namespace detail
}  // namespace basin
