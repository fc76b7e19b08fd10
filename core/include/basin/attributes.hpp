#pragma once
// Per-corner (wedge) attributes of a triangle mesh: texture coordinates, normals, colours and tangents as an
// asset holds them. Positions are welded for topology (one basin::Mesh vertex per point), and each face corner
// names its wedge, one row of attribute values; where the wedges of an edge's two faces differ the edge is a
// seam, an interior edge of the surface, never an open border.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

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

}  // namespace basin
