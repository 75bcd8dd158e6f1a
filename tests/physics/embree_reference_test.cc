// Bullet's sphere sweep (CollisionWorld::Sweep) against an Embree reference on the four real
// scenes: for random grid moves at the flight altitude, the reference finds the sphere's first
// contact with rays cast through the scene's RayScene, and Bullet's blocked/open answer and its
// contact fraction must agree with it within the reference's resolution.
//
// Reference construction. A move sweeps a sphere of radius r with its centre from a to b
// (length L, unit direction d; u, v complete an orthonormal frame). Every probe ray is cast in
// that frame and every hit becomes a sampled geometry point (s, ρ): s its position along the
// motion measured from a, ρ its distance from the motion's axis. Two families:
//  - parallel (the silhouette family): rays along +d from points of the disc through a,
//    perpendicular to the motion, at offset ρ = r·sin φ on rings φ = 0 … 90° spaced
//    kParallelSpacing_m apart along the leading hemisphere (so the rings crowd towards the
//    silhouette ρ = r, where the front surface is steep), each ring with points no more than
//    kParallelSpacing_m apart, plus rings at r + kParallelSpacing_m … r + kMargin_m outside the
//    silhouette. A ray from offset ρ that hits at distance t is a geometry point the
//    hemisphere's point at offset ρ, which lies √(r² − ρ²) ahead of the disc, meets after a
//    travel of t − √(r² − ρ²): the hit distance minus the sphere-surface offset.
//  - radial: rays perpendicular to the motion, from points of the axis every
//    kRadialSpacing_m (from s = −(r + margin) to L + r + margin), at azimuths no more than
//    kRadialSpacing_m apart on the sphere's silhouette circle, of length r + kMargin_m. The
//    parallel family sees a surface that contains d edge-on (a zero-thickness wall parallel to
//    the motion, whose edge the sphere meets: cpr_office has such panes) and misses it; the
//    radial family hits such surfaces face-on. It also samples the start sphere's back half.
// From the samples, for a sphere of radius R: contact travel = min over samples with ρ < R of
// s − √(R² − ρ²) within [0, L] (0 when a sample lies inside the start sphere), and clearance =
// min distance of a sample to the segment [a, b]. Every sample is a real geometry point, so the
// reference contact is never earlier than the true one, and its clearance never smaller.
//
// Resolution. A face whose normal makes angle γ with d is sampled by the parallel family on
// a lattice of ε_p / cos γ × ε_p (ε_p = kParallelSpacing_m) and by the radial family on one of
// ε_r / sin γ × k·ε_r (ε_r = kRadialSpacing_m, k = (r + margin) / r for the arcs' growth away
// from the axis), so every point of it lies within the covering radius
//   δ = max over γ of min(½ ε_p √(1 + 1/cos²γ), ½ ε_r √(1/sin²γ + k²))
// of a sample (Resolution(): 7.7 mm at γ ≈ 70° for 5 mm / 10 mm and r = 0.2 m), provided the
// face extends that far (features smaller than δ, and zero-thickness surfaces that contain the
// line of motion itself, which both families see edge-on, are not resolved). The distance to
// the segment is 1-Lipschitz, so the reference clearance exceeds the true one by at most δ; and
// a sphere whose gap is under g somewhere has a sample within g + δ of its centre, so the sphere
// of radius r + g + δ reaches a sample no later than it.
//
// Assertions, with Bullet stopping once the gap is under g = kContactTolerance_m = 1 mm:
//  - reference clearance < r: truly blocked, Bullet must report a hit;
//  - reference clearance ≥ r + g + δ: truly open by more than g, Bullet must report no hit;
//  - in between (the resolution band): not decided; counted, and bounded to 10 % per sample.
//  - Every Bullet hit lies in the bracket s_ref(r + g + δ) ≤ s_B ≤ s_ref(r) (travels; float
//    noise allowed), i.e. f_ref(r + g + δ) ≤ f_B ≤ f_ref(r): Bullet never stops later than the
//    true contact, which the reference never precedes, and it stops with a gap under g, where
//    the padded sphere already reaches a sample. To first order the bracket is
//    (g + δ) / (L cos θ) wide, θ the angle between the motion and the contact direction
//    (0.018 / cos θ in fraction for Δ = 0.5 m): that is the stated tolerance on the fraction.
//    Near passes (Bullet stopping at an earlier feature it passes within g of, more than
//    (g + δ) / cos θ before the reference's contact) are counted and bounded to 5 %.
//
// Samples (per scene; fewer where the scene has fewer moves):
//  - "centres" (the issue's): moves between neighbouring free-cell centres. All are open in
//    these scenes, and by construction: r = 0.2 m < Δ/2 = 0.25 m, so the swept sphere stays
//    inside the two free cells' boxes, ≥ 5 cm from their side faces (it touches only their top
//    and bottom faces), and geometry can only meet it on the shared face or at z = h ± r.
//  - "into walls": from a free-cell centre to the centre of an occupied neighbour, at the
//    flight altitude: first contacts with real walls, door frames and furniture.
//  - "offset": between neighbouring free cells with both ends shifted sideways by the same
//    amount, up to ±Δ/2: grazing passes along walls, door frames, and starts that overlap.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "drnsim/geometry/ray_scene.h"
#include "drnsim/grid/grid_model.h"
#include "drnsim/physics/collision_world.h"
#include "test_support.h"

namespace drnsim::physics {
namespace {

using Eigen::Vector3d;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = std::numbers::pi;
constexpr double kParallelSpacing_m = 0.005;
constexpr double kRadialSpacing_m = 0.01;
/// How far beyond the sphere the rays reach (at least g + δ).
constexpr double kMargin_m = 0.02;
constexpr double kBulletGap_m = CollisionWorld::kContactTolerance_m;  // g
/// Float vertices and rays at coordinates up to ≈ 100 m (ulp 7.6e-6 m), in Embree and Bullet.
constexpr double kFloat_m = 5e-5;

/// δ, the covering radius of the samples on a face (see the top of this file), maximised over
/// the face's angle γ to the motion on a 0.1° grid.
double Resolution(double r) {
  const double k = (r + kMargin_m) / r;
  double worst = 0;
  for (int i = 1; i < 900; ++i) {
    const double gamma = (kPi / 2) * i / 900, c = std::cos(gamma), s = std::sin(gamma);
    const double parallel = 0.5 * kParallelSpacing_m * std::sqrt(1 + 1 / (c * c));
    const double radial = 0.5 * kRadialSpacing_m * std::sqrt(1 / (s * s) + k * k);
    worst = std::max(worst, std::min(parallel, radial));
  }
  return worst;
}

struct Probe {
  double s0;   ///< origin along the motion (radial family)
  double rho;  ///< origin's distance from the axis (parallel family)
  double cos_a, sin_a;
  bool radial;
};

struct Sample {  // a geometry point in the move's frame
  double s, rho;
};

struct Reference {
  double contact_m = kInf;  ///< travel to first contact; 0 for a start overlap; inf: none
  double contact_cos = 1;   ///< cos θ of that contact (θ: motion vs contact direction)
  double clearance_m = kInf;
};

/// The probes for a sphere of radius r and a move of length L (the same for every move).
std::vector<Probe> MakeProbes(double r, double L) {
  std::vector<Probe> probes;
  auto ring = [&probes](double s0, double rho, double arc_rho, double spacing, bool radial) {
    const int n =
        arc_rho <= 0 ? 1 : std::max(3, static_cast<int>(std::ceil(2 * kPi * arc_rho / spacing)));
    for (int k = 0; k < n; ++k) {
      const double a = 2 * kPi * (k + (n > 1 ? 0.5 : 0.0)) / n;
      probes.push_back({s0, rho, std::cos(a), std::sin(a), radial});
    }
  };
  const int n_polar = static_cast<int>(std::ceil((kPi / 2) * r / kParallelSpacing_m));
  for (int i = 0; i <= n_polar; ++i) {
    const double rho = r * std::sin((kPi / 2) * i / n_polar);
    ring(0, rho, rho, kParallelSpacing_m, false);
  }
  for (int i = 1; i * kParallelSpacing_m <= kMargin_m + 1e-12; ++i)
    ring(0, r + i * kParallelSpacing_m, r + i * kParallelSpacing_m, kParallelSpacing_m, false);
  const double s_lo = -(r + kMargin_m), s_hi = L + r + kMargin_m;
  const int n_axial = static_cast<int>(std::ceil((s_hi - s_lo) / kRadialSpacing_m));
  for (int i = 0; i <= n_axial; ++i)
    ring(s_lo + (s_hi - s_lo) * i / n_axial, 0, r, kRadialSpacing_m, true);
  return probes;
}

class ReferenceSweeper {
 public:
  ReferenceSweeper(const geometry::RayScene& rays, double r, double L)
      : rays_(rays), r_(r), L_(L), probes_(MakeProbes(r, L)) {
    buf_.resize(probes_.size());
    hits_.resize(probes_.size());
  }
  size_t num_probes(bool radial) const {
    return static_cast<size_t>(std::count_if(
        probes_.begin(), probes_.end(), [radial](const Probe& p) { return p.radial == radial; }));
  }

  /// Casts every probe for the move from → to (length L); the samples are kept for Evaluate.
  void Cast(const Vector3d& from, const Vector3d& to) {
    const Vector3d d = (to - from).normalized();
    const Vector3d u = d.unitOrthogonal(), v = d.cross(u);
    for (size_t i = 0; i < probes_.size(); ++i) {
      const Probe& p = probes_[i];
      const Vector3d radial = p.cos_a * u + p.sin_a * v;
      geometry::Ray& ray = buf_[i];
      ray.t_near_m = 0;
      if (p.radial) {
        ray.origin = (from + p.s0 * d).cast<float>();
        ray.direction = radial.cast<float>();
        ray.t_far_m = static_cast<float>(r_ + kMargin_m);
      } else {
        ray.origin = (from + p.rho * radial).cast<float>();
        ray.direction = d.cast<float>();
        ray.t_far_m = static_cast<float>(L_ + r_ + kMargin_m);
      }
    }
    rays_.ClosestHits(buf_, hits_);
    samples_.clear();
    for (size_t i = 0; i < probes_.size(); ++i) {
      if (!hits_[i].hit()) continue;
      const double t = hits_[i].distance_m;
      samples_.push_back(probes_[i].radial ? Sample{probes_[i].s0, t} : Sample{t, probes_[i].rho});
    }
  }

  /// The reference for a sphere of radius R along the last cast move.
  Reference Evaluate(double R) const {
    Reference ref;
    for (const Sample& p : samples_) {
      const double to_start = std::hypot(p.s, p.rho);
      const double to_segment =
          p.s < 0 ? to_start : (p.s <= L_ ? p.rho : std::hypot(p.s - L_, p.rho));
      ref.clearance_m = std::min(ref.clearance_m, to_segment);
      if (p.rho >= R) continue;
      const double ahead = std::sqrt(R * R - p.rho * p.rho);  // the front surface's offset
      const double travel = p.s - ahead;
      if (to_start < R) {
        ref.contact_m = 0, ref.contact_cos = 1;
      } else if (travel >= 0 && travel <= L_ && travel < ref.contact_m) {
        ref.contact_m = travel, ref.contact_cos = ahead / R;
      }
    }
    return ref;
  }

 private:
  const geometry::RayScene& rays_;
  double r_, L_;
  std::vector<Probe> probes_;
  std::vector<geometry::Ray> buf_;
  std::vector<geometry::Hit> hits_;
  std::vector<Sample> samples_;
};

struct Move {
  Vector3d from, to;
};

enum class Kind { kCentres, kIntoWalls, kOffset };
const char* Name(Kind k) {
  return k == Kind::kCentres ? "centres" : (k == Kind::kIntoWalls ? "into walls" : "offset");
}

/// `count` moves of one kind, drawn without replacement (all of them if there are fewer).
/// Only integer draws from a fixed-seed mt19937_64: the sample is the same on every platform.
std::vector<Move> SampleMoves(const grid::NavigationGrid& g, Kind kind, size_t count,
                              std::mt19937_64& rng) {
  std::vector<Move> all;
  for (grid::CellId c : g.free_cells())
    for (int ai = 0; ai < grid::kNumActions; ++ai) {
      const grid::CellId n = g.Neighbour(c, static_cast<grid::Action>(ai));
      if (n == grid::kNoCell || g.occupied(n) != (kind == Kind::kIntoWalls)) continue;
      all.push_back({g.Centre_m(c), g.Centre_m(n)});
    }
  count = std::min(count, all.size());
  for (size_t i = 0; i < count; ++i) std::swap(all[i], all[i + rng() % (all.size() - i)]);
  all.resize(count);
  if (kind == Kind::kOffset) {
    for (Move& m : all) {
      const Vector3d d = (m.to - m.from).normalized();
      const Vector3d side(-d.y(), d.x(), 0);
      const double offset = g.cell_m() * (static_cast<double>(rng() % 1001) / 1000 - 0.5);
      m.from += offset * side;
      m.to += offset * side;
    }
  }
  return all;
}

struct KindStats {
  int moves = 0, bullet_hits = 0, start_overlaps = 0, undecided = 0, compared = 0;
  /// Compared contacts where Bullet stopped more than (g + δ) / cos θ before the reference's
  /// contact for r: a pass within g of the sphere, earlier on the path, that Bullet's tolerance
  /// turns into a hit (allowed; the bracket still holds).
  int near_passes = 0;
  double max_late_cos_m = 0;  ///< max (s_ref(r) − s_B)·cos θ over the other compared contacts
  double max_abs_df = 0, sum_abs_df = 0;  ///< |f_ref(r) − f_B| over the other compared contacts
  double max_bracket = 0;                 ///< max f_ref(r) − f_ref(r + g + δ) over them
};

void CheckScene(const std::string& name, size_t centres, size_t into_walls, size_t offset) {
  const auto model = grid::GridModel::Load(test::SourceDir() + "/scenes/" + name + ".yaml");
  const grid::NavigationGrid& g = model->grid();
  const CollisionWorld world(model->soup());
  const double r = g.uav_radius_m(), L = g.cell_m();
  ReferenceSweeper ref(model->rays(), r, L);
  const double delta_m = Resolution(r);  // δ
  // The rays must reach beyond r + g + δ, so that an open verdict comes from the samples.
  ASSERT_GE(kMargin_m, kBulletGap_m + delta_m);
  std::printf("[ stats    ] %s: %zu parallel + %zu radial probes per move, δ = %.2f mm\n",
              name.c_str(), ref.num_probes(false), ref.num_probes(true), 1e3 * delta_m);
  std::mt19937_64 rng(20250101);
  for (auto [kind, count] :
       {std::pair{Kind::kCentres, centres}, std::pair{Kind::kIntoWalls, into_walls},
        std::pair{Kind::kOffset, offset}}) {
    KindStats st;
    for (const Move& m : SampleMoves(g, kind, count, rng)) {
      ++st.moves;
      ref.Cast(m.from, m.to);
      const Reference exact = ref.Evaluate(r);
      const Reference padded = ref.Evaluate(r + kBulletGap_m + delta_m);
      const SweepHit h = world.Sweep(m.from, m.to, r);
      st.bullet_hits += h.hit;
      st.start_overlaps += h.hit && h.fraction == 0;
      const std::string where = name + " " + Name(kind) + " move (" + std::to_string(m.from.x()) +
                                ", " + std::to_string(m.from.y()) + ") → (" +
                                std::to_string(m.to.x()) + ", " + std::to_string(m.to.y()) + ")";
      if (exact.clearance_m < r - kFloat_m) {
        EXPECT_TRUE(h.hit) << where << ": reference clearance " << exact.clearance_m;
      } else if (exact.clearance_m >= r + kBulletGap_m + delta_m) {
        EXPECT_FALSE(h.hit) << where << ": reference clearance " << exact.clearance_m
                            << ", Bullet fraction " << h.fraction;
      } else {
        ++st.undecided;
      }
      if (!h.hit) continue;
      // The bracket s_ref(r + g + δ) ≤ s_B ≤ s_ref(r) (an infinite s_ref(r + g + δ) fails it).
      const double s_b = h.fraction * L;
      EXPECT_GE(s_b, padded.contact_m - kFloat_m)
          << where << ": reference contact " << exact.contact_m << " (r), " << padded.contact_m
          << " (r + g + δ)";
      if (exact.contact_m > L) continue;  // an undecided pass: only the lower bound applies
      EXPECT_LE(s_b, exact.contact_m + kFloat_m) << where;
      ++st.compared;
      const double late_cos = (exact.contact_m - s_b) * exact.contact_cos;
      if (late_cos > kBulletGap_m + delta_m) {
        ++st.near_passes;
        continue;
      }
      const double df = std::abs(exact.contact_m - s_b) / L;
      st.max_late_cos_m = std::max(st.max_late_cos_m, late_cos);
      st.max_abs_df = std::max(st.max_abs_df, df);
      st.sum_abs_df += df;
      st.max_bracket = std::max(st.max_bracket, (exact.contact_m - padded.contact_m) / L);
    }
    const int others = st.compared - st.near_passes;
    std::printf(
        "[ stats    ] %s, %s: %d moves, %d Bullet hits (%d start overlaps), %d undecided; %d "
        "contacts compared, %d near passes; the others: max (s_ref − s_B)·cos θ %.2f mm, "
        "|Δf| mean %.1e max %.1e, widest bracket %.3f\n",
        name.c_str(), Name(kind), st.moves, st.bullet_hits, st.start_overlaps, st.undecided,
        st.compared, st.near_passes, 1e3 * st.max_late_cos_m, others ? st.sum_abs_df / others : 0.0,
        st.max_abs_df, st.max_bracket);
    EXPECT_LE(st.near_passes, std::max(1, st.compared / 20)) << name << " " << Name(kind);
    // Moves within the resolution band stay rare; wall moves give many compared contacts.
    EXPECT_LE(st.undecided, st.moves / 10) << name << " " << Name(kind);
    if (kind == Kind::kIntoWalls) {
      EXPECT_GE(st.compared, st.moves / 2) << name;
    }
  }
}

TEST(EmbreeReference, Willowgarage) { CheckScene("willowgarage", 200, 200, 200); }
TEST(EmbreeReference, CprOffice) { CheckScene("cpr_office", 200, 200, 200); }
TEST(EmbreeReference, HectorSmallIndoor) { CheckScene("hector_small_indoor", 200, 200, 200); }
TEST(EmbreeReference, WillowLaserMap) { CheckScene("willow_laser_map", 200, 200, 200); }

}  // namespace
}  // namespace drnsim::physics
