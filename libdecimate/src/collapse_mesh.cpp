// The mesh arrays and the collapse on them: conversion in, the collapse, conversion out.
#include "collapse_mesh.hpp"

#include <algorithm>
#include <string>

#include "basin/error.hpp"
#include "basin/internal/memory.hpp"

namespace basin::detail {

namespace {
/// Spare slots in each vertex's face list.
constexpr uint32_t kListSlack = 2;
}  // namespace

CollapseMesh::CollapseMesh(const Mesh& mesh) {
  const size_t nv = mesh.n_vertices(), nf = mesh.n_faces();
  // The large arrays get 2 MB pages: at 1M faces 4 KB page faults on fresh memory are a sizeable share of the
  // run (bench/README.md, Decimation).
  assign_large(pos_, nv, Vec3(0, 0, 0));
  for (auto v : mesh.vertices()) pos_[v.idx()] = mesh.point(v);
  assign_large(tri_, 3 * nf);
  for (auto f : mesh.faces()) {
    int k = 0;
    for (auto v : mesh.fv_range(f)) tri_[3 * f.idx() + k++] = v.idx();
  }
  face_alive_.assign(nf, 1);
  live_faces_ = nf;
  list_begin_.assign(nv, 0);
  list_size_.assign(nv, 0);
  list_cap_.assign(nv, 0);
  for (int32_t v : tri_) ++list_size_[v];
  uint32_t at = 0;
  // Two spare slots a list: a vertex that takes in a neighbour's faces usually loses two on the edge, so most
  // lists then never move (how many moved with none spare: bench/README.md, Decimation). Room for the moves
  // is reserved up front, so the pool never reallocates on the way.
  for (size_t v = 0; v < nv; ++v) {
    list_begin_[v] = at;
    list_cap_[v] = list_size_[v] + kListSlack;
    at += list_cap_[v];
    list_size_[v] = 0;
  }
  reserve_large(pool_, 2 * static_cast<size_t>(at));
  pool_.assign(at, -1);
  for (size_t f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) {
      const int32_t v = tri_[3 * f + k];
      pool_[list_begin_[v] + list_size_[v]++] = static_cast<int32_t>(f);
    }
  }
  vertex_alive_.assign(nv, 1);
}

void CollapseMesh::remove_from_list(int32_t v, int32_t f) {
  int32_t* p = pool_.data() + list_begin_[v];
  uint32_t& n = list_size_[v];
  for (uint32_t i = 0; i < n; ++i) {
    if (p[i] == f) {
      std::copy(p + i + 1, p + n, p + i);  // keeps the order: the output must not depend on swaps
      --n;
      return;
    }
  }
}

void CollapseMesh::collapse(int32_t gone, int32_t keep, const Vec3& p) {
  pos_[keep] = p;
  // Faces on the edge die (and leave their apex's list); the others of `gone` now use `keep`.
  const uint32_t gb = list_begin_[gone], gn = list_size_[gone];
  for (uint32_t i = 0; i < gn; ++i) {
    const int32_t f = pool_[gb + i];
    if (has_vertex(f, keep)) {
      face_alive_[f] = 0;
      --live_faces_;
      remove_from_list(third(f, gone, keep), f);
      remove_from_list(keep, f);
    } else {
      for (int k = 0; k < 3; ++k) {
        if (tri_[3 * f + k] == gone) tri_[3 * f + k] = keep;
      }
    }
  }
  // Append gone's surviving faces to keep's list, moving keep's list to the end of the pool if it is full.
  uint32_t need = list_size_[keep];
  for (uint32_t i = 0; i < gn; ++i) need += face_alive_[pool_[gb + i]];
  if (need > list_cap_[keep]) {
    const uint32_t at = static_cast<uint32_t>(pool_.size());
    pool_.resize(at + 2 * need);
    std::copy(pool_.begin() + list_begin_[keep], pool_.begin() + list_begin_[keep] + list_size_[keep],
              pool_.begin() + at);
    list_begin_[keep] = at;
    list_cap_[keep] = 2 * need;
  }
  uint32_t& kn = list_size_[keep];
  for (uint32_t i = 0; i < gn; ++i) {
    const int32_t f = pool_[gb + i];
    if (face_alive_[f]) pool_[list_begin_[keep] + kn++] = f;
  }
  list_size_[gone] = 0;
  vertex_alive_[gone] = 0;
}

void CollapseMesh::remove_face(int32_t f) {
  if (!face_alive_[f]) return;
  face_alive_[f] = 0;
  --live_faces_;
  for (int k = 0; k < 3; ++k) {
    const int32_t v = tri_[3 * f + k];
    remove_from_list(v, f);
    if (list_size_[v] == 0) vertex_alive_[v] = 0;
  }
}

CollapseMesh::Snapshot CollapseMesh::take(const std::vector<int32_t>& face_label,
                                          const std::vector<int32_t>& vertex_label,
                                          const std::vector<uint8_t>& face_seam) const {
  Snapshot snap;
  MeshArrays& out = snap.arrays;
  std::vector<int32_t> index(pos_.size(), -1);
  for (size_t v = 0; v < pos_.size(); ++v) {
    if (!vertex_alive_[v]) continue;
    index[v] = static_cast<int32_t>(snap.source_vertex.size());
    snap.source_vertex.push_back(static_cast<int32_t>(v));
    for (int k = 0; k < 3; ++k) out.positions.push_back(pos_[v][k]);
  }
  const size_t nf = tri_.size() / 3;
  for (size_t f = 0; f < nf; ++f) {
    if (!face_alive_[f]) continue;
    snap.source_face.push_back(static_cast<int32_t>(f));
    for (int k = 0; k < 3; ++k) out.triangles.push_back(index[tri_[3 * f + k]]);
    if (!face_label.empty()) snap.face_labels.push_back(face_label[f]);
    if (!face_seam.empty()) snap.face_seam.push_back(face_seam[f]);
  }
  if (!vertex_label.empty()) {
    for (int32_t v : snap.source_vertex) snap.vertex_labels.push_back(vertex_label[v]);
  }
  return snap;
}

void CollapseMesh::build(Snapshot&& snap, Mesh& mesh, DecimateReport& r) {
  BuildReport report;
  Mesh result = from_arrays(snap.arrays, &report);
  if (report.faces_added != report.faces_in) {
    // The legality checks exist so that this cannot happen; say so loudly rather than shift the labels.
    throw MeshError("decimate: internal error: " + std::to_string(report.faces_in - report.faces_added) +
                    " output faces were refused as non-manifold or degenerate");
  }
  r.seam_edges.clear();
  if (!snap.face_seam.empty()) {
    // The output face's corners may start at another corner than the snapshot's: move each bit with its edge.
    r.seam_edges.assign(result.n_faces(), 0);
    for (auto fh : result.faces()) {
      const uint8_t bits = snap.face_seam[fh.idx()];
      if (!bits) continue;
      int32_t out_corner[3], k = 0;
      for (auto v : result.fv_range(fh)) out_corner[k++] = v.idx();
      for (int j = 0; j < 3; ++j) {
        if (!(bits & (1u << j))) continue;
        const int32_t from = snap.arrays.triangles[3 * static_cast<size_t>(fh.idx()) + j];
        for (int i = 0; i < 3; ++i) {
          if (out_corner[i] == from) r.seam_edges[fh.idx()] |= static_cast<uint8_t>(1u << i);
        }
      }
    }
  }
  r.source_vertex = std::move(snap.source_vertex);
  r.source_face = std::move(snap.source_face);
  r.face_labels = std::move(snap.face_labels);
  if (!snap.vertex_labels.empty()) r.vertex_labels = std::move(snap.vertex_labels);
  result.update_face_normals();
  mesh = std::move(result);
}

void CollapseMesh::write(Mesh& mesh, const std::vector<int32_t>& face_label,
                         const std::vector<int32_t>& vertex_label, const std::vector<uint8_t>& face_seam,
                         DecimateReport& r) const {
  build(take(face_label, vertex_label, face_seam), mesh, r);
}

}  // namespace basin::detail
