// SR (eq. 26) in both readings from hand-made k̂ lists, and the Student-t interval.
#include <gtest/gtest.h>

#include <cmath>

#include "drnsim/mission/success_rate.h"

namespace drnsim::mission {
namespace {

TEST(SuccessRate, CumulativeReadingByHand) {
  // K = 10; run succeeds first in episode 2 at k = 4, then fails in 3, succeeds in 4.
  std::vector<int> khat = {-1, 4, -1, 9};
  auto c = CumulativeSrContribution(khat, 10);
  ASSERT_EQ(c.size(), 4u);
  EXPECT_DOUBLE_EQ(c[0], 0.0);
  EXPECT_DOUBLE_EQ(c[1], (10 - 4 + 1) / 10.0);  // (K − k̂ + 1)/K in the first success episode
  EXPECT_DOUBLE_EQ(c[2], 1.0);                  // 1 after it, whatever happens later
  EXPECT_DOUBLE_EQ(c[3], 1.0);
  auto p = PerEpisodeSrContribution(khat, 10);
  EXPECT_DOUBLE_EQ(p[0], 0.0);
  EXPECT_DOUBLE_EQ(p[1], 0.7);
  EXPECT_DOUBLE_EQ(p[2], 0.0);
  EXPECT_DOUBLE_EQ(p[3], 0.2);
}

TEST(SuccessRate, SuccessAtTheFirstStepCountsFully) {
  auto c = CumulativeSrContribution(std::vector<int>{1}, 150);
  EXPECT_DOUBLE_EQ(c[0], 1.0);
  auto p = PerEpisodeSrContribution(std::vector<int>{150}, 150);
  EXPECT_DOUBLE_EQ(p[0], 1.0 / 150);
}

TEST(SuccessRate, CurvesAverageRunsAndCountSuccesses) {
  std::vector<std::vector<int>> khat = {{-1, 1}, {5, -1}, {-1, -1}, {3, 3}};
  SrCurves s = ComputeSr(khat, 10);
  ASSERT_EQ(s.cumulative.size(), 2u);
  // Episode 1: contributions 0, 0.6, 0, 0.8 → mean 0.35.
  EXPECT_DOUBLE_EQ(s.cumulative[0].mean, (0.6 + 0.8) / 4);
  // Episode 2: 1.0 (first success), 1 (after), 0, 1 → 0.75.
  EXPECT_DOUBLE_EQ(s.cumulative[1].mean, 0.75);
  EXPECT_DOUBLE_EQ(s.per_episode[1].mean, (1.0 + 0.8) / 4);
  EXPECT_DOUBLE_EQ(s.success_fraction[0], 0.5);
  EXPECT_DOUBLE_EQ(s.success_fraction[1], 0.5);
  EXPECT_DOUBLE_EQ(s.mean_khat, (1 + 5 + 3 + 3) / 4.0);
  EXPECT_LE(s.cumulative[0].lo, s.cumulative[0].mean);
  EXPECT_GE(s.cumulative[0].hi, s.cumulative[0].mean);
}

TEST(SuccessRate, StudentTQuantiles) {
  EXPECT_NEAR(StudentT975(1), 12.706, 1e-3);
  EXPECT_NEAR(StudentT975(10), 2.228, 1e-3);
  EXPECT_NEAR(StudentT975(40), 2.021, 2e-3);
  EXPECT_NEAR(StudentT975(49), 2.010, 2e-3);
  EXPECT_NEAR(StudentT975(100000), 1.960, 1e-3);
}

TEST(SuccessRate, IntervalOfKnownSample) {
  // Sample {0, 1, 0, 1}: mean 0.5, sd = sqrt(1/3), t_3 = 3.182: half-width 0.9186.
  std::vector<double> v = {0, 1, 0, 1};
  MeanCi m = MeanWithCi(v, false);
  EXPECT_DOUBLE_EQ(m.mean, 0.5);
  EXPECT_NEAR(m.hi - m.mean, 3.182 * std::sqrt(1.0 / 3) / 2, 1e-3);
  MeanCi clipped = MeanWithCi(v, true);
  EXPECT_DOUBLE_EQ(clipped.lo, 0.0);
  EXPECT_DOUBLE_EQ(clipped.hi, 1.0);
}

}  // namespace
}  // namespace drnsim::mission
