#include "drnsim/grid/navigation_grid.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "drnsim/grid/box_triangle.h"

namespace drnsim::grid {
namespace {

/// The scene-file key of a GridSpec field: "grid.cell_m" when the spec came from a file.
std::string KeyOf(const scene::GridSpec& spec, const char* field) {
  return spec.ref.key.empty() ? std::string(field) : spec.ref.key + "." + field;
}

[[noreturn]] void Fail(const scene::GridSpec& spec, const std::string& key, const std::string& got,
                       const std::string& expected) {
  ThrowInputError(spec.ref.file, spec.ref.line, key, got, expected);
}

/// Number of cells of side `cell_m` that cover `extent_m`, robust to rounding (kWidenSlack).
int64_t CellsCovering(double extent_m, double cell_m) {
  const double q = extent_m / cell_m;
  const double n = std::ceil(q * (1.0 - NavigationGrid::kWidenSlack));
  if (!(n < 1e15)) return std::numeric_limits<int64_t>::max();  // also NaN
  return std::max<int64_t>(1, static_cast<int64_t>(n));
}

/// The cell range [lo, hi] ⊂ [0, n) whose half-open intervals [o + iΔ, o + (i+1)Δ) cover
/// [x_min, x_max]; empty (lo > hi) when the interval misses the grid. A cell outside this range
/// can meet the triangle only within rounding error (≈ 1e-16 × |x| / Δ cells), far below the
/// touching tolerance, so no overlap is lost.
void CellRange(double x_min, double x_max, double origin, double cell_m, int n, int& lo, int& hi) {
  const double q_lo = std::floor((x_min - origin) / cell_m);
  const double q_hi = std::floor((x_max - origin) / cell_m);
  lo = q_lo < 0 ? 0 : (q_lo >= n ? n : static_cast<int>(q_lo));
  hi = q_hi < 0 ? -1 : (q_hi >= n ? n - 1 : static_cast<int>(q_hi));
}

// ---- inside-a-solid test ------------------------------------------------------------------

/// Fractions of a cell (x, y) and of r above h (z) that place a cell's probe point, at which
/// its inside-a-solid test is evaluated. Generic values, so that probe lines do not run
/// through the edges of plan-made geometry (multiples of Δ/2, wall heights); exact hits are
/// still handled consistently (Side).
constexpr double kProbeX = 0.5173, kProbeY = 0.4781, kProbeZ = 0.1371;
/// Direction of the symbolic perturbation of a probe point that lies exactly on an edge.
constexpr double kPerturbU = 1.0, kPerturbV = 0.7548776662466927;

/// The side (+1 left, −1 right, never 0) of the 2-D point (xu, xv) with respect to the directed
/// line p → q. Evaluated on the endpoints in lexicographic order, so that the triangles sharing
/// an edge compute identical bits for it; a point exactly on the line is perturbed by
/// ε · (kPerturbU, kPerturbV), the same for every edge. Together these make the crossing count
/// watertight: a line through a shared edge or vertex crosses exactly one of the triangles of a
/// surface there.
int Side(double pu, double pv, double qu, double qv, double xu, double xv) {
  const bool swap = qu < pu || (qu == pu && qv < pv);
  if (swap) {
    std::swap(pu, qu);
    std::swap(pv, qv);
  }
  const double du = qu - pu, dv = qv - pv;
  double w = du * (xv - pv) - dv * (xu - pu);
  if (w == 0) w = du * kPerturbV - dv * kPerturbU;
  const int s = w < 0 ? -1 : 1;
  return swap ? -s : s;
}

/// Whether the line {(u, v) = (xu, xv)} along axis `w` crosses triangle (v0, v1, v2), where
/// (u, v, w) is a permutation of the axes; if so `at` is the crossing's w coordinate and
/// `ccw` is +1 when the triangle winds counter-clockwise in the (u, v) plane, else −1.
bool LineCrossing(const Eigen::Vector3d& v0, const Eigen::Vector3d& v1, const Eigen::Vector3d& v2,
                  int u, int v, int w, double xu, double xv, double& at, int& ccw) {
  const int s0 = Side(v0[u], v0[v], v1[u], v1[v], xu, xv);
  const int s1 = Side(v1[u], v1[v], v2[u], v2[v], xu, xv);
  const int s2 = Side(v2[u], v2[v], v0[u], v0[v], xu, xv);
  if (s0 != s1 || s1 != s2) return false;  // outside, or a projection of zero area
  ccw = s0;
  // Barycentric weights from the sub-triangle areas (the crossing is interpolated, clamped).
  auto area = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
    return (q[u] - p[u]) * (xv - p[v]) - (q[v] - p[v]) * (xu - p[u]);
  };
  const double b0 = area(v1, v2), b1 = area(v2, v0), b2 = area(v0, v1);
  const double sum = b0 + b1 + b2;
  if (sum == 0) return false;
  at = (b0 * v0[w] + b1 * v1[w] + b2 * v2[w]) / sum;
  at = std::clamp(at, std::min({v0[w], v1[w], v2[w]}), std::max({v0[w], v1[w], v2[w]}));
  return true;
}

/// A probe line's crossing with a triangle: where, and which way the triangle faces.
struct Crossing {
  double at;   ///< coordinate along the line
  int facing;  ///< sign of the triangle normal's component along the line's + direction
  bool operator<(const Crossing& o) const { return at < o.at; }
};

/// The winding numbers of the rays from the probe point at `x` towards + and towards − on a
/// line with the sorted crossings `cs` and prefix sums `prefix` of their `facing`: the faces
/// the ray sees from behind (normal along the ray: leaving a solid) minus those it sees from
/// the front (entering one). For closed, outward-oriented solids this is the number of solids
/// that contain the point, whatever the ray.
void Windings(const std::vector<Crossing>& cs, const std::vector<int>& prefix, double x,
              int& towards_plus, int& towards_minus) {
  const Crossing probe{x, 0};
  const auto below = std::lower_bound(cs.begin(), cs.end(), probe) - cs.begin();
  const auto above = std::upper_bound(cs.begin(), cs.end(), probe) - cs.begin();
  towards_plus = prefix.back() - prefix[static_cast<size_t>(above)];
  towards_minus = -prefix[static_cast<size_t>(below)];
}

/// The soup's vertices in double, once.
std::vector<Eigen::Vector3d> VerticesInDouble(const scene::TriangleSoup& soup) {
  std::vector<Eigen::Vector3d> v(soup.vertices.size());
  for (size_t i = 0; i < v.size(); ++i) v[i] = soup.vertices[i].cast<double>();
  return v;
}

}  // namespace

NavigationGrid NavigationGrid::Build(const scene::TriangleSoup& soup, const scene::GridSpec& spec,
                                     double uav_radius_m) {
  // ---- validate, footprint (docs/model.md §1) ---------------------------------------------------
  if (!(std::isfinite(spec.cell_m) && spec.cell_m > 0))
    Fail(spec, KeyOf(spec, "cell_m"), fmt::format("{}", spec.cell_m),
         "a positive, finite cell size in metres");
  if (!std::isfinite(spec.altitude_m))
    Fail(spec, KeyOf(spec, "altitude_m"), fmt::format("{}", spec.altitude_m),
         "a finite altitude in metres");
  if (!(std::isfinite(uav_radius_m) && uav_radius_m > 0))
    Fail(spec, "uav_radius_m", fmt::format("{}", uav_radius_m),
         "a positive, finite UAV radius in metres");

  const scene::Aabb bounds = soup.Bounds();
  const bool has_geometry = !bounds.empty();
  const Eigen::Vector2d soup_min = bounds.min.head<2>(), soup_max = bounds.max.head<2>();
  if (!has_geometry && !(spec.bounds_min_m && spec.bounds_max_m))
    Fail(spec, KeyOf(spec, "bounds_min_m"), "a scene without geometry and no grid bounds",
         "geometry, or both bounds_min_m and bounds_max_m");
  // Automatic bounds are rounded to the snap lattice (docs/grid.md, "Footprint"): the cell
  // boundaries then sit at round coordinates, where a building's faces usually are, and the same
  // building loaded two ways (float noise of a few µm between them) gets the same cells.
  auto snapped = [&](const Eigen::Vector2d& v) -> Eigen::Vector2d {
    if (!(spec.bounds_snap_m > 0)) return v;
    return (v / spec.bounds_snap_m).array().round() * spec.bounds_snap_m;
  };
  const Eigen::Vector2d lo = spec.bounds_min_m ? *spec.bounds_min_m : snapped(soup_min);
  const Eigen::Vector2d hi = spec.bounds_max_m ? *spec.bounds_max_m : snapped(soup_max);
  if (!lo.allFinite())
    Fail(spec, KeyOf(spec, "bounds_min_m"), fmt::format("[{}, {}]", lo.x(), lo.y()),
         "finite coordinates in metres");
  if (!hi.allFinite())
    Fail(spec, KeyOf(spec, "bounds_max_m"), fmt::format("[{}, {}]", hi.x(), hi.y()),
         "finite coordinates in metres");
  // Without bounds, a flat soup (all geometry in one x or y plane) still gets one cell across.
  if ((spec.bounds_min_m || spec.bounds_max_m) && !(lo.array() < hi.array()).all())
    Fail(spec, KeyOf(spec, "bounds_max_m"),
         fmt::format("[{}, {}] with bounds_min_m [{}, {}]", hi.x(), hi.y(), lo.x(), lo.y()),
         "bounds_max_m greater than bounds_min_m on both axes");

  const int64_t w = CellsCovering(hi.x() - lo.x(), spec.cell_m);
  const int64_t h = CellsCovering(hi.y() - lo.y(), spec.cell_m);
  if (w > kMaxCells || h > kMaxCells || w * h > kMaxCells)
    Fail(spec, KeyOf(spec, "cell_m"),
         fmt::format("{} m, which makes a grid of {} x {} cells", spec.cell_m, w, h),
         fmt::format("a cell size giving at most {} cells", kMaxCells));

  NavigationGrid g;
  g.width_ = static_cast<int>(w);
  g.height_ = static_cast<int>(h);
  g.cell_m_ = spec.cell_m;
  g.altitude_m_ = spec.altitude_m;
  g.uav_radius_m_ = uav_radius_m;
  g.origin_m_ = lo;
  g.occupancy_.assign(static_cast<size_t>(g.num_cells()), 0);
  {
    double scale = std::max({std::abs(lo.x()), std::abs(lo.y()), std::abs(hi.x()), std::abs(hi.y()),
                             std::abs(spec.altitude_m) + uav_radius_m});
    if (has_geometry)
      scale = std::max({scale, bounds.min.cwiseAbs().maxCoeff(), bounds.max.cwiseAbs().maxCoeff()});
    // Two float ulps at the scene's largest coordinate (FLT_EPSILON = 2^-23).
    g.touch_tolerance_m_ = kBoxTriangleTouchTolerance_m + 2.0 * 0x1.0p-23 * scale;
  }

  // ---- cells outside the scene's x–y bounds are occupied (docs/model.md §1) ---------------------
  // "Outside" = the cell's rectangle shares at most its border with the soup's x–y bounding
  // box; a cell partly inside is decided by the geometry.
  for (CellId c = 0; c < g.num_cells(); ++c) {
    const scene::Aabb box = g.CellBox(c);
    const double tol = g.touch_tolerance_m_;
    const bool inside = has_geometry && box.min.x() < soup_max.x() - tol &&
                        box.max.x() > soup_min.x() + tol && box.min.y() < soup_max.y() - tol &&
                        box.max.y() > soup_min.y() + tol;
    if (!inside) g.occupancy_[static_cast<size_t>(c)] = 1;
  }

  const std::vector<Eigen::Vector3d> vertices = VerticesInDouble(soup);
  g.MarkSurfaces(soup, vertices);
  g.MarkSolids(soup, vertices);

  // ---- free cells and the neighbour table ----------------------------------------------
  for (CellId c = 0; c < g.num_cells(); ++c)
    if (!g.occupancy_[static_cast<size_t>(c)]) g.free_cells_.push_back(c);
  g.neighbours_.resize(static_cast<size_t>(g.num_cells()) * kNumActions);
  for (int y = 0; y < g.height_; ++y) {
    for (int x = 0; x < g.width_; ++x) {
      const size_t base = static_cast<size_t>(g.Id(x, y)) * kNumActions;
      g.neighbours_[base + static_cast<size_t>(Action::kRight)] = g.Id(x + 1, y);
      g.neighbours_[base + static_cast<size_t>(Action::kLeft)] = g.Id(x - 1, y);
      g.neighbours_[base + static_cast<size_t>(Action::kUp)] = g.Id(x, y + 1);
      g.neighbours_[base + static_cast<size_t>(Action::kDown)] = g.Id(x, y - 1);
    }
  }
  return g;
}

void NavigationGrid::MarkSurfaces(const scene::TriangleSoup& soup,
                                  const std::vector<Eigen::Vector3d>& vertices) {
  const double z_lo = altitude_m_ - uav_radius_m_, z_hi = altitude_m_ + uav_radius_m_;
  // Each triangle against the cells its x–y bounding box covers, not against every cell.
  // Parallelisable: iterations are independent and only ever set occupancy bytes to 1, so
  // the result does not depend on their order; a parallel version (tbb::parallel_for over
  // triangles) must make those writes race-free (std::atomic_ref<uint8_t>, or per-thread
  // buffers OR-reduced at the end).
  for (const auto& tri : soup.triangles) {
    const Eigen::Vector3d& a = vertices[tri[0]];
    const Eigen::Vector3d& b = vertices[tri[1]];
    const Eigen::Vector3d& c = vertices[tri[2]];
    const Eigen::Vector3d t_min = a.cwiseMin(b).cwiseMin(c), t_max = a.cwiseMax(b).cwiseMax(c);
    if (!(t_min.allFinite() && t_max.allFinite())) continue;
    if (t_max.z() <= z_lo || t_min.z() >= z_hi) continue;  // misses the altitude band
    int x0, x1, y0, y1;
    CellRange(t_min.x(), t_max.x(), origin_m_.x(), cell_m_, width_, x0, x1);
    CellRange(t_min.y(), t_max.y(), origin_m_.y(), cell_m_, height_, y0, y1);
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const CellId id = x + y * width_;
        uint8_t& m = occupancy_[static_cast<size_t>(id)];
        if (m) continue;
        const scene::Aabb box = CellBox(id);
        if (BoxTriangleOverlap(box.min, box.max, a, b, c, touch_tolerance_m_)) m = 1;
      }
    }
  }
}

void NavigationGrid::MarkSolids(const scene::TriangleSoup& soup,
                                const std::vector<Eigen::Vector3d>& vertices) {
  // A cell box that no triangle enters lies wholly inside or wholly outside every closed
  // surface, e.g. a cell filled by a plan's wall box whose faces lie on the cell's boundaries
  // (docs/model.md §1: such a cell meets the wall's geometry, so it is occupied). Its probe point
  // is inside when the four rays from it along ±x and ±y all have a winding number ≥ 1 (Windings).
  // Solids must be closed and outward-oriented, as plan extrusion and TriangleSoup::AddBox make
  // them; they may overlap. An inward-facing closed surface (a room modelled by its inside faces)
  // has winding −1 and stays free; an open surface (a lone quad, a window pane, a zero-thickness
  // wall) shifts the winding of the rays that cross it only, so demanding all four rays keeps it
  // from filling the cells beside it.
  //
  // Probe points: cell (i, j) → (px[i], py[j], pz); row j's line runs along x through
  // (py[j], pz), column i's along y through (px[i], pz).
  const double pz = altitude_m_ + kProbeZ * uav_radius_m_;
  std::vector<double> px(static_cast<size_t>(width_)), py(static_cast<size_t>(height_));
  for (int i = 0; i < width_; ++i)
    px[static_cast<size_t>(i)] = origin_m_.x() + (i + kProbeX) * cell_m_;
  for (int j = 0; j < height_; ++j)
    py[static_cast<size_t>(j)] = origin_m_.y() + (j + kProbeY) * cell_m_;

  // The triangles that may cross each line (a superset; LineCrossing decides), by the same
  // bounding-box culling as MarkSurfaces (parallelisable in the same way).
  std::vector<std::vector<uint32_t>> row_tris(static_cast<size_t>(height_));
  std::vector<std::vector<uint32_t>> col_tris(static_cast<size_t>(width_));
  auto line_range = [&](double v_min, double v_max, double origin, double frac, int count,
                        int& first, int& last) {
    const double f = std::floor((v_min - origin) / cell_m_ - frac);
    const double l = std::ceil((v_max - origin) / cell_m_ - frac);
    first = f < 0 ? 0 : (f >= count ? count : static_cast<int>(f));
    last = l < 0 ? -1 : (l >= count ? count - 1 : static_cast<int>(l));
  };
  for (size_t t = 0; t < soup.triangles.size(); ++t) {
    const auto& tri = soup.triangles[t];
    const Eigen::Vector3d& a = vertices[tri[0]];
    const Eigen::Vector3d& b = vertices[tri[1]];
    const Eigen::Vector3d& c = vertices[tri[2]];
    const Eigen::Vector3d t_min = a.cwiseMin(b).cwiseMin(c), t_max = a.cwiseMax(b).cwiseMax(c);
    if (!(t_min.z() <= pz && pz <= t_max.z())) continue;  // also drops non-finite triangles
    int first, last;
    line_range(t_min.y(), t_max.y(), origin_m_.y(), kProbeY, height_, first, last);
    for (int j = first; j <= last; ++j) row_tris[static_cast<size_t>(j)].push_back(uint32_t(t));
    line_range(t_min.x(), t_max.x(), origin_m_.x(), kProbeX, width_, first, last);
    for (int i = first; i <= last; ++i) col_tris[static_cast<size_t>(i)].push_back(uint32_t(t));
  }

  // Parallelisable over the lines of each pass (each line writes its own cells' bits).
  std::vector<uint8_t> inside(occupancy_.size(), 0);  // bits 0, 1: +x, −x; bits 2, 3: +y, −y
  std::vector<Crossing> crossings;
  std::vector<int> prefix;
  for (int pass = 0; pass < 2; ++pass) {
    const bool rows = pass == 0;
    // Rows project on (u, v) = (y, z), a cyclic order of the axes: n_x has the sign of the
    // projected area; columns project on (x, z), an odd order: n_y has the opposite sign.
    const int u = rows ? 1 : 0, along = rows ? 0 : 1, orientation = rows ? 1 : -1;
    const int lines = rows ? height_ : width_, cells = rows ? width_ : height_;
    const int shift = rows ? 0 : 2;
    for (int l = 0; l < lines; ++l) {
      crossings.clear();
      const double line_pos = rows ? py[static_cast<size_t>(l)] : px[static_cast<size_t>(l)];
      for (uint32_t t :
           rows ? row_tris[static_cast<size_t>(l)] : col_tris[static_cast<size_t>(l)]) {
        const auto& tri = soup.triangles[t];
        double at;
        int ccw;
        if (LineCrossing(vertices[tri[0]], vertices[tri[1]], vertices[tri[2]], u, 2, along,
                         line_pos, pz, at, ccw))
          crossings.push_back({at, ccw * orientation});
      }
      if (crossings.empty()) continue;
      std::sort(crossings.begin(), crossings.end());
      prefix.assign(1, 0);
      for (const Crossing& c : crossings) prefix.push_back(prefix.back() + c.facing);
      for (int k = 0; k < cells; ++k) {
        int plus, minus;
        Windings(crossings, prefix, rows ? px[static_cast<size_t>(k)] : py[static_cast<size_t>(k)],
                 plus, minus);
        uint8_t& bits = inside[static_cast<size_t>(rows ? Id(k, l) : Id(l, k))];
        if (plus >= 1) bits |= static_cast<uint8_t>(1 << shift);
        if (minus >= 1) bits |= static_cast<uint8_t>(2 << shift);
      }
    }
  }
  for (size_t c = 0; c < inside.size(); ++c)
    if (inside[c] == 0xF) occupancy_[c] = 1;
}

Eigen::Vector3d NavigationGrid::Centre_m(CellId c) const {
  const Eigen::Vector2i xy = Coords(c);
  return {origin_m_.x() + (xy.x() + 0.5) * cell_m_, origin_m_.y() + (xy.y() + 0.5) * cell_m_,
          altitude_m_};
}

CellId NavigationGrid::CellAt(double x_m, double y_m) const {
  // Index along one axis, consistent with CellBox's boundaries o + iΔ (half-open cells).
  auto index = [this](double v, double origin, int n) {
    const double q = std::floor((v - origin) / cell_m_);
    if (!(q >= -1.0 && q <= n)) return -1;  // far outside, or NaN
    int i = static_cast<int>(q);
    if (v < origin + i * cell_m_)
      --i;
    else if (v >= origin + (i + 1) * cell_m_)
      ++i;
    return i >= 0 && i < n ? i : -1;
  };
  const int x = index(x_m, origin_m_.x(), width_);
  const int y = index(y_m, origin_m_.y(), height_);
  return x < 0 || y < 0 ? kNoCell : Id(x, y);
}

scene::Aabb NavigationGrid::CellBox(CellId c) const {
  const Eigen::Vector2i xy = Coords(c);
  scene::Aabb box;
  box.min = {origin_m_.x() + xy.x() * cell_m_, origin_m_.y() + xy.y() * cell_m_,
             altitude_m_ - uav_radius_m_};
  box.max = {origin_m_.x() + (xy.x() + 1) * cell_m_, origin_m_.y() + (xy.y() + 1) * cell_m_,
             altitude_m_ + uav_radius_m_};
  return box;
}

}  // namespace drnsim::grid
