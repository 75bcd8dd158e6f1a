// CollisionWorld::Sweep against analytic oracles: a plane (closed form), an axis-aligned box
// (bisection on the exact point–box distance), a doorway (blocked iff narrower than the sphere),
// plus the edge cases (start in contact or overlap, zero length, empty world) and concurrent use.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>
#include <thread>
#include <vector>

#include "drnsim/physics/collision_world.h"
#include "test_support.h"

namespace drnsim::physics {
namespace {

using Eigen::Vector3d;
using Eigen::Vector3f;

// Bullet stops its conservative advancement within 1 mm of contact (collision_world.h); float
// coordinates near 10 m add a few µm.
constexpr double kGapTol_m = CollisionWorld::kContactTolerance_m;
constexpr double kFloatTol_m = 2e-5;

scene::TriangleSoup Quad_x(float c, float half) {  // the square x = c, |y|, |z| ≤ half
  scene::TriangleSoup s;
  auto m = s.InternMaterial("wall");
  s.AddQuad({c, -half, -half}, {c, half, -half}, {c, half, half}, {c, -half, half}, m);
  return s;
}

scene::TriangleSoup Box(const Vector3f& lo, const Vector3f& hi) {
  scene::TriangleSoup s;
  s.AddBox(lo, hi, s.InternMaterial("box"));
  return s;
}

// Exact distance from p to the solid box [lo, hi] (0 inside).
double BoxDistance(const Vector3d& p, const Vector3d& lo, const Vector3d& hi) {
  return (p - p.cwiseMax(lo).cwiseMin(hi)).norm();
}

// First t in [0, 1] with dist(from + t (to − from)) < r, by dense sampling then bisection;
// -1 if none. Independent of Bullet.
template <class Dist>
double FirstContact(const Vector3d& from, const Vector3d& to, double r, Dist dist,
                    int samples = 4000) {
  auto inside = [&](double t) { return dist(Vector3d(from + t * (to - from))) < r; };
  if (inside(0)) return 0;
  for (int k = 1; k <= samples; ++k) {
    double t1 = double(k) / samples;
    if (!inside(t1)) continue;
    double t0 = double(k - 1) / samples;
    for (int it = 0; it < 60; ++it) {
      double tm = 0.5 * (t0 + t1);
      (inside(tm) ? t1 : t0) = tm;
    }
    return t1;
  }
  return -1;
}

// ---- plane ---------------------------------------------------------------------------------

TEST(SweepPlane, FractionIsClosedForm) {
  const double c = 2.0;
  CollisionWorld world(Quad_x(float(c), 5.f));
  EXPECT_EQ(world.num_triangles(), 2u);
  for (double r : {0.05, 0.2, 0.5}) {
    for (double x0 : {-1.0, 0.0, 0.7, 1.4}) {
      for (double x1 : {2.5, 3.0, 6.0}) {
        const Vector3d from(x0, 0.3, -0.2), to(x1, 0.3, -0.2);
        SweepHit h = world.Sweep(from, to, r);
        const double expected = (c - r - x0) / (x1 - x0);
        ASSERT_TRUE(h.hit) << r << " " << x0 << " " << x1;
        // Head-on against a plane, conservative advancement lands on contact in one step.
        EXPECT_NEAR(h.fraction, expected, kFloatTol_m / (x1 - x0)) << r << " " << x0 << " " << x1;
        EXPECT_NEAR(h.normal.x(), -1.0, 1e-6);
        EXPECT_NEAR(h.normal.norm(), 1.0, 1e-9);
        EXPECT_NEAR(h.point_m.x(), c, kFloatTol_m);
        EXPECT_NEAR(h.point_m.y(), 0.3, kFloatTol_m);
        EXPECT_NEAR(h.point_m.z(), -0.2, kFloatTol_m);
      }
    }
  }
}

TEST(SweepPlane, BothSidesAndReverseDirection) {
  CollisionWorld world(Quad_x(2.f, 5.f));
  SweepHit h = world.Sweep({4, 0, 0}, {0, 0, 0}, 0.25);  // from the back side, along −x
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.fraction, (4 - 2 - 0.25) / 4.0, 1e-5);
  EXPECT_NEAR(h.normal.x(), 1.0, 1e-6);  // away from the geometry, toward the sphere
}

TEST(SweepPlane, StopsShortOfPlaneIsNoHit) {
  CollisionWorld world(Quad_x(2.f, 5.f));
  SweepHit h = world.Sweep({0, 0, 0}, {1.79, 0, 0}, 0.2);  // ends 1 cm before contact
  EXPECT_FALSE(h.hit);
  EXPECT_EQ(h.fraction, 1.0);
  h = world.Sweep({0, 0, 0}, {1.81, 0, 0}, 0.2);  // ends 1 cm past contact
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.fraction, 1.8 / 1.81, 1e-5);
}

TEST(SweepPlane, PassingBesideTheQuadMisses) {
  CollisionWorld world(Quad_x(2.f, 1.f));
  // Line at y = 1.25: 5 cm clearance to the quad's edge y = 1 for r = 0.2.
  SweepHit h = world.Sweep({0, 1.25, 0}, {4, 1.25, 0}, 0.2);
  EXPECT_FALSE(h.hit);
  EXPECT_EQ(h.fraction, 1.0);
  EXPECT_EQ(h.normal, Vector3d::Zero());
  // At y = 1.15 the sphere catches the edge: first contact where (x − 2)² + 0.15² = 0.2².
  h = world.Sweep({0, 1.15, 0}, {4, 1.15, 0}, 0.2);
  ASSERT_TRUE(h.hit);
  const double t_exact = (2 - std::sqrt(0.04 - 0.0225)) / 4;
  EXPECT_LE(h.fraction, t_exact + 1e-6);
  EXPECT_GE(h.fraction, t_exact - kGapTol_m / (4 * std::sqrt(0.04 - 0.0225) / 0.2));
  EXPECT_NEAR(h.point_m.y(), 1.0, kFloatTol_m);  // on the edge
  EXPECT_NEAR(h.point_m.x(), 2.0, kFloatTol_m);
}

// ---- box -----------------------------------------------------------------------------------

class SweepBox : public ::testing::Test {
 protected:
  const Vector3d lo_{1, 1, 0}, hi_{2, 2.5, 3};
  CollisionWorld world_{Box(lo_.cast<float>(), hi_.cast<float>())};
  double Dist(const Vector3d& p) const { return BoxDistance(p, lo_, hi_); }
};

TEST_F(SweepBox, AxisAlignedFaces) {
  EXPECT_EQ(world_.num_triangles(), 12u);
  const double r = 0.2;
  struct Case {
    Vector3d from, to, normal;
    double expected;
  } cases[] = {
      {{0, 1.7, 1.5}, {3, 1.7, 1.5}, {-1, 0, 0}, (1 - r - 0) / 3},       // +x onto x = 1
      {{3.5, 1.2, 0.5}, {0, 1.2, 0.5}, {1, 0, 0}, (3.5 - 2 - r) / 3.5},  // −x onto x = 2
      {{1.5, 0, 2}, {1.5, 4, 2}, {0, -1, 0}, (1 - r - 0) / 4},           // +y onto y = 1
      {{1.5, 2, 4}, {1.5, 2, 0}, {0, 0, 1}, (4 - 3 - r) / 4},            // −z onto z = 3
  };
  for (const auto& c : cases) {
    SweepHit h = world_.Sweep(c.from, c.to, r);
    ASSERT_TRUE(h.hit);
    EXPECT_NEAR(h.fraction, c.expected, 1e-5);
    EXPECT_LT((h.normal - c.normal).norm(), 1e-5) << h.normal.transpose();
    EXPECT_NEAR(Dist(h.point_m), 0.0, kFloatTol_m);  // the point is on the box
  }
}

TEST_F(SweepBox, ObliqueSweepsMatchBisectionOracle) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  int hits = 0, misses = 0;
  double worst_gap = 0;
  for (int i = 0; i < 300; ++i) {
    const double r = 0.05 + 0.35 * u(rng);
    // Start on a sphere of radius 2.5 around the box centre, aim near the box.
    Vector3d dir(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
    dir.normalize();
    const Vector3d centre = 0.5 * (lo_ + hi_);
    const Vector3d from = centre + 2.6 * dir;
    const Vector3d aim = centre + Vector3d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5) * 2.4;
    const Vector3d to = from + 1.6 * (aim - from);
    if (Dist(from) < r + 0.01) continue;
    const double L = (to - from).norm();
    SweepHit h = world_.Sweep(from, to, r);
    const double t_ref = FirstContact(from, to, r, [&](const Vector3d& p) { return Dist(p); });
    // Minimum gap along the whole segment (dense sampling): decides whether a miss is ambiguous.
    double min_gap = 1e9;
    for (int k = 0; k <= 4000; ++k)
      min_gap = std::min(min_gap, Dist(Vector3d(from + (k / 4000.0) * (to - from))) - r);
    if (t_ref < 0) {
      if (min_gap > kGapTol_m + kFloatTol_m) {
        EXPECT_FALSE(h.hit) << i;
        ++misses;
      }
      continue;
    }
    if (min_gap > -kFloatTol_m) continue;  // grazing within float noise: either answer is fine
    ASSERT_TRUE(h.hit) << i << " min gap " << min_gap;
    ++hits;
    // Never late, and the sphere at Bullet's fraction is within 1 mm of the box.
    EXPECT_LE(h.fraction, t_ref + kFloatTol_m / L) << i;
    const Vector3d c = from + h.fraction * (to - from);
    const double gap = Dist(c) - r;
    EXPECT_GE(gap, -kFloatTol_m) << i;
    EXPECT_LE(gap, kGapTol_m + kFloatTol_m) << i;
    worst_gap = std::max(worst_gap, gap);
    // Convexity of the box distance along the line: (t_ref − t) · L · cosθ ≤ gap ≤ 1 mm.
    const Vector3d c_ref = from + t_ref * (to - from);
    const Vector3d n_ref = (c_ref - c_ref.cwiseMax(lo_).cwiseMin(hi_)).normalized();
    const double approach = -n_ref.dot((to - from) / L);
    EXPECT_LE((t_ref - h.fraction) * L * approach, kGapTol_m + kFloatTol_m) << i;
    // Point on the box; the normal points from it to the sphere centre.
    EXPECT_NEAR(Dist(h.point_m), 0.0, kFloatTol_m) << i;
    const Vector3d n_at = (c - h.point_m).normalized();
    EXPECT_GT(h.normal.dot(n_at), 1 - 1e-3)
        << i << " " << h.normal.transpose() << " vs " << n_at.transpose();
    // The point belongs to the first triangle that came within Bullet's tolerance, which near
    // an edge may be the neighbouring face's, so it is within r + 1 mm of the centre but not
    // always the box's closest point.
    EXPECT_GE((c - h.point_m).norm(), r - kFloatTol_m) << i;
    EXPECT_LE((c - h.point_m).norm(), r + kGapTol_m + kFloatTol_m) << i;
  }
  EXPECT_GT(hits, 100);
  EXPECT_GT(misses, 20);
  EXPECT_GT(worst_gap, 0);  // Bullet's tolerance is real: results are not exact
}

TEST_F(SweepBox, SweepAlongFaceWithClearanceMisses) {
  // Parallel to the face x = 1 at 5 mm clearance: no hit; at 5 mm overlap: hit at fraction 0.
  SweepHit h = world_.Sweep({1 - 0.205, 0, 1.5}, {1 - 0.205, 4, 1.5}, 0.2);
  EXPECT_FALSE(h.hit);
  h = world_.Sweep({1 - 0.195, 0, 1.5}, {1 - 0.195, 4, 1.5}, 0.2);
  ASSERT_TRUE(h.hit);  // the front edge x = 1, y = 1 is reached, not the face
  EXPECT_GT(h.fraction, 0.15);
  EXPECT_LT(h.fraction, 0.25);
}

// ---- doorway -------------------------------------------------------------------------------

// Two wall boxes at x ∈ [1, 1.5] leaving a gap |y| < w/2; the sweep runs along y = 0.
CollisionWorld Doorway(double w) {
  scene::TriangleSoup s;
  auto m = s.InternMaterial("wall");
  const float hw = static_cast<float>(w / 2);
  s.AddBox({1, -3, 0}, {1.5f, -hw, 3}, m);
  s.AddBox({1, hw, 0}, {1.5f, 3, 3}, m);
  return CollisionWorld(s);
}

TEST(SweepDoorway, BlockedIffNarrowerThanTheSphere) {
  const double r = 0.2;
  for (double w : {0.30, 0.36, 0.39, 0.395, 0.405, 0.41, 0.44, 0.6}) {
    CollisionWorld world = Doorway(w);
    SweepHit h = world.Sweep({0, 0, 1.5}, {2.5, 0, 1.5}, r);
    EXPECT_EQ(h.hit, w < 2 * r) << "w = " << w;
    if (w < 2 * r && h.hit) {
      // First contact on the vertical edges x = 1, y = ±w/2: (x − 1)² + (w/2)² = r².
      const double s = std::sqrt(r * r - w * w / 4);
      const double t_exact = (1 - s) / 2.5;
      const double approach = s / r;  // cos θ between the motion and the contact normal
      EXPECT_LE(h.fraction, t_exact + 1e-6) << w;
      EXPECT_GE(h.fraction, t_exact - (kGapTol_m + kFloatTol_m) / (2.5 * approach)) << w;
      EXPECT_NEAR(h.point_m.x(), 1.0, kFloatTol_m) << w;
      EXPECT_NEAR(std::abs(h.point_m.y()), w / 2, kFloatTol_m) << w;
      EXPECT_LT(h.normal.x(), 0) << w;
      EXPECT_NEAR(h.normal.z(), 0, 1e-4) << w;
    }
  }
}

// ---- start in contact, zero length, empty world --------------------------------------------

TEST(SweepStart, OverlapAtStartIsHitAtZeroWhateverTheDirection) {
  CollisionWorld world(Quad_x(2.f, 5.f));
  // Centre 0.1 m in front of the plane, r = 0.2: 0.1 m penetration.
  for (const Vector3d& to : {Vector3d(3, 0, 0), Vector3d(0, 0, 0), Vector3d(1.9, 2, 0)}) {
    SweepHit h = world.Sweep({1.9, 0, 0}, to, 0.2);
    ASSERT_TRUE(h.hit) << to.transpose();
    EXPECT_EQ(h.fraction, 0.0);
    EXPECT_NEAR((h.point_m - Vector3d(2, 0, 0)).norm(), 0, 1e-6);
    EXPECT_NEAR((h.normal - Vector3d(-1, 0, 0)).norm(), 0, 1e-9);
  }
}

TEST(SweepStart, TouchingAtStart) {
  CollisionWorld world(Quad_x(2.f, 5.f));
  // Exactly touching (gap 0): sliding along the wall and leaving it are free, pushing in is not.
  EXPECT_FALSE(world.Sweep({1.8, 0, 0}, {1.8, 3, 0}, 0.2).hit);
  EXPECT_FALSE(world.Sweep({1.8, 0, 0}, {0, 0, 0}, 0.2).hit);
  SweepHit h = world.Sweep({1.8, 0, 0}, {2.5, 0, 0}, 0.2);
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.fraction, 0.0, 1e-5);
}

TEST(SweepStart, ZeroLength) {
  CollisionWorld world(Quad_x(2.f, 5.f));
  SweepHit h = world.Sweep({1, 0, 0}, {1, 0, 0}, 0.2);
  EXPECT_FALSE(h.hit);
  EXPECT_EQ(h.fraction, 1.0);
  h = world.Sweep({1.95, 0, 0}, {1.95, 0, 0}, 0.2);
  ASSERT_TRUE(h.hit);
  EXPECT_EQ(h.fraction, 0.0);
  EXPECT_NEAR(h.normal.x(), -1, 1e-9);
  // Centre exactly on the triangle: the face normal, facing against the motion.
  h = world.Sweep({2, 0.1, 0.1}, {2.5, 0.1, 0.1}, 0.2);
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.normal.x(), -1, 1e-9);
}

TEST(SweepStart, EmptyWorldNeverHits) {
  scene::TriangleSoup empty;
  CollisionWorld world(empty);
  EXPECT_EQ(world.num_triangles(), 0u);
  EXPECT_FALSE(world.Sweep({0, 0, 0}, {1, 0, 0}, 0.2).hit);
  EXPECT_FALSE(world.Sweep({0, 0, 0}, {0, 0, 0}, 0.2).hit);
  EXPECT_TRUE(world.UavContacts().empty());
}

TEST(SweepStart, BadArgumentsAreInternalErrors) {
  CollisionWorld world(Quad_x(2.f, 5.f));
  EXPECT_THROW(world.Sweep({0, 0, 0}, {1, 0, 0}, 0.0), std::logic_error);
  EXPECT_THROW(world.Sweep({0, 0, 0}, {NAN, 0, 0}, 0.2), std::logic_error);
}

TEST(SweepStart, UavSpheresAreIgnored) {
  CollisionWorld world(Quad_x(2.f, 5.f));
  world.AddUav({1, 0, 0}, 0.3);  // right on the sweep's path
  SweepHit h = world.Sweep({0, 0, 0}, {3, 0, 0}, 0.2);
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.fraction, 1.8 / 3, 1e-5);  // the plane, not the UAV
}

// ---- several threads -----------------------------------------------------------------------

TEST(SweepThreads, ConcurrentSweepsMatchSequential) {
  // A small building so the BVH has depth: a grid of pillars.
  scene::TriangleSoup s;
  auto m = s.InternMaterial("pillar");
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j) s.AddBox({float(i), float(j), 0}, {i + 0.3f, j + 0.3f, 3}, m);
  CollisionWorld world(s);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 8);
  std::vector<std::pair<Vector3d, Vector3d>> segments;
  for (int k = 0; k < 2000; ++k)
    segments.push_back({Vector3d(u(rng), u(rng), 1.5), Vector3d(u(rng), u(rng), 1.5)});
  auto run = [&](size_t begin, size_t end, std::vector<SweepHit>& out) {
    for (size_t k = begin; k < end; ++k)
      out[k] = world.Sweep(segments[k].first, segments[k].second, 0.2);
  };
  std::vector<SweepHit> sequential(segments.size()), parallel(segments.size());
  run(0, segments.size(), sequential);
  const size_t half = segments.size() / 2;
  std::thread a(run, 0, half, std::ref(parallel)),
      b(run, half, segments.size(), std::ref(parallel));
  a.join();
  b.join();
  int hits = 0;
  for (size_t k = 0; k < segments.size(); ++k) {
    hits += sequential[k].hit;
    ASSERT_EQ(sequential[k].hit, parallel[k].hit) << k;
    ASSERT_EQ(sequential[k].fraction, parallel[k].fraction) << k;
    ASSERT_EQ(sequential[k].point_m, parallel[k].point_m) << k;
  }
  EXPECT_GT(hits, 600);
}

}  // namespace
}  // namespace drnsim::physics
