#pragma once
// The graphs the watershed runs on, in CSR form (paper 3.2: only the topology and the heights shape the
// basins). Nodes are either the mesh's vertices or, for sparse meshes, its edges (the edge-node dual, 4.3).
#include <cstdint>
#include <vector>

#include "basin/topology.hpp"

namespace basin {

/// Undirected graph: the neighbours of node i are neighbors[offsets[i] .. offsets[i+1]).
struct Graph {
  std::vector<int32_t> offsets{0};
  std::vector<int32_t> neighbors;
  int32_t node_count() const { return static_cast<int32_t>(offsets.size()) - 1; }
  int32_t degree(int32_t i) const { return offsets[i + 1] - offsets[i]; }
};

/// Builds a CSR graph from an undirected edge list (pairs); duplicate pairs are kept once.
Graph graph_from_edges(int32_t node_count, const std::vector<std::pair<int32_t, int32_t>>& edges);

/// Node i is vertex i; neighbours are the vertices sharing an edge with it.
Graph vertex_graph(const Topology& topo);

/// Node i is edge i; two nodes are neighbours when their edges bound a common face (each interior edge node has
/// four neighbours, a border edge two).
Graph edge_graph(const Topology& topo);

}  // namespace basin
