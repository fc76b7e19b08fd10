// Region merging by watershed depth (paper 3.5): the fast merge against the loop written from 3.5.
#include <gtest/gtest.h>

#include <random>

#include "basin/merge.hpp"
#include "merge_naive.hpp"
#include "test_helpers.hpp"

namespace basin {
namespace {

using test::merge_naive;
using test::path_graph;

// Same partition of basins up to renaming (both are numbered by smallest basin id, so equal vectors).
void expect_same_partition(const std::vector<int32_t>& a, const std::vector<int32_t>& b,
                           const std::string& what) {
  EXPECT_EQ(a, b) << what;
}

TEST(Merge, SpillHeightUsesTheRidgeVertex) {
  // Fig. 5: basins 0 (min 0) and 1 (min 1) on a path 0 3 1: the ridge node (height 3) flows into basin 1
  // (smaller neighbour is ... 1 < 0? no: neighbours are 0 and 1, lowest is 0) -> it is labelled 0.
  // The spill height is max(h(ridge), h(other side)) = 3, not the lower boundary value of basin 1 (1).
  const Graph g = path_graph(3);
  const std::vector<double> h{0, 3, 1};
  const Basins b = watershed(g, h);
  const MergeHierarchy m = build_merge_hierarchy(g, h, b);
  ASSERT_EQ(m.adjacency.size(), 1u);
  EXPECT_DOUBLE_EQ(m.adjacency[0].spill, 3.0);
  // Basin of node 2 has depth 3 - 1 = 2: kept at T = 1.9, merged at T = 2.1.
  EXPECT_EQ(cut_by_threshold(m, 1.9), (std::vector<int32_t>{0, 1}));
  EXPECT_EQ(cut_by_threshold(m, 2.1), (std::vector<int32_t>{0, 0}));
}

TEST(Merge, ShallowRegionJoinsNeighbourAcrossLowestSpill) {
  // 0 5 2 3 1 9 0.5: basins at 0 (0), 4 (1), 6 (0.5), and the shallow one at 2 (depth 3 - 2 = 1) which
  // must join basin 4's region across the lower spill (3) rather than basin 0's (5).
  const Graph g = path_graph(7);
  const std::vector<double> h{0, 5, 2, 3, 1, 9, 0.5};
  const Basins b = watershed(g, h);
  ASSERT_EQ(b.count, 4);
  const MergeHierarchy m = build_merge_hierarchy(g, h, b);
  const auto cut = cut_by_threshold(m, 1.5);
  EXPECT_EQ(cut[b.label[2]], cut[b.label[4]]);
  EXPECT_NE(cut[b.label[0]], cut[b.label[2]]);
  EXPECT_EQ(cut, merge_naive(g, h, b, 1.5));
}

TEST(Merge, FastMergeMatchesNaiveLoopOnRandomGraphs) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  int compared = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int n = 8 + static_cast<int>(rng() % 120);
    const Graph g = test::random_graph(n, n, rng);
    std::vector<double> h(n);
    for (double& x : h) x = u(rng);
    const Basins b = watershed(g, h);
    const MergeHierarchy m = build_merge_hierarchy(g, h, b);
    for (double t : {0.0, 0.05, 0.1, 0.2, 0.35, 0.6, 2.0}) {
      const auto fast = cut_by_threshold(m, t);
      const auto naive = merge_naive(g, h, b, t);
      expect_same_partition(fast, naive, "trial " + std::to_string(trial) + " T " + std::to_string(t));
      // Every final region is at least T deep.
      std::vector<int32_t> node_region(n);
      for (int v = 0; v < n; ++v) node_region[v] = fast[b.label[v]];
      const int32_t regions = 1 + *std::max_element(fast.begin(), fast.end());
      const std::vector<double> depths = region_depths(g, h, node_region, regions);
      for (double d : depths) EXPECT_GE(d, t);
      // The hierarchy's basin pairs give the same depths as the graph's edges.
      EXPECT_EQ(region_depths(m, fast, regions), depths) << "trial " << trial << " T " << t;
      // The hierarchy cut at the same region count gives the same partition.
      EXPECT_EQ(cut_by_count(m, regions), fast) << "trial " << trial << " T " << t;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 400 * 7);
}

TEST(Merge, CountCutIsNested) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  const int n = 300;
  const Graph g = test::random_graph(n, n, rng);
  std::vector<double> h(n);
  for (double& x : h) x = u(rng);
  const Basins b = watershed(g, h);
  const MergeHierarchy m = build_merge_hierarchy(g, h, b);
  std::vector<int32_t> finer = cut_by_count(m, b.count);
  for (int k = b.count - 1; k >= 1; --k) {
    const auto coarser = cut_by_count(m, k);
    EXPECT_EQ(1 + *std::max_element(coarser.begin(), coarser.end()), k);
    // Nested: basins together in the finer cut stay together.
    for (int32_t x = 0; x < b.count; ++x)
      for (int32_t y = x + 1; y < b.count; ++y)
        if (finer[x] == finer[y]) {
          ASSERT_EQ(coarser[x], coarser[y]);
        }
    finer = coarser;
  }
}

TEST(Merge, VolumeSaliencyFavoursLargeRegions) {
  // Path 0.6 0.7 0.0 1.0 0.7: a deep basin at node 2 between two shallow ones, node 0 (depth 0.7 - 0.6 = 0.1)
  // and node 4 (depth 1.0 - 0.7 = 0.3). Node 0 weighs 10, node 4 0.1: by depth node 0's basin is the
  // shallower and merges first; by volume (depth x area fraction: 0.1 x 10 / 13.1 against 0.3 x 0.1 / 13.1)
  // node 4's.
  const Graph g = path_graph(5);
  const std::vector<double> h{0.6, 0.7, 0.0, 1.0, 0.7};
  const Basins b = watershed(g, h);
  ASSERT_EQ(b.count, 3);
  const std::vector<double> area{10, 1, 1, 1, 0.1};
  const MergeHierarchy depth = build_merge_hierarchy(g, h, b, Saliency::kDepth, area);
  const MergeHierarchy volume = build_merge_hierarchy(g, h, b, Saliency::kVolume, area);
  const int32_t big = b.label[0], deep = b.label[2], small = b.label[4];
  const std::vector<int32_t> by_depth = cut_by_count(depth, 2), by_volume = cut_by_count(volume, 2);
  EXPECT_EQ(by_depth[big], by_depth[deep]) << "depth merges the shallowest basin (node 0's) first";
  EXPECT_NE(by_depth[small], by_depth[deep]);
  EXPECT_EQ(by_volume[small], by_volume[deep]) << "volume merges the smallest depth x area (node 4's) first";
  EXPECT_NE(by_volume[big], by_volume[deep]);
  // The same order under a threshold: depth 0.2 takes node 0's basin only; volume 0.01 node 4's only.
  EXPECT_EQ(cut_by_threshold(depth, 0.2), by_depth);
  EXPECT_EQ(cut_by_threshold(volume, 0.01), by_volume);
}

}  // namespace
}  // namespace basin
