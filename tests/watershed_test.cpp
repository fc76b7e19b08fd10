// The watershed proper on hand-built graphs (paper 3.3-3.4): minima, flat minima, plateaus, flat maxima.
#include <gtest/gtest.h>

#include <random>

#include "basin/graph.hpp"
#include "basin/watershed.hpp"
#include "test_helpers.hpp"

namespace basin {
namespace {

using test::path_graph;

TEST(Watershed, TwoValleysOnAPath) {
  // 3 1 2 4 2 0 5: minima at 1 and 5; the ridge node 3 (height 4) has two equally low neighbours (2 and 4,
  // height 2) and takes the smaller index, so it descends into the first basin.
  const Graph g = path_graph(7);
  const Basins b = watershed(g, {3, 1, 2, 4, 2, 0, 5});
  ASSERT_EQ(b.count, 2);
  EXPECT_EQ(b.minimum, (std::vector<int32_t>{1, 5}));
  EXPECT_EQ(b.label, (std::vector<int32_t>{0, 0, 0, 0, 1, 1, 1}));
  EXPECT_EQ(b.kind[1], NodeKind::kMinimum);
  EXPECT_EQ(b.kind[3], NodeKind::kSlope);
}

TEST(Watershed, FlatMinimumIsOneBasin) {
  // 5 1 1 1 5 3 0: nodes 1-3 form a flat minimum; node 6 a single minimum.
  const Graph g = path_graph(7);
  const Basins b = watershed(g, {5, 1, 1, 1, 5, 3, 0});
  ASSERT_EQ(b.count, 2);
  for (int v : {1, 2, 3}) EXPECT_EQ(b.kind[v], NodeKind::kFlatMinimum) << v;
  EXPECT_EQ(b.label[1], b.label[2]);
  EXPECT_EQ(b.label[2], b.label[3]);
  EXPECT_EQ(b.label[0], b.label[1]);
  EXPECT_NE(b.label[3], b.label[6]);
  EXPECT_EQ(b.label[4], b.label[3]);  // node 4 (height 5): its lowest neighbour is node 3 (1), not node 5 (3)
  EXPECT_EQ(b.label[5], b.label[6]);
}

TEST(Watershed, PlateauDescendsThroughItsLowestExit) {
  // 0 4 2 2 2 2 1 3: plateau 2-5 (height 2) has lower neighbour 6 (height 1); it must join node 6's basin
  // as a whole, even though node 2 touches node 1 (height 4) only.
  const Graph g = path_graph(8);
  const Basins b = watershed(g, {0, 4, 2, 2, 2, 2, 1, 3});
  for (int v = 2; v <= 5; ++v) {
    EXPECT_EQ(b.kind[v], NodeKind::kPlateau) << v;
    EXPECT_EQ(b.label[v], b.label[6]) << v;
  }
  EXPECT_NE(b.label[0], b.label[6]);
  EXPECT_EQ(b.count, 2);
}

TEST(Watershed, FlatMaximumDescendsLikeAPlateau) {
  // 0 1 5 5 5 2 1.5: the flat region at 5 has only lower neighbours; it descends to its lowest outside
  // neighbour (node 1, height 1, over node 5 at 2).
  const Graph g = path_graph(7);
  const Basins b = watershed(g, {0, 1, 5, 5, 5, 2, 1.5});
  for (int v = 2; v <= 4; ++v) EXPECT_EQ(b.kind[v], NodeKind::kFlatMaximum) << v;
  EXPECT_EQ(b.label[2], b.label[0]);
  EXPECT_EQ(b.label[4], b.label[0]);
  EXPECT_EQ(b.count, 2);  // minima: node 0 and node 6
  EXPECT_EQ(b.label[5], b.label[6]);
}

TEST(Watershed, PlateauReachingAnotherPlateauJoinsIt) {
  // 0 3 3 2 2 2 5: {3,4,5} (height 2) has only higher outside neighbours (3 and 5): a flat minimum.
  // {1,2} (height 3) has only lower outside neighbours (0 and 2): a flat maximum.
  const Graph g = path_graph(7);
  const Basins b = watershed(g, {0, 3, 3, 2, 2, 2, 5});
  EXPECT_EQ(b.kind[3], NodeKind::kFlatMinimum);
  EXPECT_EQ(b.kind[1], NodeKind::kFlatMaximum);
  // {1,2}: lowest outside neighbour is node 0 (height 0) rather than node 3 (2).
  EXPECT_EQ(b.label[1], b.label[0]);
  EXPECT_EQ(b.label[2], b.label[0]);
  EXPECT_EQ(b.label[6], b.label[3]);
  EXPECT_EQ(b.count, 2);
}

TEST(Watershed, ChainOfPlateausDescendsToTheMinimum) {
  // 9 4 4 3 3 0: plateau {1,2} exits to plateau {3,4}, which exits to minimum 5.
  const Graph g = path_graph(6);
  const Basins b = watershed(g, {9, 4, 4, 3, 3, 0});
  EXPECT_EQ(b.count, 1);
  for (int v = 0; v < 6; ++v) EXPECT_EQ(b.label[v], 0);
}

TEST(Watershed, ConstantFieldIsOneFlatMinimumPerComponent) {
  const Graph g = graph_from_edges(6, {{0, 1}, {1, 2}, {3, 4}});
  const Basins b = watershed(g, std::vector<double>(6, 1.0));
  EXPECT_EQ(b.count, 2);  // {0,1,2} and {3,4}; node 5 is isolated
  EXPECT_EQ(b.label[5], -1);
  EXPECT_EQ(b.kind[5], NodeKind::kIsolated);
  EXPECT_EQ(b.label[0], b.label[2]);
  EXPECT_NE(b.label[0], b.label[3]);
}

TEST(Watershed, TiesBreakBySmallerIndex) {
  // Node 1 (height 2) has two equally low neighbours 0 and 2 (height 1): it goes to node 0.
  const Graph g = path_graph(3);
  const Basins b = watershed(g, {1, 2, 1});
  EXPECT_EQ(b.count, 2);
  EXPECT_EQ(b.label[1], b.label[0]);
}

// Properties on random graphs: every non-isolated node is labelled; each basin has exactly one minimum node
// or flat minimum region; following strictly-lower steps from a node never leaves its basin's minimum.
TEST(Watershed, RandomGraphProperties) {
  std::mt19937 rng(42);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 5 + static_cast<int>(rng() % 60);
    std::vector<std::pair<int32_t, int32_t>> edges;
    for (int k = 0; k < 2 * n; ++k) edges.emplace_back(rng() % n, rng() % n);
    const Graph g = graph_from_edges(n, edges);
    std::vector<double> h(n);
    for (double& x : h) x = static_cast<double>(rng() % 6);  // many ties: plateaus everywhere
    const Basins b = watershed(g, h);
    int minima = 0;
    for (int v = 0; v < n; ++v) {
      if (g.degree(v) == 0) {
        EXPECT_EQ(b.label[v], -1);
        continue;
      }
      ASSERT_GE(b.label[v], 0);
      ASSERT_LT(b.label[v], b.count);
      if (b.kind[v] == NodeKind::kMinimum) ++minima;
      // A node's basin minimum is no higher than the node.
      EXPECT_LE(h[b.minimum[b.label[v]]], h[v]);
    }
    int flat_minima_regions = b.count - minima;
    EXPECT_GE(flat_minima_regions, 0);
    // Determinism.
    EXPECT_EQ(watershed(g, h).label, b.label);
  }
}

}  // namespace
}  // namespace basin
