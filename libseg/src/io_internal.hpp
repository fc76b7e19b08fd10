#pragma once
// Private to libseg: what a format reader hands to load_mesh's shared validation and clean-up, and the readers
// that do not go through OpenMesh (our OBJ reader and writer, glTF through tinygltf).
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "basin/io.hpp"

namespace basin::detail {

/// A polygon soup as a reader found it. Indices are 0-based; the shared code checks them again, triangulates,
/// counts duplicates, welds and builds the Mesh.
struct RawPolygons {
  std::vector<double> positions;         ///< x, y, z per vertex
  std::vector<int32_t> corners;          ///< the corners of every polygon, one after the other
  std::vector<uint32_t> polygon_start;   ///< polygon p is corners[polygon_start[p] .. polygon_start[p + 1])
  std::vector<int32_t> polygon_material; ///< per polygon, or empty when the file names no material
  std::vector<MaterialInfo> materials;
  size_t faces_read = 0;                 ///< faces in the file, including those dropped below
  size_t dropped_degenerate = 0;         ///< faces the reader dropped (fewer than 3 distinct corners)
  std::map<std::string, size_t> not_carried;
  size_t polygon_count() const { return polygon_start.empty() ? 0 : polygon_start.size() - 1; }
};

/// Reads a Wavefront OBJ file (one read of the whole file, std::from_chars). Throws IoError naming the file and
/// line for a line it cannot read, a NaN/Inf coordinate or an index out of range.
RawPolygons read_obj(const std::string& path);

/// Reads glTF 2.0 (.gltf with embedded, data: or external buffers; .glb; the bytes decide which). Throws
/// IoError for a malformed file, a bad accessor, buffer view or index, or a NaN/Inf position.
RawPolygons read_gltf(const std::string& path, bool binary);

/// The glTF (or, with `binary`, GLB) bytes of `mesh`: one primitive per face label. Throws IoError(kWrite).
std::string gltf_bytes(const Mesh& mesh, const std::string& path, bool binary, const SaveOptions& options);

/// OBJ text of `mesh`: "v" lines (shortest round-trip doubles), then "f" lines, deleted elements skipped.
std::string obj_text(const Mesh& mesh);

}  // namespace basin::detail
