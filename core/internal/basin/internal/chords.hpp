#pragma once
// The fewest vertices of a polyline that keep it within a tolerance on its own vertices: what a curve needs of an
// output that keeps it the way preserve does (a curve vertex moves only onto a neighbour along its curve).
// Shared by the decimator (DecimateOptions::curve_vertex_share) and the metrics (boundary_vertex_needs), which
// differ only in what a curve is.
#include <algorithm>
#include <cstddef>
#include <limits>
#include <vector>

#include "basin/mesh.hpp"

namespace basin::detail {

/// A chord is tried over at most this many input edges (a straight run longer than that is counted a vertex or
/// so high).
constexpr size_t kMaxChordEdges = 128;

inline double point_segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double l2 = ab.sqrnorm();
  const double t = l2 > 0 ? std::clamp(OpenMesh::dot(p - a, ab) / l2, 0.0, 1.0) : 0.0;
  return (p - (a + ab * t)).norm();
}

/// The fewest of `chain`'s points (in order, both ends kept) whose chords pass within `tolerance` of every point
/// between their ends (then of every point of the edges between them too: the distance to a segment is convex
/// along an edge). A chord is tried up to the first point it misses and over at most kMaxChordEdges edges.
/// 0 for an empty chain.
inline size_t fewest_chord_vertices(const std::vector<Vec3>& chain, double tolerance) {
  const size_t n = chain.size();
  if (n == 0) return 0;
  constexpr size_t kUnreached = std::numeric_limits<size_t>::max();
  std::vector<size_t> best(n, kUnreached);
  best[0] = 1;
  for (size_t i = 0; i + 1 < n; ++i) {
    if (best[i] == kUnreached) continue;  // cannot happen: the edge (i - 1, i) always holds
    for (size_t j = i + 1; j < n && j - i <= kMaxChordEdges; ++j) {
      bool holds = true;
      for (size_t k = i + 1; k < j && holds; ++k) {
        holds = point_segment_distance(chain[k], chain[i], chain[j]) <= tolerance;
      }
      if (!holds) break;
      best[j] = std::min(best[j], best[i] + 1);
    }
  }
  return best[n - 1];
}

/// The vertices an output needs to keep a mesh's curves within `tolerance` on their own vertices: every fixed
/// vertex on a curve, and along each curve between fixed vertices (or around a closed one, which keeps 3 or
/// more) the fewest of its vertices by fewest_chord_vertices. `on_curve(h)` says whether halfedge h's edge is a
/// curve edge, `fixed(v)` whether a curve vertex ends the curves through it (a junction, a corner); a vertex
/// that is not fixed has two curve edges.
template <class OnCurve, class Fixed>
size_t curve_vertices_needed(const Mesh& mesh, OnCurve on_curve, Fixed fixed, double tolerance) {
  std::vector<char> walked(mesh.n_edges(), 0);
  std::vector<Vec3> chain;
  // From h on, through vertices that are not fixed, until a fixed one or back at the start.
  auto walk = [&](Mesh::HalfedgeHandle h) {
    const auto start = mesh.from_vertex_handle(h);
    chain.assign(1, mesh.point(start));
    while (true) {
      walked[mesh.edge_handle(h).idx()] = 1;
      const auto v = mesh.to_vertex_handle(h);
      chain.push_back(mesh.point(v));
      if (v == start || fixed(v)) return;
      Mesh::HalfedgeHandle next;
      for (auto g : mesh.voh_range(v)) {
        if (!walked[mesh.edge_handle(g).idx()] && on_curve(g)) next = g;
      }
      if (!next.is_valid()) return;
      h = next;
    }
  };
  size_t needed = 0;
  for (int pass = 0; pass < 2; ++pass) {  // the curves from fixed vertices first, then the closed loops left
    for (auto v : mesh.vertices()) {
      if (fixed(v) != (pass == 0)) continue;
      bool on_one = false;
      for (auto h : mesh.voh_range(v)) {
        if (!on_curve(h)) continue;
        on_one = true;
        if (walked[mesh.edge_handle(h).idx()]) continue;
        walk(h);
        const size_t kept = fewest_chord_vertices(chain, tolerance);
        // Between fixed vertices: the ends are counted as such. A loop: its start is its end too.
        needed += pass == 0 ? kept - 2 : std::max<size_t>(kept - 1, 3);
      }
      if (pass == 0 && on_one) ++needed;
    }
  }
  return needed;
}

}  // namespace basin::detail
