#pragma once
// The paper's 3.5 merge loop as written, for tests only: the oracle the fast merge (basin/merge.hpp) must
// match. Repeatedly merges the shallowest region whose depth is below T into the neighbour across its lowest
// spill point, O(R^2 E).
#include <algorithm>
#include <cstdint>
#include <limits>
#include <numeric>
#include <vector>

#include "basin/error.hpp"
#include "basin/graph.hpp"
#include "basin/watershed.hpp"

namespace basin::test {

/// Basin -> region id after the loop, numbered by smallest basin id like cut_by_threshold. Throws
/// basin::Error if it takes more rounds than there are basins (each round merges one region, so it cannot).
inline std::vector<int32_t> merge_naive(const Graph& g, const std::vector<double>& h, const Basins& basins,
                                        double threshold) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const int32_t nb = basins.count;
  std::vector<int32_t> region_of_basin(nb);
  std::iota(region_of_basin.begin(), region_of_basin.end(), 0);
  std::vector<int32_t> node_region(basins.label.size());
  // Every round merges one region into another, so there are at most nb rounds; the cap makes sure of it.
  for (int32_t round = 0;; ++round) {
    if (round > nb) throw InvariantError("merge_naive: more merge rounds than basins");
    for (size_t v = 0; v < node_region.size(); ++v) {
      node_region[v] = basins.label[v] < 0 ? -1 : region_of_basin[basins.label[v]];
    }
    // Step 1: each region's lowest point and its lowest boundary point with each neighbour.
    std::vector<double> lo(nb, kInf), best_spill(nb, kInf), best_low(nb, kInf);
    std::vector<int32_t> best_nb(nb, -1);
    for (int32_t u = 0; u < g.node_count(); ++u) {
      const int32_t ru = node_region[u];
      if (ru < 0) continue;
      lo[ru] = std::min(lo[ru], h[u]);
      for (int32_t i = g.offsets[u]; i < g.offsets[u + 1]; ++i) {
        const int32_t v = g.neighbors[i], rv = node_region[v];
        if (rv < 0 || rv == ru) continue;
        const double s = std::max(h[u], h[v]), low = std::min(h[u], h[v]);
        const bool better =
            s < best_spill[ru] ||
            (s == best_spill[ru] && (low < best_low[ru] || (low == best_low[ru] && rv < best_nb[ru])));
        if (better) best_spill[ru] = s, best_low[ru] = low, best_nb[ru] = rv;
      }
    }
    // Steps 2-3: the shallowest region below T merges across its lowest spill point.
    int32_t pick = -1;
    double pick_depth = kInf;
    for (int32_t r = 0; r < nb; ++r) {
      if (best_nb[r] < 0) continue;
      const double d = best_spill[r] - lo[r];
      if (d < threshold && (pick < 0 || d < pick_depth)) pick = r, pick_depth = d;
    }
    if (pick < 0) break;  // step 4
    const int32_t into = best_nb[pick];
    for (int32_t& r : region_of_basin) {
      if (r == pick) r = into;
    }
  }
  // Number regions by smallest basin id, like the fast cut.
  std::vector<int32_t> id(nb, -1), out(nb);
  int32_t next = 0;
  for (int32_t b = 0; b < nb; ++b) {
    const int32_t r = region_of_basin[b];
    if (id[r] < 0) id[r] = next++;
    out[b] = id[r];
  }
  return out;
}

}  // namespace basin::test
