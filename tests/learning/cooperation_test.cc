// Cooperation schemes (eqs. 14–17) on hand-made 2- and 3-UAV tables, against a slow
// reference exchange written here; synchronous semantics, share_every, state-only sharing,
// neighbour masks, CC's shared table and the text names.
#include "drnsim/learning/cooperation.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <numeric>
#include <vector>

#include "drnsim/core/random.h"
#include "drnsim/learning/q_learning.h"

namespace drnsim::learning {
namespace {

using Scheme = CooperationScheme;

CooperationParams Params(Scheme s, BestAbsMode m = BestAbsMode::kSigned,
                         ShareScope scope = ShareScope::kWholeTable, int every = 1) {
  CooperationParams p;
  p.scheme = s;
  p.best_abs = m;
  p.scope = scope;
  p.share_every = every;
  return p;
}

std::vector<RowKey> NoKeys(int m) { return std::vector<RowKey>(static_cast<size_t>(m)); }

/// Independent oracle for one entry, written from the paper's formulas:
/// eq. 15 max; eq. 16 signed: the value whose |·| is largest (ties → larger value);
/// eq. 16 literal: max |·|; eq. 17: (Q_best + own) / 2.
double Oracle(Scheme s, BestAbsMode m, const std::vector<double>& values_incl_own, double own) {
  if (s == Scheme::kMaxQ) return *std::max_element(values_incl_own.begin(), values_incl_own.end());
  double best;
  if (m == BestAbsMode::kLiteral) {
    best = 0;
    for (double v : values_incl_own) best = std::max(best, std::fabs(v));
  } else {
    best =
        *std::max_element(values_incl_own.begin(), values_incl_own.end(), [](double a, double b) {
          return std::fabs(a) < std::fabs(b) || (std::fabs(a) == std::fabs(b) && a < b);
        });
  }
  return s == Scheme::kBestAbs ? best : (best + own) / 2;
}

/// Slow reference exchange for the whole table over copies of the tables.
std::vector<QTable> ReferenceExchange(const std::vector<QTable>& before, Scheme s, BestAbsMode m,
                                      const NeighbourMask& mask) {
  std::vector<QTable> after = before;
  const int n_uav = static_cast<int>(before.size());
  for (int i = 0; i < n_uav; ++i) {
    for (size_t e = 0; e < before[0].size(); ++e) {
      std::vector<double> vals{before[static_cast<size_t>(i)].values()[e]};
      for (int j = 0; j < n_uav; ++j) {
        if (j != i && mask.heard(i, j)) vals.push_back(before[static_cast<size_t>(j)].values()[e]);
      }
      after[static_cast<size_t>(i)].values()[e] = Oracle(s, m, vals, vals[0]);
    }
  }
  return after;
}

void FillRandom(TeamQTables& t, uint64_t seed) {
  RandomStream rng(seed, {static_cast<uint64_t>(StreamPurpose::kTest)});
  for (int i = 0; i < t.num_uavs(); ++i) {
    for (double& v : t.table(i).values()) {
      // Mix of signs, some exact zeros and some equal magnitudes of opposite sign.
      const uint32_t kind = rng.UniformInt(6);
      v = kind == 0 ? 0.0 : kind == 1 ? -1.0 : kind == 2 ? 1.0 : 4.0 * rng.Uniform01() - 2.0;
    }
  }
}

std::vector<QTable> Copy(const TeamQTables& t) {
  std::vector<QTable> out;
  for (int i = 0; i < t.num_uavs(); ++i) out.push_back(t.table(i));
  return out;
}

// ---- per-entry f -------------------------------------------------------------------------

TEST(CombineEntry, HandCases) {
  const std::vector<double> others{3.0, -5.0};
  EXPECT_EQ(CombineEntry(Scheme::kIndependent, BestAbsMode::kSigned, 1.0, others), 1.0);
  EXPECT_EQ(CombineEntry(Scheme::kCentralized, BestAbsMode::kSigned, 1.0, others), 1.0);
  EXPECT_EQ(CombineEntry(Scheme::kMaxQ, BestAbsMode::kSigned, 1.0, others), 3.0);  // eq. 15
  EXPECT_EQ(CombineEntry(Scheme::kBestAbs, BestAbsMode::kSigned, 1.0, others), -5.0);
  EXPECT_EQ(CombineEntry(Scheme::kBestAbs, BestAbsMode::kLiteral, 1.0, others), 5.0);
  EXPECT_EQ(CombineEntry(Scheme::kAvgQ, BestAbsMode::kSigned, 1.0, others), (-5.0 + 1.0) / 2);
  EXPECT_EQ(CombineEntry(Scheme::kAvgQ, BestAbsMode::kLiteral, 1.0, others), (5.0 + 1.0) / 2);
  // Own is the best: BestAbs keeps it, Avg-Q keeps it ((q + q)/2).
  EXPECT_EQ(CombineEntry(Scheme::kBestAbs, BestAbsMode::kSigned, -7.0, others), -7.0);
  EXPECT_EQ(CombineEntry(Scheme::kAvgQ, BestAbsMode::kSigned, -7.0, others), -7.0);
  // Equal magnitude, opposite sign: +q whatever the order.
  EXPECT_EQ(CombineEntry(Scheme::kBestAbs, BestAbsMode::kSigned, -2.0, std::vector{2.0}), 2.0);
  EXPECT_EQ(CombineEntry(Scheme::kBestAbs, BestAbsMode::kSigned, 2.0, std::vector{-2.0}), 2.0);
  // No neighbours: f(own) = own (literal: |own|, eq. 16 read literally).
  EXPECT_EQ(CombineEntry(Scheme::kMaxQ, BestAbsMode::kSigned, -3.0, {}), -3.0);
  EXPECT_EQ(CombineEntry(Scheme::kBestAbs, BestAbsMode::kLiteral, -3.0, {}), 3.0);
}

// ---- whole-table exchange, hand-made tables ----------------------------------------------

TEST(Exchange, TwoUavsMaxQ) {
  TeamQTables t(2, 1, 2, false);
  t.table(0).at(0, 0, 0) = 1.0;
  t.table(1).at(0, 0, 0) = 2.0;
  t.table(0).at(0, 1, 3) = -1.0;  // a penalty: MaxQ drops it for the neighbour's 0
  t.table(1).at(0, 1, 2) = 0.5;
  QSharing sharing(Params(Scheme::kMaxQ), 2, 1, 2);
  sharing.Exchange(t, NeighbourMask(2), NoKeys(2));
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(t.table(i).at(0, 0, 0), 2.0);
    EXPECT_EQ(t.table(i).at(0, 1, 3), 0.0);
    EXPECT_EQ(t.table(i).at(0, 1, 2), 0.5);
  }
}

TEST(Exchange, TwoUavsBestAbsSignedKeepsPenalty) {
  TeamQTables t(2, 1, 1, false);
  t.table(0).at(0, 0, 1) = -1.0;  // obstacle penalty of UAV 0
  t.table(1).at(0, 0, 1) = 0.4;
  t.table(0).at(0, 0, 2) = 0.3;
  t.table(1).at(0, 0, 2) = -0.2;
  QSharing sharing(Params(Scheme::kBestAbs), 2, 1, 1);
  sharing.Exchange(t, NeighbourMask(2), NoKeys(2));
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(t.table(i).at(0, 0, 1), -1.0);  // largest magnitude, with its sign
    EXPECT_EQ(t.table(i).at(0, 0, 2), 0.3);
  }
}

TEST(Exchange, TwoUavsBestAbsLiteralTurnsPenaltyPositive) {
  TeamQTables t(2, 1, 1, false);
  t.table(0).at(0, 0, 1) = -1.0;
  t.table(1).at(0, 0, 1) = 0.4;
  t.table(0).at(0, 0, 3) = -0.5;  // no neighbour has more: |−0.5|
  QSharing sharing(Params(Scheme::kBestAbs, BestAbsMode::kLiteral), 2, 1, 1);
  sharing.Exchange(t, NeighbourMask(2), NoKeys(2));
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(t.table(i).at(0, 0, 1), 1.0);
    EXPECT_EQ(t.table(i).at(0, 0, 3), 0.5);
  }
}

TEST(Exchange, TwoUavsAvgQ) {
  TeamQTables t(2, 1, 1, false);
  t.table(0).at(0, 0, 0) = -5.0;
  t.table(1).at(0, 0, 0) = 3.0;
  t.table(0).at(0, 0, 1) = 1.0;
  t.table(1).at(0, 0, 1) = 4.0;
  QSharing sharing(Params(Scheme::kAvgQ), 2, 1, 1);
  sharing.Exchange(t, NeighbourMask(2), NoKeys(2));
  // Q_best(a=0) = −5: UAV 0 → (−5 − 5)/2, UAV 1 → (−5 + 3)/2.
  EXPECT_EQ(t.table(0).at(0, 0, 0), -5.0);
  EXPECT_EQ(t.table(1).at(0, 0, 0), -1.0);
  // Q_best(a=1) = 4: UAV 0 → (4 + 1)/2, UAV 1 → 4.
  EXPECT_EQ(t.table(0).at(0, 0, 1), 2.5);
  EXPECT_EQ(t.table(1).at(0, 0, 1), 4.0);
}

TEST(Exchange, TwoUavsAvgQLiteral) {
  TeamQTables t(2, 1, 1, false);
  t.table(0).at(0, 0, 0) = -5.0;
  t.table(1).at(0, 0, 0) = 3.0;
  QSharing sharing(Params(Scheme::kAvgQ, BestAbsMode::kLiteral), 2, 1, 1);
  sharing.Exchange(t, NeighbourMask(2), NoKeys(2));
  EXPECT_EQ(t.table(0).at(0, 0, 0), 0.0);  // (5 − 5)/2
  EXPECT_EQ(t.table(1).at(0, 0, 0), 4.0);  // (5 + 3)/2
}

TEST(Exchange, ThreeUavsHand) {
  // One entry, values 1, −4, 2 for UAVs 0, 1, 2; full mask.
  for (auto [scheme, mode, e0, e1, e2] :
       {std::tuple{Scheme::kMaxQ, BestAbsMode::kSigned, 2.0, 2.0, 2.0},
        std::tuple{Scheme::kBestAbs, BestAbsMode::kSigned, -4.0, -4.0, -4.0},
        std::tuple{Scheme::kBestAbs, BestAbsMode::kLiteral, 4.0, 4.0, 4.0},
        std::tuple{Scheme::kAvgQ, BestAbsMode::kSigned, -1.5, -4.0, -1.0},
        std::tuple{Scheme::kAvgQ, BestAbsMode::kLiteral, 2.5, 0.0, 3.0}}) {
    TeamQTables t(3, 1, 1, false);
    t.table(0).at(0, 0, 2) = 1.0;
    t.table(1).at(0, 0, 2) = -4.0;
    t.table(2).at(0, 0, 2) = 2.0;
    QSharing sharing(Params(scheme, mode), 3, 1, 1);
    sharing.Exchange(t, NeighbourMask(3), NoKeys(3));
    EXPECT_EQ(t.table(0).at(0, 0, 2), e0) << ToString(scheme) << " " << ToString(mode);
    EXPECT_EQ(t.table(1).at(0, 0, 2), e1) << ToString(scheme) << " " << ToString(mode);
    EXPECT_EQ(t.table(2).at(0, 0, 2), e2) << ToString(scheme) << " " << ToString(mode);
    EXPECT_EQ(t.table(0).at(0, 0, 0), 0.0);
  }
}

TEST(Exchange, ILAndCCDoNothing) {
  for (Scheme s : {Scheme::kIndependent, Scheme::kCentralized}) {
    TeamQTables t(2, 1, 1, false);
    t.table(0).at(0, 0, 0) = 1.0;
    QSharing sharing(Params(s), 2, 1, 1);
    EXPECT_FALSE(sharing.ShouldShare(1));
    sharing.Exchange(t, NeighbourMask(2), NoKeys(2));
    EXPECT_EQ(t.table(1).at(0, 0, 0), 0.0);
  }
}

// ---- against the reference, random tables, several masks ---------------------------------

NeighbourMask MaskFromBits(int m, uint32_t bits) {
  NeighbourMask mask(m, false);
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < m; ++j) mask.Set(i, j, (bits >> (i * m + j)) & 1u);
  }
  return mask;
}

TEST(Exchange, MatchesReferenceForEverySchemeAndMask) {
  const int m = 3;
  for (Scheme s : {Scheme::kMaxQ, Scheme::kBestAbs, Scheme::kAvgQ}) {
    for (BestAbsMode mode : {BestAbsMode::kSigned, BestAbsMode::kLiteral}) {
      for (uint32_t bits : {0x1FFu, 0x000u, 0x002u, 0x0A4u, 0x16Bu, 0x0C3u}) {
        TeamQTables t(m, 2, 5, false);
        FillRandom(t, bits * 7 + static_cast<uint64_t>(s));
        const NeighbourMask mask = MaskFromBits(m, bits);
        const auto expected = ReferenceExchange(Copy(t), s, mode, mask);
        QSharing sharing(Params(s, mode), m, 2, 5);
        sharing.Exchange(t, mask, NoKeys(m));
        for (int i = 0; i < m; ++i) {
          for (size_t e = 0; e < t.table(i).size(); ++e) {
            ASSERT_EQ(t.table(i).values()[e], expected[static_cast<size_t>(i)].values()[e])
                << ToString(s) << " " << ToString(mode) << " mask " << bits << " uav " << i
                << " entry " << e;
          }
        }
      }
    }
  }
}

// Write tracking is a cache: over a long random history (sparse writes announced with
// NoteWritten, masks that change between full, partial and empty), the tracked exchange
// leaves every table bit-identical to the full exchange of an untracked twin, for every
// scheme and variant — and with everyone connected it keeps no row live once the tables
// agree (that is where the saving is).
TEST(Exchange, WriteTrackingEqualsFullExchange) {
  const int m = 4, tasks = 2, states = 30;
  for (Scheme s : {Scheme::kMaxQ, Scheme::kBestAbs, Scheme::kAvgQ}) {
    for (BestAbsMode mode : {BestAbsMode::kSigned, BestAbsMode::kLiteral}) {
      RandomStream rng(11, {static_cast<uint64_t>(StreamPurpose::kTest), static_cast<uint64_t>(s),
                            static_cast<uint64_t>(mode)});
      TeamQTables tracked(m, tasks, states, false), full(m, tasks, states, false);
      QSharing a(Params(s, mode), m, tasks, states), b(Params(s, mode), m, tasks, states);
      a.EnableWriteTracking();
      for (int step = 1; step <= 400; ++step) {
        const int writes = static_cast<int>(rng.UniformInt(4));
        for (int w = 0; w < writes; ++w) {
          const int uav = static_cast<int>(rng.UniformInt(m));
          const RowKey key{static_cast<TaskId>(rng.UniformInt(tasks)),
                           static_cast<StateId>(rng.UniformInt(states))};
          const int action = static_cast<int>(rng.UniformInt(kNumActions));
          const uint32_t kind = rng.UniformInt(5);
          const double v = kind == 0 ? -1.0 : kind == 1 ? 0.0 : 4.0 * rng.Uniform01() - 2.0;
          tracked.table(uav).at(key.task, key.state, action) = v;
          full.table(uav).at(key.task, key.state, action) = v;
          a.NoteWritten(key);
        }
        // Phases: everyone connected, a random partial mask, nobody.
        const int phase = (step / 50) % 3;
        const NeighbourMask mask =
            phase == 0   ? NeighbourMask(m)
            : phase == 1 ? MaskFromBits(m, static_cast<uint32_t>(rng.UniformInt(1u << 12)))
                         : NeighbourMask(m, false);
        a.Exchange(tracked, mask, NoKeys(m));
        b.Exchange(full, mask, NoKeys(m));
        for (int i = 0; i < m; ++i) {
          const auto x = tracked.table(i).values();
          const auto y = full.table(i).values();
          ASSERT_TRUE(std::equal(x.begin(), x.end(), y.begin(),
                                 [](double p, double q) {
                                   return std::bit_cast<uint64_t>(p) == std::bit_cast<uint64_t>(q);
                                 }))
              << ToString(s) << " " << ToString(mode) << " step " << step << " uav " << i;
        }
        if (phase == 0 && s != Scheme::kAvgQ) {
          // One exchange among all makes every table equal under MaxQ and BestAbs-Q (both
          // variants: literal leaves only magnitudes, which are settled).
          EXPECT_EQ(a.num_live_rows(), 0u) << ToString(s) << " step " << step;
        }
      }
    }
  }
}

TEST(Exchange, EmptyMaskChangesNothing) {
  TeamQTables t(3, 1, 4, false);
  FillRandom(t, 11);
  const auto before = Copy(t);
  for (Scheme s : {Scheme::kMaxQ, Scheme::kBestAbs, Scheme::kAvgQ}) {
    QSharing sharing(Params(s), 3, 1, 4);
    sharing.Exchange(t, NeighbourMask(3, false), NoKeys(3));
    for (int i = 0; i < 3; ++i) {
      EXPECT_TRUE(std::equal(before[static_cast<size_t>(i)].values().begin(),
                             before[static_cast<size_t>(i)].values().end(),
                             t.table(i).values().begin()));
    }
  }
}

// ---- synchronous semantics ---------------------------------------------------------------

TEST(Exchange, SynchronousIndependentOfUavOrder) {
  // Relabel the UAVs by a permutation π (table k of the permuted team = table π(k)): the
  // result must be the same permutation of the original result.
  const int m = 3;
  const int perm[m] = {2, 0, 1};
  for (Scheme s : {Scheme::kMaxQ, Scheme::kBestAbs, Scheme::kAvgQ}) {
    for (uint32_t bits : {0x1FFu, 0x0A4u, 0x16Bu}) {
      TeamQTables a(m, 1, 6, false), b(m, 1, 6, false);
      FillRandom(a, 99 + bits);
      NeighbourMask mask_a = MaskFromBits(m, bits), mask_b(m, false);
      for (int k = 0; k < m; ++k) {
        const auto src = a.table(perm[k]).values();
        std::copy(src.begin(), src.end(), b.table(k).values().begin());
        for (int l = 0; l < m; ++l) mask_b.Set(k, l, mask_a.heard(perm[k], perm[l]));
      }
      QSharing sharing(Params(s), m, 1, 6);
      sharing.Exchange(a, mask_a, NoKeys(m));
      sharing.Exchange(b, mask_b, NoKeys(m));
      for (int k = 0; k < m; ++k) {
        const auto x = a.table(perm[k]).values();
        const auto y = b.table(k).values();
        EXPECT_TRUE(std::equal(x.begin(), x.end(), y.begin())) << ToString(s) << " " << k;
      }
    }
  }
}

TEST(Exchange, ChainDoesNotPropagateInOneExchange) {
  // 0 hears 1, 1 hears 2: a sequential in-place exchange in the order 1, 0 would hand UAV 0
  // UAV 2's value; the synchronous one gives UAV 0 only max(Q0, Q1) as they were.
  TeamQTables t(3, 1, 1, false);
  t.table(0).at(0, 0, 0) = 1.0;
  t.table(1).at(0, 0, 0) = 2.0;
  t.table(2).at(0, 0, 0) = 9.0;
  NeighbourMask mask(3, false);
  mask.Set(0, 1, true);
  mask.Set(1, 2, true);
  QSharing sharing(Params(Scheme::kMaxQ), 3, 1, 1);
  sharing.Exchange(t, mask, NoKeys(3));
  EXPECT_EQ(t.table(0).at(0, 0, 0), 2.0);
  EXPECT_EQ(t.table(1).at(0, 0, 0), 9.0);
  EXPECT_EQ(t.table(2).at(0, 0, 0), 9.0);
  sharing.Exchange(t, mask, NoKeys(3));
  EXPECT_EQ(t.table(0).at(0, 0, 0), 9.0);
}

TEST(Exchange, AsymmetricMask) {
  TeamQTables t(2, 1, 1, false);
  t.table(0).at(0, 0, 0) = 1.0;
  t.table(1).at(0, 0, 0) = 5.0;
  NeighbourMask mask(2, false);
  mask.Set(0, 1, true);  // 0 hears 1, 1 does not hear 0
  t.table(0).at(0, 0, 1) = 3.0;
  QSharing sharing(Params(Scheme::kMaxQ), 2, 1, 1);
  sharing.Exchange(t, mask, NoKeys(2));
  EXPECT_EQ(t.table(0).at(0, 0, 0), 5.0);
  EXPECT_EQ(t.table(0).at(0, 0, 1), 3.0);
  EXPECT_EQ(t.table(1).at(0, 0, 0), 5.0);
  EXPECT_EQ(t.table(1).at(0, 0, 1), 0.0);  // not heard
  mask.SetSymmetric(0, 1, false);
  EXPECT_FALSE(mask.heard(0, 1));
  mask.SetAll(true);
  EXPECT_TRUE(mask.heard(1, 0));
}

// ---- share_every -------------------------------------------------------------------------

TEST(Exchange, ShareEvery) {
  QSharing sharing(Params(Scheme::kMaxQ, BestAbsMode::kSigned, ShareScope::kWholeTable, 3), 2, 1,
                   1);
  std::vector<int> shared_steps;
  for (int k = 1; k <= 10; ++k) {
    if (sharing.ShouldShare(k)) shared_steps.push_back(k);
  }
  EXPECT_EQ(shared_steps, (std::vector<int>{3, 6, 9}));
  TeamQTables t(2, 1, 1, false);
  t.table(1).at(0, 0, 0) = 1.0;
  const NeighbourMask mask(2);
  EXPECT_FALSE(sharing.AfterStep(1, t, mask, NoKeys(2)));
  EXPECT_FALSE(sharing.AfterStep(2, t, mask, NoKeys(2)));
  EXPECT_EQ(t.table(0).at(0, 0, 0), 0.0);
  EXPECT_TRUE(sharing.AfterStep(3, t, mask, NoKeys(2)));
  EXPECT_EQ(t.table(0).at(0, 0, 0), 1.0);
  QSharing every(Params(Scheme::kAvgQ), 2, 1, 1);
  for (int k = 1; k <= 5; ++k) EXPECT_TRUE(every.ShouldShare(k));
}

// ---- state-only sharing (footnote 8) -----------------------------------------------------

TEST(Exchange, SenderStateOnlyTouchesSendersRows) {
  // 3 UAVs, 1 task, 4 states. UAV j shares the row of its key; every other row unchanged.
  TeamQTables t(3, 1, 4, false);
  FillRandom(t, 5);
  const auto before = Copy(t);
  const std::vector<RowKey> keys{{0, 1}, {0, 2}, {0, 1}};  // UAVs 0 and 2 both at state 1
  QSharing sharing(Params(Scheme::kMaxQ, BestAbsMode::kSigned, ShareScope::kSenderState), 3, 1, 4);
  sharing.Exchange(t, NeighbourMask(3), keys);
  auto b = [&](int uav, int s, int a) { return before[static_cast<size_t>(uav)].at(0, s, a); };
  for (int a = 0; a < kNumActions; ++a) {
    // Row 1 (shared by UAVs 0 and 2): each UAV gets max over own and the senders at 1.
    EXPECT_EQ(t.table(0).at(0, 1, a), std::max(b(0, 1, a), b(2, 1, a)));
    EXPECT_EQ(t.table(1).at(0, 1, a), std::max({b(1, 1, a), b(0, 1, a), b(2, 1, a)}));
    EXPECT_EQ(t.table(2).at(0, 1, a), std::max(b(2, 1, a), b(0, 1, a)));
    // Row 2 (UAV 1's): UAVs 0 and 2 get max(own, UAV 1's); UAV 1 keeps its own.
    EXPECT_EQ(t.table(0).at(0, 2, a), std::max(b(0, 2, a), b(1, 2, a)));
    EXPECT_EQ(t.table(2).at(0, 2, a), std::max(b(2, 2, a), b(1, 2, a)));
    EXPECT_EQ(t.table(1).at(0, 2, a), b(1, 2, a));
    // Rows 0 and 3 are nobody's: unchanged.
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(t.table(i).at(0, 0, a), b(i, 0, a));
      EXPECT_EQ(t.table(i).at(0, 3, a), b(i, 3, a));
    }
  }
}

TEST(Exchange, SenderStateAvgQAndMask) {
  TeamQTables t(2, 2, 3, false);
  t.table(0).at(1, 2, 0) = 1.0;   // UAV 0 at (task 1, state 2)
  t.table(1).at(1, 2, 0) = -3.0;  // UAV 1's entry of that row
  t.table(1).at(0, 0, 3) = 2.0;   // UAV 1 at (task 0, state 0)
  t.table(0).at(0, 0, 3) = 1.0;
  const std::vector<RowKey> keys{{1, 2}, {0, 0}};
  QSharing sharing(Params(Scheme::kAvgQ, BestAbsMode::kSigned, ShareScope::kSenderState), 2, 2, 3);
  NeighbourMask mask(2, false);
  mask.Set(1, 0, true);  // only UAV 1 hears (UAV 0's row)
  sharing.Exchange(t, mask, keys);
  EXPECT_EQ(t.table(1).at(1, 2, 0), (-3.0 + -3.0) / 2);  // own has the largest |·|: kept
  EXPECT_EQ(t.table(0).at(1, 2, 0), 1.0);
  EXPECT_EQ(t.table(0).at(0, 0, 3), 1.0);  // UAV 0 does not hear UAV 1
  mask.SetAll(true);
  sharing.Exchange(t, mask, keys);
  EXPECT_EQ(t.table(0).at(0, 0, 3), (2.0 + 1.0) / 2);
  EXPECT_EQ(t.table(0).at(1, 2, 0), 1.0);  // its own row: no other sender there
}

TEST(Exchange, ReceiverStateOnlyTouchesOwnRow) {
  TeamQTables t(3, 1, 4, false);
  FillRandom(t, 8);
  const auto before = Copy(t);
  const std::vector<RowKey> keys{{0, 0}, {0, 1}, {0, 3}};
  QSharing sharing(Params(Scheme::kBestAbs, BestAbsMode::kSigned, ShareScope::kReceiverState), 3, 1,
                   4);
  sharing.Exchange(t, NeighbourMask(3), keys);
  for (int i = 0; i < 3; ++i) {
    for (int s = 0; s < 4; ++s) {
      for (int a = 0; a < kNumActions; ++a) {
        std::vector<double> vals;
        for (int j = 0; j < 3; ++j) vals.push_back(before[static_cast<size_t>(j)].at(0, s, a));
        std::swap(vals[0], vals[static_cast<size_t>(i)]);
        const double own = before[static_cast<size_t>(i)].at(0, s, a);
        const double expected = s == keys[static_cast<size_t>(i)].state
                                    ? Oracle(Scheme::kBestAbs, BestAbsMode::kSigned, vals, own)
                                    : own;
        EXPECT_EQ(t.table(i).at(0, s, a), expected) << i << " " << s << " " << a;
      }
    }
  }
}

TEST(Exchange, WholeTableCoversEveryTask) {
  TeamQTables t(2, 3, 2, false);
  t.table(1).at(2, 1, 3) = 0.7;
  t.table(0).at(0, 0, 0) = -0.2;
  QSharing sharing(Params(Scheme::kBestAbs), 2, 3, 2);
  sharing.Exchange(t, NeighbourMask(2), NoKeys(2));
  EXPECT_EQ(t.table(0).at(2, 1, 3), 0.7);
  EXPECT_EQ(t.table(1).at(0, 0, 0), -0.2);
}

// ---- CC ----------------------------------------------------------------------------------

TEST(TeamQTables, CentralizedSharesOneTable) {
  TeamQTables cc = TeamQTables::For(Scheme::kCentralized, 3, 1, 4);
  EXPECT_TRUE(cc.shared());
  EXPECT_EQ(cc.num_tables(), 1);
  EXPECT_EQ(&cc.table(0), &cc.table(2));
  // eq. 14 in UAV index order with s' = the next state: UAV 1's update sees UAV 0's.
  QLearningParams p;
  QLearningUpdate(cc.table(0), p, 0, 1, 0, 1.0, 2);  // Q(1, 0) = 0.99
  QLearningUpdate(cc.table(1), p, 0, 0, 0, 0.0, 1);  // bootstraps max Q(1, ·) = 0.99
  EXPECT_DOUBLE_EQ(cc.table(2).at(0, 0, 0), 0.99 * 0.9 * 0.99);
  TeamQTables il = TeamQTables::For(Scheme::kIndependent, 3, 1, 4);
  EXPECT_FALSE(il.shared());
  EXPECT_EQ(il.num_tables(), 3);
  EXPECT_NE(&il.table(0), &il.table(1));
  il.table(0).at(0, 0, 0) = 1.0;
  EXPECT_EQ(il.table(1).at(0, 0, 0), 0.0);
  il.SetZero();
  EXPECT_EQ(il.table(0).at(0, 0, 0), 0.0);
  EXPECT_FALSE(TeamQTables::For(Scheme::kBestAbs, 2, 1, 1).shared());
}

// ---- names and validation ----------------------------------------------------------------

TEST(CooperationNames, RoundTripAndErrors) {
  for (Scheme s : {Scheme::kIndependent, Scheme::kCentralized, Scheme::kMaxQ, Scheme::kBestAbs,
                   Scheme::kAvgQ}) {
    EXPECT_EQ(ParseCooperationScheme(ToString(s)), s);
  }
  EXPECT_EQ(ParseCooperationScheme("il"), Scheme::kIndependent);
  EXPECT_EQ(ParseCooperationScheme("cc"), Scheme::kCentralized);
  EXPECT_EQ(ParseCooperationScheme("dc_maxq"), Scheme::kMaxQ);
  EXPECT_EQ(ParseCooperationScheme("dc_bestabs"), Scheme::kBestAbs);
  EXPECT_EQ(ParseCooperationScheme("dc_avg"), Scheme::kAvgQ);
  try {
    ParseCooperationScheme("DC", "mission.cooperation");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::ContainsRegex(
                              "key 'mission.cooperation': got 'DC', expected one of il, cc, "
                              "dc_maxq, dc_bestabs, dc_avg"));
  }
  EXPECT_EQ(ParseBestAbsMode("literal"), BestAbsMode::kLiteral);
  EXPECT_EQ(ParseBestAbsMode("signed"), BestAbsMode::kSigned);
  EXPECT_THAT([] { ParseBestAbsMode("abs"); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("signed, literal")));
  for (ShareScope s :
       {ShareScope::kWholeTable, ShareScope::kSenderState, ShareScope::kReceiverState}) {
    EXPECT_EQ(ParseShareScope(ToString(s)), s);
  }
  EXPECT_THROW(ParseShareScope("state"), InputError);
  CooperationParams p;
  EXPECT_EQ(p.scheme, Scheme::kBestAbs);
  EXPECT_EQ(p.share_every, 1);
  EXPECT_TRUE(std::isinf(p.comm_range_m));
  EXPECT_NO_THROW(p.Validate());
  p.share_every = 0;
  EXPECT_THAT([&] { p.Validate(); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("share_every")));
  p.share_every = 1;
  p.comm_range_m = -1;
  EXPECT_THROW(p.Validate(), InputError);
  EXPECT_THROW(QSharing(p, 2, 1, 1), InputError);
}

}  // namespace
}  // namespace drnsim::learning
