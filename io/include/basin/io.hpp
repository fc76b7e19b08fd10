#pragma once
// Loading and saving meshes: OBJ, OFF and PLY (our own readers), STL (OpenMesh IO), glTF 2.0 (tinygltf), with
// validation: every problem either throws a typed IoError naming the file, or is counted in a LoadReport.
#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "basin/attributes.hpp"
#include "basin/mesh.hpp"

namespace basin {

struct LoadOptions {
  /// Merge vertices closer than `weld_tolerance` (relative to the bounding-box diagonal; 0 = identical
  /// positions only) and drop vertices no face uses. Off by default so vertex order matches the file.
  bool weld = false;
  double weld_tolerance = 0.0;
  /// STL stores every triangle with its own three corners, and CAD programs write the corner shared by two
  /// faces from each face's own computation, so copies of one vertex can differ by rounding (1e-16 beside
  /// 0 is common): left apart they are cracks, borders inside the part. When reading STL without `weld`,
  /// corners closer than this fraction of the bounding-box diagonal are joined (counted in
  /// LoadReport::stl_joined_vertices); 0 keeps the corners as OpenMesh's reader merged them (identical
  /// positions only). 1e-7 of the diagonal is at a CAD kernel's own resolution, far below any feature.
  double stl_join_tolerance = 1e-7;
  /// Faces OpenMesh refuses to join to the rest are kept on copies of their vertices (LoadReport::
  /// faces_kept_apart) instead of dropped (LoadReport::nonmanifold_faces).
  bool keep_refused_faces = true;
};

/// How a material's alpha (base_color[3] times its base colour texture's) is drawn, as glTF's alphaMode says:
/// ignored (opaque), a cut-out at alpha_cutoff, or blended.
enum class AlphaMode { kOpaque, kMask, kBlend };

/// A material as far as a basin::Mesh can carry it: glTF's name, base colour, metallic and roughness factors,
/// alpha mode and double-sidedness; OBJ's usemtl name with its library's Kd, d (or Tr) and map_Kd; a PLY's
/// TextureFile. Its textures are read with base_color_textures().
struct MaterialInfo {
  std::string name;
  std::array<double, 4> base_color{1, 1, 1, 1};  ///< linear RGBA
  double metallic = 1.0, roughness = 1.0;
  bool double_sided = false;
  AlphaMode alpha_mode = AlphaMode::kOpaque;  ///< OBJ: kBlend where the library makes it translucent
  double alpha_cutoff = 0.5;                  ///< kMask: alpha below it is not drawn
  /// The file of its base colour texture, as a path from the working directory (an OBJ library's map_Kd, a
  /// PLY's TextureFile); it may be missing (then LoadReport::missing_files says so). Empty for none, and for
  /// glTF, whose images are in LoadedMesh::gltf_assets.
  std::string texture_file{};
};

/// The names of the part of the file a face was in: OBJ's object (`o`) and group (`g`) names, glTF's node and
/// mesh names (WebXR controller models name their moving parts so, "trigger", "thumbstick"). Either may be
/// empty. An OBJ output writes them as `o` and `g` lines, a glTF output as a node (`object`) instancing a
/// mesh (`group`); so an OBJ's objects become a glTF's nodes and back.
struct PartName {
  std::string object;  ///< OBJ `o`; glTF node name
  std::string group;   ///< OBJ `g`; glTF mesh name
  bool operator==(const PartName& o) const { return object == o.object && group == o.group; }
};

/// What loading found and did. Nothing is dropped without being counted here.
struct LoadReport {
  /// the format read, "obj", ...: the file's extension in lower case, unless its content clearly is another
  /// format (a GLB renamed .obj), which it is read as
  std::string format;
  std::string named_format;  ///< the format the extension names where `format` is another; empty otherwise
  size_t vertices_read = 0;          ///< vertices in the file
  size_t faces_read = 0;             ///< polygons in the file
  size_t polygons_triangulated = 0;  ///< faces with more than 3 corners, split as a fan
  size_t degenerate_faces = 0;       ///< faces with a repeated corner (dropped)
  /// faces OpenMesh refused as non-manifold and dropped: none unless LoadOptions::keep_refused_faces is off
  size_t nonmanifold_faces = 0;
  size_t duplicate_faces = 0;        ///< faces with the corners of an earlier face, in the same order (dropped)
  /// Faces OpenMesh would not join to the rest (an edge wound the same way by a neighbour, a third face on an
  /// edge, a corner whose fan cannot take it), kept on copies of their vertices (LoadOptions::keep_refused_faces):
  /// the mesh then has `vertex_copies` more vertices than the file, after the file's.
  size_t faces_kept_apart = 0;
  size_t vertex_copies = 0;
  size_t duplicate_vertices = 0;     ///< vertices at the position of an earlier vertex
  size_t isolated_vertices = 0;      ///< vertices no face uses (kept unless welding)
  size_t welded_vertices = 0;        ///< vertices removed by welding
  size_t stl_joined_vertices = 0;    ///< STL corners joined to a copy within stl_join_tolerance
  /// Rounding some coordinate to a 32-bit float would move it by more than a millionth of the bounding-box
  /// diagonal (coordinates far from the origin for the mesh's size: a part in a plant's frame, survey data),
  /// so the file's precision is more than a float's where it matters; the CLI then sets
  /// SaveOptions::exact_coordinates. (Decimal text is seldom a float exactly, and rounding it further
  /// below a millionth of the size is nothing a mesh shows.)
  bool beyond_float = false;
  /// What the file holds that a basin::Mesh cannot carry (normals, texture coordinates, colours, skins, morph
  /// targets, line and point primitives, ...), each with how many (primitives, lines or objects): dropped,
  /// but counted, never silently.
  std::map<std::string, size_t> not_carried;
  /// What some elements of the file lack that others have, each with how many: a glTF primitive without a
  /// channel (NORMAL, TEXCOORD_0, COLOR_0, ...) that other primitives have, OBJ face corners without the vt
  /// or vn that others have. Nothing is dropped: they are given a default value, which the text names with
  /// what an output does.
  std::map<std::string, size_t> defaults_given;
  /// Files that the mesh file names and that were not found or could not be read (glTF image files, OBJ
  /// material libraries and the textures they name, and an OBJ's usemtl materials that no library defines),
  /// one line each naming the file and what follows without it. The mesh loads all the same.
  std::vector<std::string> missing_files;
  /// The other files the load read (OBJ material libraries and the textures they name, glTF buffers and
  /// images), as paths from the working directory: what an output made from the file is made from too.
  std::vector<std::string> files_read;
  /// Human-readable notes, one per kind of problem found and one per missing file (empty for a clean file).
  std::vector<std::string> warnings() const;
};

/// A glTF file's materials, textures, samplers and images (their encoded bytes), kept as the file has them so
/// that a glTF output carries them unchanged, and per material the attribute channels its primitives had, so
/// that each output primitive writes only those (opaque: only the io library reads it).
struct GltfAssets;

struct LoadedMesh {
  Mesh mesh;
  LoadReport report;
  /// Per face of `mesh`: the index in `materials` of the material it had in the file (glTF: its primitive's
  /// material; OBJ: its usemtl, numbered in order of first use), -1 for none. Empty when the file names none.
  std::vector<int32_t> face_materials;
  std::vector<MaterialInfo> materials;
  /// Per-corner attributes (glTF NORMAL, TEXCOORD_0, TEXCOORD_1, COLOR_0, TANGENT; OBJ vn and vt, as NORMAL
  /// and TEXCOORD_0 with v running down the image as in glTF; PLY's per vertex, and a face's texcoord list
  /// per corner, as TEXCOORD_0 so), one wedge index per corner of `mesh`; empty
  /// when the file has none. A file with attributes has its vertices at identical
  /// positions welded (counted in LoadReport::welded_vertices), so a seam is an interior edge of the mesh.
  CornerAttributes attributes;
  /// glTF: the file's materials, textures and images, for SaveOptions::gltf_assets (null for other formats).
  std::shared_ptr<const GltfAssets> gltf_assets;
  /// OBJ: the material libraries (mtllib) the file names, as paths from the working directory.
  std::vector<std::string> material_libraries;
  /// Per face of `mesh`: the index in `names` of the names of its part in the file (OBJ: its `o` and `g`;
  /// glTF: the node that instances its mesh, and that mesh), -1 for none; numbered in order of first use.
  /// Empty when the file names no part.
  std::vector<int32_t> face_names;
  std::vector<PartName> names;
};

/// An image file's bytes as they are encoded (PNG, JPEG, ...), and where it came from.
struct EncodedImage {
  std::string source;              ///< the file, or "<file>: image N" for an image inside a glTF
  std::string mime;                ///< "image/png", "image/jpeg", ... ("" where unknown)
  std::vector<unsigned char> bytes;  ///< empty: the material has no base colour texture, or it was not found
};

/// Per material of `in` (LoadedMesh::materials, in order): its base colour texture, the image glTF's
/// baseColorTexture names, else the file of MaterialInfo::texture_file (an OBJ library's map_Kd, a PLY's
/// TextureFile). Materials without one, and textures whose file is missing, get empty bytes.
std::vector<EncodedImage> base_color_textures(const LoadedMesh& in);

/// What an output at `path` (its format, by the extension) would not hold of what `in` carries: one line per
/// kind, for a warning. OBJ writes texture coordinates (TEXCOORD_0), normals and, in its material library,
/// each material's colour, opacity and base colour texture; glTF embeds PNG and JPEG images; PLY writes normals,
/// texture coordinates and colours per vertex, and no materials but one texture for all faces (comment
/// TextureFile, written beside it); OFF and STL positions alone. Empty where the output holds everything (the
/// input's own format holds what it gave).
std::vector<std::string> not_written(const LoadedMesh& in, const std::string& path);

/// Whether every coordinate of `mesh` is a 32-bit float: formats that store floats (STL, glTF, binary OFF) then
/// hold its positions exactly. (PLY and ASCII OFF hold any; a PLY declares them double where this is false.)
bool float_exact(const Mesh& mesh);

/// The files an output at `path` (as save_mesh writes it) names beside itself, as paths from the working
/// directory: an OBJ's material libraries and their textures, a PLY's TextureFile, a .gltf's buffers and
/// images (not data: URIs). None for other formats or a file that cannot be read.
std::vector<std::string> files_beside(const std::string& path);

/// Extensions load_mesh accepts (lower case, without dot).
std::vector<std::string> readable_formats();
/// Extensions save_mesh writes (lower case, without dot).
std::vector<std::string> writable_formats();
/// Why save_mesh would not write `path` for its extension ("unknown output format 'xyz' (writable: obj, off,
/// ...)"), or "" when it names a format save_mesh writes: for a caller to refuse an output before any work.
std::string unwritable_format(const std::string& path);

/// Loads a triangle or polygon mesh. Throws IoError for a missing or unreadable file, an unknown extension, a
/// file that cannot be parsed (naming the line for OBJ, the accessor or primitive for glTF), an empty mesh
/// (no faces), NaN/Inf coordinates or a face index out of range.
///
/// glTF (.gltf with embedded, data: or external buffers; .glb): every triangle primitive (TRIANGLES, and
/// TRIANGLE_STRIP and TRIANGLE_FAN converted to triangles) of every mesh that a node of the default scene
/// instances, placed by the node's world transform (a mesh instanced twice is loaded twice); meshes no node
/// of that scene instances are loaded untransformed (counted in not_carried). Positions and indices of any
/// index type; primitives that share a POSITION accessor under the same transform share their vertices,
/// others get vertices of their own (weld to join them). The primitive's material gives `face_materials`.
LoadedMesh load_mesh(const std::string& path, const LoadOptions& options = {});

using Rgb = std::array<uint8_t, 3>;

struct SaveOptions {
  bool binary = false;                            ///< binary encoding where the format has one (PLY, STL)
  /// PLY and ASCII OFF: coordinates that no 32-bit float holds written in full (a PLY declares them double),
  /// so they read back exact; without it they are rounded to floats, as every format but OBJ stores them (a
  /// decimated mesh's new positions are far finer than its error; the CLI asks for them where its input's
  /// precision matters, LoadReport::beyond_float, and for `extract`'s regions, the input's own positions).
  /// A mesh a float cannot hold at all (a coordinate beyond 3.4e38, or one far below a float's range for the
  /// mesh's size, which a float would make 0) is written in full by PLY and text OFF without it, and refused
  /// by STL, glTF and binary OFF (save_mesh).
  bool exact_coordinates = false;
  const std::vector<Rgb>* face_colors = nullptr;  ///< one colour per face, written where the format allows
  /// glTF: one label per face; the faces of each label become one primitive whose material index is the label
  /// (-1: no material). Without labels, faces of one colour (face_colors) make a primitive, else there is
  /// one.
  const std::vector<int32_t>* face_labels = nullptr;
  /// glTF: the materials that labels index (e.g. LoadedMesh::materials); a label beyond them gets a generic
  /// material named "region-<label>", coloured by face_colors where given.
  const std::vector<MaterialInfo>* materials = nullptr;
  /// Per-corner attributes of `mesh` (one wedge per corner): glTF writes them as vertex attributes (a vertex
  /// per distinct position and wedge), other formats leave them out.
  const CornerAttributes* attributes = nullptr;
  /// glTF: the input's materials, textures, samplers and images (LoadedMesh::gltf_assets), written unchanged,
  /// images embedded; face_labels then index these materials instead of `materials`, and the primitive of a
  /// material writes only the attribute channels the input's primitives of that material had (without
  /// assets, and for a label beyond the input's materials, every channel).
  const GltfAssets* gltf_assets = nullptr;
  /// OBJ: material libraries (LoadedMesh::material_libraries) to copy beside the output, with the textures
  /// they name, and to name in mtllib lines; face_labels then give each face's usemtl from `materials`.
  const std::vector<std::string>* material_libraries = nullptr;
  /// Per material of `materials`: its base colour texture (base_color_textures() of the input; empty bytes for
  /// none), for an output whose format holds textures otherwise than the input's did. glTF without
  /// gltf_assets embeds each (PNG and JPEG, glTF's own) as its material's baseColorTexture; OBJ without
  /// material_libraries writes a library `<stem>.mtl` (newmtl, map_Kd) and the images beside the output.
  const std::vector<EncodedImage>* base_color_textures = nullptr;
  /// OBJ and glTF: one index into `names` per face (LoadedMesh::face_names; -1 for none), with the table. An
  /// OBJ output writes an `o` line where the object changes and a `g` line where the group does; a glTF
  /// output a node of the object's name with a mesh of the group's name per distinct names, holding the
  /// primitives (one per label) of their faces. Without them (or with an empty table) nothing changes: one
  /// unnamed node.
  const std::vector<int32_t>* face_names = nullptr;
  const std::vector<PartName>* names = nullptr;
  /// The files the input's load read (LoadReport::files_read): a library or texture an output writes beside
  /// itself never replaces one of them, even where an earlier output named it; it takes another free name.
  /// (Without them, a file of another's bytes is left alone all the same, unless an earlier output wrote it.)
  const std::vector<std::string>* inputs = nullptr;
};

/// Writes atomically: to a temporary file beside `path`, then renamed over it, so a reader never sees half a
/// file. The files an output writes beside itself (an OBJ's material library and textures, a PLY's texture)
/// are written before that rename; where the write fails, those of them it created are removed again. Throws
/// IoError (kUnknownFormat, kWrite, and kBadCoordinates where a float-only format cannot hold the mesh:
/// SaveOptions::exact_coordinates) naming `path`. Formats: obj, off, ply, stl, gltf (buffers
/// embedded as a data: URI, so one file) and glb. glTF positions are 32-bit floats (the format's type); all
/// primitives share one POSITION accessor, so the mesh reads back with the same vertices and faces (faces
/// grouped by label, in their order within each label).
void save_mesh(const Mesh& mesh, const std::string& path, const SaveOptions& options = {});

/// Writes `text` to `path` atomically (temporary file, then rename). Throws IoError(kWrite).
void write_file_atomic(const std::string& path, const std::string& text);

/// Reads one integer per line (blank lines and lines starting with '#' skipped). Throws IoError(kParse).
std::vector<int> read_labels(const std::string& path);

/// Writes one integer per line, atomically.
void write_labels(const std::string& path, const std::vector<int>& labels);

/// Merges vertices closer than `tolerance` (absolute) and drops unreferenced ones, in place on the arrays.
/// Faces that become degenerate are dropped, and with them their entry in `face_labels` (one per face) when
/// given. Returns the number of vertices removed.
size_t weld_vertices(MeshArrays& arrays, double tolerance, std::vector<int32_t>* face_labels = nullptr);

}  // namespace basin
