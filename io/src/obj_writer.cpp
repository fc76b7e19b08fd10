// Wavefront OBJ writer: every coordinate in its shortest form that reads back to the same double
// (std::to_chars), so a mesh written and read back is the same mesh; OpenMesh's writer rounds to float first.
// With attributes, vt and vn lines and v/t/n corners; with materials, usemtl groups and the input's material
// libraries (and the textures they name) beside the output.
#include <algorithm>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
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

// Whether a material library statement's key names a texture file.
bool is_texture_key(const std::string& key) {
  return key.rfind("map_", 0) == 0 || key == "bump" || key == "disp" || key == "decal" || key == "refl" ||
         key == "norm";
}

// `bytes` to be written to `to`, unless `from` is that very file (an output beside its input leaves the
// input's files alone).
void write_beside(const fs::path& from, const fs::path& to, const std::string& bytes, SideFiles& side) {
  std::error_code ec;
  if (fs::equivalent(from, to, ec)) return;
  side.add(to.string(), bytes);
}

std::string bytes_of(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

// A material library as its copy beside an output has it: the file names of its texture statements with '/'
// where the input wrote '\' (so that the copy reads anywhere), those in `renamed` (as the library writes them,
// with '/') under their new names, every other line as it was.
std::string library_for_output(const fs::path& lib, const std::map<std::string, std::string>& renamed) {
  std::string text = bytes_of(lib), out;
  out.reserve(text.size());
  for (size_t at = 0; at < text.size();) {
    const size_t end = std::min(text.find('\n', at), text.size() - 1) + 1;
    std::string line = text.substr(at, end - at);
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (is_texture_key(key)) {
      line = forward_slashes(line);
      for (const auto& [from, to] : renamed) {
        const size_t k = line.rfind(from);
        if (k != std::string::npos && k > 0 && (line[k - 1] == ' ' || line[k - 1] == '\t')) {
          line.replace(k, from.size(), to);
          break;
        }
      }
    }
    out += line;
    at = end;
  }
  return out;
}

// Whether `to` is one of `inputs` (SaveOptions::inputs), the files the load read: never replaced.
bool is_input(const fs::path& to, const std::vector<std::string>* inputs) {
  if (!inputs) return false;
  std::error_code ec;
  return std::any_of(inputs->begin(), inputs->end(), [&](const std::string& f) { return fs::equivalent(f, to, ec); });
}

// Where a file written beside an output goes: `dir / name`, unless a different file of that name is there
// already (another input's library or texture of the same name, when a batch writes several inputs into one
// folder), which is left alone: then `<stem>_<name>`, or `<stem>_2_<name>`, ... A file with the same bytes,
// or the source itself (an output beside its input), is the same file. A file the load read (`inputs`) is
// never taken, even where an earlier output named it, nor a name this output gave another file (`used`). A
// file this output holds to write (`side`) counts as there already.
std::string name_beside(const fs::path& dir, const std::string& name, const std::string& stem,
                        const fs::path& from, const std::string& bytes, const std::set<std::string>& earlier,
                        const std::vector<std::string>* inputs, const SideFiles& side,
                        const std::set<std::string>& used = {}) {
  const fs::path rel(name);
  for (int n = 0;; ++n) {
    const std::string candidate =
        n == 0 ? name
               : (rel.parent_path() / (stem + (n > 1 ? "_" + std::to_string(n) : std::string()) + "_" +
                                      rel.filename().string()))
                     .generic_string();
    if (used.count(candidate)) continue;
    const fs::path to = dir / candidate;
    if (const std::string* held = side.bytes_at(to.string())) {
      if (*held == bytes) return candidate;
      continue;
    }
    std::error_code ec;
    if (!fs::exists(to, ec) || (!from.empty() && fs::equivalent(from, to, ec))) return candidate;
    if (is_input(to, inputs)) continue;
    if (earlier.count(candidate)) return candidate;
    // The same bytes: the size first, so that a large texture of another name is not read.
    const std::uintmax_t size = fs::file_size(to, ec);
    if (!ec && size == bytes.size() && bytes_of(to) == bytes) {
      return candidate;
    }
  }
}

// The files an earlier output at `path` named beside itself: written again, they are its own to replace, not
// another input's.
std::set<std::string> files_of_earlier_output(const std::string& path) {
  const std::vector<std::string> names = obj_files_beside(path);
  return std::set<std::string>(names.begin(), names.end());
}

// A material's name as a library of the output's own writes it (newmtl and usemtl): '#' starts a comment in
// OBJ, so it becomes '_'; a material without a name is called material<k>.
std::string mtl_name(const std::string& name, size_t index) {
  std::string out = name;
  std::replace(out.begin(), out.end(), '#', '_');
  const bool blank = out.find_first_not_of(" \t") == std::string::npos;
  return blank ? "material" + std::to_string(index) : out;
}

// A part's name as an `o` or `g` line writes it: '#' would start a comment and a line break end the line, so
// both become '_'.
std::string obj_name(const std::string& name) {
  std::string out = name;
  for (char& c : out) {
    if (c == '#' || c == '\n' || c == '\r') c = '_';
  }
  return out;
}

}  // namespace

std::vector<std::string> obj_files_beside(const std::string& path) {
  std::vector<std::string> out;
  std::ifstream in(path);
  std::string line;
  for (int n = 0; n < 64 && std::getline(in, line); ++n) {  // the header: mtllib lines come first
    if (line.rfind("mtllib ", 0) != 0) continue;
    std::string lib = line.substr(7);
    while (!lib.empty() && (lib.back() == '\r' || lib.back() == ' ')) lib.pop_back();
    out.push_back(lib);
    for (const MtlTexture& t : material_library_textures((fs::path(path).parent_path() / lib).string())) {
      out.push_back(t.file);
    }
  }
  return out;
}

// A texture statement's file is the last token of the line, or the rest of it after the options when the name
// has spaces (the longest tail of tokens that names a file beside the library).
std::vector<MtlTexture> material_library_textures(const std::string& library) {
  std::vector<MtlTexture> out;
  const fs::path lib(library);
  std::ifstream in(lib);
  std::string line, material;
  for (bool first = true; std::getline(in, line); first = false) {
    if (first) drop_utf8_bom(line);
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
    if (!is_texture_key(key) || tokens.empty()) continue;
    MtlTexture t{material, key, tokens.back(), forward_slashes(tokens.back()), false};
    for (size_t from = 0; from < tokens.size() && !t.found; ++from) {
      std::string tail = tokens[from];
      for (size_t k = from + 1; k < tokens.size(); ++k) tail += " " + tokens[k];
      std::error_code ec;
      if (fs::is_regular_file(lib.parent_path() / forward_slashes(tail), ec)) {
        t = {material, key, tail, forward_slashes(tail), true};
      }
    }
    out.push_back(t);
  }
  return out;
}

std::string texture_beside(const std::string& path, const EncodedImage& image, size_t material,
                           std::map<std::string, std::string>& written,
                           const std::vector<std::string>* inputs, const std::set<std::string>& earlier,
                           SideFiles& side) {
  std::string ext = image.mime == "image/png" ? "png" : image.mime == "image/jpeg" ? "jpg" : "";
  if (ext.empty()) {
    ext = fs::path(image.source).extension().string();  // ".tga", or ""
    if (!ext.empty()) ext.erase(0, 1);
  }
  if (image.bytes.empty() || ext.empty()) return "";
  const std::string bytes(image.bytes.begin(), image.bytes.end());
  auto it = written.find(bytes);
  if (it == written.end()) {
    std::set<std::string> used;
    for (const auto& [b, n] : written) used.insert(n);
    const std::string stem = fs::path(path).stem().string();
    const std::string name =
        name_beside(fs::path(path).parent_path(), stem + "_material" + std::to_string(material) + "." + ext,
                    stem, {}, bytes, earlier, inputs, side, used);
    write_beside({}, fs::path(path).parent_path() / name, bytes, side);
    it = written.emplace(bytes, name).first;
  }
  return it->second;
}

std::vector<std::string> missing_material_files(const std::vector<std::string>& libraries) {
  std::vector<std::string> out;
  for (const std::string& lib : libraries) {
    std::error_code ec;
    if (!fs::is_regular_file(lib, ec)) {
      out.push_back("material library " + lib +
                    " (mtllib) not found: its textures are not copied beside an output");
      continue;
    }
    for (const MtlTexture& t : material_library_textures(lib)) {
      if (t.found) continue;
      const fs::path looked = (fs::path(lib).parent_path() / t.file).lexically_normal();
      out.push_back(lib + ": " + t.key + " texture " + t.written + " (material " + t.material +
                    ") not found at " + looked.string() + " (not copied beside an output)");
    }
  }
  return out;
}

std::string obj_text(const Mesh& mesh, const SaveOptions& options, const std::string& path, SideFiles& side) {
  std::string out;
  out.reserve(mesh.n_vertices() * 60 + mesh.n_faces() * 24 + 64);
  out += "# " + std::to_string(mesh.n_vertices()) + " vertices, " + std::to_string(mesh.n_faces()) + " faces\n";
  // The material libraries, copied beside the output with the textures they name (relative paths kept, but
  // never out of the output's folder).
  const fs::path dir = fs::path(path).parent_path();
  const std::string stem = fs::path(path).stem().string();
  const std::set<std::string> earlier = files_of_earlier_output(path);
  const bool input_libraries = options.material_libraries && !options.material_libraries->empty();
  const bool own_library = !input_libraries && options.base_color_textures && options.materials &&
                           !options.materials->empty() && options.face_labels;
  if (input_libraries) {
    for (const std::string& lib : *options.material_libraries) {
      const fs::path src(lib);
      std::map<std::string, std::string> renamed;  // texture names the library's copy writes otherwise
      for (const MtlTexture& tex : material_library_textures(lib)) {
        if (!tex.found) continue;
        const fs::path from = src.parent_path() / tex.file;
        const std::string bytes = bytes_of(from);
        // A texture up or away from the library's folder (../common/wood.png, an absolute path) goes beside
        // the output by its file name: the output's folder holds all it needs, and nothing outside is written.
        const fs::path rel = fs::path(tex.file).lexically_normal();
        const bool inside = !rel.is_absolute() && !rel.empty() && *rel.begin() != "..";
        const std::string wanted = inside ? tex.file : rel.filename().string();
        const std::string name = name_beside(dir, wanted, stem, from, bytes, earlier, options.inputs, side);
        if (name != tex.file) renamed[tex.file] = name;
        write_beside(from, dir / name, bytes, side);
      }
      std::string name = src.filename().string();
      std::error_code ec;
      if (fs::is_regular_file(src, ec)) {
        const std::string text = library_for_output(src, renamed);
        name = name_beside(dir, name, stem, src, text, earlier, options.inputs, side);
        write_beside(src, dir / name, text, side);
      }
      out += "mtllib " + name + "\n";
    }
  } else if (own_library) {
    // Materials from a format that holds them otherwise (glTF): a library of the output's own, each material's
    // colour and base colour texture, each distinct image written once beside the output as
    // <stem>_material<k>.<ext> (k: the first material that has it). These names are the output's own.
    std::string lib = "# materials of " + fs::path(path).filename().string() + "\n";
    std::map<std::string, std::string> written;  // image bytes -> file name
    for (size_t m = 0; m < options.materials->size(); ++m) {
      const MaterialInfo& info = (*options.materials)[m];
      lib += "newmtl " + mtl_name(info.name, m) + "\nKd";
      for (int k = 0; k < 3; ++k) put_number(lib, info.base_color[static_cast<size_t>(k)]);
      lib += '\n';
      // glTF draws the alpha of an OPAQUE material as 1, and a MASK's as all or nothing: d (which every OBJ
      // reader blends) only for BLEND.
      if (info.alpha_mode == AlphaMode::kBlend && info.base_color[3] < 1) {
        lib += 'd';
        put_number(lib, info.base_color[3]);
        lib += '\n';
      }
      if (m >= options.base_color_textures->size()) continue;
      const std::string name =
          texture_beside(path, (*options.base_color_textures)[m], m, written, options.inputs, earlier, side);
      if (name.empty()) continue;
      lib += "map_Kd " + name + "\n";
      // The texture's alpha, where the material uses it, as an opacity map of the same image (Blender's
      // exporter writes it so, and OBJ readers, ours too, blend it); a MASK's cut-out becomes a blend.
      if (info.alpha_mode != AlphaMode::kOpaque) lib += "map_d " + name + "\n";
    }
    const std::string lib_name =
        name_beside(dir, stem + ".mtl", stem, {}, lib, earlier, options.inputs, side);
    write_beside({}, dir / lib_name, lib, side);
    out += "mtllib " + lib_name + "\n";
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
  // Faces, grouped by material where the faces have one (usemtl before each change). A face without one after
  // faces with one names kNoMaterialName, as usemtl holds until the next: the faces keep their order (a
  // --write-labels file is per face of the output, in order).
  const std::vector<int32_t>* labels = options.face_labels;
  if (labels && labels->size() != mesh.n_faces()) labels = nullptr;
  const bool named = labels && options.materials;
  int32_t current = -2;  // -2: no usemtl yet, -1: kNoMaterialName, -3: to be named again (after o or g)
  // Part names: an `o` line where the object changes (a new object has no group), a `g` line where the group
  // does (`g default`, the spec's name for none, where it ends). OBJ has no way to leave an object: a face of
  // no object after faces of one stays in theirs.
  const std::vector<int32_t>* parts = options.face_names;
  if (!options.names || (parts && parts->size() != mesh.n_faces())) parts = nullptr;
  const PartName no_part;
  PartName part;  // what a reader holds
  for (auto f : mesh.faces()) {
    if (parts) {
      const int32_t n = (*parts)[f.idx()];
      const PartName& want =
          n >= 0 && static_cast<size_t>(n) < options.names->size() ? (*options.names)[n] : no_part;
      const size_t before = out.size();
      if (want.object != part.object && !want.object.empty()) {
        out += "o " + obj_name(want.object) + "\n";
        part = {want.object, ""};
      }
      if (want.group != part.group) {
        out += "g " + (want.group.empty() ? std::string("default") : obj_name(want.group)) + "\n";
        part.group = want.group;
      }
      // A reader may start a new object or group with its default material: the face's is named again.
      if (out.size() != before && current != -2) current = -3;
    }
    if (named) {
      const int32_t l = (*labels)[f.idx()];
      if (l != current && l >= 0 && static_cast<size_t>(l) < options.materials->size()) {
        const std::string& name = (*options.materials)[l].name;
        out += "usemtl " + (own_library ? mtl_name(name, static_cast<size_t>(l)) : name) + "\n";
        current = l;
      } else if ((current >= 0 || current == -3) &&
                 (l < 0 || static_cast<size_t>(l) >= options.materials->size())) {
        out += std::string("usemtl ") + kNoMaterialName + "\n";
        current = -1;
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
