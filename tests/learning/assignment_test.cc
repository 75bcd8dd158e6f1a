// The independent assignments: max-RSSI (eq. 23) and random (paper §IV.B.3).
#include "drnsim/learning/assignment.h"

#include <gtest/gtest.h>

#include <vector>

namespace drnsim::learning {
namespace {

TEST(MaxRssi, PicksStrongestDecodedUnfound) {
  const std::vector<double> rssi{-60.0, -40.0, -30.0, -50.0};
  // Target 2 is the strongest but not decoded; target 1 is found.
  const std::vector<uint8_t> decoded{1, 1, 0, 1}, found{0, 1, 0, 0};
  EXPECT_EQ(AssignMaxRssiTarget(rssi, decoded, found), 3);
  const std::vector<uint8_t> none_found{0, 0, 0, 0};
  EXPECT_EQ(AssignMaxRssiTarget(rssi, decoded, none_found), 1);
  const std::vector<uint8_t> all{1, 1, 1, 1};
  EXPECT_EQ(AssignMaxRssiTarget(rssi, all, none_found), 2);
  EXPECT_EQ(AssignMaxRssiTarget(rssi, none_found, none_found), kNoTarget);
  EXPECT_EQ(AssignMaxRssiTarget(rssi, all, all), kNoTarget);
  // Exact tie → lowest id.
  const std::vector<double> tie{-45.0, -45.0, -80.0};
  const std::vector<uint8_t> d3{1, 1, 1}, f3{0, 0, 0};
  EXPECT_EQ(AssignMaxRssiTarget(tie, d3, f3), 0);
}

TEST(RandomAssignment, NeverUndecodedOrFoundAndUniform) {
  const std::vector<uint8_t> decoded{1, 0, 1, 1, 1}, found{0, 0, 0, 1, 0};
  RandomStream rng(3, {static_cast<uint64_t>(StreamPurpose::kTest)});
  int counts[5] = {};
  constexpr int kDraws = 30000;
  for (int i = 0; i < kDraws; ++i) {
    const int t = AssignRandomTarget(decoded, found, rng);
    ASSERT_GE(t, 0);
    ++counts[t];
  }
  EXPECT_EQ(counts[1], 0);  // not decoded
  EXPECT_EQ(counts[3], 0);  // found
  double chi2 = 0;
  for (int t : {0, 2, 4}) {
    const double e = kDraws / 3.0;
    chi2 += (counts[t] - e) * (counts[t] - e) / e;
  }
  EXPECT_LT(chi2, 13.8);  // 2 dof, p = 0.001
  const std::vector<uint8_t> zero{0, 0, 0, 0, 0};
  EXPECT_EQ(AssignRandomTarget(zero, zero, rng), kNoTarget);
  EXPECT_EQ(AssignRandomTarget(decoded, decoded, rng), kNoTarget);
}

}  // namespace
}  // namespace drnsim::learning
