// Per-corner attributes beside the mesh: the corners of built faces, and split-vertex buffers to and from a
// welded mesh with wedges.
#include "basin/attributes.hpp"

#include <cstring>
#include <unordered_map>

#include "basin/error.hpp"

namespace basin {

std::vector<int32_t> corners_of_built_faces(const MeshArrays& arrays, const Mesh& mesh, const BuildReport& build,
                                            const std::vector<int32_t>& corner_wedges) {
  if (corner_wedges.size() != arrays.triangles.size()) {
    throw MeshError("corner wedges: " + std::to_string(corner_wedges.size()) + " for " +
                    std::to_string(arrays.triangles.size()) + " corners");
  }
  std::vector<int32_t> out(3 * mesh.n_faces(), 0);
  size_t skip = 0, t = 0;
  for (auto f : mesh.faces()) {
    while (skip < build.skipped_faces.size() && static_cast<size_t>(build.skipped_faces[skip]) == t) ++skip, ++t;
    const int32_t* tri = &arrays.triangles[3 * t];
    int k = 0;
    for (auto v : mesh.fv_range(f)) {
      int r = 0;
      while (r < 3 && tri[r] != v.idx()) ++r;
      out[3 * static_cast<size_t>(f.idx()) + static_cast<size_t>(k++)] = corner_wedges[3 * t + (r < 3 ? r : 0)];
    }
    ++t;
  }
  return out;
}

namespace {

struct PositionKey {
  double x, y, z;
  bool operator==(const PositionKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct PositionHash {
  size_t operator()(const PositionKey& k) const {
    const std::hash<double> h;
    return h(k.x + 0.0) * 73856093u ^ h(k.y + 0.0) * 19349663u ^ h(k.z + 0.0) * 83492791u;
  }
};

}  // namespace

SplitMesh from_split_arrays(const MeshArrays& split, const std::vector<float>& vertex_values,
                            const CornerAttributes& channels) {
  SplitMesh out;
  out.split_vertex_count = split.vertex_count();
  if (channels.stride <= 0) {
    MeshArrays arrays = split;
    std::vector<int32_t> copies;
    out.mesh = from_arrays_keeping_faces(arrays, out.build, &copies);
    if (!copies.empty()) {
      // The vertices are the buffers' but for the copies of the faces kept apart: each maps to its original.
      for (size_t v = 0; v < split.vertex_count(); ++v) out.first_split_vertex.push_back(static_cast<int32_t>(v));
      out.first_split_vertex.insert(out.first_split_vertex.end(), copies.begin(), copies.end());
    }
    return out;
  }
  const size_t nv = split.vertex_count();
  if (vertex_values.size() != nv * static_cast<size_t>(channels.stride)) {
    throw MeshError("attributes: " + std::to_string(vertex_values.size()) + " values for " + std::to_string(nv) +
                    " vertices of " + std::to_string(channels.stride));
  }
  MeshArrays welded;
  std::vector<int32_t> remap(nv, -1);
  std::unordered_map<PositionKey, int32_t, PositionHash> seen;
  seen.reserve(nv);
  for (size_t i = 0; i < nv; ++i) {
    const PositionKey k{split.positions[3 * i] + 0.0, split.positions[3 * i + 1] + 0.0,
                        split.positions[3 * i + 2] + 0.0};
    const auto it = seen.emplace(k, static_cast<int32_t>(welded.vertex_count()));
    if (it.second) {
      welded.positions.insert(welded.positions.end(), {k.x, k.y, k.z});
      out.first_split_vertex.push_back(static_cast<int32_t>(i));
    }
    remap[i] = it.first->second;
  }
  // Each corner's wedge is the input vertex it named.
  std::vector<int32_t> corner_wedges(split.triangles.size());
  welded.triangles.resize(split.triangles.size());
  for (size_t c = 0; c < split.triangles.size(); ++c) {
    const int32_t v = split.triangles[c];
    if (v < 0 || static_cast<size_t>(v) >= nv) {
      throw MeshError("face " + std::to_string(c / 3) + " uses vertex index " + std::to_string(v) +
                      ", out of range");
    }
    welded.triangles[c] = remap[static_cast<size_t>(v)];
    corner_wedges[c] = v;
  }
  // Joined at identical positions, two parts that touch along an edge give it four faces, and a face wound
  // against its neighbour is refused: both are kept on copies of their vertices (from_arrays_keeping_faces),
  // each copy standing for the first split vertex at its position as its original does.
  std::vector<int32_t> copies;
  out.mesh = from_arrays_keeping_faces(welded, out.build, &copies);
  for (int32_t c : copies) out.first_split_vertex.push_back(out.first_split_vertex[static_cast<size_t>(c)]);
  out.attributes.channels = channels.channels;
  out.attributes.stride = channels.stride;
  out.attributes.values = vertex_values;
  out.attributes.corners = corners_of_built_faces(welded, out.mesh, out.build, corner_wedges);
  return out;
}

MeshArrays split_vertices(const Mesh& mesh, const CornerAttributes& a, std::vector<float>& values,
                          std::vector<int32_t>* vertex_of) {
  values.clear();
  if (a.empty()) {
    MeshArrays out = to_arrays(mesh);
    if (vertex_of) {
      vertex_of->resize(out.vertex_count());
      for (size_t v = 0; v < vertex_of->size(); ++v) (*vertex_of)[v] = static_cast<int32_t>(v);
    }
    return out;
  }
  if (a.corners.size() != 3 * mesh.n_faces()) {
    throw MeshError("attributes: " + std::to_string(a.corners.size()) + " corner wedges for " +
                    std::to_string(mesh.n_faces()) + " faces");
  }
  MeshArrays out;
  if (vertex_of) vertex_of->clear();
  std::unordered_map<uint64_t, int32_t> number;
  out.triangles.reserve(a.corners.size());
  for (auto f : mesh.faces()) {
    int k = 0;
    for (auto v : mesh.fv_range(f)) {
      const int32_t w = a.corners[3 * static_cast<size_t>(f.idx()) + static_cast<size_t>(k++)];
      if (w < 0 || static_cast<size_t>(w) >= a.wedge_count()) throw MeshError("attributes: wedge out of range");
      const uint64_t key = (static_cast<uint64_t>(v.idx()) << 32) | static_cast<uint32_t>(w);
      const auto it = number.emplace(key, static_cast<int32_t>(out.vertex_count()));
      if (it.second) {
        const Vec3& p = mesh.point(v);
        out.positions.insert(out.positions.end(), {p[0], p[1], p[2]});
        values.insert(values.end(), a.wedge(w), a.wedge(w) + a.stride);
        if (vertex_of) vertex_of->push_back(v.idx());
      }
      out.triangles.push_back(it.first->second);
    }
  }
  return out;
}

}  // namespace basin
