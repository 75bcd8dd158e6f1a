// Image similarity (eqs. 27–28, spec §7): IS(m, m) = 0, a wall cell shifted by one cell worked
// out term by term, the empty-class rules, the thresholds, and the linear-time distance
// transform against an O(N²) brute force on random maps.
#include "drnsim/mapping/image_similarity.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "drnsim/core/error.h"
#include "drnsim/mapping/occupancy_belief.h"
#include "test_grids.h"

namespace drnsim::mapping {
namespace {

constexpr uint8_t F = kClassFree, O = kClassOccupied, U = kClassUndetermined;

/// Eq. 28 by brute force: for each class-c cell of m1, scan all of m2 for the nearest class-c
/// cell (Manhattan distance); the empty-class rules of spec §7.
double BruteD(int w, int h, const std::vector<uint8_t>& m1, const std::vector<uint8_t>& m2,
              uint8_t c) {
  double sum = 0.0;
  int n = 0;
  for (int i = 0; i < w * h; ++i) {
    if (m1[static_cast<size_t>(i)] != c) continue;
    ++n;
    int best = std::numeric_limits<int>::max();
    for (int j = 0; j < w * h; ++j)
      if (m2[static_cast<size_t>(j)] == c)
        best = std::min(best, std::abs(i % w - j % w) + std::abs(i / w - j / w));
    sum += best == std::numeric_limits<int>::max() ? w + h : best;
  }
  return n == 0 ? 0.0 : sum / n;
}

TEST(ImageSimilarity, OfAMapWithItselfIsZero) {
  const grid::NavigationGrid g = test::RoomGrid(20, 20, 0.5, test::PaperSingleWalls());
  const std::vector<uint8_t>& m = g.occupancy();
  const ImageSimilarity is = ComputeImageSimilarity(20, 20, m, m);
  EXPECT_EQ(is.free_est_to_true, 0.0);
  EXPECT_EQ(is.free_true_to_est, 0.0);
  EXPECT_EQ(is.occupied_est_to_true, 0.0);
  EXPECT_EQ(is.occupied_true_to_est, 0.0);
  EXPECT_EQ(is.total(), 0.0);
}

TEST(ImageSimilarity, IsolatedWallCellShiftedByOneCell) {
  // 7 × 7, truth: one wall cell at (3, 3); estimate: the same map with the wall at (4, 3).
  //  d(m̂, m, 1): m̂'s wall (4, 3) is 1 from the true wall        → 1
  //  d(m, m̂, 1): the true wall (3, 3) is 1 from m̂'s wall        → 1
  //  d(m̂, m, 0): of m̂'s 48 free cells only (3, 3) is not truly free; its nearest true free
  //              cell is 1 away                                   → 1/48
  //  d(m, m̂, 0): likewise the true free cell (4, 3) is 1 from m̂'s free cells → 1/48
  const int w = 7, h = 7;
  std::vector<uint8_t> truth(49, F), est(49, F);
  truth[3 + 3 * w] = O;
  est[4 + 3 * w] = O;
  const ImageSimilarity is = ComputeImageSimilarity(w, h, est, truth);
  EXPECT_DOUBLE_EQ(is.occupied_est_to_true, 1.0);
  EXPECT_DOUBLE_EQ(is.occupied_true_to_est, 1.0);
  EXPECT_DOUBLE_EQ(is.free_est_to_true, 1.0 / 48.0);
  EXPECT_DOUBLE_EQ(is.free_true_to_est, 1.0 / 48.0);
  EXPECT_DOUBLE_EQ(is.occupied(), 2.0);
  EXPECT_DOUBLE_EQ(is.free(), 2.0 / 48.0);
  EXPECT_DOUBLE_EQ(is.total(), 2.0 + 1.0 / 24.0);

  // Only the shifted wall cell known (the rest undetermined): m̂ has no free cell, so
  // d(m̂, m, 0) = 0 and each true free cell counts width + height = 14.
  std::vector<uint8_t> only(49, U);
  only[4 + 3 * w] = O;
  const ImageSimilarity o = ComputeImageSimilarity(w, h, only, truth);
  EXPECT_DOUBLE_EQ(o.occupied_est_to_true, 1.0);
  EXPECT_DOUBLE_EQ(o.occupied_true_to_est, 1.0);
  EXPECT_DOUBLE_EQ(o.free_est_to_true, 0.0);
  EXPECT_DOUBLE_EQ(o.free_true_to_est, 14.0);
}

TEST(ImageSimilarity, UnknownMapCostsWidthPlusHeightPerTrueClass) {
  // The prior belief (all 0.5) is undetermined everywhere: IS = 2 (W + H).
  const grid::NavigationGrid g = test::RoomGrid(20, 20, 0.5, test::PaperSingleWalls());
  OccupancyBelief b(g, test::Radar(), {});
  ImageSimilarityEvaluator eval(g);
  const ImageSimilarity is = eval.EvaluateLogOdds(b.log_odds());
  EXPECT_EQ(is.free_est_to_true, 0.0);
  EXPECT_EQ(is.occupied_est_to_true, 0.0);
  EXPECT_EQ(is.free_true_to_est, 40.0);
  EXPECT_EQ(is.occupied_true_to_est, 40.0);
  EXPECT_EQ(eval.EvaluateProbabilities(b.Probabilities()).total(), 80.0);
}

TEST(ImageSimilarity, Thresholds) {
  const std::vector<double> p = {
      0.0, 0.4, std::nextafter(0.4, 1.0), 0.5, 0.6, std::nextafter(0.6, 1.0), 1.0, std::nan("")};
  std::vector<uint8_t> c(p.size());
  ClassifyProbabilities(p, c);
  EXPECT_EQ(c, (std::vector<uint8_t>{F, F, U, U, U, O, O, U}));
  // Log-odds classes agree with probability classes away from the exact thresholds.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> l(-6, 6);
  std::vector<double> lo(2000), pr(2000);
  for (size_t i = 0; i < lo.size(); ++i) {
    lo[i] = l(rng);
    pr[i] = Probability(lo[i]);
  }
  std::vector<uint8_t> a(lo.size()), b(lo.size());
  ClassifyLogOdds(lo, a);
  ClassifyProbabilities(pr, b);
  EXPECT_EQ(a, b);
}

TEST(ImageSimilarity, DistanceTransformMatchesBruteForce) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 40; ++trial) {
    const int w = 1 + static_cast<int>(rng() % 23), h = 1 + static_cast<int>(rng() % 17);
    std::bernoulli_distribution src(trial % 4 == 0 ? 0.01 : 0.15);
    std::vector<uint8_t> m(static_cast<size_t>(w * h));
    for (auto& v : m) v = src(rng) ? O : F;
    std::vector<int32_t> dt(m.size());
    ManhattanDistanceTransform(w, h, m, O, dt);
    for (int i = 0; i < w * h; ++i) {
      int best = std::numeric_limits<int>::max();
      for (int j = 0; j < w * h; ++j)
        if (m[static_cast<size_t>(j)] == O)
          best = std::min(best, std::abs(i % w - j % w) + std::abs(i / w - j / w));
      const int32_t want = best == std::numeric_limits<int>::max() ? kNoSource : best;
      ASSERT_EQ(dt[static_cast<size_t>(i)], want) << w << "×" << h << " cell " << i;
    }
  }
}

TEST(ImageSimilarity, EqualsBruteForceOnRandomMaps) {
  std::mt19937 rng(9);
  for (int trial = 0; trial < 60; ++trial) {
    const int w = 1 + static_cast<int>(rng() % 25), h = 1 + static_cast<int>(rng() % 19);
    const size_t n = static_cast<size_t>(w * h);
    // Class mixes from "mostly undetermined" to "no occupied at all".
    std::discrete_distribution<int> est_class(
        {trial % 5 == 0 ? 0.0 : 0.5, trial % 7 == 0 ? 0.0 : 0.2, 0.3 + (trial % 3)});
    std::bernoulli_distribution wall(trial % 11 == 0 ? 0.0 : 0.2);
    std::vector<uint8_t> truth(n), est(n);
    for (auto& v : truth) v = wall(rng) ? O : F;
    for (auto& v : est) v = static_cast<uint8_t>(est_class(rng));
    const ImageSimilarity is = ComputeImageSimilarity(w, h, est, truth);
    EXPECT_NEAR(is.free_est_to_true, BruteD(w, h, est, truth, F), 1e-12) << trial;
    EXPECT_NEAR(is.free_true_to_est, BruteD(w, h, truth, est, F), 1e-12) << trial;
    EXPECT_NEAR(is.occupied_est_to_true, BruteD(w, h, est, truth, O), 1e-12) << trial;
    EXPECT_NEAR(is.occupied_true_to_est, BruteD(w, h, truth, est, O), 1e-12) << trial;
  }
}

TEST(ImageSimilarity, ParamsValidateNamesTheKey) {
  ImageSimilarityParams p;
  p.occupied_min = 0.3;
  try {
    p.Validate();
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("image_similarity.occupied_min"), std::string::npos);
  }
}

}  // namespace
}  // namespace drnsim::mapping
