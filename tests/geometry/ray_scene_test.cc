// RayScene against independent oracles: closed-form ray–plane and ray–box (slab method)
// distances, face normals and materials known by construction, and the single-ray path as the
// reference for the packet path.
#include "drnsim/geometry/ray_scene.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "drnsim/core/error.h"
#include "test_support.h"

namespace drnsim::geometry {
namespace {

using Eigen::Vector3d;
using Eigen::Vector3f;

Vector3f RandomUnit(std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  for (;;) {
    Vector3d v(g(rng), g(rng), g(rng));
    if (v.norm() > 1e-3) return v.normalized().cast<float>();
  }
}

Vector3f RandomPoint(std::mt19937& rng, const Vector3d& lo, const Vector3d& hi) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  return Vector3d(lo.x() + u(rng) * (hi.x() - lo.x()), lo.y() + u(rng) * (hi.y() - lo.y()),
                  lo.z() + u(rng) * (hi.z() - lo.z()))
      .cast<float>();
}

// Normals must be unit and face the ray's origin (Hit::normal's contract).
void ExpectNormalFacesOrigin(const Hit& h, const Ray& r) {
  EXPECT_NEAR(h.normal.norm(), 1.0f, 1e-6f);
  EXPECT_LT(h.normal.dot(r.direction), 0.0f);
}

// ---- analytic plane ----------------------------------------------------------------------

// A 200 m × 200 m quad at z = c; rays from random origins in a 20 m box, random directions.
// Oracle: t = (c − o_z)/d_z if positive and the hit point lies on the quad, else a miss.
TEST(RaySceneTest, DistancesMatchAnalyticPlane) {
  const float c = 1.25f, half = 100.0f;
  scene::TriangleSoup soup;
  auto mat = soup.InternMaterial("plane");
  soup.AddQuad({-half, -half, c}, {half, -half, c}, {half, half, c}, {-half, half, c}, mat);
  RayScene rs(soup);
  EXPECT_EQ(rs.num_triangles(), 2u);

  std::mt19937 rng(7);
  int hits = 0, misses = 0, skipped = 0;
  for (int k = 0; k < 20000; ++k) {
    Ray r{RandomPoint(rng, {-10, -10, -5}, {10, 10, 5}), RandomUnit(rng)};
    const Vector3d o = r.origin.cast<double>(), d = r.direction.cast<double>();
    const double t = (c - o.z()) / d.z();
    const Vector3d p = o + t * d;
    const double edge = std::max(std::abs(p.x()), std::abs(p.y()));
    if (t > 0 && std::abs(edge - half) < 1.0) {  // lands on the quad's border: ambiguous
      ++skipped;
      continue;
    }
    const bool expect_hit = t > 0 && edge < half;
    Hit h = rs.ClosestHit(r);
    ASSERT_EQ(h.hit(), expect_hit) << "ray " << k << " t " << t;
    if (!expect_hit) {
      ++misses;
      EXPECT_TRUE(std::isinf(h.distance_m));
      EXPECT_EQ(h.triangle, kNoHit);
      continue;
    }
    ++hits;
    // Float rounding in Embree's triangle test grows as 1/|cos θ| at grazing incidence.
    EXPECT_TRUE(test::NearRel(h.distance_m, t, 2e-6 / std::abs(d.z()), 1e-6)) << "ray " << k;
    ExpectNormalFacesOrigin(h, r);
    EXPECT_FLOAT_EQ(h.normal.z(), d.z() > 0 ? -1.0f : 1.0f);
    EXPECT_EQ(h.material, mat);
    EXPECT_LT(h.triangle, 2u);
  }
  // Both branches of the oracle were exercised.
  EXPECT_GT(hits, 5000);
  EXPECT_GT(misses, 5000);
  EXPECT_LT(skipped, 200);
}

// ---- axis-aligned box (slab method) --------------------------------------------------------

struct Slab {
  double t_enter, t_exit;  // t_enter > t_exit: the line misses the box
  int enter_axis, exit_axis;
  double enter_margin, exit_margin;  // gap to the runner-up axis (small = near an edge)
};

// The closed-form ray–box intersection, in double (Kay–Kajiya slabs).
Slab SlabIntersect(const Vector3d& o, const Vector3d& d, const Vector3d& lo, const Vector3d& hi) {
  std::array<double, 3> t0{}, t1{};
  for (int a = 0; a < 3; ++a) {
    double ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
    t0[a] = std::min(ta, tb);
    t1[a] = std::max(ta, tb);
  }
  Slab s{};
  s.enter_axis = static_cast<int>(std::max_element(t0.begin(), t0.end()) - t0.begin());
  s.exit_axis = static_cast<int>(std::min_element(t1.begin(), t1.end()) - t1.begin());
  s.t_enter = t0[s.enter_axis];
  s.t_exit = t1[s.exit_axis];
  s.enter_margin = s.exit_margin = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (a != s.enter_axis) s.enter_margin = std::min(s.enter_margin, s.t_enter - t0[a]);
    if (a != s.exit_axis) s.exit_margin = std::min(s.exit_margin, t1[a] - s.t_exit);
  }
  return s;
}

std::string QualityName(const ::testing::TestParamInfo<BuildQuality>& param_info) {
  switch (param_info.param) {
    case BuildQuality::kLow:
      return "Low";
    case BuildQuality::kMedium:
      return "Medium";
    case BuildQuality::kHigh:
      return "High";
  }
  return "Unknown";
}

class RaySceneBoxTest : public ::testing::TestWithParam<BuildQuality> {
 protected:
  const Vector3f lo_{-1.5f, 0.5f, 0.0f}, hi_{2.0f, 3.0f, 2.5f};
};

TEST_P(RaySceneBoxTest, RaysFromOutsideMatchSlabs) {
  scene::TriangleSoup soup;
  soup.AddBox(lo_, hi_, soup.InternMaterial("box"));
  RayScene rs(soup, GetParam());
  const Vector3d lo = lo_.cast<double>(), hi = hi_.cast<double>();
  std::mt19937 rng(11);
  int hits = 0, misses = 0;
  for (int k = 0; k < 20000; ++k) {
    Ray r{RandomPoint(rng, lo - Vector3d(2, 2, 2), hi + Vector3d(2, 2, 2)), RandomUnit(rng)};
    const Vector3d o = r.origin.cast<double>(), d = r.direction.cast<double>();
    if (((o.array() >= lo.array()) && (o.array() <= hi.array())).all()) continue;  // inside
    Slab s = SlabIntersect(o, d, lo, hi);
    const bool expect_hit = s.t_enter <= s.t_exit && s.t_enter > 0;
    if (std::abs(s.t_exit - s.t_enter) < 1e-4) continue;  // grazes an edge or corner
    Hit h = rs.ClosestHit(r);
    ASSERT_EQ(h.hit(), expect_hit) << "ray " << k;
    if (!expect_hit) {
      ++misses;
      continue;
    }
    ++hits;
    EXPECT_TRUE(test::NearRel(h.distance_m, s.t_enter, 1e-5, 1e-5)) << "ray " << k;
    ExpectNormalFacesOrigin(h, r);
    if (s.enter_margin > 1e-4) {
      Vector3f expected = Vector3f::Zero();
      expected[s.enter_axis] = d[s.enter_axis] > 0 ? -1.0f : 1.0f;
      EXPECT_TRUE(h.normal.isApprox(expected, 1e-6f)) << h.normal.transpose();
    }
  }
  EXPECT_GT(hits, 2000);
  EXPECT_GT(misses, 2000);
}

TEST_P(RaySceneBoxTest, RaysFromInsideHitTheExitFace) {
  scene::TriangleSoup soup;
  soup.AddBox(lo_, hi_, soup.InternMaterial("box"));
  RayScene rs(soup, GetParam());
  const Vector3d lo = lo_.cast<double>(), hi = hi_.cast<double>();
  std::mt19937 rng(13);
  for (int k = 0; k < 20000; ++k) {
    Ray r{RandomPoint(rng, lo + Vector3d(0.01, 0.01, 0.01), hi - Vector3d(0.01, 0.01, 0.01)),
          RandomUnit(rng)};
    const Vector3d o = r.origin.cast<double>(), d = r.direction.cast<double>();
    Slab s = SlabIntersect(o, d, lo, hi);
    Hit h = rs.ClosestHit(r);
    // A closed box leaks no ray, edges and the quads' diagonals included.
    ASSERT_TRUE(h.hit()) << "ray " << k << " leaked through the box";
    EXPECT_TRUE(test::NearRel(h.distance_m, s.t_exit, 1e-5, 1e-5)) << "ray " << k;
    ExpectNormalFacesOrigin(h, r);
    if (s.exit_margin > 1e-4) {
      Vector3f expected = Vector3f::Zero();
      expected[s.exit_axis] = d[s.exit_axis] > 0 ? -1.0f : 1.0f;  // facing back inside
      EXPECT_TRUE(h.normal.isApprox(expected, 1e-6f)) << h.normal.transpose();
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Qualities, RaySceneBoxTest,
                         ::testing::Values(BuildQuality::kLow, BuildQuality::kMedium,
                                           BuildQuality::kHigh),
                         QualityName);

// ---- materials -----------------------------------------------------------------------------

// A box whose z faces are "slab" and whose side faces are "wall": the material of the hit
// must follow the face the slab method says was hit.
TEST(RaySceneTest, MaterialIdPerFace) {
  const Vector3f lo(0, 0, 0), hi(4, 3, 2.5f);
  scene::TriangleSoup soup;
  auto wall = soup.InternMaterial("wall");
  auto slab = soup.InternMaterial("slab");
  ASSERT_NE(wall, slab);
  auto P = [&](int i) {
    return Vector3f(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  };
  soup.AddQuad(P(0), P(2), P(3), P(1), slab);  // z-
  soup.AddQuad(P(4), P(5), P(7), P(6), slab);  // z+
  soup.AddQuad(P(0), P(1), P(5), P(4), wall);  // y-
  soup.AddQuad(P(2), P(6), P(7), P(3), wall);  // y+
  soup.AddQuad(P(0), P(4), P(6), P(2), wall);  // x-
  soup.AddQuad(P(1), P(3), P(7), P(5), wall);  // x+
  RayScene rs(soup);
  std::mt19937 rng(17);
  int slabs = 0, walls = 0;
  for (int k = 0; k < 5000; ++k) {
    Ray r{RandomPoint(rng, {0.1, 0.1, 0.1}, {3.9, 2.9, 2.4}), RandomUnit(rng)};
    Slab s = SlabIntersect(r.origin.cast<double>(), r.direction.cast<double>(), lo.cast<double>(),
                           hi.cast<double>());
    if (s.exit_margin < 1e-4) continue;
    Hit h = rs.ClosestHit(r);
    ASSERT_TRUE(h.hit());
    EXPECT_EQ(h.material, soup.triangle_material[h.triangle]);
    EXPECT_EQ(h.material, s.exit_axis == 2 ? slab : wall) << "ray " << k;
    (h.material == slab ? slabs : walls)++;
  }
  EXPECT_GT(slabs, 500);
  EXPECT_GT(walls, 500);
}

// ---- occlusion -----------------------------------------------------------------------------

TEST(RaySceneTest, OcclusionRespectsSegmentEnds) {
  const Vector3f lo(-1, -1, -1), hi(1, 1, 1);
  scene::TriangleSoup soup;
  soup.AddBox(lo, hi, soup.InternMaterial("box"));
  RayScene rs(soup);
  std::mt19937 rng(19);
  int occluded = 0, clear = 0;
  for (int k = 0; k < 5000; ++k) {
    // From a sphere of radius 5 towards a random point of the box's middle: enters the box.
    Vector3f origin = 5.0f * RandomUnit(rng);
    Vector3f aim = RandomPoint(rng, {-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5});
    Ray r{origin, (aim - origin).normalized()};
    Slab s = SlabIntersect(r.origin.cast<double>(), r.direction.cast<double>(), lo.cast<double>(),
                           hi.cast<double>());
    ASSERT_LT(s.t_enter, s.t_exit);
    // Segment ending 1 % short of the face: clear; 1 % past it: blocked.
    r.t_far_m = static_cast<float>(0.99 * s.t_enter);
    EXPECT_FALSE(rs.Occluded(r)) << "ray " << k;
    EXPECT_FALSE(rs.ClosestHit(r).hit());
    ++clear;
    r.t_far_m = static_cast<float>(1.01 * s.t_enter);
    EXPECT_TRUE(rs.Occluded(r)) << "ray " << k;
    ++occluded;
    // t_near past the entry face: the far face is the first hit, and still occludes.
    r.t_far_m = std::numeric_limits<float>::infinity();
    r.t_near_m = static_cast<float>(0.5 * (s.t_enter + s.t_exit));
    Hit h = rs.ClosestHit(r);
    ASSERT_TRUE(h.hit());
    EXPECT_TRUE(test::NearRel(h.distance_m, s.t_exit, 1e-5, 1e-5));
    EXPECT_TRUE(rs.Occluded(r));
    // t_near past both faces: nothing left to hit.
    r.t_near_m = static_cast<float>(1.01 * s.t_exit);
    EXPECT_FALSE(rs.Occluded(r));
    EXPECT_FALSE(rs.ClosestHit(r).hit());
  }
  EXPECT_EQ(occluded, 5000);
  EXPECT_EQ(clear, 5000);
}

// ---- batched == single -------------------------------------------------------------------

// A cluttered soup: a room, boxes inside it and random triangles, two materials.
scene::TriangleSoup ClutteredSoup() {
  scene::TriangleSoup soup;
  auto wall = soup.InternMaterial("wall");
  auto clutter = soup.InternMaterial("clutter");
  soup.AddBox({0, 0, 0}, {12, 9, 3}, wall);
  std::mt19937 rng(23);
  for (int i = 0; i < 40; ++i) {
    Vector3f a = RandomPoint(rng, {0.5, 0.5, 0}, {11, 8, 2.5});
    soup.AddBox(a, a + RandomPoint(rng, {0.1, 0.1, 0.1}, {1, 1, 0.5}), clutter);
  }
  for (int i = 0; i < 200; ++i) {
    Vector3f a = RandomPoint(rng, {0, 0, 0}, {12, 9, 3});
    soup.AddTriangle(a, a + 0.3f * RandomUnit(rng), a + 0.3f * RandomUnit(rng),
                     i % 2 ? wall : clutter);
  }
  return soup;
}

// Rays from inside and outside the room, some with short segments so that occlusion and misses
// both occur.
std::vector<Ray> MixedRays(size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<Ray> rays(n);
  for (auto& r : rays) {
    r.origin = RandomPoint(rng, {-2, -2, -1}, {14, 11, 4});
    r.direction = RandomUnit(rng);
    r.t_near_m = u(rng) < 0.2f ? u(rng) : 0.0f;
    r.t_far_m = u(rng) < 0.5f ? 0.5f + 5.0f * u(rng) : std::numeric_limits<float>::infinity();
  }
  return rays;
}

void ExpectSameHit(const Hit& a, const Hit& b, size_t i) {
  // Exact: the packet path must not change a single bit of what the single-ray path reports.
  EXPECT_EQ(a.triangle, b.triangle) << "ray " << i;
  EXPECT_EQ(a.material, b.material) << "ray " << i;
  EXPECT_EQ(a.distance_m, b.distance_m) << "ray " << i;
  EXPECT_EQ(a.normal, b.normal) << "ray " << i;
}

class RaySceneBatchTest : public ::testing::TestWithParam<size_t> {};

TEST_P(RaySceneBatchTest, BatchedEqualsSingle) {
  const size_t n = GetParam();
  auto soup = ClutteredSoup();
  RayScene rs(soup);
  auto rays = MixedRays(n, 29 + static_cast<uint32_t>(n));
  std::vector<Hit> hits(n);
  std::vector<uint8_t> occluded(n, 7);
  rs.ClosestHits(rays, hits);
  rs.Occlusions(rays, occluded);
  // The coherence hint changes Embree's traversal, never the answer.
  std::vector<Hit> coherent_hits(n);
  rs.ClosestHits(rays, coherent_hits, RayScene::Coherence::kCoherent);
  for (size_t i = 0; i < n; ++i) ExpectSameHit(coherent_hits[i], hits[i], i);
  size_t num_hit = 0, num_occluded = 0;
  for (size_t i = 0; i < n; ++i) {
    ExpectSameHit(hits[i], rs.ClosestHit(rays[i]), i);
    EXPECT_EQ(occluded[i], rs.Occluded(rays[i]) ? 1 : 0) << "ray " << i;
    // Occlusion and closest hit agree on whether the segment hits anything.
    EXPECT_EQ(occluded[i], hits[i].hit() ? 1 : 0) << "ray " << i;
    num_hit += hits[i].hit();
    num_occluded += occluded[i];
  }
  if (n >= 1000) {  // both outcomes occur, so a constant answer cannot pass
    EXPECT_GT(num_hit, n / 5);
    EXPECT_LT(num_hit, n - n / 5);
  }
}

INSTANTIATE_TEST_SUITE_P(Sizes, RaySceneBatchTest,
                         ::testing::Values(size_t{0}, size_t{1}, size_t{15}, size_t{16}, size_t{17},
                                           size_t{33}, size_t{1000}));

// A RayPacket16 filled lane by lane (some lanes masked, the packet reused so that stale outputs
// of the previous trace are there) reports for each active lane exactly the single-ray Hit, and
// a miss for each masked lane.
TEST(RaySceneTest, PacketInPlaceEqualsSingle) {
  auto soup = ClutteredSoup();
  const RayScene rs(soup);
  const auto rays = MixedRays(16 * 40, 41);
  alignas(64) RayPacket16 p;
  p.SetActiveCount(16);
  std::mt19937 rng(5);
  int num_hit = 0;
  for (size_t base = 0; base < rays.size(); base += 16) {
    const uint32_t active = base == 0 ? 0xFFFFu : static_cast<uint32_t>(rng()) & 0xFFFFu;
    for (int i = 0; i < 16; ++i) {
      const Ray& r = rays[base + i];
      const bool on = (active >> i) & 1;
      p.org_x[i] = r.origin.x();
      p.org_y[i] = r.origin.y();
      p.org_z[i] = r.origin.z();
      p.t_near[i] = r.t_near_m;
      p.dir_x[i] = on ? r.direction.x() : 1.0f;
      p.dir_y[i] = on ? r.direction.y() : 0.0f;
      p.dir_z[i] = on ? r.direction.z() : 0.0f;
      p.t_far[i] = r.t_far_m;
      p.active[i] = on ? -1 : 0;
    }
    rs.ClosestHits(
        p, base % 32 == 0 ? RayScene::Coherence::kCoherent : RayScene::Coherence::kIncoherent);
    for (int i = 0; i < 16; ++i) {
      const size_t k = base + i;
      Hit h;
      h.distance_m = p.distance_m[i];
      h.normal = Vector3f(p.normal_x[i], p.normal_y[i], p.normal_z[i]);
      h.triangle = p.triangle[i];
      h.material = p.material[i];
      if ((active >> i) & 1) {
        ExpectSameHit(h, rs.ClosestHit(rays[k]), k);
        num_hit += h.hit();
      } else {
        EXPECT_FALSE(h.hit()) << "masked lane " << i << " of packet " << base / 16;
      }
    }
  }
  EXPECT_GT(num_hit, 50);
}

TEST(RaySceneTest, BatchedCallsFromTwoThreadsAgree) {
  auto soup = ClutteredSoup();
  const RayScene rs(soup);
  auto rays = MixedRays(5003, 31);
  std::vector<Hit> reference(rays.size());
  for (size_t i = 0; i < rays.size(); ++i) reference[i] = rs.ClosestHit(rays[i]);

  std::array<std::vector<Hit>, 2> hits;
  std::array<std::vector<uint8_t>, 2> occluded;
  std::array<std::thread, 2> threads;
  for (int t = 0; t < 2; ++t) {
    hits[t].resize(rays.size());
    occluded[t].resize(rays.size());
    threads[t] = std::thread([&, t] {
      for (int repeat = 0; repeat < 20; ++repeat) {
        rs.ClosestHits(rays, hits[t]);
        rs.Occlusions(rays, occluded[t]);
      }
    });
  }
  for (auto& th : threads) th.join();
  for (int t = 0; t < 2; ++t)
    for (size_t i = 0; i < rays.size(); ++i) {
      ExpectSameHit(hits[t][i], reference[i], i);
      EXPECT_EQ(occluded[t][i], reference[i].hit() ? 1 : 0) << "ray " << i;
    }
}

// ---- construction --------------------------------------------------------------------------

TEST(RaySceneTest, EmptySoupThrows) {
  scene::TriangleSoup soup;
  soup.InternMaterial("default");
  EXPECT_THAT([&] { RayScene rs(soup); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("geometry is empty")));
}

TEST(RaySceneTest, NonFiniteVertexThrows) {
  scene::TriangleSoup soup;
  soup.AddBox({0, 0, 0}, {1, 1, 1}, soup.InternMaterial("default"));
  soup.vertices[5].y() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THAT([&] { RayScene rs(soup); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("vertex 5")));
}

TEST(RaySceneTest, BoundsCountAndMove) {
  scene::TriangleSoup soup;
  soup.AddBox({-1, 2, 0}, {3, 4, 2.5f}, soup.InternMaterial("default"));
  RayScene a(soup);
  EXPECT_EQ(a.num_triangles(), 12u);
  EXPECT_EQ(a.bounds().min, Vector3d(-1, 2, 0));
  EXPECT_EQ(a.bounds().max, Vector3d(3, 4, 2.5));
  RayScene b(std::move(a));
  Ray r{{1, 3, 1}, {0, 0, 1}};
  Hit h = b.ClosestHit(r);
  ASSERT_TRUE(h.hit());
  EXPECT_FLOAT_EQ(h.distance_m, 1.5f);
  EXPECT_EQ(h.normal, Vector3f(0, 0, -1));
  // The soup can go: the scene owns copies of its buffers.
  soup = scene::TriangleSoup();
  EXPECT_FLOAT_EQ(b.ClosestHit(r).distance_m, 1.5f);
}

}  // namespace
}  // namespace drnsim::geometry
