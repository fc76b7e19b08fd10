// Wavefront OBJ writer: every coordinate in its shortest form that reads back to the same double
// (std::to_chars), so a mesh written and read back is the same mesh; OpenMesh's writer rounds to float first.
// With attributes, vt and vn lines and v/t/n corners; with materials, usemtl groups and the input's material
// libraries (and the textures they name) beside the output.
#include <charconv>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "io_internal.hpp"

namespace basin::detail {

namespace {

namespace fs = std::filesystem;

void put_number(std::string& out, double x) {
  char buf[64];
  buf[0] = ' ';
  const auto r = std::to_chars(buf + 1, buf + sizeof buf, x == 0 ? 0.0 : x);  // no "-0"
  out.append(buf, r.ptr);
}

void put_index(std::string& out, int64_t i) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, i);
  out.append(buf, r.ptr);
}

void copy_beside(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  if (!fs::exists(from, ec) || fs::equivalent(from, to, ec)) return;
  std::ifstream in(from, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  fs::create_directories(to.parent_path(), ec);
  write_file_atomic(to.string(), bytes.str());
}

}  // namespace

// A texture statement's file is the last token of the line, or the rest of it after the options when the name
// has spaces (the longest tail of tokens that names a file beside the library).
std::vector<MtlTexture> material_library_textures(const std::string& library) {
  std::vector<MtlTexture> out;
  const fs::path lib(library);
  std::ifstream in(lib);
  std::string line, material;
  while (std::getline(in, line)) {
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) line.pop_back();
    std::istringstream words(line);
    std::string key;
    words >> key;
    std::vector<std::string> tokens;
    for (std::string t; words >> t;) tokens.push_back(t);
    if (key == "newmtl") {
      material.clear();
      for (size_t k = 0; k < tokens.size(); ++k) material += (k ? " " : "") + tokens[k];
      continue;
    }
    if (key.rfind("map_", 0) != 0 && key != "bump" && key != "disp" && key != "decal" && key != "refl" &&
        key != "norm") {
      continue;
    }
    if (tokens.empty()) continue;
    std::string name = tokens.back();
    for (size_t from = 0; from < tokens.size(); ++from) {
      std::string tail = tokens[from];
      for (size_t k = from + 1; k < tokens.size(); ++k) tail += " " + tokens[k];
      if (fs::exists(lib.parent_path() / tail)) {
        name = tail;
        break;
      }
    }
    out.push_back({material, key, name});
  }
  return out;
}

std::string obj_text(const Mesh& mesh, const SaveOptions& options, const std::string& path) {
  std::string out;
  out.reserve(mesh.n_vertices() * 60 + mesh.n_faces() * 24 + 64);
  out += "# " + std::to_string(mesh.n_vertices()) + " vertices, " + std::to_string(mesh.n_faces()) + " faces\n";
  // The material libraries, copied beside the output with the textures they name (relative paths kept).
  if (options.material_libraries) {
    const fs::path dir = fs::path(path).parent_path();
    for (const std::string& lib : *options.material_libraries) {
      const fs::path src(lib);
      copy_beside(src, dir / src.filename());
      for (const MtlTexture& tex : material_library_textures(lib)) {
        copy_beside(src.parent_path() / tex.file, dir / tex.file);
      }
      out += "mtllib " + src.filename().string() + "\n";
    }
  }
  // Deleted elements are skipped and the rest numbered densely, in order.
  std::vector<int64_t> number(mesh.n_vertices(), 0);
  int64_t next = 0;
  for (auto v : mesh.vertices()) {
    number[v.idx()] = ++next;
    const Vec3& p = mesh.point(v);
    out += 'v';
    for (int k = 0; k < 3; ++k) put_number(out, p[k]);
    out += '\n';
  }
  // Attributes: a vt line per distinct texture coordinate wedge, a vn line per distinct normal wedge.
  const CornerAttributes* a = options.attributes && !options.attributes->empty() ? options.attributes : nullptr;
  if (a && a->corners.size() != 3 * mesh.n_faces()) {
    throw OptionError("attributes: " + std::to_string(a->corners.size()) + " corner wedges for " +
                      std::to_string(mesh.n_faces()) + " faces");
  }
  const AttributeChannel* uv = a ? a->channel("TEXCOORD_0") : nullptr;
  const AttributeChannel* nrm = a ? a->channel("NORMAL") : nullptr;
  std::vector<int64_t> vt_of, vn_of;  // per wedge
  if (a) {
    vt_of.assign(a->wedge_count(), 0);
    vn_of.assign(a->wedge_count(), 0);
    std::map<std::vector<float>, int64_t> seen_vt, seen_vn;
    for (int32_t w : a->corners) {
      if (w < 0 || static_cast<size_t>(w) >= a->wedge_count()) throw OptionError("attributes: wedge out of range");
      const float* x = a->wedge(w);
      if (uv && vt_of[w] == 0) {
        std::vector<float> key{x[uv->offset], x[uv->offset + 1]};
        const auto it = seen_vt.emplace(key, static_cast<int64_t>(seen_vt.size() + 1));
        if (it.second) {
          out += "vt";
          put_number(out, key[0]);
          put_number(out, 1.0 - key[1]);  // OBJ's v runs up the image
          out += '\n';
        }
        vt_of[w] = it.first->second;
      }
      if (nrm && vn_of[w] == 0) {
        std::vector<float> key{x[nrm->offset], x[nrm->offset + 1], x[nrm->offset + 2]};
        const auto it = seen_vn.emplace(key, static_cast<int64_t>(seen_vn.size() + 1));
        if (it.second) {
          out += "vn";
          for (float c : key) put_number(out, c);
          out += '\n';
        }
        vn_of[w] = it.first->second;
      }
    }
  }
  // Faces, grouped by material where the faces have one (usemtl before each change).
  const std::vector<int32_t>* labels = options.face_labels;
  if (labels && labels->size() != mesh.n_faces()) labels = nullptr;
  const bool named = labels && options.materials;
  int32_t current = -2;
  for (auto f : mesh.faces()) {
    if (named) {
      const int32_t l = (*labels)[f.idx()];
      if (l != current && l >= 0 && static_cast<size_t>(l) < options.materials->size()) {
        out += "usemtl " + (*options.materials)[l].name + "\n";
        current = l;
      }
    }
    out += 'f';
    int k = 0;
    for (auto v : mesh.fv_range(f)) {
      out += ' ';
      put_index(out, number[v.idx()]);
      if (a) {
        const int32_t w = a->corners[3 * f.idx() + k];
        if (uv || nrm) out += '/';
        if (uv) put_index(out, vt_of[w]);
        if (nrm) {
          out += '/';
          put_index(out, vn_of[w]);
        }
      }
      ++k;
    }
    out += '\n';
  }
  return out;
}

}  // namespace basin::detail
