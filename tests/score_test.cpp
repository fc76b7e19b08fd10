// basin::score_segmentation: exact values on hand-computed labellings, symmetry, invariance to renaming.
#include <gtest/gtest.h>

#include <random>

#include "basin/error.hpp"
#include "basin/score.hpp"

namespace basin {
namespace {

void expect_score(const SegmentationScore& s, double ri, double rm, double rf, double gce, double lce,
                  const char* what) {
  EXPECT_NEAR(s.rand_index_error, ri, 1e-12) << what;
  EXPECT_NEAR(s.hamming_rm, rm, 1e-12) << what;
  EXPECT_NEAR(s.hamming_rf, rf, 1e-12) << what;
  EXPECT_NEAR(s.hamming, (rm + rf) / 2, 1e-12) << what;
  EXPECT_NEAR(s.gce, gce, 1e-12) << what;
  EXPECT_NEAR(s.lce, lce, 1e-12) << what;
}

TEST(Score, IdenticalAndRenamedLabellingsScoreZero) {
  const std::vector<int32_t> a = {0, 0, 1, 1, 2, 2, 2};
  expect_score(score_segmentation(a, a), 0, 0, 0, 0, 0, "identical");
  const std::vector<int32_t> renamed = {7, 7, -3, -3, 40, 40, 40};
  expect_score(score_segmentation(a, renamed), 0, 0, 0, 0, 0, "permuted labels");
  expect_score(score_segmentation(a, renamed, {1, 2, 3, 4, 5, 6, 7}), 0, 0, 0, 0, 0, "permuted, weighted");
}

// One region against two equal halves of 4 faces: 4 of the 6 face pairs are split by the reference (RI error
// 2/3); every reference half lies inside the one region (Rm 0) while the one region loses the other half
// (Rf 2/4); one is a refinement of the other, so GCE = LCE = 0.
TEST(Score, OneRegionAgainstTwoHalves) {
  const std::vector<int32_t> one = {0, 0, 0, 0}, halves = {0, 0, 1, 1};
  expect_score(score_segmentation(one, halves), 2.0 / 3, 0, 0.5, 0, 0, "one vs halves");
  expect_score(score_segmentation(halves, one), 2.0 / 3, 0.5, 0, 0, 0, "halves vs one");
}

// pred {0,1 | 2,3}, ref {0,1,2 | 3}. Pairs: 02, 12 together only in ref, 23 only in pred: RI error 3/6.
// Rm: ref {0,1,2} best matched by pred {0,1} leaves face 2, ref {3} inside pred {2,3}: 1/4. Rf: pred {0,1}
// inside ref {0,1,2}; pred {2,3} overlaps each ref region by one face, leaves one: 1/4.
// E(pred, ref): faces 2 and 3 lose half their pred region: sum 1. E(ref, pred): faces 0, 1 lose 1/3, face 2
// 2/3, face 3 none: sum 4/3. GCE = min(1, 4/3) / 4 = 1/4; LCE = (0 + 0 + 1/2 + 0) / 4 = 1/8.
TEST(Score, FourFaceExample) {
  const std::vector<int32_t> pred = {0, 0, 1, 1}, ref = {0, 0, 0, 1};
  expect_score(score_segmentation(pred, ref), 0.5, 0.25, 0.25, 0.25, 0.125, "4 faces");
  expect_score(score_segmentation(ref, pred), 0.5, 0.25, 0.25, 0.25, 0.125, "4 faces, swapped");
}

// Area weighting: face 2 of the example weighs 2. Pair weights: 01 1, 02 2, 03 1, 12 2, 13 1, 23 2 (total 9);
// split pairs 02, 12, 23 weigh 6: RI error 2/3. Rm: ref {0,1,2} (area 4) minus pred {0,1} (2): 2/5.
// Rf: pred {2,3} (3) best ref overlap is face 2 (2), leaves 1: 1/5.
// E(pred, ref) = 1/3 for face 2 (weight 2), 2/3 for face 3: (2/3 + 2/3) / 5. E(ref, pred): faces 0, 1 lose
// 2/4, face 2 loses 2/4: (1/2 + 1/2 + 1) / 5 = 2/5. GCE = min(4/15, 2/5) = 4/15; LCE: face 2 min(1/3, 1/2)
// weight 2 -> 2/3; faces 0, 1, 3 have a zero side: 2/15.
TEST(Score, AreaWeighted) {
  const std::vector<int32_t> pred = {0, 0, 1, 1}, ref = {0, 0, 0, 1};
  const std::vector<double> area = {1, 1, 2, 1};
  expect_score(score_segmentation(pred, ref, area), 2.0 / 3, 0.4, 0.2, 4.0 / 15, 2.0 / 15, "weighted");
}

TEST(Score, SymmetricWhereTheDefinitionIs) {
  std::mt19937 rng(3);
  std::uniform_int_distribution<int32_t> label(0, 4);
  std::uniform_real_distribution<double> area(0.1, 2.0);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<int32_t> a(50), b(50);
    std::vector<double> w(50);
    for (int f = 0; f < 50; ++f) a[f] = label(rng), b[f] = label(rng) / 2, w[f] = area(rng);
    const SegmentationScore ab = score_segmentation(a, b, w), ba = score_segmentation(b, a, w);
    EXPECT_NEAR(ab.rand_index_error, ba.rand_index_error, 1e-12);
    EXPECT_NEAR(ab.hamming, ba.hamming, 1e-12);
    EXPECT_NEAR(ab.hamming_rm, ba.hamming_rf, 1e-12);  // the directed parts swap
    EXPECT_NEAR(ab.gce, ba.gce, 1e-12);
    EXPECT_NEAR(ab.lce, ba.lce, 1e-12);
    for (double x : {ab.rand_index_error, ab.hamming, ab.gce, ab.lce}) {
      EXPECT_GE(x, 0);
      EXPECT_LE(x, 1);
    }
    EXPECT_LE(ab.lce, ab.gce + 1e-12);  // LCE <= GCE always
  }
}

TEST(Score, AveragesOverReferences) {
  const std::vector<int32_t> pred = {0, 0, 1, 1};
  const SegmentationScore s = score_segmentation(pred, {{0, 0, 1, 1}, {0, 0, 0, 1}});
  expect_score(s, 0.25, 0.125, 0.125, 0.125, 0.0625, "mean of 0 and the 4-face example");
}

TEST(Score, BadInputThrows) {
  EXPECT_THROW(score_segmentation({0, 1}, std::vector<int32_t>{0}), OptionError);
  EXPECT_THROW(score_segmentation({}, std::vector<int32_t>{}), OptionError);
  EXPECT_THROW(score_segmentation({0, 1}, std::vector<int32_t>{0, 1}, {1.0}), OptionError);
  EXPECT_THROW(score_segmentation({0, 1}, std::vector<int32_t>{0, 1}, {1.0, -1.0}), OptionError);
  EXPECT_THROW(score_segmentation({0, 1}, std::vector<int32_t>{0, 1}, {0.0, 0.0}), OptionError);
  EXPECT_THROW(score_segmentation({0, 1}, std::vector<std::vector<int32_t>>{}), OptionError);
}

}  // namespace
}  // namespace basin
