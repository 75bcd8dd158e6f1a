// MAB-UCB (eqs. 18–22): arm counts against eq. 18 computed here by factorials, injectivity
// and order of the enumeration, UCB indices on a hand-made reward sequence, untried arms
// first, tie-breaks, and the per-target-set bank.
#include "drnsim/learning/bandit.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <set>
#include <vector>

#include "drnsim/core/error.h"

namespace drnsim::learning {
namespace {

int64_t Factorial(int n) { return n <= 1 ? 1 : n * Factorial(n - 1); }

// eq. 18, case by case as the paper writes it.
int64_t Eq18(int m, int t) {
  if (m == t) return Factorial(m);
  if (m > t) return Factorial(m) / Factorial(m - t);
  return Factorial(t) / Factorial(t - m);
}

TEST(Arms, CountsMatchEq18AndAreInjective) {
  EXPECT_EQ(EnumerateArms(4, std::vector{0, 1, 2, 3}).size(), 24u);
  EXPECT_EQ(EnumerateArms(2, std::vector{0, 1, 2}).size(), 6u);
  EXPECT_EQ(EnumerateArms(3, std::vector{0, 1}).size(), 6u);  // M!/(M − T̂)! = 3!/1!
  for (int m = 1; m <= 4; ++m) {
    for (int t = 0; t <= 4; ++t) {
      std::vector<int> targets(static_cast<size_t>(t));
      std::iota(targets.begin(), targets.end(), 10);  // ids 10, 11, …
      const auto arms = EnumerateArms(m, targets);
      ASSERT_EQ(static_cast<int64_t>(arms.size()), Eq18(m, t)) << "M " << m << " T " << t;
      EXPECT_EQ(NumArms(m, t), Eq18(m, t));
      std::set<std::vector<int>> distinct;
      for (const Arm& a : arms) {
        ASSERT_EQ(a.target_of_uav.size(), static_cast<size_t>(m));
        std::set<int> used;
        int assigned = 0;
        for (int target : a.target_of_uav) {
          if (target == kNoTarget) continue;
          ++assigned;
          EXPECT_GE(target, 10);
          EXPECT_LT(target, 10 + t);
          EXPECT_TRUE(used.insert(target).second) << "target used twice";
        }
        EXPECT_EQ(assigned, std::min(m, t));  // as many UAVs served as possible
        distinct.insert(a.target_of_uav);
      }
      EXPECT_EQ(distinct.size(), arms.size()) << "repeated arm";
    }
  }
}

TEST(Arms, EnumerationOrder) {
  const int n = kNoTarget;
  using V = std::vector<int>;
  auto as_vectors = [](const std::vector<Arm>& arms) {
    std::vector<V> out;
    for (const Arm& a : arms) out.push_back(a.target_of_uav);
    return out;
  };
  EXPECT_EQ(as_vectors(EnumerateArms(2, std::vector{7, 5})), (std::vector<V>{{7, 5}, {5, 7}}));
  EXPECT_EQ(as_vectors(EnumerateArms(3, std::vector{0, 1})),
            (std::vector<V>{{0, 1, n}, {0, n, 1}, {1, 0, n}, {1, n, 0}, {n, 0, 1}, {n, 1, 0}}));
  EXPECT_EQ(as_vectors(EnumerateArms(1, std::vector{4, 2, 9})), (std::vector<V>{{4}, {2}, {9}}));
  EXPECT_EQ(as_vectors(EnumerateArms(2, std::vector<int>{})), (std::vector<V>{{n, n}}));
  // Deterministic: same input, same list.
  EXPECT_EQ(EnumerateArms(3, std::vector{0, 1, 2, 3}), EnumerateArms(3, std::vector{0, 1, 2, 3}));
}

TEST(Arms, BadInput) {
  EXPECT_THAT(
      [] {
        EnumerateArms(2, std::vector{1, 1});
      },
      ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("distinct")));
  EXPECT_THROW(EnumerateArms(2, std::vector{-2}), InputError);
  EXPECT_THROW(EnumerateArms(-1, std::vector{0}), InputError);
  std::vector<int> many(12);
  std::iota(many.begin(), many.end(), 0);
  EXPECT_THROW(EnumerateArms(12, many), InputError);  // 12! > kMaxArms
}

TEST(Ucb, HandMadeSequence) {
  UcbBandit b(3);  // c = 2 (eq. 20)
  EXPECT_TRUE(std::isinf(b.Index(0, 1)));
  // Explore-all in enumeration order (eq. 19).
  const double r[3] = {0.5, 0.2, 0.9};
  for (int a = 0; a < 3; ++a) {
    ASSERT_EQ(b.Select(), a);
    b.Update(a, r[a]);
  }
  EXPECT_EQ(b.plays(), 3);
  // t = 4: μ̂ + sqrt(2 ln 4 / 1).
  const double bonus4 = std::sqrt(2.0 * std::log(4.0));
  EXPECT_NEAR(b.Index(0, 4), 0.5 + bonus4, 1e-15);
  EXPECT_NEAR(b.Index(1, 4), 0.2 + bonus4, 1e-15);
  EXPECT_NEAR(b.Index(2, 4), 0.9 + bonus4, 1e-15);
  ASSERT_EQ(b.Select(), 2);
  b.Update(2, 0.1);  // arm 2: rewards 0.9, 0.1 → μ̂ = 0.5, N = 2
  EXPECT_NEAR(b.mean(2), 0.5, 1e-15);
  EXPECT_EQ(b.count(2), 2);
  // t = 5: arm 0: 0.5 + sqrt(2 ln 5) ≈ 2.2941, arm 1: 0.2 + 1.7941 ≈ 1.9941,
  // arm 2: 0.5 + sqrt(2 ln 5 / 2) ≈ 1.7687 → arm 0.
  EXPECT_NEAR(b.Index(0, 5), 0.5 + std::sqrt(2.0 * std::log(5.0)), 1e-15);
  EXPECT_NEAR(b.Index(2, 5), 0.5 + std::sqrt(std::log(5.0)), 1e-15);
  EXPECT_NEAR(b.Index(0, 5), 2.29412, 1e-5);
  ASSERT_EQ(b.Select(), 0);
  b.Update(0, 0.3);  // arm 0: 0.5, 0.3 → 0.4
  EXPECT_NEAR(b.mean(0), 0.4, 1e-15);
  // t = 6: arm 0: 0.4 + sqrt(ln 6) ≈ 1.7386, arm 1: 0.2 + sqrt(2 ln 6) ≈ 2.0930,
  // arm 2: 0.5 + sqrt(ln 6) ≈ 1.8386 → arm 1.
  EXPECT_NEAR(b.Index(1, 6), 2.09302, 1e-5);
  EXPECT_EQ(b.Select(), 1);
  // Running mean equals sum / N.
  b.Update(1, 0.7);
  EXPECT_NEAR(b.mean(1), (0.2 + 0.7) / 2, 1e-15);
  b.Reset();
  EXPECT_EQ(b.plays(), 0);
  EXPECT_EQ(b.count(1), 0);
  EXPECT_EQ(b.Select(), 0);
}

TEST(Ucb, UntriedArmsFirstEvenIfOthersLookGreat) {
  UcbBandit b(4);
  b.Update(2, 100.0);  // played out of order by the caller
  EXPECT_EQ(b.Select(), 0);
  b.Update(0, 50.0);
  EXPECT_EQ(b.Select(), 1);
  b.Update(1, -1.0);
  EXPECT_EQ(b.Select(), 3);
  b.Update(3, -1.0);
  EXPECT_EQ(b.Select(), 2);  // all tried: argmax of eq. 20
}

TEST(Ucb, ExplorationConstant) {
  UcbBandit b(2, 0.5);
  b.Update(0, 1.0);
  b.Update(1, 0.0);
  EXPECT_NEAR(b.Index(1, 3), std::sqrt(0.5 * std::log(3.0)), 1e-15);
  UcbBandit greedy(2, 0.0);
  greedy.Update(0, 0.2);
  greedy.Update(1, 0.3);
  EXPECT_EQ(greedy.Select(), 1);
}

TEST(Ucb, TiesLowestIndexOrRandom) {
  UcbBandit b(3);
  for (int a = 0; a < 3; ++a) b.Update(a, a == 1 ? 0.0 : 1.0);  // arms 0 and 2 tie
  EXPECT_EQ(b.Select(), 0);
  RandomStream rng(7, {static_cast<uint64_t>(StreamPurpose::kTest)});
  int counts[3] = {0, 0, 0};
  for (int i = 0; i < 4000; ++i) ++counts[b.Select(rng)];
  EXPECT_EQ(counts[1], 0);
  EXPECT_GT(counts[0], 1800);
  EXPECT_GT(counts[2], 1800);
}

TEST(TaskBandits, OneBanditPerTargetSet) {
  UcbParams p;
  EXPECT_EQ(p.exploration, 2.0);
  EXPECT_TRUE(p.persist);
  EXPECT_EQ(p.schedule, MabSchedule::kPerInstant);
  TaskBandits bank(2, 3, p);
  const std::vector<int> both{0, 2}, both_reversed{2, 0}, one{1};
  EXPECT_EQ(bank.Arms(both).size(), 2u);
  EXPECT_EQ(bank.Arms(one).size(), 2u);  // M = 2 > T̂ = 1: {1, none}, {none, 1}
  EXPECT_EQ(bank.Arms(both_reversed), bank.Arms(both));
  EXPECT_EQ(bank.Arms(both)[0].target_of_uav, (std::vector<int>{0, 2}));
  RandomStream rng(1, {99});
  EXPECT_EQ(bank.Select(both, rng), 0);
  bank.Update(both, 0, 0.5);
  EXPECT_EQ(bank.Select(both, rng), 1);
  EXPECT_EQ(bank.Select(one, rng), 0);  // independent statistics
  EXPECT_EQ(bank.Bandit(both_reversed).plays(), 1);
  bank.Reset();  // persist: false
  EXPECT_EQ(bank.Bandit(both).plays(), 0);
  EXPECT_THROW(TaskBandits(0, 2, p), InputError);
  EXPECT_THROW(TaskBandits(2, 65, p), InputError);
  p.exploration = -1;
  EXPECT_THROW(TaskBandits(2, 2, p), InputError);
}

TEST(MabSchedule, Names) {
  EXPECT_EQ(ParseMabSchedule("per_instant"), MabSchedule::kPerInstant);
  EXPECT_EQ(ParseMabSchedule("per_step"), MabSchedule::kPerStep);
  EXPECT_EQ(ToString(MabSchedule::kPerStep), "per_step");
  EXPECT_THAT([] { ParseMabSchedule("instant"); },
              ::testing::ThrowsMessage<InputError>(
                  ::testing::HasSubstr("got 'instant', expected one of per_instant, per_step")));
}

}  // namespace
}  // namespace drnsim::learning
