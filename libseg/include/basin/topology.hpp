#pragma once
// Flat-array view of a mesh's connectivity and per-face geometry, built once so that the per-vertex and
// per-edge passes of segmentation run over contiguous arrays rather than through mesh circulators.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "basin/mesh.hpp"

namespace basin {

struct Topology {
  int32_t vertex_count = 0, face_count = 0, edge_count = 0;
  std::vector<Vec3> position;        ///< per vertex
  std::vector<int32_t> tri;          ///< 3 vertex ids per face
  std::vector<Vec3> face_normal;     ///< unit normal per face (zero for a zero-area face)
  std::vector<double> face_area;     ///< per face
  std::vector<int32_t> edge_vertex;  ///< 2 vertex ids per edge (OpenMesh edge order)
  std::vector<int32_t> edge_face;    ///< 2 face ids per edge, -1 on a mesh border
  std::vector<int32_t> face_edge;    ///< 3 edge ids per face
  // Vertex -> neighbouring vertices and vertex -> incident faces, in CSR form.
  std::vector<int32_t> vv_offset, vv;
  std::vector<int32_t> vf_offset, vf;

  std::vector<double> edge_angles;  ///< per edge, see edge_angle (computed once: several stages read it)

  /// Exterior (dihedral) angle at an edge in radians: 0 where flat, pi/2 at a cube's crease; 0 on a border.
  double edge_angle(int32_t e) const { return edge_angles[e]; }
};

/// Builds the flat view. The mesh must have no deleted elements (garbage-collect first).
Topology build_topology(const Mesh& mesh);

}  // namespace basin
