#pragma once
// Per-corner (wedge) attributes of a triangle mesh: texture coordinates, normals, colours and tangents as an
// asset holds them. Positions are welded for topology (one basin::Mesh vertex per point), and each face corner
// names its wedge, one row of attribute values; where the wedges of an edge's two faces differ the edge is a
// seam, an interior edge of the surface, never an open border.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "basin/mesh.hpp"

namespace basin {

enum class AttributeKind : uint8_t {
  kNormal,    ///< 3 values, unit length (renormalised after interpolation)
  kTexcoord,  ///< 2 values (u, v)
  kColor,     ///< 3 or 4 values (linear RGB or RGBA)
  kTangent,   ///< 4 values: a unit xyz and the handedness w (+1 or -1)
  kOther,     ///< interpolated as they are
};

/// One attribute of a wedge row: `width` values from `offset`. `name` is the file's (glTF "TEXCOORD_0",
/// "NORMAL", ...; OBJ "vt", "vn").
struct AttributeChannel {
  std::string name;
  AttributeKind kind = AttributeKind::kOther;
  int offset = 0;
  int width = 0;
};

struct CornerAttributes {
  std::vector<AttributeChannel> channels;
  int stride = 0;                ///< values per wedge: the channels' widths summed
  std::vector<float> values;     ///< stride values per wedge
  std::vector<int32_t> corners;  ///< per face, its 3 corners in the mesh's face-vertex order: a wedge index
  bool empty() const { return stride == 0 || corners.empty(); }
  size_t wedge_count() const { return stride > 0 ? values.size() / static_cast<size_t>(stride) : 0; }
  const float* wedge(int32_t w) const { return values.data() + static_cast<size_t>(w) * static_cast<size_t>(stride); }
  /// The channel of that name, or null.
  const AttributeChannel* channel(const std::string& name) const {
    for (const AttributeChannel& c : channels) {
      if (c.name == name) return &c;
    }
    return nullptr;
  }
  /// Appends a channel of `width` values at the end of the row (existing rows must be empty).
  void add_channel(const std::string& name, AttributeKind kind, int width) {
    channels.push_back(AttributeChannel{name, kind, stride, width});
    stride += width;
  }
};

/// Corner wedges per face of `arrays` (3 per face, in the arrays' corner order) as the corners of `mesh`, which
/// from_arrays(arrays) built (`build` its report): the skipped faces' corners go, and each face's corners follow
/// the face-vertex order the mesh gave it.
std::vector<int32_t> corners_of_built_faces(const MeshArrays& arrays, const Mesh& mesh, const BuildReport& build,
                                            const std::vector<int32_t>& corner_wedges);

/// A mesh whose vertices carry their attributes, as index buffers hold them (glTF, the C API, numpy), joined
/// into a basin::Mesh with wedges.
struct SplitMesh {
  Mesh mesh;
  /// A wedge per input vertex (its row of the values), a wedge per corner of `mesh`; empty without channels.
  CornerAttributes attributes;
  BuildReport build;  ///< from_arrays_with_faces's, over the input's faces in their order
  /// Per mesh vertex, the first input vertex at its position (empty without channels and faces kept apart: the
  /// same vertices). The faces OpenMesh refuses are kept on copies of their vertices (from_arrays_keeping_faces).
  std::vector<int32_t> first_split_vertex;
  size_t split_vertex_count = 0;  ///< the input's vertices, as given (before they were joined)
};

/// Builds the mesh of `split`, whose vertices come once per position and attribute row (a seam's twice), with
/// `vertex_values` (channels.stride per input vertex): the vertices at identical positions are joined, so a
/// seam is an interior edge, and each input vertex becomes a wedge. `channels` gives the channels and stride
/// (its values and corners are not read); without channels the vertices are not joined. Throws MeshError as
/// from_arrays_with_faces, and for values that do not fit.
SplitMesh from_split_arrays(const MeshArrays& split, const std::vector<float>& vertex_values,
                            const CornerAttributes& channels);

/// The reverse: one vertex per distinct (vertex, wedge) pair of `mesh`, in the order the faces first use
/// them, with its attribute row in `values`; `vertex_of`, if given, gets each split vertex's mesh vertex.
/// Without attributes (empty) it is to_arrays(mesh), each vertex its own.
MeshArrays split_vertices(const Mesh& mesh, const CornerAttributes& attributes, std::vector<float>& values,
                          std::vector<int32_t>* vertex_of = nullptr);

}  // namespace basin
