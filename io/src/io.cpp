#include "basin/io.hpp"

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/IO/importer/BaseImporter.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <unordered_map>

#include "basin/detail/openmesh_reader.hpp"
#include "basin/error.hpp"
#include "io_internal.hpp"
#include "basin/internal/byte_order.hpp"

namespace basin {

namespace fs = std::filesystem;

namespace {

// OpenMesh readers and writers print to omerr/omlog; a library must not, so both are muted during IO.
struct MuteOpenMeshStreams {
  bool err, log, out;
  MuteOpenMeshStreams() : err(omerr().is_enabled()), log(omlog().is_enabled()), out(omout().is_enabled()) {
    omerr().disable();
    omlog().disable();
    omout().disable();
  }
  ~MuteOpenMeshStreams() {
    if (err) omerr().enable();
    if (log) omlog().enable();
    if (out) omout().enable();
  }
};

/// A format's name as messages write it: "GLB", "OBJ".
std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  if (!ext.empty() && ext[0] == '.') ext.erase(0, 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

// Receives what an OpenMesh reader parses, as raw arrays, so that nothing is dropped before we can count it
// (OpenMesh's own importer would silently refuse non-manifold faces).
class RawImporter : public OpenMesh::IO::BaseImporter {
 public:
  using VertexHandle = OpenMesh::VertexHandle;
  using FaceHandle = OpenMesh::FaceHandle;
  using HalfedgeHandle = OpenMesh::HalfedgeHandle;
  using EdgeHandle = OpenMesh::EdgeHandle;
  using Vec2f = OpenMesh::Vec2f;
  using Vec3f = OpenMesh::Vec3f;
  using Vec3d = OpenMesh::Vec3d;
  using Vec4f = OpenMesh::Vec4f;
  using Vec3uc = OpenMesh::Vec3uc;
  using Vec4uc = OpenMesh::Vec4uc;

  std::vector<double> positions;
  std::vector<int32_t> corners;
  std::vector<uint32_t> polygon_start{0};

  VertexHandle add_vertex(const Vec3f& p) override { return add_vertex(Vec3d(p[0], p[1], p[2])); }
  VertexHandle add_vertex(const Vec3d& p) override {
    positions.insert(positions.end(), {p[0], p[1], p[2]});
    return VertexHandle(static_cast<int>(positions.size() / 3 - 1));
  }
  VertexHandle add_vertex() override { return add_vertex(Vec3d(0, 0, 0)); }
  HalfedgeHandle add_edge(VertexHandle, VertexHandle) override { return HalfedgeHandle(); }
  FaceHandle add_face(const VHandles& ids) override {
    for (const auto& v : ids) corners.push_back(v.idx());
    polygon_start.push_back(static_cast<uint32_t>(corners.size()));
    return FaceHandle(static_cast<int>(polygon_start.size() - 2));
  }
  FaceHandle add_face(HalfedgeHandle) override { return FaceHandle(); }
  void add_face_texcoords(FaceHandle, VertexHandle, const std::vector<Vec2f>&) override {}
  void add_face_texcoords(FaceHandle, VertexHandle, const std::vector<Vec3f>&) override {}
  void set_face_texindex(FaceHandle, int) override {}
  void set_point(VertexHandle v, const Vec3f& p) override {
    if (v.is_valid() && static_cast<size_t>(v.idx()) < positions.size() / 3) {
      std::copy(p.data(), p.data() + 3, positions.begin() + 3 * v.idx());
    }
  }
  void set_halfedge(VertexHandle, HalfedgeHandle) override {}
  void set_normal(VertexHandle, const Vec3f&) override {}
  void set_normal(VertexHandle, const Vec3d&) override {}
  void set_color(VertexHandle, const Vec3uc&) override {}
  void set_color(VertexHandle, const Vec4uc&) override {}
  void set_color(VertexHandle, const Vec3f&) override {}
  void set_color(VertexHandle, const Vec4f&) override {}
  void set_texcoord(VertexHandle, const Vec2f&) override {}
  void set_status(VertexHandle, const OpenMesh::Attributes::StatusInfo&) override {}
  void set_next(HalfedgeHandle, HalfedgeHandle) override {}
  void set_face(HalfedgeHandle, FaceHandle) override {}
  void request_face_texcoords2D() override {}
  void set_texcoord(HalfedgeHandle, const Vec2f&) override {}
  void set_texcoord(VertexHandle, const Vec3f&) override {}
  void set_texcoord(HalfedgeHandle, const Vec3f&) override {}
  void set_status(HalfedgeHandle, const OpenMesh::Attributes::StatusInfo&) override {}
  void set_color(EdgeHandle, const Vec3uc&) override {}
  void set_color(EdgeHandle, const Vec4uc&) override {}
  void set_color(EdgeHandle, const Vec3f&) override {}
  void set_color(EdgeHandle, const Vec4f&) override {}
  void set_status(EdgeHandle, const OpenMesh::Attributes::StatusInfo&) override {}
  void set_normal(FaceHandle, const Vec3f&) override {}
  void set_normal(FaceHandle, const Vec3d&) override {}
  void set_color(FaceHandle, const Vec3uc&) override {}
  void set_color(FaceHandle, const Vec4uc&) override {}
  void set_color(FaceHandle, const Vec3f&) override {}
  void set_color(FaceHandle, const Vec4f&) override {}
  void set_status(FaceHandle, const OpenMesh::Attributes::StatusInfo&) override {}
  void add_texture_information(int, std::string) override {}
  bool is_triangle_mesh() const override { return false; }
  size_t n_vertices() const override { return positions.size() / 3; }
  size_t n_faces() const override { return polygon_start.size() - 1; }
  size_t n_edges() const override { return 0; }
};

// Exact-position duplicates, counted with a hash of the coordinate bits.
size_t count_duplicate_positions(const std::vector<double>& positions) {
  // Open addressing over vertex indices (a node-based map costs more than the parse at 1M vertices).
  const size_t n = positions.size() / 3;
  size_t cap = 16;
  while (cap < 2 * n) cap <<= 1;
  std::vector<uint32_t> slot(cap, 0);  // vertex index + 1; 0 = empty
  auto bits = [](double x) {
    x += 0.0;  // -0.0 and 0.0 compare equal but differ in bits; fold them
    uint64_t b;
    std::memcpy(&b, &x, sizeof b);
    return b;
  };
  size_t dup = 0;
  for (size_t i = 0; i < n; ++i) {
    const double* p = &positions[3 * i];
    uint64_t h = bits(p[0]) * 0x9E3779B97F4A7C15ull;
    h = (h ^ (h >> 29) ^ bits(p[1])) * 0xBF58476D1CE4E5B9ull;
    h = (h ^ (h >> 31) ^ bits(p[2])) * 0x94D049BB133111EBull;
    h ^= h >> 32;
    for (size_t k = static_cast<size_t>(h) & (cap - 1);; k = (k + 1) & (cap - 1)) {
      if (slot[k] == 0) {
        slot[k] = static_cast<uint32_t>(i + 1);
        break;
      }
      const double* q = &positions[3 * (slot[k] - 1)];
      if (q[0] == p[0] && q[1] == p[1] && q[2] == p[2]) {
        ++dup;
        break;
      }
    }
  }
  return dup;
}

// What a file says about itself, read independently of OpenMesh's reader so that a truncated or partly
// unreadable file is reported instead of loaded as something else. Only cheap structural facts are read.
struct DeclaredCounts {
  int64_t vertices = -1, faces = -1;  // -1: not declared by the format
  int64_t obj_face_lines = -1;        // OBJ: number of "f" lines
};

bool is_nan_or_inf_token(const std::string& tok) {
  std::string t;
  for (char c : tok) t.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  if (!t.empty() && (t[0] == '-' || t[0] == '+')) t.erase(0, 1);
  return t.rfind("nan", 0) == 0 || t.rfind("inf", 0) == 0;
}

[[noreturn]] void fail(IoError::Kind kind, const std::string& path, const std::string& problem) {
  throw IoError(kind, path, problem);
}

// OBJ: every "v" line must hold three finite numbers (OpenMesh skips a line it cannot read, which would shift
// every later index); "f" lines are counted so faces the reader drops are reported.
DeclaredCounts scan_obj(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  DeclaredCounts d;
  d.vertices = 0;
  d.obj_face_lines = 0;
  std::string line;
  int64_t line_no = 0;
  while (std::getline(in, line)) {
    if (++line_no == 1) detail::drop_utf8_bom(line);
    size_t i = line.find_first_not_of(" \t");
    if (i == std::string::npos || i + 1 >= line.size()) continue;
    const char c0 = line[i], c1 = line[i + 1];
    if (c0 == 'v' && (c1 == ' ' || c1 == '\t')) {
      std::istringstream ss(line.substr(i + 2));
      std::string tok;
      int n = 0;
      while (n < 3 && ss >> tok) {
        if (is_nan_or_inf_token(tok)) {
          fail(IoError::Kind::kBadCoordinates, path,
               "line " + std::to_string(line_no) + ": vertex has a NaN or infinite coordinate");
        }
        char* end = nullptr;
        std::strtod(tok.c_str(), &end);
        if (end == tok.c_str()) {
          fail(IoError::Kind::kParse, path,
               "line " + std::to_string(line_no) + ": vertex coordinates cannot be read");
        }
        ++n;
      }
      if (n < 3) {
        fail(IoError::Kind::kParse, path,
             "line " + std::to_string(line_no) + ": vertex has " + std::to_string(n) +
                 " coordinates, 3 needed");
      }
      ++d.vertices;
    } else if (c0 == 'f' && (c1 == ' ' || c1 == '\t')) {
      ++d.obj_face_lines;
    }
  }
  return d;
}

// Next line that is not blank and not a comment.
// Binary STL: 80-byte header, a triangle count, 50 bytes per triangle. ASCII STL must end in "endsolid".
// Returns whether the file is binary.
bool check_stl(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char head[84] = {};
  in.read(head, 84);
  const std::streamsize got = in.gcount();
  std::error_code ec;
  const uintmax_t size = fs::file_size(path, ec);
  uint32_t n = 0;
  if (got == 84) std::memcpy(&n, head + 80, 4);
  const bool binary_size_matches = got == 84 && size == 84 + 50ull * n;
  const bool looks_ascii = std::strncmp(head, "solid", 5) == 0 && !binary_size_matches;
  if (looks_ascii) {
    // The last non-blank word of the file must be "endsolid ..." for a complete ASCII STL.
    std::ifstream t(path, std::ios::binary);
    t.seekg(static_cast<std::streamoff>(size > 4096 ? size - 4096 : 0));
    std::string tail((std::istreambuf_iterator<char>(t)), std::istreambuf_iterator<char>());
    if (tail.find("endsolid") == std::string::npos)
      fail(IoError::Kind::kParse, path, "truncated ASCII STL (no endsolid)");
    // OpenMesh's reader joins corners by position, and a NaN joins wherever its comparisons lead (a face
    // lost, or a "point cloud"): refused here, as every other reader refuses one.
    std::ifstream text(path, std::ios::binary);
    std::string line;
    size_t line_no = 0;
    while (std::getline(text, line)) {
      ++line_no;
      const size_t at = line.find_first_not_of(" \t");
      if (at == std::string::npos || line.compare(at, 6, "vertex") != 0) continue;
      const char* p = line.c_str() + at + 6;
      for (int k = 0; k < 3; ++k) {
        char* end = nullptr;
        const double v = std::strtod(p, &end);
        if (end == p) break;  // not a number: OpenMesh's reader says what it makes of it
        if (!std::isfinite(v)) {
          fail(IoError::Kind::kParse, path,
               "line " + std::to_string(line_no) + ": vertex has a NaN or infinite coordinate");
        }
        p = end;
      }
    }
    return false;
  }
  if (got < 84) fail(IoError::Kind::kParse, path, "truncated binary STL (shorter than its 84-byte header)");
  if (size < 84 + 50ull * n) {
    fail(IoError::Kind::kParse, path,
         "truncated binary STL: header declares " + std::to_string(n) + " triangles (" +
             std::to_string(84 + 50ull * n) + " bytes), file has " + std::to_string(size) + " bytes");
  }
  // A NaN corner came out at (0, 0, 0) of OpenMesh's reader (its corners are joined by position), with
  // no word: refused, naming the triangle. (A NaN normal is harmless: the normals are not read.)
  char triangle[50];
  for (uint32_t t = 0; t < n && in.read(triangle, 50); ++t) {
    for (int k = 3; k < 12; ++k) {
      float v = 0;
      std::memcpy(&v, triangle + 4 * k, 4);
      if (!std::isfinite(v)) {
        fail(IoError::Kind::kParse, path,
             "triangle " + std::to_string(t) + ": corner " + std::to_string(k / 3 - 1) +
                 " has a NaN or infinite coordinate");
      }
    }
  }
  return true;
}

}  // namespace

std::vector<std::string> LoadReport::warnings() const {
  std::vector<std::string> w;
  auto add = [&](size_t n, const char* what) {
    if (n) w.push_back(std::to_string(n) + " " + what);
  };
  add(polygons_triangulated, "polygons with more than 3 corners triangulated as fans");
  add(degenerate_faces, "degenerate faces (repeated corner) dropped");
  add(nonmanifold_faces, "non-manifold faces dropped");
  add(duplicate_faces, "duplicate faces (the corners of an earlier face, in the same order) dropped");
  add(faces_kept_apart,
      "faces wound against a neighbour or on an edge that has two faces already, kept on copies of their "
      "vertices, apart from the rest");
  add(duplicate_vertices, "duplicate vertices (same position as an earlier one)");
  add(isolated_vertices, "isolated vertices (used by no face)");
  add(welded_vertices, "vertices removed by welding");
  add(stl_joined_vertices, "STL corners joined to a copy at the same place (cracks closed)");
  for (const auto& [what, n] : not_carried) {
    if (n) w.push_back(std::to_string(n) + " " + what + ": not carried (dropped)");
  }
  for (const auto& [what, n] : defaults_given) {
    if (n) w.push_back(std::to_string(n) + " " + what);
  }
  w.insert(w.end(), missing_files.begin(), missing_files.end());
  if (!named_format.empty()) {
    w.insert(w.begin(), "content is " + upper(format) + ", not " + upper(named_format) +
                            " as its name says: read as " + upper(format));
  }
  return w;
}

std::vector<std::string> readable_formats() {
  return {"obj", "off", "ply", "stl", "gltf", "glb"};
}

std::vector<std::string> writable_formats() {
  return {"obj", "off", "ply", "stl", "gltf", "glb"};
}

std::string unwritable_format(const std::string& path) {
  const std::string ext = lower_extension(path);
  const std::vector<std::string> formats = writable_formats();
  if (std::find(formats.begin(), formats.end(), ext) != formats.end()) return "";
  std::string list;
  for (const std::string& f : formats) list += (list.empty() ? "" : ", ") + f;
  return "unknown output format '" + (ext.empty() ? std::string("(no extension)") : ext) +
         "' (writable: " + list + ")";
}

namespace {
size_t weld(MeshArrays& arrays, double tolerance, std::vector<int32_t>* face_labels,
            std::vector<int32_t>* corner_values);
}  // namespace

size_t weld_vertices(MeshArrays& arrays, double tolerance, std::vector<int32_t>* face_labels) {
  return weld(arrays, tolerance, face_labels, nullptr);
}

namespace {

// weld_vertices, with per-corner values (3 per face) following the faces kept.
size_t weld(MeshArrays& arrays, double tolerance, std::vector<int32_t>* face_labels,
            std::vector<int32_t>* corner_values) {
  const size_t nv = arrays.vertex_count();
  std::vector<int32_t> remap(nv, -1);
  // Grid hashing: cells of size `tolerance` (or exact positions for tolerance 0); a vertex joins the first
  // earlier representative within tolerance in its cell or the 26 around it.
  const double cell = tolerance > 0 ? tolerance : 1.0;
  auto key_of = [&](double x, double y, double z, int dx, int dy, int dz) {
    if (tolerance <= 0) {
      const std::hash<double> h;
      return h(x + 0.0) * 73856093u ^ h(y + 0.0) * 19349663u ^ h(z + 0.0) * 83492791u;
    }
    // Cell indices in double, clamped before the conversion: a tolerance far below the coordinates' size
    // (1e-20 of the diagonal) gives quotients beyond int64. Clamped points share a cell, so a neighbour within
    // the tolerance is still found (only the hashing gets coarser).
    auto index = [cell](double v, int d) {
      const double q = std::floor(v / cell) + d;
      const double limit = 4.0e18;
      return static_cast<uint64_t>(static_cast<int64_t>(std::max(-limit, std::min(limit, q))));
    };
    const uint64_t ix = index(x, dx), iy = index(y, dy), iz = index(z, dz);
    return static_cast<size_t>(ix * 73856093ULL ^ iy * 19349663ULL ^ iz * 83492791ULL);
  };
  std::unordered_multimap<size_t, int32_t> grid;
  grid.reserve(nv);
  std::vector<double> out_pos;
  out_pos.reserve(arrays.positions.size());
  // Only referenced vertices survive.
  std::vector<char> used(nv, 0);
  for (int32_t v : arrays.triangles) used[v] = 1;
  const double tol2 = tolerance * tolerance;
  for (size_t i = 0; i < nv; ++i) {
    if (!used[i]) continue;
    const double x = arrays.positions[3 * i], y = arrays.positions[3 * i + 1],
                 z = arrays.positions[3 * i + 2];
    int32_t found = -1;
    const int r = tolerance > 0 ? 1 : 0;
    for (int dx = -r; dx <= r && found < 0; ++dx)
      for (int dy = -r; dy <= r && found < 0; ++dy)
        for (int dz = -r; dz <= r && found < 0; ++dz) {
          auto range = grid.equal_range(key_of(x, y, z, dx, dy, dz));
          for (auto it = range.first; it != range.second; ++it) {
            const double* q = &out_pos[3 * it->second];
            const double d2 = (q[0] - x) * (q[0] - x) + (q[1] - y) * (q[1] - y) + (q[2] - z) * (q[2] - z);
            if (d2 <= tol2) {
              found = it->second;
              break;
            }
          }
        }
    if (found < 0) {
      found = static_cast<int32_t>(out_pos.size() / 3);
      out_pos.insert(out_pos.end(), {x, y, z});
      grid.emplace(key_of(x, y, z, 0, 0, 0), found);
    }
    remap[i] = found;
  }
  std::vector<int32_t> tris;
  tris.reserve(arrays.triangles.size());
  size_t kept = 0;
  for (size_t f = 0; f < arrays.face_count(); ++f) {
    const int32_t a = remap[arrays.triangles[3 * f]], b = remap[arrays.triangles[3 * f + 1]],
                  c = remap[arrays.triangles[3 * f + 2]];
    if (a == b || b == c || a == c) continue;
    tris.insert(tris.end(), {a, b, c});
    if (face_labels) (*face_labels)[kept] = (*face_labels)[f];
    if (corner_values) {
      for (int k = 0; k < 3; ++k) (*corner_values)[3 * kept + k] = (*corner_values)[3 * f + k];
    }
    ++kept;
  }
  if (face_labels) face_labels->resize(kept);
  if (corner_values) corner_values->resize(3 * kept);
  const size_t removed = nv - out_pos.size() / 3;
  arrays.positions = std::move(out_pos);
  arrays.triangles = std::move(tris);
  return removed;
}

// STL (and OBJ, OFF and PLY on request) through OpenMesh's readers, checked against what the file declares.
detail::RawPolygons read_with_openmesh(const std::string& path, const std::string& ext) {
  using Kind = IoError::Kind;
  DeclaredCounts declared;
  if (ext == "obj") declared = scan_obj(path);
  const bool binary_stl = ext == "stl" && check_stl(path);

  RawImporter raw;
  bool ok = false;
  {
    MuteOpenMeshStreams mute;
    OpenMesh::IO::Options opt;
    try {
      if (lower_extension(path) == ext) {
        ok = OpenMesh::IO::IOManager().read(path, raw, opt);
      } else {
        // Named as another format (content_format): OpenMesh picks its reader by the name, so it reads a
        // stream.
        std::ifstream in(path, std::ios::binary);
        if (binary_stl) opt += OpenMesh::IO::Options::Binary;
        ok = OpenMesh::IO::IOManager().read(in, ext, raw, opt);
      }
    } catch (const std::exception& e) {
      throw IoError(Kind::kParse, path, std::string("cannot be parsed as ") + ext + ": " + e.what());
    }
  }
  if (!ok) throw IoError(Kind::kParse, path, "cannot be parsed as " + ext + " (malformed or truncated)");
  detail::RawPolygons out;
  out.positions = std::move(raw.positions);
  out.corners = std::move(raw.corners);
  out.polygon_start = std::move(raw.polygon_start);
  const size_t nv = out.positions.size() / 3, nf = out.polygon_count();
  if (declared.vertices >= 0 && ext != "obj" && static_cast<int64_t>(nv) != declared.vertices) {
    throw IoError(Kind::kParse, path,
                  "header declares " + std::to_string(declared.vertices) + " vertices but " +
                      std::to_string(nv) + " could be read (truncated or inconsistent)");
  }
  if (declared.faces >= 0 && static_cast<int64_t>(nf) != declared.faces) {
    throw IoError(Kind::kParse, path,
                  "header declares " + std::to_string(declared.faces) + " faces but " + std::to_string(nf) +
                      " could be read (truncated or inconsistent)");
  }
  if (declared.obj_face_lines > static_cast<int64_t>(nf)) {
    // OpenMesh's OBJ reader drops faces it cannot use (repeated corners, fewer than 3 corners) on its own.
    out.dropped_degenerate = static_cast<size_t>(declared.obj_face_lines - static_cast<int64_t>(nf));
  }
  return out;
}

// An OBJ material's colour as its library gives it (Kd, and d or Tr for the opacity), for an output that
// holds colours (glTF's base colour factor), with its alpha mode and its base colour texture (map_Kd). OBJ
// materials are not metals: metallic 0, whatever the library says. Adds a line to report.missing_files per
// material that usemtl names and no readable library defines, or the file names no library at all (none when
// no library can be read: that is reported as missing already), but for kNoMaterialName, which the caller
// drops. Returns, per material, whether a library defines it.
//
// Opacity: `d` is the opacity and `Tr` its complement (1 - d), but exporters disagree on Tr. Blender's
// importer reads d alone; assimp's takes whichever of d and Tr comes last; MeshLab (and OpenMVS, mvs-texturing)
// wrote `Tr 1` for opaque materials for years, which by the complement would make them invisible. So: d, where
// a material has one, wins whatever Tr says; a lone Tr gives 1 - Tr, except a lone `Tr 1`, read as opaque (an
// invisible material is never what such a file means; `d 0` still says it) and counted in not_carried. A
// material below opacity 1, or with an opacity texture (map_d), is blended (glTF's alphaMode BLEND: a glTF
// reader draws the alpha of an OPAQUE material as 1).
std::vector<bool> read_library_materials(const std::vector<std::string>& libraries,
                                         std::vector<MaterialInfo>& materials, LoadReport& report) {
  struct Opacity {
    double d = -1, tr = -1;  // -1: not given
    bool map_d = false;
  };
  std::vector<Opacity> opacity(materials.size());
  for (MaterialInfo& m : materials) m.metallic = 0.0;
  std::vector<bool> defined(materials.size(), false), texture_found(materials.size(), false);
  bool any_read = false;
  for (const std::string& lib : libraries) {
    std::ifstream in(lib);
    any_read = any_read || static_cast<bool>(in);
    std::string line;
    std::vector<size_t> current;  // the materials of the newmtl being read
    for (bool first = true; std::getline(in, line); first = false) {
      if (first) detail::drop_utf8_bom(line);
      while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) line.pop_back();
      std::istringstream words(line);
      std::string key;
      words >> key;
      if (key == "newmtl") {
        std::string name;
        std::getline(words >> std::ws, name);
        current.clear();
        for (size_t k = 0; k < materials.size(); ++k) {
          if (materials[k].name != name) continue;
          current.push_back(k);
          defined[k] = true;
        }
        continue;
      }
      double c[3];
      const bool colour = key == "Kd" && words >> c[0] >> c[1] >> c[2];
      const bool alpha = (key == "d" || key == "Tr") && words >> c[0];
      for (size_t k : current) {
        if (colour) {
          for (size_t i = 0; i < 3; ++i) materials[k].base_color[i] = std::clamp(c[i], 0.0, 1.0);
        } else if (alpha) {
          (key == "d" ? opacity[k].d : opacity[k].tr) = std::clamp(c[0], 0.0, 1.0);
        } else if (key == "map_d") {
          opacity[k].map_d = true;
        }
      }
    }
    for (const detail::MtlTexture& t : detail::material_library_textures(lib)) {
      if (t.key != "map_Kd") continue;
      // The first map_Kd of the material, or a later one where the first's file is not there.
      for (size_t k = 0; k < materials.size(); ++k) {
        if (materials[k].name != t.material || texture_found[k]) continue;
        if (materials[k].texture_file.empty() || t.found) {
          materials[k].texture_file = (fs::path(lib).parent_path() / t.file).string();
        }
        texture_found[k] = t.found;
      }
    }
  }
  size_t lone_opaque_tr = 0;
  for (size_t k = 0; k < materials.size(); ++k) {
    const Opacity& o = opacity[k];
    double& alpha = materials[k].base_color[3];
    if (o.d >= 0) {
      alpha = o.d;
    } else if (o.tr >= 0) {
      alpha = o.tr < 1 ? 1 - o.tr : 1;
      lone_opaque_tr += o.tr == 1;
    }
    if (alpha < 1 || o.map_d) materials[k].alpha_mode = AlphaMode::kBlend;
  }
  if (lone_opaque_tr) {
    report.not_carried["OBJ materials whose opacity is a lone Tr 1 (read as opaque, as MeshLab and other "
                       "exporters mean it, not as invisible)"] += lone_opaque_tr;
  }
  // A file that names no library at all says so too: its usemtl names are all there is of its materials.
  for (size_t k = 0; k < materials.size() && (any_read || libraries.empty()); ++k) {
    if (!defined[k] && materials[k].name != detail::kNoMaterialName) {
      report.missing_files.push_back("usemtl " + materials[k].name.substr(0, 80) + ": no material library " +
                                     (libraries.empty() ? "(the file has no mtllib)" : "of the file") +
                                     " defines it (white, no texture)");
    }
  }
  return defined;
}

// The faces of kNoMaterialName, where no library defines it (an OBJ output's faces without a material that
// follow faces with one), without a material again; the material is dropped and those after it renumbered.
void drop_no_material(const std::vector<bool>& defined, std::vector<MaterialInfo>& materials,
                      std::vector<int32_t>& face_materials) {
  for (size_t k = 0; k < materials.size(); ++k) {
    if (defined[k] || materials[k].name != detail::kNoMaterialName) continue;
    const auto none = static_cast<int32_t>(k);
    for (int32_t& l : face_materials) l = l == none ? -1 : l > none ? l - 1 : l;
    materials.erase(materials.begin() + static_cast<std::ptrdiff_t>(k));
    if (materials.empty()) face_materials.clear();  // as a file without usemtl
    return;
  }
}

// The labels of the triangles from_arrays kept. The mesh's faces are the kept triangles in input order, and a
// triangle is refused only when degenerate or when it cannot be added, which stays so as more faces are added
// (an edge or vertex never becomes free again); so the greedy match of each triangle against the next face,
// up to rotation of its corners, is exact.
std::vector<int32_t> labels_of_built_faces(const MeshArrays& arrays, const Mesh& mesh,
                                           const std::vector<int32_t>& labels) {
  if (mesh.n_faces() == arrays.face_count()) return labels;
  std::vector<int32_t> out;
  out.reserve(mesh.n_faces());
  size_t k = 0;
  for (size_t f = 0; f < arrays.face_count() && k < mesh.n_faces(); ++f) {
    const int32_t* t = &arrays.triangles[3 * f];
    int c[3], n = 0;
    for (auto v : mesh.fv_range(Mesh::FaceHandle(static_cast<int>(k)))) c[n++] = v.idx();
    bool same = false;
    for (int r = 0; r < 3 && !same; ++r)
      same = c[0] == t[r] && c[1] == t[(r + 1) % 3] && c[2] == t[(r + 2) % 3];
    if (!same) continue;
    out.push_back(labels[f]);
    ++k;
  }
  return out;
}

// "mesh has no faces", with what the file holds instead where that says why: text in an encoding the readers do
// not read (UTF-16 or UTF-32, which an editor on Windows can write), elements the mesh cannot carry (OBJ
// lines, glTF points), or vertices alone.
std::string why_no_faces(const std::string& path, const std::string& ext, const LoadReport& r) {
  std::string head(64, '\0');
  {
    std::ifstream f(path, std::ios::binary);
    f.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<size_t>(std::max<std::streamsize>(f.gcount(), 0)));
  }
  auto starts = [&](const char* bom, size_t n) { return head.size() >= n && std::memcmp(head.data(), bom, n) == 0; };
  std::string encoding;
  if (starts("\xFF\xFE\0\0", 4) || starts("\0\0\xFE\xFF", 4)) {
    encoding = "UTF-32";
  } else if (starts("\xFF\xFE", 2) || starts("\xFE\xFF", 2)) {
    encoding = "UTF-16";
  } else if (ext == "obj" || ext == "off") {
    // Without a byte-order mark: ASCII characters with a zero byte beside every one.
    size_t zeros = 0;
    for (char c : head) zeros += c == '\0';
    if (head.size() >= 8 && 2 * zeros >= head.size() - 1) encoding = "UTF-16";
  }
  if (!encoding.empty()) {
    return "mesh has no faces: the file is " + encoding + " text, and " + upper(ext) +
           " files are read as UTF-8 or ASCII (save it in one of those)";
  }
  // Only the kinds that are elements instead of faces say why (a glTF's nodes or cameras do not).
  std::string held;
  for (const auto& [what, n] : r.not_carried) {
    bool element = false;
    for (const char* word : {"line", "point", "POINTS", "curves", "primitives", "elements"}) {
      element = element || what.find(word) != std::string::npos;
    }
    if (n && element) held += (held.empty() ? "" : ", ") + std::to_string(n) + " " + what;
  }
  if (!held.empty()) return "mesh has no faces; the file has " + held + ", which a mesh of triangles does not carry";
  if (r.vertices_read > 0) {
    return "mesh has no faces, only " + std::to_string(r.vertices_read) + " vertices (a point cloud?)";
  }
  return "mesh has no faces";
}

// What every format shares once its reader is done: validation, fan triangulation, counting, welding,
// building.
LoadedMesh finish_load(const std::string& path, const std::string& ext, detail::RawPolygons raw,
                       const LoadOptions& options) {
  using Kind = IoError::Kind;
  LoadReport r;
  r.format = ext;
  r.vertices_read = raw.positions.size() / 3;
  r.faces_read = raw.polygon_count();
  r.degenerate_faces = raw.dropped_degenerate;
  r.not_carried = std::move(raw.not_carried);
  r.defaults_given = std::move(raw.defaults_given);
  r.missing_files = std::move(raw.missing_files);
  r.files_read = std::move(raw.files_read);
  if (r.faces_read == 0) throw IoError(Kind::kEmpty, path, why_no_faces(path, ext, r));
  for (size_t i = 0; i < raw.positions.size(); ++i) {
    if (!std::isfinite(raw.positions[i])) {
      throw IoError(Kind::kBadCoordinates, path,
                    "vertex " + std::to_string(i / 3) + " has a NaN or infinite coordinate");
    }
  }
  const bool labelled = !raw.polygon_material.empty();
  const bool named = !raw.polygon_name.empty();
  const bool attributed = raw.attributes.stride > 0;
  // Per triangle, a label that goes with it through welding and building: its material, or with part names an
  // index into `keys`, its (material, name) pairs.
  std::vector<int32_t> labels, wedges;  // per triangle; per triangle corner
  std::vector<std::pair<int32_t, int32_t>> keys;
  std::map<std::pair<int32_t, int32_t>, int32_t> key_of;
  auto label_of = [&](size_t f) {
    const int32_t m = labelled ? raw.polygon_material[f] : -1;
    if (!named) return m;
    const auto it = key_of.emplace(std::make_pair(m, raw.polygon_name[f]), static_cast<int32_t>(keys.size()));
    if (it.second) keys.push_back(it.first->first);
    return it.first->second;
  };
  const bool keyed = labelled || named;
  MeshArrays arrays;
  arrays.positions = std::move(raw.positions);
  arrays.triangles.reserve(3 * r.faces_read);
  if (keyed) labels.reserve(r.faces_read);
  const int64_t nv = static_cast<int64_t>(r.vertices_read);
  for (size_t f = 0; f < r.faces_read; ++f) {
    const int32_t* poly = raw.corners.data() + raw.polygon_start[f];
    const size_t n = raw.polygon_start[f + 1] - raw.polygon_start[f];
    for (size_t k = 0; k < n; ++k) {
      if (poly[k] < 0 || poly[k] >= nv) {
        throw IoError(Kind::kBadIndex, path,
                      "face " + std::to_string(f) + " uses vertex index " + std::to_string(poly[k]) +
                          " but the file has " + std::to_string(nv) + " vertices");
      }
    }
    if (n < 3) {
      ++r.degenerate_faces;
      continue;
    }
    if (n > 3) ++r.polygons_triangulated;
    for (size_t k = 1; k + 1 < n; ++k) {
      arrays.triangles.insert(arrays.triangles.end(), {poly[0], poly[k], poly[k + 1]});
      if (keyed) labels.push_back(label_of(f));
      if (attributed) {
        const int32_t* w = raw.attributes.corners.data() + raw.polygon_start[f];
        wedges.insert(wedges.end(), {w[0], w[k], w[k + 1]});
      }
    }
  }
  raw.corners = {};
  raw.attributes.corners = {};
  r.duplicate_vertices = count_duplicate_positions(arrays.positions);
  const bool join_stl = ext == "stl" && !options.weld && options.stl_join_tolerance > 0;
  if (options.weld || join_stl) {
    const double tolerance = options.weld ? options.weld_tolerance : options.stl_join_tolerance;
    double diag = 0;
    if (tolerance > 0) {
      double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
      for (size_t i = 0; i < arrays.positions.size(); ++i) {
        lo[i % 3] = std::min(lo[i % 3], arrays.positions[i]);
        hi[i % 3] = std::max(hi[i % 3], arrays.positions[i]);
      }
      diag = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                       (hi[2] - lo[2]) * (hi[2] - lo[2]));
    }
    const size_t before_faces = arrays.face_count();
    const size_t removed =
        weld(arrays, tolerance * diag, keyed ? &labels : nullptr, attributed ? &wedges : nullptr);
    (options.weld ? r.welded_vertices : r.stl_joined_vertices) = removed;
    r.degenerate_faces += before_faces - arrays.face_count();
  } else if (attributed) {
    // Attributes part at seams, where an exporter writes one vertex per side: joined at identical positions,
    // a seam is an edge inside the surface, not a border.
    const size_t before_faces = arrays.face_count();
    r.welded_vertices = weld(arrays, 0.0, keyed ? &labels : nullptr, &wedges);
    r.degenerate_faces += before_faces - arrays.face_count();
  }
  BuildReport build;
  // Built in place: an OpenMesh mesh has no move assignment, and a copy costs as much as the build.
  LoadedMesh out{from_arrays(arrays, &build), std::move(r), {}, {}, {}, {}, {}, {}, {}};
  if (options.keep_refused_faces) {
    const size_t file_vertices = arrays.vertex_count();
    out.report.faces_kept_apart = keep_refused_faces(arrays, out.mesh, build, out.report.duplicate_faces);
    out.report.vertex_copies = arrays.vertex_count() - file_vertices;
  }
  out.report.degenerate_faces += build.degenerate_faces;
  out.report.nonmanifold_faces = build.nonmanifold_faces - out.report.duplicate_faces;
  if (keyed) {
    std::vector<int32_t> built = labels_of_built_faces(arrays, out.mesh, labels);
    if (named) {
      out.face_names.resize(built.size());
      for (size_t f = 0; f < built.size(); ++f) {
        out.face_names[f] = keys[static_cast<size_t>(built[f])].second;
        built[f] = keys[static_cast<size_t>(built[f])].first;
      }
      out.names = std::move(raw.names);
    }
    if (labelled) {
      out.face_materials = std::move(built);
      out.materials = std::move(raw.materials);
    }
  }
  if (attributed) {
    // The built faces are the triangles from_arrays did not skip, each starting at any of its corners.
    out.attributes = std::move(raw.attributes);
    out.attributes.corners = corners_of_built_faces(arrays, out.mesh, build, wedges);
  }
  out.gltf_assets = std::move(raw.gltf_assets);
  for (const std::string& lib : raw.material_libraries) {
    const fs::path library = fs::path(path).parent_path() / detail::forward_slashes(lib);
    out.material_libraries.push_back(library.lexically_normal().string());
  }
  if (ext == "obj" && !out.materials.empty()) {
    const std::vector<bool> defined =
        read_library_materials(out.material_libraries, out.materials, out.report);
    drop_no_material(defined, out.materials, out.face_materials);
  }
  const std::vector<std::string> missing = detail::missing_material_files(out.material_libraries);
  out.report.missing_files.insert(out.report.missing_files.end(), missing.begin(), missing.end());
  for (const std::string& lib : out.material_libraries) {
    std::error_code ec;
    if (!fs::is_regular_file(lib, ec)) continue;
    out.report.files_read.push_back(lib);
    for (const detail::MtlTexture& t : detail::material_library_textures(lib)) {
      if (t.found) out.report.files_read.push_back((fs::path(lib).parent_path() / t.file).lexically_normal().string());
    }
  }
  // Counted on the built mesh: a vertex whose only faces were refused is isolated too.
  for (auto v : out.mesh.vertices()) out.report.isolated_vertices += out.mesh.is_isolated(v);
  if (out.mesh.n_faces() == 0)
    throw IoError(Kind::kEmpty, path, "no usable faces (all degenerate or non-manifold)");
  {
    const double allowed = 1e-6 * bbox_diagonal(out.mesh);
    for (auto v : out.mesh.vertices()) {
      const Vec3& p = out.mesh.point(v);
      for (int k = 0; k < 3 && !out.report.beyond_float; ++k) {
        out.report.beyond_float = std::abs(static_cast<double>(static_cast<float>(p[k])) - p[k]) > allowed;
      }
    }
  }
  return out;
}

// The format a file's bytes clearly are, by what each format starts with, or "" where they say nothing that
// clear: for a file named as another format (a GLB renamed .obj, a binary STL saved as .off), read as what it
// is. Each test is one that a file of another format does not pass by chance of its text.
std::string content_format(const std::string& path, uintmax_t size) {
  std::string head(4096, '\0');
  {
    std::ifstream f(path, std::ios::binary);
    f.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<size_t>(std::max<std::streamsize>(f.gcount(), 0)));
  }
  auto u32 = [&head](size_t at) {
    uint32_t v = 0;
    for (int k = 3; k >= 0; --k) v = (v << 8) | static_cast<unsigned char>(head[at + static_cast<size_t>(k)]);
    return v;
  };
  // GLB: the magic "glTF", then its version, 2 (or 1), little-endian.
  if (head.size() >= 12 && head.compare(0, 4, "glTF") == 0 && (u32(4) == 1 || u32(4) == 2)) return "glb";
  if (head.compare(0, 4, "ply\n") == 0 || head.compare(0, 5, "ply\r\n") == 0) return "ply";
  // Binary STL: an 80-byte header, a triangle count and 50 bytes per triangle, exactly the file's size.
  if (head.size() >= 84 && size == 84 + 50ull * u32(80)) return "stl";
  size_t at = head.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;  // a UTF-8 byte-order mark
  at = std::min(head.find_first_not_of(" \t\r\n", at), head.size());
  // glTF JSON: an object naming its "asset" (required in every glTF).
  if (head.compare(at, 1, "{") == 0 && head.find("\"asset\"") != std::string::npos) return "gltf";
  if (head.compare(at, 6, "solid ") == 0 && head.find("facet") != std::string::npos) return "stl";
  // OFF: a first word of [ST][C][N][4][n]OFF, after comment lines.
  while (head.compare(at, 1, "#") == 0) {
    at = std::min(head.find('\n', at), head.size());
    at = std::min(head.find_first_not_of(" \t\r\n", at), head.size());
  }
  const std::string word = head.substr(at, head.find_first_of(" \t\r\n", at) - at);
  if (word.size() >= 3 && word.compare(word.size() - 3, 3, "OFF") == 0 &&
      word.find_first_not_of("STCN4n") == word.size() - 3) {
    return "off";
  }
  // OBJ: a first statement that is one of its element or grouping keywords.
  static const std::set<std::string> kObjWords = {"v", "vt", "vn", "f", "o", "g", "s", "mtllib", "usemtl"};
  if (kObjWords.count(word) && head.find_first_of(" \t", at) == at + word.size()) return "obj";
  return "";
}

// load_mesh, with OBJ, OFF and PLY read by OpenMesh's readers when `openmesh` is set.
LoadedMesh load(const std::string& path, const LoadOptions& options, bool openmesh) {
  using Kind = IoError::Kind;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw IoError(Kind::kNotFound, path, "no such file");
  if (fs::is_directory(path, ec)) throw IoError(Kind::kUnreadable, path, "is a directory, not a mesh file");
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw IoError(Kind::kUnreadable, path, "cannot be opened for reading");
  }
  const std::string named = lower_extension(path);
  const auto formats = readable_formats();
  const uintmax_t size = fs::file_size(path, ec);
  const std::string content = content_format(path, size);
  if (std::find(formats.begin(), formats.end(), named) == formats.end()) {
    throw IoError(
        Kind::kUnknownFormat, path,
        "unknown mesh format '" + (named.empty() ? std::string("(no extension)") : named) +
            "' (readable: obj, off, ply, stl, gltf, glb)" +
            (content.empty() ? "" : "; its content is " + upper(content) + ": name it ." + content));
  }
  if (size == 0) throw IoError(Kind::kEmpty, path, "file is empty");
  // A file whose bytes clearly are another format than its name says is read as what it is (said in a
  // warning). glTF's two are one: its reader tells JSON from binary by the bytes, whichever the name.
  const bool gltf = (named == "gltf" || named == "glb") && (content == "gltf" || content == "glb");
  const std::string ext = content.empty() || gltf ? named : content;
  detail::RawPolygons raw;
  if (ext == "obj" && !openmesh) {
    raw = detail::read_obj(path);
  } else if (ext == "off" && !openmesh) {
    raw = detail::read_off(path);
  } else if (ext == "ply" && !openmesh) {
    raw = detail::read_ply(path);
  } else if (ext == "gltf" || ext == "glb") {
    raw = detail::read_gltf(path, ext == "glb");
  } else {
    raw = read_with_openmesh(path, ext);
  }
  LoadedMesh m = finish_load(path, ext, std::move(raw), options);
  if (ext != named) m.report.named_format = named;
  return m;
}

}  // namespace

LoadedMesh load_mesh(const std::string& path, const LoadOptions& options) {
  return load(path, options, false);
}

LoadedMesh detail::load_mesh_with_openmesh(const std::string& path, const LoadOptions& options) {
  return load(path, options, true);
}

namespace {

// A temporary name beside `path`, keeping its extension (OpenMesh picks the writer by extension).
std::string temp_name_for(const std::string& path) {
  const fs::path p(path);
  std::random_device rd;
  char tag[32];
  std::snprintf(tag, sizeof tag, ".tmp%08x", static_cast<unsigned>(rd()));
  fs::path tmp = p.parent_path() / ("." + p.stem().string() + tag + p.extension().string());
  return tmp.string();
}

// The one material with a base colour texture (bytes) that the faces use, or -1 where they use none or several:
// a PLY names one texture for all its faces.
int32_t sole_textured_material(const std::vector<int32_t>& face_materials, const std::vector<EncodedImage>& textures) {
  int32_t sole = -1;
  for (const int32_t m : face_materials) {
    if (m < 0 || static_cast<size_t>(m) >= textures.size() || textures[static_cast<size_t>(m)].bytes.empty() || m == sole) {
      continue;
    }
    if (sole >= 0) return -1;
    sole = m;
  }
  return sole;
}

// The texture a PLY output at `path` names (comment TextureFile, the convention of MeshLab and others), written
// beside it as an OBJ output's are: the faces' one textured material's, where they have texture coordinates
// to map it with; "" for none.
std::string ply_texture_beside(const Mesh& mesh, const std::string& path, const SaveOptions& o,
                               detail::SideFiles& side) {
  const bool mapped = o.attributes && o.attributes->channel("TEXCOORD_0");
  if (!mapped || !o.base_color_textures || !o.face_labels || o.face_labels->size() != mesh.n_faces()) return "";
  const int32_t m = sole_textured_material(*o.face_labels, *o.base_color_textures);
  if (m < 0) return "";
  std::map<std::string, std::string> written;
  return detail::texture_beside(path, (*o.base_color_textures)[static_cast<size_t>(m)],
                                static_cast<size_t>(m), written, o.inputs, {}, side);
}

/// A coordinate a 32-bit float does not hold: beyond its range (it would be inf), or below it where rounding
/// to a float (a subnormal, or 0) moves the point by more than a millionth of the mesh's size (a cube of side
/// 1e-200 would be a point at 0). A coordinate below the range in a mesh many times larger (1e-40 beside 1)
/// rounds by less than that, as any float coordinate does, and is no loss.
struct BeyondFloat {
  int vertex = -1;  ///< -1: every coordinate is held
  double value = 0;
  bool below = false;
};

BeyondFloat beyond_float_range(const Mesh& mesh) {
  const double kMax = static_cast<double>(std::numeric_limits<float>::max());
  const double kMin = static_cast<double>(std::numeric_limits<float>::min());  // the least normal float
  const double side = bbox_largest_side(mesh);  // (the diagonal squares: it would be 0 at such sizes)
  BeyondFloat first;
  for (auto v : mesh.vertices()) {
    const Vec3& p = mesh.point(v);
    for (int k = 0; k < 3; ++k) {
      const double x = p[k];
      if (std::fabs(x) > kMax) return {v.idx(), x, false};
      if (first.vertex < 0 && x != 0 && std::fabs(x) < kMin &&
          std::fabs(static_cast<double>(static_cast<float>(x)) - x) > 1e-6 * side) {
        first = {v.idx(), x, true};
      }
    }
  }
  return first;
}

void commit_temp(const std::string& tmp, const std::string& path) {
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw IoError(IoError::Kind::kWrite, path, "cannot be written (rename failed)");
  }
}

// `text` in a temporary file beside `path`, whose name it returns; nothing is left where it fails.
std::string write_temp(const std::string& path, const std::string& text) {
  const std::string tmp = temp_name_for(path);
  std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
  if (!out)
    throw IoError(IoError::Kind::kWrite, path, "cannot be written (directory missing or not writable)");
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.flush();
  if (!out) {
    out.close();
    std::error_code ec;
    fs::remove(tmp, ec);
    throw IoError(IoError::Kind::kWrite, path, "cannot be written (disk full?)");
  }
  return tmp;
}

// Writes `text` to `path` and the files `side` holds beside it, each atomically: the output to a temporary
// file first, then the side files, then the output renamed into place, so that a reader of `path` finds its
// side files there. Where any step fails, the side files (and folders) this write created are removed again,
// so no library or texture is left without its output; one that was there before stays (it may be another
// output's, or this output's from an earlier write).
void write_with_side_files(const std::string& path, const std::string& text, const detail::SideFiles& side) {
  const std::string tmp = write_temp(path, text);
  std::vector<fs::path> created;  // files and folders, in the order they were made
  try {
    for (const auto& [file, bytes] : side.files) {
      const fs::path to(file);
      std::error_code ec;
      std::vector<fs::path> folders;  // those missing, innermost first
      for (fs::path d = to.parent_path(); !d.empty() && !fs::exists(d, ec); d = d.parent_path())
        folders.push_back(d);
      fs::create_directories(to.parent_path(), ec);
      created.insert(created.end(), folders.rbegin(), folders.rend());
      const bool existed = fs::exists(to, ec);
      write_file_atomic(file, bytes);
      if (!existed) created.push_back(to);
    }
    commit_temp(tmp, path);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    for (auto it = created.rbegin(); it != created.rend(); ++it)
      fs::remove(*it, ec);  // a folder only if empty
    throw;
  }
}

}  // namespace

void write_file_atomic(const std::string& path, const std::string& text) {
  commit_temp(write_temp(path, text), path);
}

void save_mesh(const Mesh& mesh, const std::string& path, const SaveOptions& options) {
  const std::string ext = lower_extension(path);
  if (const std::string why = unwritable_format(path); !why.empty()) {
    throw IoError(IoError::Kind::kUnknownFormat, path, why);
  }
  if (options.face_colors && options.face_colors->size() != mesh.n_faces()) {
    throw OptionError("face colour count " + std::to_string(options.face_colors->size()) +
                      " does not match " + std::to_string(mesh.n_faces()) + " faces");
  }
  if (ext == "obj") {
    detail::SideFiles side;
    const std::string text = detail::obj_text(mesh, options, path, side);
    write_with_side_files(path, text, side);
    return;
  }
  // STL, glTF and binary OFF store 32-bit floats, and so do PLY and OFF wherever the coordinates are floats.
  // A coordinate beyond a float's range would be written as inf (a file basin and every other reader refuse),
  // one far below it as 0 (a tiny mesh collapsed to a point): PLY and text OFF then store every coordinate as
  // a double, the other formats write nothing and say so.
  const BeyondFloat beyond = beyond_float_range(mesh);
  const bool holds_doubles = ext == "ply" || (ext == "off" && !options.binary);
  if (beyond.vertex >= 0 && !holds_doubles) {
    std::ostringstream x;
    x << beyond.value;
    const std::string what = ext == "off" ? "binary off" : ext;
    throw IoError(IoError::Kind::kBadCoordinates, path,
                  "vertex " + std::to_string(beyond.vertex) + " has a coordinate (" + x.str() +
                      (beyond.below ? ") below the range of the 32-bit floats " + what +
                                          " stores (it would be written as 0)"
                                    : ") beyond the 32-bit floats " + what + " stores (3.4e38 at most)") +
                      ": nothing written; a .ply, .obj or text .off output keeps it");
  }
  if (ext == "gltf" || ext == "glb") {
    write_file_atomic(path, detail::gltf_bytes(mesh, path, ext == "glb", options));
    return;
  }
  OpenMesh::IO::Options opt;
  if (options.binary) opt += OpenMesh::IO::Options::Binary;
  Mesh copy;
  const Mesh* to_write = &mesh;
  const CornerAttributes* attr = options.attributes && !options.attributes->empty() ? options.attributes : nullptr;
  if (attr && ext == "ply") {
    // PLY holds attributes per vertex: a vertex per distinct (position, wedge), its normal, texture
    // coordinates (v up, as PLY writers have it) and colour (bytes).
    std::vector<float> values;
    const MeshArrays split = split_vertices(mesh, *attr, values);
    copy = from_arrays(split);
    const size_t stride = static_cast<size_t>(attr->stride);
    if (const AttributeChannel* n = attr->channel("NORMAL")) {
      copy.request_vertex_normals();
      for (auto v : copy.vertices()) {
        const float* x = values.data() + static_cast<size_t>(v.idx()) * stride + static_cast<size_t>(n->offset);
        copy.set_normal(v, Vec3(x[0], x[1], x[2]));
      }
      opt += OpenMesh::IO::Options::VertexNormal;
    }
    if (const AttributeChannel* t = attr->channel("TEXCOORD_0")) {
      copy.request_vertex_texcoords2D();
      for (auto v : copy.vertices()) {
        const float* x = values.data() + static_cast<size_t>(v.idx()) * stride + static_cast<size_t>(t->offset);
        copy.set_texcoord2D(v, Mesh::TexCoord2D(x[0], 1.0f - x[1]));
      }
      opt += OpenMesh::IO::Options::VertexTexCoord;
    }
    if (const AttributeChannel* c = attr->channel("COLOR_0")) {
      copy.request_vertex_colors();
      for (auto v : copy.vertices()) {
        const float* x = values.data() + static_cast<size_t>(v.idx()) * stride + static_cast<size_t>(c->offset);
        auto byte = [](float f) { return static_cast<unsigned char>(std::lround(std::clamp(f, 0.0f, 1.0f) * 255)); };
        copy.set_color(v, Mesh::Color(byte(x[0]), byte(x[1]), byte(x[2])));
      }
      opt += OpenMesh::IO::Options::VertexColor;
    }
    to_write = &copy;
  }
  if (options.face_colors && (ext == "ply" || ext == "off")) {
    if (to_write != &copy) copy = mesh;
    copy.request_face_colors();
    for (auto f : copy.faces()) {
      const Rgb& c = (*options.face_colors)[f.idx()];
      copy.set_color(f, Mesh::Color(c[0], c[1], c[2]));
    }
    opt += OpenMesh::IO::Options::FaceColor;
    to_write = &copy;
  }
  // PLY and OFF are written here; STL, float32 by definition, by OpenMesh.
  if (ext == "ply" || ext == "off") {
    detail::WrittenProperties w;
    w.binary = options.binary;
    w.vertex_normals = opt.check(OpenMesh::IO::Options::VertexNormal);
    w.vertex_texcoords = opt.check(OpenMesh::IO::Options::VertexTexCoord);
    w.vertex_colours = opt.check(OpenMesh::IO::Options::VertexColor);
    w.face_colours = opt.check(OpenMesh::IO::Options::FaceColor);
    w.exact_coordinates = options.exact_coordinates || beyond.vertex >= 0;
    detail::SideFiles side;
    if (ext == "ply") w.texture_file = ply_texture_beside(mesh, path, options, side);
    write_with_side_files(
        path, ext == "ply" ? detail::ply_bytes(*to_write, w) : detail::off_bytes(*to_write, w), side);
    return;
  }
  const std::string tmp = temp_name_for(path);
  bool ok = false;
  {
    MuteOpenMeshStreams mute;
    ok = OpenMesh::IO::write_mesh(*to_write, tmp, opt, 17);
  }
  if (!ok) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw IoError(IoError::Kind::kWrite, path, "cannot be written (directory missing or not writable?)");
  }
  commit_temp(tmp, path);
}

/// "image/png" or "image/jpeg" by the file's first bytes; "" for anything else or a file that cannot be read.
std::string image_kind(const std::string& file) {
  unsigned char b[8] = {};
  std::ifstream f(file, std::ios::binary);
  f.read(reinterpret_cast<char*>(b), 8);
  if (f.gcount() >= 8 && std::memcmp(b, "\x89PNG\r\n\x1a\n", 8) == 0) return "image/png";
  if (f.gcount() >= 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF) return "image/jpeg";
  return "";
}

std::vector<EncodedImage> base_color_textures(const LoadedMesh& in) {
  if (in.gltf_assets) {
    std::vector<EncodedImage> out = gltf_base_color_textures(*in.gltf_assets);
    out.resize(in.materials.size());
    return out;
  }
  std::vector<EncodedImage> out(in.materials.size());
  for (size_t m = 0; m < in.materials.size(); ++m) {
    const std::string& file = in.materials[m].texture_file;
    if (file.empty()) continue;
    out[m].source = file;
    std::ifstream f(file, std::ios::binary);
    out[m].bytes.assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
    out[m].mime = image_kind(file);  // by the bytes, not the name
  }
  return out;
}

std::vector<std::string> files_beside(const std::string& path) {
  const std::string ext = lower_extension(path);
  std::vector<std::string> named;
  if (ext == "obj") named = detail::obj_files_beside(path);
  if (ext == "gltf") named = detail::gltf_files_beside(path);
  if (ext == "ply") {
    std::ifstream in(path, std::ios::binary);
    for (std::string line; std::getline(in, line) && line.rfind("end_header", 0) != 0;) {
      while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
      if (line.rfind("comment TextureFile ", 0) == 0) named.push_back(line.substr(20));
    }
  }
  std::vector<std::string> out;
  for (const std::string& n : named) {
    out.push_back((fs::path(path).parent_path() / detail::forward_slashes(n)).lexically_normal().string());
  }
  return out;
}

std::vector<std::string> not_written(const LoadedMesh& in, const std::string& path) {
  const std::string to = lower_extension(path);
  const std::string from = in.report.format;
  const bool to_gltf = to == "gltf" || to == "glb";
  const bool from_gltf = from == "gltf" || from == "glb";
  const bool same_format = to == from || (to_gltf && from_gltf);
  const std::string format = upper(to);
  const std::string output = format + " output";
  std::vector<std::string> out;
  // Attribute channels the format has no place for.
  std::vector<std::string> held;
  if (to == "obj") held = {"TEXCOORD_0", "NORMAL"};
  if (to == "ply") held = {"NORMAL", "TEXCOORD_0", "COLOR_0"};
  std::string lost;
  for (const AttributeChannel& c : in.attributes.channels) {
    if (!to_gltf && std::find(held.begin(), held.end(), c.name) == held.end()) lost += (lost.empty() ? "" : ", ") + c.name;
  }
  if (!lost.empty()) {
    out.push_back("attributes " + lost + " not written: " + output + " holds " +
                  (held.empty() ? std::string("positions alone") : "only " + [&] {
                    std::string h;
                    for (const std::string& x : held) h += (h.empty() ? "" : ", ") + x;
                    return h;
                  }()));
  }
  // PLY colours are bytes of red, green and blue.
  const AttributeChannel* colour = in.attributes.channel("COLOR_0");
  if (to == "ply" && colour && colour->width == 4) {
    bool translucent = false;
    for (size_t w = 0; w < in.attributes.wedge_count() && !translucent; ++w) {
      translucent = in.attributes.wedge(static_cast<int32_t>(w))[colour->offset + 3] < 1.0f;
    }
    if (translucent) out.push_back("COLOR_0 alpha not written: PLY output holds red, green and blue");
  }
  // Images that hold no texture (an image URI may name any file) or lie outside the asset's folder.
  if (in.gltf_assets && (to_gltf || to == "obj" || to == "ply")) {
    for (const std::string& w : gltf_image_warnings(*in.gltf_assets)) out.push_back(w);
  }
  // Part names (OBJ o and g, glTF node and mesh names): OBJ and glTF hold them.
  if (!in.names.empty() && to != "obj" && !to_gltf) {
    out.push_back("part names (" + std::to_string(in.names.size()) +
                  ": OBJ o and g, glTF node and mesh names) not written: " + output +
                  " holds none (obj, gltf and glb do)");
  }
  const std::string materials = "materials (" + std::to_string(in.materials.size()) + ")";
  if (!in.materials.empty() && to == "ply") {
    // One texture for all faces (comment TextureFile), the faces' one textured material's, and no material.
    const std::vector<EncodedImage> textures = base_color_textures(in);
    std::set<int32_t> textured;
    for (const int32_t m : in.face_materials) {
      if (m >= 0 && static_cast<size_t>(m) < textures.size() && !textures[static_cast<size_t>(m)].bytes.empty()) {
        textured.insert(m);
      }
    }
    const bool mapped = in.attributes.channel("TEXCOORD_0") != nullptr;
    const std::string holds = output + " holds one texture for all faces (comment TextureFile) and no material";
    if (textured.size() == 1 && mapped) {
      // Nothing lost where the texture is all the material is (a PLY's own, an OBJ's white map_Kd material).
      const MaterialInfo& sole = in.materials[static_cast<size_t>(*textured.begin())];
      const bool plain = sole.base_color == std::array<double, 4>{1, 1, 1, 1} &&
                         sole.alpha_mode == AlphaMode::kOpaque && !sole.double_sided;
      const bool others = std::any_of(in.face_materials.begin(), in.face_materials.end(),
                                      [&](int32_t m) { return m >= 0 && m != *textured.begin(); });
      if (!plain || others) {
        out.push_back(materials + " not written but the base colour texture of " + sole.name.substr(0, 80) + ": " +
                      holds);
      }
    } else if (textured.empty()) {
      if (!same_format) out.push_back(materials + " not written: " + holds);
    } else {
      out.push_back(materials + " and their textures not written: " + holds + ", and the faces have " +
                    (mapped ? std::to_string(textured.size()) + " textured materials"
                            : std::string("no texture coordinates to map one with")));
    }
    return out;
  }
  if (same_format) return out;
  if (!in.materials.empty() && to != "obj" && !to_gltf) {
    out.push_back(materials + " and their textures not written: " + output + " holds none (obj, gltf and glb do)");
    return out;
  }
  if (to == "obj" && from_gltf) {
    // Per material, glTF's alpha cut-out and double-sidedness, which an MTL library has no statement for.
    std::vector<std::string> masked, two_sided;
    for (size_t m = 0; m < in.materials.size(); ++m) {
      const MaterialInfo& info = in.materials[m];
      const std::string name = info.name.empty() ? "material " + std::to_string(m) : info.name.substr(0, 80);
      if (info.alpha_mode == AlphaMode::kMask) {
        std::ostringstream cutoff;
        cutoff << info.alpha_cutoff;
        masked.push_back(name + " (alphaCutoff " + cutoff.str() + ")");
      }
      if (info.double_sided) two_sided.push_back(name);
    }
    auto listed = [](const std::vector<std::string>& names) {
      constexpr size_t kShown = 8;
      std::string s = names.size() == 1 ? "material " : "materials ";
      for (size_t k = 0; k < names.size() && k < kShown; ++k) s += (k ? ", " : "") + names[k];
      if (names.size() > kShown) s += " and " + std::to_string(names.size() - kShown) + " more";
      return s;
    };
    if (!masked.empty()) {
      out.push_back("glTF alphaMode MASK of " + listed(masked) + " not written: " + output +
                    " has no alpha cut-out (a base colour texture's alpha goes to map_d, which OBJ readers blend; "
                    "without one the faces are opaque)");
    }
    if (!two_sided.empty()) {
      out.push_back("glTF doubleSided of " + listed(two_sided) + " not written: " + output +
                    " has no double-sided materials (a reader may cull their back faces)");
    }
  }
  if (to == "obj" && in.gltf_assets) {
    std::string lost_here;
    for (const std::string& w : gltf_material_losses_in_obj(*in.gltf_assets)) lost_here += (lost_here.empty() ? "" : ", ") + w;
    if (!lost_here.empty()) {
      out.push_back("glTF " + lost_here + " not written: " + output +
                    " holds a colour, opacity and base colour texture per material");
    }
  }
  // A base colour texture glTF cannot embed: `where` names it, as the input does.
  auto not_embedded = [&](const std::string& where, const std::string& file, const std::string& material,
                          const char* coordinates) {
    // By its bytes: a file named .jpg that is not one is not embedded either (base_color_textures).
    if (!in.attributes.channel("TEXCOORD_0")) {
      out.push_back(where + " (material " + material + ") not embedded: the faces have no texture coordinates (" +
                    coordinates + ") to map it with");
    } else if (image_kind(file).empty()) {
      out.push_back(where + " (material " + material + ") not embedded: it is not a PNG or JPEG image, and glTF holds those");
    }
  };
  if (to_gltf && from == "ply") {
    for (const MaterialInfo& m : in.materials) {
      std::error_code ec;
      if (m.texture_file.empty() || !fs::is_regular_file(m.texture_file, ec)) continue;  // reported on load
      not_embedded("base colour texture " + m.texture_file, m.texture_file, m.name, "u, v or texcoord");
    }
  }
  if (to_gltf && !in.material_libraries.empty()) {
    std::map<std::string, size_t> other_maps;  // key -> statements
    for (const std::string& lib : in.material_libraries) {
      const std::vector<detail::MtlTexture> textures = detail::material_library_textures(lib);
      for (const detail::MtlTexture& t : textures) {
        if (!t.found) continue;  // reported on load
        if (t.key == "map_d") {
          // The alpha of the material's own base colour texture (Blender writes it so) is glTF's too: BLEND.
          const auto same = [&t](const detail::MtlTexture& k) {
            return k.key == "map_Kd" && k.material == t.material && k.file == t.file;
          };
          if (std::any_of(textures.begin(), textures.end(), same)) continue;
        }
        if (t.key != "map_Kd") {
          ++other_maps[t.key];
          continue;
        }
        not_embedded(lib + ": base colour texture " + t.written, (fs::path(lib).parent_path() / t.file).string(),
                     t.material, "vt");
      }
    }
    if (!other_maps.empty()) {
      std::string keys;
      for (const auto& [key, n] : other_maps) keys += (keys.empty() ? "" : ", ") + key + " (" + std::to_string(n) + ")";
      out.push_back("OBJ material maps other than map_Kd not written: " + keys + "; " + output +
                    " takes each material's colour and base colour texture");
    }
  }
  return out;
}

std::vector<int> read_labels(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw IoError(IoError::Kind::kNotFound, path, "no such file");
  std::ifstream in(path);
  if (!in) throw IoError(IoError::Kind::kUnreadable, path, "cannot be opened for reading");
  std::vector<int> labels;
  std::string line;
  size_t line_no = 0;
  while (std::getline(in, line)) {
    if (++line_no == 1) detail::drop_utf8_bom(line);
    size_t a = line.find_first_not_of(" \t\r");
    if (a == std::string::npos || line[a] == '#') continue;
    size_t b = line.find_last_not_of(" \t\r");
    const std::string tok = line.substr(a, b - a + 1);
    char* end = nullptr;
    errno = 0;
    const long v = std::strtol(tok.c_str(), &end, 10);
    if (errno != 0 || *end != '\0' || v < -1 || v > std::numeric_limits<int>::max()) {
      throw IoError(IoError::Kind::kParse, path,
                    "line " + std::to_string(line_no) + ": '" + tok + "' is not a label (an integer >= -1)");
    }
    labels.push_back(static_cast<int>(v));
  }
  return labels;
}

void write_labels(const std::string& path, const std::vector<int>& labels) {
  std::string text;
  text.reserve(labels.size() * 4);
  for (int l : labels) {
    text += std::to_string(l);
    text += '\n';
  }
  write_file_atomic(path, text);
}

}  // namespace basin
