#pragma once
// Region merging by watershed depth (paper 3.5), as a hierarchy that can be cut at a depth threshold or at a
// region count without running the watershed again.
#include <cstdint>
#include <vector>

#include "basin/graph.hpp"
#include "basin/watershed.hpp"

namespace basin {

enum class Saliency {
  kDepth,   ///< depth: lowest spill height minus the region's minimum (the paper's measure)
  kVolume,  ///< depth times the region's area as a fraction of the total (the paper's "volume" variant)
};

/// Lowest spill height between two adjacent basins: the smallest max(h(u), h(v)) over graph edges u in one, v
/// in the other. The higher end of that edge is the ridge node ("A" in Fig. 5), so ridge nodes count.
///
/// Several basins can touch the same ridge node, so spill heights tie. 3.5 resolves that by merging into the
/// region "into which the lowest boundary vertex would flow during descent": among edges of equal spill
/// height the one whose lower end is lowest (the ridge node's steepest way down) comes first. `low` is that
/// height; every "lowest spill point" here is the smallest (spill, low) pair.
struct BasinAdjacency {
  int32_t a, b;  ///< a < b
  double spill;
  double low;  ///< min(h(u), h(v)) of the spill edge
};

/// One merge of the full hierarchy: cluster `absorbed` (named by the basin at its root) joins `into` across
/// its lowest spill point. `saliency` is the absorbed cluster's depth (or volume) at that moment.
struct MergeEvent {
  int32_t absorbed, into;
  int32_t basin_a, basin_b;  ///< the two basins the spill edge joins
  double spill;
  double saliency;
};

struct MergeHierarchy {
  int32_t basin_count = 0;
  std::vector<double> basin_minimum;      ///< per basin: lowest height
  std::vector<double> basin_area;         ///< per basin: sum of node areas (fraction of the total)
  std::vector<BasinAdjacency> adjacency;  ///< all adjacent basin pairs, sorted by spill
  std::vector<MergeEvent> events;  ///< in the order they happen when every region is merged (Kruskal order)
  bool saliency_volume = false;    ///< saliency of the events: depth (false) or volume (true)
};

/// Builds the hierarchy. `node_area` may be empty (every node counts alike) or one weight per node.
///
/// The adjacency list is sorted by spill height and scanned once with a union-find (O(E log E)): when an edge
/// joins two clusters, it is the lowest spill point of both (every lower edge is already inside a cluster),
/// so the cluster with the higher minimum is the shallower one and is absorbed across it, as step 3 of 3.5
/// says.
MergeHierarchy build_merge_hierarchy(const Graph& graph, const std::vector<double>& height,
                                     const Basins& basins, Saliency saliency = Saliency::kDepth,
                                     const std::vector<double>& node_area = {});

/// Basin -> region id after merging every cluster whose saliency is below `threshold` (T). Regions are
/// numbered 0..R-1 in order of their smallest basin id. Afterwards every region's saliency is >= T.
std::vector<int32_t> cut_by_threshold(const MergeHierarchy& h, double threshold);

/// Basin -> region id after merging the least salient clusters until `regions` remain (or no merge is left).
std::vector<int32_t> cut_by_count(const MergeHierarchy& h, int32_t regions);

/// Depth of each region of a labelling: its lowest spill height to any other region minus its minimum height
/// (infinity for a region with no neighbour). `node_region` maps node -> region (-1 ignored).
std::vector<double> region_depths(const Graph& graph, const std::vector<double>& height,
                                  const std::vector<int32_t>& node_region, int32_t region_count);
/// The same depths for regions made of whole basins (`basin_region`: basin -> region, as a cut returns), from
/// the hierarchy's basin pairs instead of every graph edge.
std::vector<double> region_depths(const MergeHierarchy& hierarchy, const std::vector<int32_t>& basin_region,
                                  int32_t region_count);
/// Lowest height of each region made of whole basins (`basin_region` as for region_depths; infinity for a
/// region no basin maps to).
std::vector<double> region_minima(const MergeHierarchy& hierarchy, const std::vector<int32_t>& basin_region,
                                  int32_t region_count);

}  // namespace basin
