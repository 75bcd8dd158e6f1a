#include "drnsim/grid/box_triangle.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace drnsim::grid {
namespace {

/// An axis shorter than this fraction of the product of the lengths it is built from is
/// numerically zero (parallel edges, a degenerate triangle) and skipped. Skipping an axis can
/// only turn "separated" into "overlapping", and only by about this fraction of the
/// triangle's size, far below the touching tolerance.
constexpr double kNearZeroAxis = 1e-12;

double Min3(double x, double y, double z) { return std::min(x, std::min(y, z)); }
double Max3(double x, double y, double z) { return std::max(x, std::max(y, z)); }

}  // namespace

bool BoxTriangleOverlap(const Eigen::Vector3d& box_min, const Eigen::Vector3d& box_max,
                        const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                        const Eigen::Vector3d& c, double tolerance_m) {
  if (!(box_min.allFinite() && box_max.allFinite() && a.allFinite() && b.allFinite() &&
        c.allFinite()))
    return false;
  if (!(box_min.array() < box_max.array()).all()) return false;  // empty interior

  // Axes 1–3, the box face normals, on the raw coordinates (exact for touching faces).
  for (int k = 0; k < 3; ++k) {
    if (Min3(a[k], b[k], c[k]) >= box_max[k] - tolerance_m) return false;
    if (Max3(a[k], b[k], c[k]) <= box_min[k] + tolerance_m) return false;
  }

  // The remaining axes in box-centred coordinates: the box projects onto u as [−r, r] with
  // r = Σ h_k |u_k|.
  const Eigen::Vector3d centre = 0.5 * (box_min + box_max);
  const Eigen::Vector3d half = 0.5 * (box_max - box_min);
  const Eigen::Vector3d v0 = a - centre, v1 = b - centre, v2 = c - centre;
  // Separated along u (of length u_norm) when the triangle's projection stays within the
  // tolerance of either end of the box's projection, or beyond it.
  auto separated = [&](const Eigen::Vector3d& u, double u_norm) {
    const double p0 = u.dot(v0), p1 = u.dot(v1), p2 = u.dot(v2);
    const double r = half.dot(u.cwiseAbs());
    const double slack = tolerance_m * u_norm;
    return Min3(p0, p1, p2) >= r - slack || Max3(p0, p1, p2) <= -r + slack;
  };

  const Eigen::Vector3d edge[3] = {v1 - v0, v2 - v1, v0 - v2};
  const double edge_len[3] = {edge[0].norm(), edge[1].norm(), edge[2].norm()};

  // Axis 4, the triangle normal (skipped for a degenerate triangle).
  {
    const Eigen::Vector3d n = edge[0].cross(edge[1]);
    const double n_norm = n.norm();
    if (n_norm > kNearZeroAxis * edge_len[0] * edge_len[1] && separated(n, n_norm)) return false;
  }

  // Axes 5–13, box edge e_k × triangle edge f (skipped when f ∥ e_k or f = 0).
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d& f = edge[i];
    if (edge_len[i] == 0.0) continue;
    const Eigen::Vector3d axes[3] = {Eigen::Vector3d(0.0, -f.z(), f.y()),   // x̂ × f
                                     Eigen::Vector3d(f.z(), 0.0, -f.x()),   // ŷ × f
                                     Eigen::Vector3d(-f.y(), f.x(), 0.0)};  // ẑ × f
    for (const Eigen::Vector3d& u : axes) {
      const double u_norm = u.norm();
      if (u_norm > kNearZeroAxis * edge_len[i] && separated(u, u_norm)) return false;
    }
  }
  return true;
}

}  // namespace drnsim::grid
