// BoxTriangleOverlap against an independent oracle (Sutherland–Hodgman clipping) on random
// cases, against constructions whose answer is known exactly (touching from outside, a vertex
// strictly inside), and on hand cases.
#include "drnsim/grid/box_triangle.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace drnsim::grid {
namespace {

using Eigen::Vector3d;
using Poly = std::vector<Vector3d>;

// ---- oracle ------------------------------------------------------------------------------

/// Keeps the part of the (possibly degenerate) polygon with sign · (p_k − bound) ≥ 0.
Poly ClipHalfSpace(const Poly& poly, int k, double bound, double sign) {
  Poly out;
  for (size_t i = 0; i < poly.size(); ++i) {
    const Vector3d& p = poly[i];
    const Vector3d& q = poly[(i + 1) % poly.size()];
    const double dp = sign * (p[k] - bound), dq = sign * (q[k] - bound);
    if (dp >= 0) out.push_back(p);
    if ((dp >= 0) != (dq >= 0)) {
      Vector3d x = p + (dp / (dp - dq)) * (q - p);
      x[k] = bound;
      out.push_back(x);
    }
  }
  return out;
}

/// Whether the closed triangle meets the CLOSED box [lo, hi]: Sutherland–Hodgman clipping of
/// the triangle against the box's six half-spaces leaves something. Works unchanged for
/// degenerate triangles (a segment or a point is clipped the same way).
bool MeetsClosedBox(const Vector3d& lo, const Vector3d& hi, const Vector3d& a, const Vector3d& b,
                    const Vector3d& c) {
  Poly poly{a, b, c};
  for (int k = 0; k < 3 && !poly.empty(); ++k) {
    poly = ClipHalfSpace(poly, k, lo[k], +1.0);
    if (!poly.empty()) poly = ClipHalfSpace(poly, k, hi[k], -1.0);
  }
  return !poly.empty();
}

enum class Truth { kOverlap, kSeparate, kAmbiguous };

/// The triangle meets the open box iff it meets every closed box shrunk by some ε > 0. With
/// δ ≫ the tolerance of BoxTriangleOverlap: meeting the box shrunk by δ ⇒ overlap; missing the
/// box grown by δ ⇒ no overlap (a gap ≥ δ); otherwise the case is within δ of touching and is
/// not judged (random cases land there with probability ≈ δ / scale).
Truth Oracle(const Vector3d& lo, const Vector3d& hi, const Vector3d& a, const Vector3d& b,
             const Vector3d& c) {
  constexpr double kDelta = 1e-7;
  const Vector3d d = Vector3d::Constant(kDelta);
  if (MeetsClosedBox(lo + d, hi - d, a, b, c)) return Truth::kOverlap;
  if (!MeetsClosedBox(lo - d, hi + d, a, b, c)) return Truth::kSeparate;
  return Truth::kAmbiguous;
}

// ---- random cases --------------------------------------------------------------------------

struct Case {
  Vector3d lo, hi, a, b, c;
};

class Generator {
 public:
  explicit Generator(uint64_t seed) : rng_(seed) {}
  double U(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  int I(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng_); }
  Vector3d InBox(const Vector3d& lo, const Vector3d& hi) {
    return {U(lo.x(), hi.x()), U(lo.y(), hi.y()), U(lo.z(), hi.z())};
  }
  Vector3d Ball(double r) { return {U(-r, r), U(-r, r), U(-r, r)}; }
  Vector3d UnitDirection() {
    Vector3d v;
    do v = Ball(1.0);
    while (v.norm() < 0.1 || v.norm() > 1.0);
    return v.normalized();
  }

  /// A random box and a random triangle of category `kind` (see kNumKinds).
  Case Random(int kind) {
    Case k;
    k.lo = Ball(1.0);
    k.hi = k.lo + Vector3d(U(0.05, 2), U(0.05, 2), U(0.05, 2));
    const Vector3d pad = Vector3d::Constant(0.7);
    const Vector3d size = k.hi - k.lo;
    switch (kind) {
      case 0:  // anywhere around the box
        k.a = InBox(k.lo - pad, k.hi + pad);
        k.b = InBox(k.lo - pad, k.hi + pad);
        k.c = InBox(k.lo - pad, k.hi + pad);
        break;
      case 1: {  // small, near the box surface
        Vector3d p = InBox(k.lo, k.hi);
        const int axis = I(3);
        p[axis] = I(2) ? k.hi[axis] : k.lo[axis];
        const double s = U(0.01, 0.3);
        p += Ball(0.2);
        k.a = p + Ball(s);
        k.b = p + Ball(s);
        k.c = p + Ball(s);
        break;
      }
      case 2: {  // large (tens of metres), centroid near the box
        const Vector3d q = InBox(k.lo - pad, k.hi + pad);
        k.a = Ball(20);
        k.b = Ball(20);
        k.c = 3.0 * q - k.a - k.b;
        break;
      }
      case 3: {  // sliver: nearly collinear, width 1e-12 … 1e-4
        k.a = InBox(k.lo - pad, k.hi + pad);
        k.b = InBox(k.lo - pad, k.hi + pad);
        k.c = k.a + U(-0.5, 1.5) * (k.b - k.a) + std::pow(10.0, U(-12, -4)) * UnitDirection();
        break;
      }
      case 4: {  // exact segment: two vertices coincide
        k.a = InBox(k.lo - pad, k.hi + pad);
        k.b = InBox(k.lo - pad, k.hi + pad);
        k.c = I(2) ? k.a : k.b;
        break;
      }
      case 5:  // exact point
        k.a = k.b = k.c = InBox(k.lo - Vector3d::Constant(0.3), k.hi + Vector3d::Constant(0.3));
        break;
      case 6: {  // axis-parallel edges: vertices share coordinates
        k.a = InBox(k.lo - pad, k.hi + pad);
        k.b = InBox(k.lo - pad, k.hi + pad);
        k.c = InBox(k.lo - pad, k.hi + pad);
        const int i = I(3), j = (i + 1 + I(2)) % 3;
        k.b[i] = k.a[i];
        k.c[j] = k.a[j];
        break;
      }
      default: {  // in an axis plane (floors, ceilings, walls), at a random offset
        const int axis = I(3);
        const double plane = U(k.lo[axis] - 0.2 * size[axis], k.hi[axis] + 0.2 * size[axis]);
        k.a = InBox(k.lo - pad, k.hi + pad);
        k.b = InBox(k.lo - pad, k.hi + pad);
        k.c = InBox(k.lo - pad, k.hi + pad);
        k.a[axis] = k.b[axis] = k.c[axis] = plane;
        break;
      }
    }
    // Random vertex order, so no axis or edge is favoured.
    std::array<Vector3d, 3> v{k.a, k.b, k.c};
    std::shuffle(v.begin(), v.end(), rng_);
    k.a = v[0];
    k.b = v[1];
    k.c = v[2];
    return k;
  }
  static constexpr int kNumKinds = 8;

 private:
  std::mt19937_64 rng_;
};

TEST(BoxTriangleOverlap, AgreesWithClippingOracleOnRandomCases) {
  Generator gen(20240611);
  constexpr int kCases = 200'000;
  std::array<int, Generator::kNumKinds> overlap{}, separate{}, ambiguous{};
  int mismatches = 0;
  for (int i = 0; i < kCases; ++i) {
    const int kind = i % Generator::kNumKinds;
    const Case k = gen.Random(kind);
    const Truth truth = Oracle(k.lo, k.hi, k.a, k.b, k.c);
    if (truth == Truth::kAmbiguous) {
      ++ambiguous[kind];
      continue;
    }
    const bool expected = truth == Truth::kOverlap;
    (expected ? overlap : separate)[kind]++;
    const bool got = BoxTriangleOverlap(k.lo, k.hi, k.a, k.b, k.c);
    if (got != expected && ++mismatches <= 10) {
      ADD_FAILURE() << "kind " << kind << ": got " << got << ", oracle " << expected << "\n box "
                    << k.lo.transpose() << " .. " << k.hi.transpose() << "\n a " << k.a.transpose()
                    << "\n b " << k.b.transpose() << "\n c " << k.c.transpose();
    }
  }
  EXPECT_EQ(mismatches, 0);
  int total_ambiguous = 0;
  for (int kind = 0; kind < Generator::kNumKinds; ++kind) {
    // Every category exercises both answers, often enough to mean something.
    EXPECT_GT(overlap[kind], kCases / Generator::kNumKinds / 20) << "kind " << kind;
    EXPECT_GT(separate[kind], kCases / Generator::kNumKinds / 20) << "kind " << kind;
    total_ambiguous += ambiguous[kind];
  }
  // Near-touching cases are vanishingly rare in this generator.
  EXPECT_LT(total_ambiguous, kCases / 1000);
}

TEST(BoxTriangleOverlap, TouchingFromOutsideIsNotOverlapping) {
  // Triangles that meet the box only on its boundary, built exactly: one vertex on a face, an
  // edge or a corner of the box, the others strictly beyond a plane that supports the box
  // there (or on it). Answer: false, always.
  Generator gen(7);
  int cases = 0;
  for (int i = 0; i < 30'000; ++i) {
    const Vector3d lo = gen.Ball(1.0);
    const Vector3d hi = lo + Vector3d(gen.U(0.05, 2), gen.U(0.05, 2), gen.U(0.05, 2));
    // Contact point: a random boundary point whose 1, 2 or 3 fixed coordinates define the
    // supporting plane's normal cone.
    const int fixed = 1 + i % 3;
    Vector3d p = gen.InBox(lo, hi), n = Vector3d::Zero();
    std::array<int, 3> axes{0, 1, 2};
    std::shuffle(axes.begin(), axes.end(), std::mt19937(static_cast<unsigned>(i)));
    for (int j = 0; j < fixed; ++j) {
      const int k = axes[static_cast<size_t>(j)];
      const double side = gen.I(2) ? 1.0 : -1.0;
      p[k] = side > 0 ? hi[k] : lo[k];
      n[k] = side * gen.U(0.1, 1.0);
    }
    // Box ⊂ {n·(x − p) ≤ 0}; other vertices in {n·(x − p) > margin}, or in the plane for a
    // face contact (a triangle lying in the face plane).
    std::array<Vector3d, 2> others;
    for (auto& v : others) {
      if (fixed == 1 && gen.I(4) == 0) {
        v = gen.InBox(lo - Vector3d::Constant(1), hi + Vector3d::Constant(1));
        for (int k = 0; k < 3; ++k)
          if (n[k] != 0) v[k] = p[k];
        continue;
      }
      do v = gen.InBox(lo - Vector3d::Constant(1), hi + Vector3d::Constant(1));
      while (n.dot(v - p) < 1e-6);
    }
    ++cases;
    EXPECT_FALSE(BoxTriangleOverlap(lo, hi, p, others[0], others[1]))
        << "contact with " << fixed << " fixed coordinates at " << p.transpose() << "\n box "
        << lo.transpose() << " .. " << hi.transpose() << "\n others " << others[0].transpose()
        << " / " << others[1].transpose();
    if (HasFailure()) break;
  }
  EXPECT_EQ(cases, 30'000);
}

TEST(BoxTriangleOverlap, VertexStrictlyInsideIsOverlapping) {
  Generator gen(11);
  for (int i = 0; i < 30'000; ++i) {
    const Vector3d lo = gen.Ball(1.0);
    const Vector3d hi = lo + Vector3d(gen.U(0.05, 2), gen.U(0.05, 2), gen.U(0.05, 2));
    const Vector3d m = Vector3d::Constant(1e-6);
    const Vector3d inside = gen.InBox(lo + m, hi - m);
    const Vector3d b = gen.Ball(10), c = i % 2 ? gen.Ball(10) : b;  // also as a segment
    ASSERT_TRUE(BoxTriangleOverlap(lo, hi, inside, b, c)) << i;
  }
}

// ---- hand cases, unit box [0,1]³ -------------------------------------------------------------

const Vector3d kLo(0, 0, 0), kHi(1, 1, 1);

TEST(BoxTriangleOverlap, HandCases) {
  // Touching a face from outside (one vertex on x = 1).
  EXPECT_FALSE(BoxTriangleOverlap(kLo, kHi, {1, 0.2, 0.2}, {2, 0.5, 0.5}, {1.5, 0.8, 0.1}));
  // An edge lying in the face x = 1, the rest outside.
  EXPECT_FALSE(BoxTriangleOverlap(kLo, kHi, {1, 0.2, 0.2}, {1, 0.8, 0.9}, {1.5, 0.5, 0.5}));
  // Lying exactly in a face plane, covering the face, and covering part of it.
  EXPECT_FALSE(BoxTriangleOverlap(kLo, kHi, {-1, -1, 1}, {3, -1, 1}, {-1, 3, 1}));
  EXPECT_FALSE(BoxTriangleOverlap(kLo, kHi, {0.2, 0.2, 0}, {0.8, 0.2, 0}, {0.5, 0.8, 0}));
  // Touching an edge and a corner only.
  EXPECT_FALSE(BoxTriangleOverlap(kLo, kHi, {1, 1, 0.5}, {2, 1.5, 0.5}, {1.5, 2, 0.7}));
  EXPECT_FALSE(BoxTriangleOverlap(kLo, kHi, {1, 1, 1}, {2, 1, 2}, {1, 2, 2}));
  // Just outside, and just inside, by far more than the tolerance.
  EXPECT_FALSE(BoxTriangleOverlap(kLo, kHi, {-1, -1, 1 + 1e-6}, {3, -1, 1}, {-1, 3, 1}));
  EXPECT_TRUE(BoxTriangleOverlap(kLo, kHi, {-1, -1, 1 - 1e-6}, {3, -1, 1}, {-1, 3, 1}));
  // Within the tolerance of a face: touching.
  EXPECT_FALSE(BoxTriangleOverlap(kLo, kHi, {-1, -1, 1 - 1e-12}, {3, -1, 1}, {-1, 3, 1}));
  // Slicing through: a horizontal triangle containing the box's cross-section, a slanted one.
  EXPECT_TRUE(BoxTriangleOverlap(kLo, kHi, {-1, -1, 0.5}, {3, -1, 0.5}, {-1, 3, 0.5}));
  EXPECT_TRUE(BoxTriangleOverlap(kLo, kHi, {-1, 0.5, -1}, {2, 0.5, -1}, {0.5, 0.5, 2}));
  // Fully inside.
  EXPECT_TRUE(BoxTriangleOverlap(kLo, kHi, {0.2, 0.2, 0.2}, {0.8, 0.3, 0.4}, {0.5, 0.7, 0.6}));
  // Huge, containing the box's cross-section.
  EXPECT_TRUE(BoxTriangleOverlap(kLo, kHi, {-1e3, -1e3, 0.3}, {1e3, -1e3, 0.7}, {0, 1e3, 0.5}));
  // Vertices all outside, triangle's plane through the box, separated only by the axis
  // ẑ × edge = (1, 1, 0): the edge from (2.05, 0, −5) to (0, 2.05, 5) passes beside the box edge
  // x = y = 1; the same at x + y = 2 touches the corner (1, 1, 0); at 1.95 it cuts the box.
  EXPECT_FALSE(BoxTriangleOverlap(kLo, kHi, {2.05, 0, -5}, {0, 2.05, 5}, {5, 5, 0}));
  EXPECT_FALSE(BoxTriangleOverlap(kLo, kHi, {2, 0, -5}, {0, 2, 5}, {5, 5, 0}));
  EXPECT_TRUE(BoxTriangleOverlap(kLo, kHi, {1.95, 0, -5}, {0, 1.95, 5}, {5, 5, 0}));
}

TEST(BoxTriangleOverlap, DegenerateInput) {
  // Segment through the box, segment along an edge, point inside / on a face.
  EXPECT_TRUE(BoxTriangleOverlap(kLo, kHi, {-1, 0.5, 0.5}, {2, 0.5, 0.5}, {2, 0.5, 0.5}));
  EXPECT_FALSE(BoxTriangleOverlap(kLo, kHi, {-1, 1, 0}, {2, 1, 0}, {0.5, 1, 0}));
  EXPECT_TRUE(BoxTriangleOverlap(kLo, kHi, {0.5, 0.5, 0.5}, {0.5, 0.5, 0.5}, {0.5, 0.5, 0.5}));
  EXPECT_FALSE(BoxTriangleOverlap(kLo, kHi, {0.5, 0.5, 1}, {0.5, 0.5, 1}, {0.5, 0.5, 1}));
  // Box with an empty interior; non-finite input.
  EXPECT_FALSE(BoxTriangleOverlap({0, 0, 0}, {1, 1, 0}, {-1, -1, 0}, {3, -1, 0}, {-1, 3, 0}));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(BoxTriangleOverlap(kLo, kHi, {nan, 0.5, 0.5}, {0.5, 0.5, 0.5}, {0.2, 0.2, 0.2}));
}

TEST(BoxTriangleOverlap, ToleranceIsAbsoluteAndConfigurable) {
  // Penetration 1e-6 m: overlapping at the default tolerance, touching at 1e-5 m.
  const Vector3d a{-1, -1, 1 - 1e-6}, b{3, -1, 1 - 1e-6}, c{-1, 3, 1 - 1e-6};
  EXPECT_TRUE(BoxTriangleOverlap(kLo, kHi, a, b, c));
  EXPECT_FALSE(BoxTriangleOverlap(kLo, kHi, a, b, c, 1e-5));
  // Exact arithmetic: zero tolerance still treats an exact face contact as touching.
  EXPECT_FALSE(BoxTriangleOverlap(kLo, kHi, {-1, -1, 1}, {3, -1, 1}, {-1, 3, 1}, 0.0));
}

}  // namespace
}  // namespace drnsim::grid
