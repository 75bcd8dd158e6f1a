// Bullet's sphere sweep against an Embree-free, Bullet-free reference on random triangles: the
// exact sphere–triangle distance (closest point on the triangle by projection onto its plane,
// else onto its three edges — a different construction from the Voronoi-region walk the
// production code uses for its start-overlap test), sampled densely along the segment and
// refined by bisection.
//
// Stated tolerance: Bullet reports contact no later than the reference (up to float noise) and
// with the sphere at most 1 mm from the geometry (CollisionWorld::kContactTolerance_m), hence
// (t_ref − t) · L · cos θ ≤ 1 mm; a miss is only accepted when the segment's closest approach
// leaves more than 1 mm of clearance.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "drnsim/physics/collision_world.h"

namespace drnsim::physics {
namespace {

using Eigen::Vector3d;

constexpr double kGapTol_m = CollisionWorld::kContactTolerance_m;
constexpr double kFloatTol_m = 2e-5;

Vector3d ClosestOnSegment(const Vector3d& p, const Vector3d& a, const Vector3d& b) {
  const Vector3d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return a + t * ab;
}

// Closest point on triangle abc: the plane projection if it falls inside (all three edge tests
// agree with the normal), otherwise the nearest of the three edge projections.
Vector3d ClosestOnTriangle(const Vector3d& p, const std::array<Vector3d, 3>& v) {
  const Vector3d n = (v[1] - v[0]).cross(v[2] - v[0]).normalized();
  const Vector3d q = p - n.dot(p - v[0]) * n;
  bool inside = true;
  for (int i = 0; i < 3; ++i)
    inside = inside && (v[(i + 1) % 3] - v[i]).cross(q - v[i]).dot(n) >= 0;
  if (inside) return q;
  Vector3d best = ClosestOnSegment(p, v[0], v[1]);
  for (int i = 1; i < 3; ++i) {
    Vector3d c = ClosestOnSegment(p, v[i], v[(i + 1) % 3]);
    if ((p - c).squaredNorm() < (p - best).squaredNorm()) best = c;
  }
  return best;
}

struct Reference {
  std::vector<std::array<Vector3d, 3>> triangles;
  std::vector<Vector3d> centres;  // bounding spheres, only to skip far triangles quickly
  std::vector<double> radii;
  void Add(const std::array<Vector3d, 3>& t) {
    triangles.push_back(t);
    const Vector3d c = (t[0] + t[1] + t[2]) / 3;
    centres.push_back(c);
    radii.push_back(std::max({(t[0] - c).norm(), (t[1] - c).norm(), (t[2] - c).norm()}));
  }
  double Distance(const Vector3d& p) const {
    double d = 1e300;
    for (size_t i = 0; i < triangles.size(); ++i) {
      if ((p - centres[i]).norm() - radii[i] >= d) continue;  // cannot be closer
      d = std::min(d, (p - ClosestOnTriangle(p, triangles[i])).norm());
    }
    return d;
  }
};

TEST(SweepReference, RandomTrianglesAgreeWithExactDistance) {
  std::mt19937 rng(20240611);
  std::uniform_real_distribution<double> u(-1, 1);
  int hits = 0, misses = 0, compared = 0, near_passes = 0;
  double worst_gap = 0, sum_abs_dt = 0;
  for (int world_index = 0; world_index < 12; ++world_index) {
    scene::TriangleSoup soup;
    auto m = soup.InternMaterial("random");
    Reference ref;
    for (int k = 0; k < 6; ++k) {
      const Vector3d centre(1.5 * u(rng), 1.5 * u(rng), 1.5 * u(rng));
      const double size = 0.3 + 0.7 * (u(rng) + 1);
      std::array<Vector3d, 3> t;
      for (auto& v : t) v = centre + size * Vector3d(u(rng), u(rng), u(rng));
      // Float vertices are what Bullet sees: the reference uses exactly the same numbers.
      for (auto& v : t) v = v.cast<float>().cast<double>();
      if ((t[1] - t[0]).cross(t[2] - t[0]).norm() < 0.05) continue;  // skip slivers
      soup.AddTriangle(t[0].cast<float>(), t[1].cast<float>(), t[2].cast<float>(), m);
      ref.Add(t);
    }
    CollisionWorld world(soup);
    for (int s = 0; s < 40; ++s) {
      const double r = 0.05 + 0.3 * (u(rng) + 1) / 2;
      Vector3d dir(u(rng), u(rng), u(rng));
      dir.normalize();
      const Vector3d from = 4.0 * dir;
      const Vector3d aim(1.5 * u(rng), 1.5 * u(rng), 1.5 * u(rng));
      const Vector3d to = from + (0.6 + 0.8 * (u(rng) + 1) / 2) * (aim - from);
      if (ref.Distance(from) < r + 0.01) continue;
      const double L = (to - from).norm();
      const int samples = 4000;  // spacing ≤ 2 mm: a dip missed between samples is < 1e-5 m deep
      auto point = [&](double t) { return Vector3d(from + t * (to - from)); };
      double t_ref = -1, min_gap = 1e300;
      for (int k = 0; k <= samples; ++k) {
        const double gap = ref.Distance(point(double(k) / samples)) - r;
        min_gap = std::min(min_gap, gap);
        if (gap < 0 && t_ref < 0) {
          double t0 = double(k - 1) / samples, t1 = double(k) / samples;
          for (int it = 0; it < 60; ++it) {
            const double tm = 0.5 * (t0 + t1);
            (ref.Distance(point(tm)) < r ? t1 : t0) = tm;
          }
          t_ref = t1;
          break;
        }
      }
      const SweepHit h = world.Sweep(from, to, r);
      if (t_ref < 0) {
        if (min_gap > kGapTol_m + kFloatTol_m) {
          EXPECT_FALSE(h.hit) << world_index << "/" << s;
          ++misses;
        }
        continue;
      }
      // A contact so shallow that float noise decides it is left out: find the deepest dip.
      double deepest = 0;
      for (int k = 0; k <= 400; ++k)
        deepest = std::min(deepest, ref.Distance(point(t_ref + (1 - t_ref) * k / 400.0)) - r);
      if (deepest > -kFloatTol_m) continue;
      ASSERT_TRUE(h.hit) << world_index << "/" << s << " penetration " << -deepest;
      ++hits;
      EXPECT_LE(h.fraction, t_ref + kFloatTol_m / L) << world_index << "/" << s;
      const double gap = ref.Distance(point(h.fraction)) - r;
      EXPECT_GE(gap, -kFloatTol_m) << world_index << "/" << s;
      EXPECT_LE(gap, kGapTol_m + kFloatTol_m) << world_index << "/" << s;
      worst_gap = std::max(worst_gap, gap);
      // The reference contact normal at t_ref bounds the fraction error through the convexity
      // of each triangle's distance along the line: (t_ref − t) · L · cos θ ≤ gap. The one
      // exception is a near pass: the sphere came within 1 mm of another triangle earlier
      // (allowed by the tolerance, and checked by the gap above); those are counted.
      const Vector3d c_ref = point(t_ref);
      Vector3d q_best = Vector3d::Zero();
      double d_best = 1e300;
      for (const auto& t : ref.triangles) {
        Vector3d q = ClosestOnTriangle(c_ref, t);
        if ((c_ref - q).norm() < d_best) d_best = (c_ref - q).norm(), q_best = q;
      }
      const double approach = -(c_ref - q_best).normalized().dot((to - from) / L);
      if ((t_ref - h.fraction) * L * approach > kGapTol_m + kFloatTol_m) {
        ++near_passes;
      } else {
        sum_abs_dt += std::abs(h.fraction - t_ref);
        ++compared;
      }
      // Hit point on the geometry; normal from it toward the sphere centre.
      EXPECT_LT(ref.Distance(h.point_m), kFloatTol_m) << world_index << "/" << s;
      const Vector3d c = point(h.fraction);
      EXPECT_GT(h.normal.dot((c - h.point_m).normalized()), 1 - 1e-3) << world_index << "/" << s;
    }
  }
  EXPECT_GT(hits, 150);
  EXPECT_GT(misses, 40);
  EXPECT_GT(worst_gap, 0);
  EXPECT_LE(near_passes, hits / 50);
  // On average Bullet is far better than its worst case.
  EXPECT_LT(sum_abs_dt / compared, 2e-4);
  std::printf(
      "[ stats    ] %d hits (%d near passes), %d misses; worst gap %.2e m, mean |dt| %.2e\n", hits,
      near_passes, misses, worst_gap, sum_abs_dt / compared);
}

}  // namespace
}  // namespace drnsim::physics
