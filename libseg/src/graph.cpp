#include "basin/graph.hpp"
#include "basin/internal/memory.hpp"

#include <algorithm>

namespace basin {

Graph graph_from_edges(int32_t n, const std::vector<std::pair<int32_t, int32_t>>& edges) {
  std::vector<std::pair<int32_t, int32_t>> both;
  both.reserve(2 * edges.size());
  for (auto [a, b] : edges) {
    if (a == b) continue;
    both.emplace_back(a, b);
    both.emplace_back(b, a);
  }
  std::sort(both.begin(), both.end());
  both.erase(std::unique(both.begin(), both.end()), both.end());
  Graph g;
  g.offsets.assign(n + 1, 0);
  for (auto [a, b] : both) ++g.offsets[a + 1];
  for (int32_t i = 0; i < n; ++i) g.offsets[i + 1] += g.offsets[i];
  g.neighbors.reserve(both.size());
  for (auto [a, b] : both) g.neighbors.push_back(b);
  return g;
}

Graph vertex_graph(const Topology& t) {
  Graph g;
  copy_large(g.offsets, t.vv_offset);
  copy_large(g.neighbors, t.vv);
  return g;
}

Graph edge_graph(const Topology& t) {
  Graph g;
  assign_large(g.offsets, t.edge_count + 1, 0);
  for (int32_t e = 0; e < t.edge_count; ++e) {
    g.offsets[e + 1] = 2 * ((t.edge_face[2 * e] >= 0) + (t.edge_face[2 * e + 1] >= 0));
  }
  for (int32_t e = 0; e < t.edge_count; ++e) g.offsets[e + 1] += g.offsets[e];
  assign_large(g.neighbors, static_cast<size_t>(g.offsets.back()));
  std::vector<int32_t> fill(g.offsets.begin(), g.offsets.end() - 1);
  for (int32_t f = 0; f < t.face_count; ++f) {
    const int32_t* fe = &t.face_edge[3 * f];
    for (int k = 0; k < 3; ++k) {
      g.neighbors[fill[fe[k]]++] = fe[(k + 1) % 3];
      g.neighbors[fill[fe[k]]++] = fe[(k + 2) % 3];
    }
  }
  return g;
}

}  // namespace basin
