#include "basin/topology.hpp"

#include <sys/mman.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "threads.hpp"

namespace basin {

namespace {
[[maybe_unused]] constexpr int32_t kParallelMin = kParallelMinElements;  // unused without OpenMP
constexpr uintptr_t kHuge = uintptr_t(2) << 20;
// From 1 MB on, one or two 2 MB faults are cheaper than the 256-512 faults of 4 KB pages (what one costs:
// bench/README.md); per-vertex int arrays at 1M faces are 1.9 MB.
constexpr size_t kMinAdvised = size_t(1) << 20;

// CSR rows from items (row, value) that `items(item)` produces by calling item(row, value) in a fixed order:
// each row lists its values in that order. Every thread owns a contiguous block of rows and runs through all
// of the items, keeping its own rows': the result is the same for any thread count, and the wall time is
// about one pass over the items plus 1/threads of the writes.
template <class Items>
void fill_csr(int32_t rows, std::vector<int32_t>& offset, std::vector<int32_t>& values, const Items& items) {
  assign_large(offset, static_cast<size_t>(rows) + 1, 0);
#pragma omp parallel if (rows > kParallelMin)
  {
    const int32_t threads = detail::thread_count(), id = detail::thread_index();
    const int32_t lo = static_cast<int32_t>(int64_t(rows) * id / threads);
    const uint32_t span = static_cast<uint32_t>(int64_t(rows) * (id + 1) / threads - lo);
    auto mine = [&](int32_t r) { return static_cast<uint32_t>(r - lo) < span; };
    items([&](int32_t r, int32_t) {
      if (mine(r)) ++offset[r + 1];
    });
#pragma omp barrier
#pragma omp single
    {
      for (int32_t r = 0; r < rows; ++r) offset[r + 1] += offset[r];
      assign_large(values, static_cast<size_t>(offset.back()), 0);
    }
    // Each row is filled through its own offset, which ends at the next row's start; the starts are
    // restored after: no second cursor array.
    items([&](int32_t r, int32_t x) {
      if (mine(r)) values[offset[r]++] = x;
    });
  }
  for (size_t i = offset.size() - 1; i > 0; --i) offset[i] = offset[i - 1];
  offset[0] = 0;
}

}  // namespace

void advise_huge_pages(const void* data, size_t bytes) {
  // A 1M-face topology is about 150 MB of fresh memory; touched 4 KB at a time its page faults cost more than
  // all of the arithmetic (bench/README.md, Segmentation: BM_Topology with and without 2 MB pages).
  if (bytes < kMinAdvised) return;
  // The advice covers every 2 MB page the array overlaps. Arrays below glibc's mmap threshold lie in the heap
  // side by side, and a page shared by two of them would otherwise be left to 4 KB faults at both of its ends
  // (about 512 faults per array). What is flagged beyond the array is a neighbouring block's memory, for
  // which the advice only says that huge pages are welcome; addresses outside any mapping are skipped by the
  // kernel.
  const uintptr_t begin = reinterpret_cast<uintptr_t>(data) & ~(kHuge - 1);
  const uintptr_t end = (reinterpret_cast<uintptr_t>(data) + bytes + kHuge - 1) & ~(kHuge - 1);
#ifdef MADV_HUGEPAGE
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#endif
}

size_t large_capacity_bytes(size_t bytes) {
  if (bytes < kMinAdvised) return bytes;
  // glibc maps a large block as its request plus a 16-byte header, rounded up to 4 KB; 32 bytes of slack keep
  // that at a whole number of 2 MB pages (Linux aligns such anonymous mappings to 2 MB since 6.7).
  constexpr size_t kSlack = 32;
  const size_t pages = (bytes + kSlack + kHuge - 1) / kHuge;
  return pages * kHuge - kSlack;
}

Topology build_topology(const Mesh& mesh) {
  Topology t;
  t.vertex_count = static_cast<int32_t>(mesh.n_vertices());
  t.face_count = static_cast<int32_t>(mesh.n_faces());
  t.edge_count = static_cast<int32_t>(mesh.n_edges());
  resize_large(t.position, t.vertex_count);  // positions and face normals: every element is written below
#pragma omp parallel for schedule(static) if (t.vertex_count > kParallelMin)
  for (int32_t v = 0; v < t.vertex_count; ++v) t.position[v] = mesh.point(Mesh::VertexHandle(v));

  assign_large(t.tri, 3 * static_cast<size_t>(t.face_count));
  assign_large(t.face_edge, 3 * static_cast<size_t>(t.face_count));
  resize_large(t.face_normal, t.face_count);
  assign_large(t.face_area, t.face_count);
  // Faces and edges are filled independently (each writes its own slots): parallel where OpenMP is on.
#pragma omp parallel for schedule(static) if (t.face_count > kParallelMin)
  for (int32_t f = 0; f < t.face_count; ++f) {
    auto h = mesh.halfedge_handle(Mesh::FaceHandle(f));
    for (int k = 0; k < 3; ++k) {
      t.tri[3 * f + k] = mesh.to_vertex_handle(h).idx();
      t.face_edge[3 * f + k] = mesh.edge_handle(h).idx();
      h = mesh.next_halfedge_handle(h);
    }
    const Vec3& a = t.position[t.tri[3 * f]];
    const Vec3& b = t.position[t.tri[3 * f + 1]];
    const Vec3& c = t.position[t.tri[3 * f + 2]];
    Vec3 n = OpenMesh::cross(b - a, c - a);
    const double len = n.norm();
    t.face_area[f] = 0.5 * len;
    t.face_normal[f] = len > 0 ? n / len : Vec3(0, 0, 0);
  }

  assign_large(t.edge_vertex, 2 * static_cast<size_t>(t.edge_count));
  assign_large(t.edge_face, 2 * static_cast<size_t>(t.edge_count));
  assign_large(t.edge_angles, t.edge_count, 0.0);
#pragma omp parallel for schedule(static) if (t.edge_count > kParallelMin)
  for (int32_t e = 0; e < t.edge_count; ++e) {
    const auto h0 = mesh.halfedge_handle(Mesh::EdgeHandle(e), 0);
    const auto h1 = mesh.halfedge_handle(Mesh::EdgeHandle(e), 1);
    t.edge_vertex[2 * e] = mesh.to_vertex_handle(h1).idx();
    t.edge_vertex[2 * e + 1] = mesh.to_vertex_handle(h0).idx();
    const int32_t f0 = mesh.face_handle(h0).idx(), f1 = mesh.face_handle(h1).idx();
    t.edge_face[2 * e] = f0;
    t.edge_face[2 * e + 1] = f1;
    if (f0 >= 0 && f1 >= 0) {
      t.edge_angles[e] =
          std::acos(std::clamp(OpenMesh::dot(t.face_normal[f0], t.face_normal[f1]), -1.0, 1.0));
    }
  }

  // CSR adjacency, each row in edge (or face) order, which is deterministic.
  fill_csr(t.vertex_count, t.vv_offset, t.vv, [&](auto&& item) {
    for (int32_t e = 0; e < t.edge_count; ++e) {
      const int32_t a = t.edge_vertex[2 * e], b = t.edge_vertex[2 * e + 1];
      item(a, b);
      item(b, a);
    }
  });
  fill_csr(t.vertex_count, t.vf_offset, t.vf, [&](auto&& item) {
    for (int32_t f = 0; f < t.face_count; ++f) {
      item(t.tri[3 * f], f);
      item(t.tri[3 * f + 1], f);
      item(t.tri[3 * f + 2], f);
    }
  });
  return t;
}

}  // namespace basin
