#pragma once
// The decimation peers the benchmarks measure basin against, called one way everywhere (decimate_bench,
// quality): meshoptimizer's meshopt_simplify (0.18) on an index buffer, plain or with vertices split per
// region, and OpenMesh's Decimater with ModQuadricT and ModNormalFlippingT.
#include <meshoptimizer.h>

#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>

#include <cfloat>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "basin/mesh.hpp"

namespace basin::bench {

/// A mesh as meshoptimizer takes it: float positions and an index buffer. `source_vertex[i]` is the vertex of
/// the basin::Mesh that vertex i copies (the identity unless vertices were split per region).
struct MeshoptInput {
  std::vector<float> positions;
  std::vector<unsigned> indices;
  std::vector<unsigned> source_vertex;
  size_t vertex_count() const { return positions.size() / 3; }
};

/// The mesh's own (welded) vertices and triangles.
inline MeshoptInput meshopt_input(const Mesh& mesh) {
  const MeshArrays a = to_arrays(mesh);
  MeshoptInput in;
  in.positions.assign(a.positions.begin(), a.positions.end());
  in.indices.assign(a.triangles.begin(), a.triangles.end());
  in.source_vertex.resize(a.vertex_count());
  for (size_t v = 0; v < in.source_vertex.size(); ++v) in.source_vertex[v] = static_cast<unsigned>(v);
  return in;
}

/// Every vertex gets one copy per region among its faces (`face_labels`, one per face). meshopt_simplify
/// finds copies at one position through its position remap and treats the edges between them as seams: a seam
/// vertex moves only along its seam and one where more than two seam edges meet never moves, so region
/// boundaries survive as meshoptimizer keeps UV seams.
inline MeshoptInput meshopt_input_split(const Mesh& mesh, const std::vector<int32_t>& face_labels) {
  const MeshArrays a = to_arrays(mesh);
  MeshoptInput in;
  std::unordered_map<uint64_t, unsigned> copy;  // (vertex, region) -> index of its copy
  copy.reserve(a.vertex_count() * 2);
  in.indices.resize(a.triangles.size());
  for (size_t c = 0; c < a.triangles.size(); ++c) {
    const auto v = static_cast<uint32_t>(a.triangles[c]);
    const auto region = static_cast<uint32_t>(face_labels[c / 3]);
    const auto [it, added] =
        copy.emplace(uint64_t{v} << 32 | region, static_cast<unsigned>(in.source_vertex.size()));
    if (added) {
      in.source_vertex.push_back(v);
      for (int k = 0; k < 3; ++k) in.positions.push_back(static_cast<float>(a.positions[3 * v + k]));
    }
    in.indices[c] = it->second;
  }
  return in;
}

/// The simplification itself (what a benchmark times): `dst` receives the index buffer, which it must hold
/// in.indices.size() entries for; returns the number of indices written. No error bound (the face count
/// decides) and no options: 0.18's only option locks mesh borders, which the other methods do not.
inline size_t meshopt_run(const MeshoptInput& in, size_t target_faces, std::vector<unsigned>& dst) {
  dst.resize(in.indices.size());
  float error = 0;
  return meshopt_simplify(dst.data(), in.indices.data(), in.indices.size(), in.positions.data(),
                          in.vertex_count(), 3 * sizeof(float), 3 * target_faces, FLT_MAX, 0, &error);
}

/// meshopt_run's `count` indices as a mesh over the vertices of `mesh` (split copies joined again).
/// `report` says which faces the mesh could not take (non-manifold ones).
inline Mesh meshopt_output(const Mesh& mesh, const MeshoptInput& in, const std::vector<unsigned>& dst,
                           size_t count, BuildReport* report = nullptr) {
  MeshArrays b;
  b.positions = to_arrays(mesh).positions;
  b.triangles.resize(count);
  for (size_t c = 0; c < count; ++c) b.triangles[c] = static_cast<int32_t>(in.source_vertex[dst[c]]);
  return from_arrays(b, report);
}

/// OpenMesh's Decimater (ModQuadricT, unbounded, + ModNormalFlippingT) to `faces`, garbage collected.
inline void openmesh_decimate(Mesh& mesh, size_t faces) {
  {
    OpenMesh::Decimater::DecimaterT<Mesh> dec(mesh);
    OpenMesh::Decimater::ModQuadricT<Mesh>::Handle quadric;
    OpenMesh::Decimater::ModNormalFlippingT<Mesh>::Handle flipping;
    dec.add(quadric);
    dec.add(flipping);
    dec.initialize();
    dec.decimate_to_faces(0, faces);
  }
  mesh.garbage_collection();
}

}  // namespace basin::bench
