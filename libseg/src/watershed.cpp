#include "basin/watershed.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "basin/error.hpp"
#include "basin/internal/memory.hpp"
#include "basin/internal/threads.hpp"

namespace basin {

Basins watershed(const Graph& g, const std::vector<double>& h) {
  const int32_t n = g.node_count();
  if (static_cast<int32_t>(h.size()) != n) throw OptionError("watershed: one height per node is required");
  // NaN compares false with everything, so it has no place in the order that descent follows.
  for (int32_t v = 0; v < n; ++v) {
    if (std::isnan(h[v])) throw OptionError("watershed: node " + std::to_string(v) + " has a NaN height");
  }
  Basins out;
  assign_large(out.label, n, -1);
  out.kind.assign(n, NodeKind::kSlope);

  // 1. Each node's exit: -1 for a minimum, else its lowest neighbour (ties: the smaller index) when that is
  //    lower than the node. A node with a neighbour of equal height lies in a flat region (a connected set of
  //    nodes of equal height), which step 2 gives a shared exit; it is marked kEqual here. Every node is
  //    read on its own, so this pass runs in parallel.
  constexpr int32_t kEqual = -2, kNone = -1;
  std::vector<int32_t> region;  // node -> flat region id, kEqual before step 2 finds it, kNone for a singleton
  assign_large(region, n, kNone);
  std::vector<int32_t> exit;
  assign_large(exit, n, -1);
  auto lower = [&](int32_t a, int32_t b) { return h[a] < h[b] || (h[a] == h[b] && a < b); };
#pragma omp parallel for schedule(static) if (n > kParallelMinElements)
  for (int32_t v = 0; v < n; ++v) {
    if (g.degree(v) == 0) {
      out.kind[v] = NodeKind::kIsolated;
      continue;
    }
    // Written without branches on the comparisons (heights are in no order, so a branch would be
    // mispredicted about once per node).
    const double hv = h[v];
    int32_t best = g.neighbors[g.offsets[v]];
    double hb = h[best];
    bool equal = hb == hv;
    for (int32_t i = g.offsets[v] + 1; i < g.offsets[v + 1]; ++i) {
      const int32_t u = g.neighbors[i];
      const double hu = h[u];
      equal |= hu == hv;
      const bool take = hu < hb || (hu == hb && u < best);
      best = take ? u : best;
      hb = take ? hu : hb;
    }
    if (equal) {
      region[v] = kEqual;
    } else if (h[best] < h[v]) {
      exit[v] = best;
      out.kind[v] = NodeKind::kSlope;
    } else {
      out.kind[v] = NodeKind::kMinimum;
    }
  }

  // 2. Flat regions, searched from the nodes marked in step 1 only (most nodes are alone in theirs).
  std::vector<int32_t> members;  // nodes of all flat regions, grouped
  std::vector<int32_t> region_begin;
  std::vector<int32_t> stack;
  for (int32_t s = 0; s < n; ++s) {
    if (region[s] != kEqual) continue;
    const int32_t id = static_cast<int32_t>(region_begin.size());
    region_begin.push_back(static_cast<int32_t>(members.size()));
    region[s] = id;
    stack.assign(1, s);
    while (!stack.empty()) {
      const int32_t v = stack.back();
      stack.pop_back();
      members.push_back(v);
      for (int32_t i = g.offsets[v]; i < g.offsets[v + 1]; ++i) {
        const int32_t u = g.neighbors[i];
        if (region[u] < 0 && h[u] == h[v]) region[u] = id, stack.push_back(u);
      }
    }
  }
  region_begin.push_back(static_cast<int32_t>(members.size()));

  //    A flat region's members share its exit: its lowest outside neighbour.
  const int32_t regions = static_cast<int32_t>(region_begin.size()) - 1;
  for (int32_t r = 0; r < regions; ++r) {
    int32_t best = -1;
    bool any_higher = false;
    for (int32_t k = region_begin[r]; k < region_begin[r + 1]; ++k) {
      const int32_t v = members[k];
      for (int32_t i = g.offsets[v]; i < g.offsets[v + 1]; ++i) {
        const int32_t u = g.neighbors[i];
        if (region[u] == r) continue;
        if (h[u] > h[v]) any_higher = true;
        if (best < 0 || lower(u, best)) best = u;
      }
    }
    const int32_t first = members[region_begin[r]];
    NodeKind kind;
    if (best < 0 || h[best] > h[first]) {
      kind = NodeKind::kFlatMinimum;
      best = -1;
    } else {
      kind = any_higher ? NodeKind::kPlateau : NodeKind::kFlatMaximum;
    }
    for (int32_t k = region_begin[r]; k < region_begin[r + 1]; ++k) {
      exit[members[k]] = best;
      out.kind[members[k]] = kind;
    }
  }

  // 3. Basin ids for minima in node order (a flat minimum is named by its smallest node, met first).
  for (int32_t v = 0; v < n; ++v) {
    if (out.label[v] >= 0) continue;
    const NodeKind k = out.kind[v];
    if (k == NodeKind::kMinimum) {
      out.label[v] = out.count++;
      out.minimum.push_back(v);
    } else if (k == NodeKind::kFlatMinimum) {
      const int32_t id = out.count++;
      out.minimum.push_back(v);
      const int32_t r = region[v];
      for (int32_t i = region_begin[r]; i < region_begin[r + 1]; ++i) out.label[members[i]] = id;
    }
  }
  // 4. Descent: follow exits to a labelled node, then label the whole path (each node is written once).
  //    Exits go strictly down, so no path is longer than n; the cap turns a broken order (a comparison that is
  //    not a strict weak order) into an error instead of a loop that never ends.
  std::vector<int32_t> path;
  for (int32_t v = 0; v < n; ++v) {
    if (out.label[v] >= 0 || out.kind[v] == NodeKind::kIsolated) continue;
    path.clear();
    int32_t u = v;
    while (out.label[u] < 0) {
      path.push_back(u);
      u = exit[u];
      if (u < 0 || static_cast<int32_t>(path.size()) > n) {
        throw InvariantError("watershed: the descent from node " + std::to_string(v) + " does not reach a minimum");
      }
    }
    const int32_t id = out.label[u];
    for (int32_t p : path) out.label[p] = id;
  }
  return out;
}

}  // namespace basin
