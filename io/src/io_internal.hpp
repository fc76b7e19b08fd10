#pragma once
// Private to the io library: what a format reader hands to load_mesh's shared validation and clean-up, and
// the readers that do not go through OpenMesh (our OBJ reader and writer, glTF through tinygltf).
#include <charconv>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "basin/error.hpp"
#include "basin/io.hpp"

namespace basin {
/// The base colour texture of each material of a glTF's assets (empty where there is none).
std::vector<EncodedImage> gltf_base_color_textures(const GltfAssets& assets);
/// One warning per image of a glTF's assets that an output leaves out (its bytes are not PNG or JPEG), and per
/// image whose URI names a file outside the asset's folder.
std::vector<std::string> gltf_image_warnings(const GltfAssets& assets);
/// What an OBJ material library written from a glTF's materials leaves out (it writes Kd, d and map_Kd): one
/// phrase per kind, with the materials it concerns ("normal textures (2 materials)").
std::vector<std::string> gltf_material_losses_in_obj(const GltfAssets& assets);
}  // namespace basin

namespace basin::detail {

/// Drops a UTF-8 byte-order mark from the start of `line` (the first line of a text file: Windows editors
/// write one, and it would glue itself to the first keyword, `\xEF\xBB\xBFv`, and lose that line).
inline void drop_utf8_bom(std::string& line) {
  if (line.size() >= 3 && line.compare(0, 3, "\xEF\xBB\xBF") == 0) line.erase(0, 3);
}

/// A file name as an asset writes it, with each backslash made a '/': Windows exporters separate folders
/// with '\' (`.\wood.jpg`, `textures\a.png`), which is no separator elsewhere.
inline std::string forward_slashes(std::string name) {
  for (char& c : name) {
    if (c == '\\') c = '/';
  }
  return name;
}

/// A texture statement of an OBJ material library: the material it belongs to, its key (map_Kd, bump, ...),
/// the file it names as the library writes it, and that file relative to the library, with '/' separators.
struct MtlTexture {
  std::string material, key, written, file;
  bool found = false;  ///< whether `file` is beside the library
};
/// The material an OBJ output names (usemtl) for faces without one that follow faces with one: OBJ has no
/// statement that ends a material (usemtl holds until the next), so such faces name one that no library
/// defines. assimp reads this name as its default material, the one faces before any usemtl get; MeshLab
/// (vcg) gives a name no library defines its default material too; Blender a white material of that name.
/// basin's reader reads it back as no material, unless a library of the file defines a material of this name.
inline constexpr const char* kNoMaterialName = "DefaultMaterial";

/// The files an output writes beside itself (material libraries, textures), held until its own file is
/// written: save_mesh writes them next and renames the output into place last, and on a failure removes those
/// of them that it created, so that a failed write leaves no orphans (a file that was there before is never
/// removed).
struct SideFiles {
  std::vector<std::pair<std::string, std::string>> files;  ///< path, bytes; in the order they were named
  /// The bytes held for `path`, or null where none are.
  const std::string* bytes_at(const std::string& path) const {
    for (const auto& [p, b] : files) {
      if (p == path) return &b;
    }
    return nullptr;
  }
  void add(const std::string& path, const std::string& bytes) {
    if (!bytes_at(path)) files.emplace_back(path, bytes);
  }
};

/// The files an OBJ at `path` names beside itself, as it names them (from its folder): its material libraries
/// (mtllib, in the header's first 64 lines, where basin's writer puts them) and the textures those name.
std::vector<std::string> obj_files_beside(const std::string& path);
/// The buffers and images a .gltf at `path` names by URI (not data: URIs), as written; none for a .glb.
std::vector<std::string> gltf_files_beside(const std::string& path);
/// The texture statements of a material library (none when it cannot be read).
std::vector<MtlTexture> material_library_textures(const std::string& library);
/// One line per material library (paths from the working directory) that cannot be read, and per texture a
/// library names whose file is not beside it.
std::vector<std::string> missing_material_files(const std::vector<std::string>& libraries);

/// Holds the base colour texture `image` of material `material` in `side`, to be written beside an output at
/// `path` as
/// `<stem>_material<material>.<ext>` (the extension by its bytes, PNG or JPEG, else its source's), and
/// returns that name; "" (nothing written) for an image without bytes or of no known kind. `written` maps the
/// bytes written so far to their names, so that an image that several materials share is written once and two
/// images never share a name. A file of that name that `inputs` lists (SaveOptions::inputs), or another
/// file not among the names an earlier output at `path` wrote (`earlier`), is left alone: the texture takes
/// another free name (`<stem>_<name>`, as a copied material library does).
std::string texture_beside(const std::string& path, const EncodedImage& image, size_t material,
                           std::map<std::string, std::string>& written,
                           const std::vector<std::string>* inputs, const std::set<std::string>& earlier,
                           SideFiles& side);

/// A polygon soup as a reader found it. Indices are 0-based; the shared code checks them again, triangulates,
/// counts duplicates, welds and builds the Mesh.
struct RawPolygons {
  std::vector<double> positions;          ///< x, y, z per vertex
  std::vector<int32_t> corners;           ///< the corners of every polygon, one after the other
  std::vector<uint32_t> polygon_start;    ///< polygon p is corners[polygon_start[p] .. polygon_start[p + 1])
  std::vector<int32_t> polygon_material;  ///< per polygon, or empty when the file names no material
  std::vector<MaterialInfo> materials;
  size_t faces_read = 0;          ///< faces in the file, including those dropped below
  size_t dropped_degenerate = 0;  ///< faces the reader dropped (fewer than 3 distinct corners)
  std::map<std::string, size_t> not_carried;
  std::map<std::string, size_t> defaults_given;  ///< LoadReport::defaults_given
  std::vector<std::string> missing_files;        ///< LoadReport::missing_files
  std::vector<std::string> files_read;           ///< LoadReport::files_read
  /// Per-corner attributes: attributes.corners holds one wedge per entry of `corners` (empty: none).
  CornerAttributes attributes;
  std::shared_ptr<const GltfAssets> gltf_assets;
  std::vector<std::string> material_libraries;  ///< OBJ mtllib names, as the file writes them
  /// Per polygon, an index into `names` (-1: none), or empty when the file names no part (LoadedMesh::names).
  std::vector<int32_t> polygon_name;
  std::vector<PartName> names;
  size_t polygon_count() const { return polygon_start.empty() ? 0 : polygon_start.size() - 1; }
};

/// Adds corner `c` to the polygon that begins at raw.corners[start], unless it repeats one of its corners
/// (OpenMesh's readers remove such repeats too).
inline void add_polygon_corner(RawPolygons& raw, size_t start, int32_t c) {
  for (size_t i = start; i < raw.corners.size(); ++i) {
    if (raw.corners[i] == c) return;
  }
  raw.corners.push_back(c);
}

/// Ends the polygon that begins at raw.corners[start]: kept if it has 3 corners or more (true), else removed
/// and counted in dropped_degenerate (false).
inline bool end_polygon(RawPolygons& raw, size_t start, const std::string& path) {
  if (raw.corners.size() - start < 3) {
    raw.corners.resize(start);
    ++raw.dropped_degenerate;
    return false;
  }
  if (raw.corners.size() > std::numeric_limits<uint32_t>::max()) {
    throw IoError(IoError::Kind::kParse, path, "more than 2^32 face corners");
  }
  raw.polygon_start.push_back(static_cast<uint32_t>(raw.corners.size()));
  return true;
}

/// A whole token of a text format as a number: a leading '+' is allowed (writers emit it, from_chars does not
/// take it), and anything after the number makes it invalid_argument.
template <typename T>
std::from_chars_result parse_token(std::string_view tok, T& value) {
  const char* b = tok.data();
  const char* e = b + tok.size();
  if (b < e && *b == '+') ++b;
  auto r = std::from_chars(b, e, value);
  if (r.ec == std::errc() && r.ptr != e) r.ec = std::errc::invalid_argument;
  return r;
}

/// A token of a file as an error message shows it: at most 40 bytes, control bytes as '?'.
inline std::string shown_token(std::string_view tok) {
  std::string s(tok.substr(0, 40));
  for (char& c : s) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  }
  return s;
}

/// The index of `name` in `names`, added at the end where it is new; -1 for a name with both parts empty.
inline int32_t name_index(std::vector<PartName>& names, const PartName& name) {
  if (name.object.empty() && name.group.empty()) return -1;
  for (size_t i = names.size(); i-- > 0;) {  // the latest first: a file's faces of one part come together
    if (names[i] == name) return static_cast<int32_t>(i);
  }
  names.push_back(name);
  return static_cast<int32_t>(names.size() - 1);
}

/// Reads a Wavefront OBJ file (one read of the whole file, std::from_chars). Throws IoError naming the file
/// and line for a line it cannot read, a NaN/Inf coordinate or an index out of range.
RawPolygons read_obj(const std::string& path);

/// Reads an OFF file, ASCII ([ST][C][N][4][n]OFF) or binary (OFF BINARY, either byte order). Throws IoError
/// naming the file and line (or byte offset) for a count larger than the file, a token that is not a number,
/// a NaN/Inf coordinate or an index out of range.
RawPolygons read_off(const std::string& path);

/// Reads a PLY file (ASCII, binary little- or big-endian): the vertex element's x, y, z and the face
/// element's vertex_indices; normals, texture coordinates and colours per vertex, and texture coordinates per
/// corner (the face's texcoord list, MeshLab's), as attributes; a material per `comment TextureFile` (the
/// face's texnumber picks one); other properties and elements are read past and reported. Throws IoError
/// naming the file and header line, body line or byte offset for a malformed header, a count larger than the
/// file, a token that is not a number, a NaN/Inf coordinate or an index out of range.
RawPolygons read_ply(const std::string& path);

/// Reads glTF 2.0 (.gltf with embedded, data: or external buffers; .glb; the bytes decide which). Throws
/// IoError for a malformed file, a bad accessor, buffer view or index, or a NaN/Inf position.
RawPolygons read_gltf(const std::string& path, bool binary);

/// The glTF (or, with `binary`, GLB) bytes of `mesh`: one primitive per face label. Throws IoError(kWrite).
std::string gltf_bytes(const Mesh& mesh, const std::string& path, bool binary, const SaveOptions& options);

/// What a PLY or OFF output writes besides positions and faces, from the mesh's properties of those names.
struct WrittenProperties {
  bool binary = false;
  bool vertex_normals = false, vertex_texcoords = false, vertex_colours = false, face_colours = false;
  bool exact_coordinates = false;  ///< SaveOptions::exact_coordinates
  std::string texture_file;        ///< PLY: the texture its header names (comment TextureFile), "" for none
};

/// PLY bytes of `mesh` (ascii, or binary little-endian) with the properties `w` names: OpenMesh's layout,
/// positions as float (OpenMesh's bytes), but as double where `w.exact_coordinates` asks for them and a
/// float does not hold them all, so they read back exact.
std::string ply_bytes(const Mesh& mesh, const WrittenProperties& w);

/// OFF bytes of `mesh`, with face colours if `w` names them (its vertex properties are not written): ascii
/// positions as floats (17 digits; the doubles in full with `w.exact_coordinates`), binary float32 (the
/// format's), little-endian without colours, Geomview's
/// big-endian layout with them.
std::string off_bytes(const Mesh& mesh, const WrittenProperties& w);

/// OBJ text of `mesh`: "v" lines (shortest round-trip doubles), "vt" and "vn" lines for its attributes, then
/// "f" lines (usemtl groups where faces have named materials), deleted elements skipped. The material
/// libraries of `options`, with the textures they name, go to `side`, to be copied beside `path`.
std::string obj_text(const Mesh& mesh, const SaveOptions& options, const std::string& path, SideFiles& side);

}  // namespace basin::detail
