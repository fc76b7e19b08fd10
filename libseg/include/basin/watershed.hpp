#pragma once
// The watershed proper (paper 3.3 and 3.4) on any CSR graph with a height per node.
#include <cstdint>
#include <vector>

#include "basin/graph.hpp"

namespace basin {

/// What a node is, from its flat region: the connected set of nodes of exactly equal height containing it.
enum class NodeKind : uint8_t {
  kMinimum,      ///< single node, every neighbour higher
  kFlatMinimum,  ///< in a flat region whose outside neighbours are all higher (labelled like a minimum)
  kPlateau,      ///< in a flat region with a lower and a higher outside neighbour
  kFlatMaximum,  ///< in a flat region whose outside neighbours are all lower (descends like a plateau)
  kSlope,        ///< single node with a lower neighbour
  kIsolated,     ///< no neighbours: belongs to no basin (label -1)
};

struct Basins {
  std::vector<int32_t> label;    ///< per node: basin id 0..count-1, or -1 for an isolated node
  int32_t count = 0;
  std::vector<int32_t> minimum;  ///< per basin: its lowest node (the first node of a flat minimum)
  std::vector<NodeKind> kind;    ///< per node
};

/// Labels every node with the basin its path of steepest descent ends in.
///
/// Minima and flat minima get basin ids in order of their smallest node index. Every other flat region (plateau
/// or flat maximum) and every slope node descends, as a whole, to its lowest outside neighbour (ties: the
/// smaller node index), as in 3.3-3.4. Because each step goes strictly down, these exits form a forest whose
/// roots are the minima, and a node's basin is its root's. The paper descends plateaus first and the rest
/// after; with a fixed exit per region the order does not change the result, so one pass suffices. O(N + E).
/// Throws OptionError for a height count that differs from the node count or a NaN height (NaN has no place in
/// the order), and basin::Error if a descent does not reach a minimum within N steps (a watchdog; with an order
/// it cannot happen).
Basins watershed(const Graph& graph, const std::vector<double>& height);

}  // namespace basin
