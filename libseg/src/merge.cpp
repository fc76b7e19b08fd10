#include "basin/merge.hpp"

#include <algorithm>
#include <limits>
#include <numeric>

#include "basin/error.hpp"
#include "basin/internal/threads.hpp"
#include "basin/internal/memory.hpp"

namespace basin {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct UnionFind {
  std::vector<int32_t> parent;
  explicit UnionFind(int32_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int32_t find(int32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
};

std::vector<int32_t> compact_roots(UnionFind& uf, int32_t n) {
  std::vector<int32_t> id_of_root(n, -1), out(n);
  int32_t next = 0;
  for (int32_t b = 0; b < n; ++b) {
    const int32_t r = uf.find(b);
    if (id_of_root[r] < 0) id_of_root[r] = next++;
    out[b] = id_of_root[r];
  }
  return out;
}

// A cluster is "lower" (deeper) than another if its minimum is lower; ties go to the smaller basin id so that
// every choice is deterministic.
bool deeper(double min_a, int32_t a, double min_b, int32_t b) {
  return min_a < min_b || (min_a == min_b && a < b);
}

}  // namespace

MergeHierarchy build_merge_hierarchy(const Graph& g, const std::vector<double>& h, const Basins& basins,
                                     Saliency saliency, const std::vector<double>& node_area) {
  const int32_t n = g.node_count();
  if (static_cast<int32_t>(h.size()) != n || static_cast<int32_t>(basins.label.size()) != n) {
    throw OptionError("merge: heights and labels must have one entry per node");
  }
  if (!node_area.empty() && static_cast<int32_t>(node_area.size()) != n) {
    throw OptionError("merge: node areas must have one entry per node");
  }
  MergeHierarchy m;
  const int32_t nb = basins.count;
  m.basin_count = nb;
  m.basin_minimum.assign(nb, kInf);
  m.basin_area.assign(nb, 0.0);
  double total_area = 0;
  for (int32_t v = 0; v < n; ++v) {
    const int32_t b = basins.label[v];
    if (b < 0) continue;
    m.basin_minimum[b] = std::min(m.basin_minimum[b], h[v]);
    const double a = node_area.empty() ? 1.0 : node_area[v];
    m.basin_area[b] += a;
    total_area += a;
  }
  if (total_area > 0) {
    for (double& a : m.basin_area) a /= total_area;
  }

  // Adjacent basin pairs with their lowest spill point (step 1 of 3.5). Many graph edges join the same pair.
  // With the nodes grouped by basin (a counting sort), the pairs of basin a with its higher-numbered
  // neighbours are all found while a's nodes are visited, so a dense array indexed by the neighbour basin
  // finds each pair's entry: no hashing. Each edge between two basins is seen once, from its lower basin.
  std::vector<int32_t> first(nb + 1, 0), grouped;
  for (int32_t v = 0; v < n; ++v) {
    if (basins.label[v] >= 0) ++first[basins.label[v] + 1];
  }
  for (int32_t b = 0; b < nb; ++b) first[b + 1] += first[b];
  {
    std::vector<int32_t> cursor(first.begin(), first.end() - 1);
    assign_large(grouped, static_cast<size_t>(first[nb]), 0);
    for (int32_t v = 0; v < n; ++v) {
      if (basins.label[v] >= 0) grouped[cursor[basins.label[v]]++] = v;
    }
  }
  // Basins are dealt to the threads in chunks, each thread with its own list and index array. Each thread
  // sorts its list and the lists are merged; the order is total over distinct pairs, so the result is the
  // same for any thread count.
  std::vector<std::vector<BasinAdjacency>> found;
  // Spill order (3.5: lowest spill point first; ties by the lower end, then by the pair).
  auto spill_order = [](const BasinAdjacency& x, const BasinAdjacency& y) {
    if (x.spill != y.spill) return x.spill < y.spill;
    if (x.low != y.low) return x.low < y.low;
    return x.a != y.a ? x.a < y.a : x.b < y.b;
  };
#pragma omp parallel if (n > kParallelMinElements)
  {
#pragma omp single
    found.resize(static_cast<size_t>(detail::thread_count()));
    std::vector<BasinAdjacency>& mine = found[static_cast<size_t>(detail::thread_index())];
    // entry[b] = index in `mine` of the pair (a, b) while basin a is visited; older indices are stale.
    std::vector<int64_t> entry(nb, -1);
#pragma omp for schedule(dynamic, 256)
    for (int32_t a = 0; a < nb; ++a) {
      const int64_t fresh_from = static_cast<int64_t>(mine.size());
      for (int32_t k = first[a]; k < first[a + 1]; ++k) {
        const int32_t u = grouped[k];
        for (int32_t i = g.offsets[u]; i < g.offsets[u + 1]; ++i) {
          const int32_t v = g.neighbors[i];
          const int32_t lv = basins.label[v];
          if (lv <= a) continue;  // inside a, an isolated node, or seen from lv's side
          const double spill = std::max(h[u], h[v]), low = std::min(h[u], h[v]);
          int64_t& at = entry[lv];
          if (at < fresh_from) {
            at = static_cast<int64_t>(mine.size());
            mine.push_back({a, lv, spill, low});
            continue;
          }
          BasinAdjacency& best = mine[at];
          if (spill < best.spill || (spill == best.spill && low < best.low))
            best.spill = spill, best.low = low;
        }
      }
    }
    std::sort(mine.begin(), mine.end(), spill_order);  // each thread its own list
  }
  for (std::vector<BasinAdjacency>& f : found) {
    if (m.adjacency.empty()) {
      m.adjacency.swap(f);
      continue;
    }
    std::vector<BasinAdjacency> joined(m.adjacency.size() + f.size());
    std::merge(m.adjacency.begin(), m.adjacency.end(), f.begin(), f.end(), joined.begin(), spill_order);
    m.adjacency.swap(joined);
  }

  // Full hierarchy: Kruskal over spill heights. Each joining edge is both clusters' lowest spill point.
  UnionFind uf(nb);
  std::vector<double> cmin = m.basin_minimum, carea = m.basin_area;
  const bool volume = saliency == Saliency::kVolume;
  for (const auto& e : m.adjacency) {
    const int32_t ra = uf.find(e.a), rb = uf.find(e.b);
    if (ra == rb) continue;
    const bool a_deeper = deeper(cmin[ra], ra, cmin[rb], rb);
    const int32_t into = a_deeper ? ra : rb, absorbed = a_deeper ? rb : ra;
    double s = e.spill - cmin[absorbed];
    if (volume) s *= carea[absorbed];
    m.events.push_back({absorbed, into, e.a, e.b, e.spill, s});
    uf.parent[absorbed] = into;
    carea[into] += carea[absorbed];
  }
  m.saliency_volume = volume;
  return m;
}

std::vector<int32_t> cut_by_threshold(const MergeHierarchy& m, double threshold) {
  // One scan of the adjacency in spill order, as 3.5 describes but without repeated sweeps: a cluster's first
  // edge in this order is its lowest spill point; there its saliency is known, and it is merged across that
  // edge if shallow or marked settled otherwise. A settled cluster stays settled: absorbing a shallow
  // neighbour keeps its minimum, and its remaining spill points are all higher.
  const int32_t nb = m.basin_count;
  UnionFind uf(nb);
  std::vector<double> cmin = m.basin_minimum, carea = m.basin_area;
  std::vector<char> settled(nb, 0);
  for (const auto& e : m.adjacency) {
    const int32_t ra = uf.find(e.a), rb = uf.find(e.b);
    if (ra == rb) continue;
    auto salience = [&](int32_t r) {
      const double d = e.spill - cmin[r];
      return m.saliency_volume ? d * carea[r] : d;
    };
    const bool a_shallow = !settled[ra] && salience(ra) < threshold;
    const bool b_shallow = !settled[rb] && salience(rb) < threshold;
    if (!a_shallow && !b_shallow) {
      settled[ra] = settled[rb] = 1;
      continue;
    }
    int32_t absorbed, into;
    if (a_shallow && b_shallow) {
      const bool a_deeper = deeper(cmin[ra], ra, cmin[rb], rb);
      into = a_deeper ? ra : rb;
      absorbed = a_deeper ? rb : ra;
    } else {
      absorbed = a_shallow ? ra : rb;
      into = a_shallow ? rb : ra;
      settled[into] = 1;
    }
    uf.parent[absorbed] = into;
    cmin[into] = std::min(cmin[into], cmin[absorbed]);
    carea[into] += carea[absorbed];
  }
  return compact_roots(uf, nb);
}

std::vector<int32_t> cut_by_count(const MergeHierarchy& m, int32_t regions) {
  if (regions < 1) throw OptionError("region count must be at least 1");
  // Connected components of the basin graph can never merge; the cut stops there.
  std::vector<size_t> order(m.events.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t x, size_t y) { return m.events[x].saliency < m.events[y].saliency; });
  UnionFind uf(m.basin_count);
  int32_t count = m.basin_count;
  for (size_t k = 0; k < order.size() && count > regions; ++k) {
    const auto& e = m.events[order[k]];
    const int32_t ra = uf.find(e.basin_a), rb = uf.find(e.basin_b);
    if (ra == rb) continue;
    uf.parent[std::max(ra, rb)] = std::min(ra, rb);
    --count;
  }
  return compact_roots(uf, m.basin_count);
}

std::vector<double> region_depths(const Graph& g, const std::vector<double>& h,
                                  const std::vector<int32_t>& node_region, int32_t region_count) {
  std::vector<double> lo(region_count, kInf), spill(region_count, kInf);
  for (int32_t u = 0; u < g.node_count(); ++u) {
    const int32_t ru = node_region[u];
    if (ru < 0) continue;
    lo[ru] = std::min(lo[ru], h[u]);
    for (int32_t i = g.offsets[u]; i < g.offsets[u + 1]; ++i) {
      const int32_t v = g.neighbors[i];
      const int32_t rv = node_region[v];
      if (rv < 0 || rv == ru) continue;
      const double s = std::max(h[u], h[v]);
      spill[ru] = std::min(spill[ru], s);
    }
  }
  std::vector<double> depth(region_count, kInf);
  for (int32_t r = 0; r < region_count; ++r) {
    if (spill[r] < kInf) depth[r] = spill[r] - lo[r];
  }
  return depth;
}

std::vector<double> region_minima(const MergeHierarchy& m, const std::vector<int32_t>& basin_region,
                                  int32_t region_count) {
  std::vector<double> lo(region_count, kInf);
  for (int32_t b = 0; b < m.basin_count; ++b) {
    double& x = lo[basin_region[b]];
    x = std::min(x, m.basin_minimum[b]);
  }
  return lo;
}

std::vector<double> region_depths(const MergeHierarchy& m, const std::vector<int32_t>& basin_region,
                                  int32_t region_count) {
  const std::vector<double> lo = region_minima(m, basin_region, region_count);
  std::vector<double> spill(region_count, kInf);
  // Each pair holds the lowest spill height of the graph edges between its two basins, so the lowest over the
  // pairs that join two regions is the lowest over those regions' boundary edges.
  for (const BasinAdjacency& e : m.adjacency) {
    const int32_t ra = basin_region[e.a], rb = basin_region[e.b];
    if (ra == rb) continue;
    spill[ra] = std::min(spill[ra], e.spill);
    spill[rb] = std::min(spill[rb], e.spill);
  }
  std::vector<double> depth(region_count, kInf);
  for (int32_t r = 0; r < region_count; ++r) {
    if (spill[r] < kInf) depth[r] = spill[r] - lo[r];
  }
  return depth;
}

}  // namespace basin
