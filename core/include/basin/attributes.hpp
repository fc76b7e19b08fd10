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

/// A mesh whose vertices carry their attributes, as index buffers hold them (glTF, the C API, numpy): one vertex
/// per position and attribute row, so a seam's vertices come twice. Joins the vertices at identical positions
/// (a seam becomes an interior edge) and makes each input vertex a wedge: `attributes` (its channels and
/// stride set by the caller) gets `vertex_values` (stride per input vertex) as its rows and, per face of the
/// returned arrays, the corners' wedges in `corner_wedges`. `welded_of`, if given, gets each input vertex's
/// welded vertex. Faces keep their order and corners (some may become degenerate; from_arrays skips them).
MeshArrays weld_split_vertices(const MeshArrays& split, const std::vector<float>& vertex_values,
                               CornerAttributes& attributes, std::vector<int32_t>& corner_wedges,
                               std::vector<int32_t>* welded_of = nullptr);

/// The reverse: one vertex per distinct (vertex, wedge) pair of `mesh`, in the order the faces first use
/// them, with its attribute row in `values`; `vertex_of`, if given, gets each split vertex's mesh vertex.
/// Without attributes (empty) it is to_arrays(mesh), each vertex its own.
MeshArrays split_vertices(const Mesh& mesh, const CornerAttributes& attributes, std::vector<float>& values,
                          std::vector<int32_t>* vertex_of = nullptr);

}  // namespace basin
