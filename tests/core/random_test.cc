// Random streams: keyed reproducibility, independence of keys, and distribution moments
// against their closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "drnsim/core/random.h"

namespace drnsim {
namespace {

TEST(RandomStream, SameKeysSameNumbersOtherKeysOther) {
  RandomStream a(42, {3, 1, 7}), b(42, {3, 1, 7}), c(42, {3, 1, 8}), d(43, {3, 1, 7});
  int same_c = 0, same_d = 0;
  for (int i = 0; i < 1000; ++i) {
    uint64_t x = a.NextU64();
    EXPECT_EQ(x, b.NextU64());
    same_c += x == c.NextU64();
    same_d += x == d.NextU64();
  }
  EXPECT_EQ(same_c, 0);
  EXPECT_EQ(same_d, 0);
  // Key order matters: (1, 2) and (2, 1) are different streams.
  EXPECT_NE(RandomStream(1, {1, 2}).NextU64(), RandomStream(1, {2, 1}).NextU64());
}

TEST(RandomStream, MatchesTheReferenceAlgorithms) {
  // SplitMix64 from x = 0: the reference implementation's first output.
  uint64_t x = 0;
  EXPECT_EQ(SplitMix64(x), 0xE220A8397B1DCDAFULL);
  // xoshiro256++ from state {1, 2, 3, 4}: rotl(1 + 4, 23) + 1, then the reference's second
  // output computed by hand from the state update.
  RandomStream r = RandomStream::FromState(1, 2, 3, 4);
  EXPECT_EQ(r.NextU64(), (5ULL << 23) + 1);
  // State after one step: s2 = 3^1 = 2, s3 = 4^2 = 6, s1 = 2^2 = 0, s0 = 1^6 = 7,
  // s2 ^= 2 << 17, s3 = rotl(6, 45).
  uint64_t s0 = 7, s3 = (6ULL << 45) | (6ULL >> 19);
  uint64_t expect = (((s0 + s3) << 23) | ((s0 + s3) >> 41)) + s0;
  EXPECT_EQ(r.NextU64(), expect);
}

TEST(RandomStream, MomentsMatchClosedForms) {
  RandomStream r(7, {static_cast<uint64_t>(StreamPurpose::kTest)});
  const int n = 400000;
  double su = 0, su2 = 0, sn = 0, sn2 = 0, sn4 = 0, se = 0, se2 = 0;
  std::vector<int> bins(10, 0);
  for (int i = 0; i < n; ++i) {
    double u = r.Uniform01();
    su += u;
    su2 += u * u;
    double z = r.Normal();
    sn += z;
    sn2 += z * z;
    sn4 += z * z * z * z;
    double e = r.Exponential();
    se += e;
    se2 += e * e;
    bins[r.UniformInt(10)]++;
  }
  // Standard errors: uniform mean 1/sqrt(12 n) ≈ 4.6e-4; use 5σ bounds.
  EXPECT_NEAR(su / n, 0.5, 2.5e-3);
  EXPECT_NEAR(su2 / n - std::pow(su / n, 2), 1.0 / 12, 2e-3);
  EXPECT_NEAR(sn / n, 0.0, 8e-3);
  EXPECT_NEAR(sn2 / n, 1.0, 1.2e-2);
  EXPECT_NEAR(sn4 / n, 3.0, 0.1);  // kurtosis of the normal
  EXPECT_NEAR(se / n, 1.0, 8e-3);
  EXPECT_NEAR(se2 / n, 2.0, 5e-2);  // E[X²] = 2 for Exp(1)
  for (int b : bins) EXPECT_NEAR(b, n / 10.0, 5 * std::sqrt(n * 0.1 * 0.9));
}

}  // namespace
}  // namespace drnsim
