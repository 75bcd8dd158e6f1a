// The navigation grid at the flight altitude (docs/model.md §1): square cells of side Δ over the
// scene's footprint, the ground-truth occupancy m_j of each cell, its free cells and the
// precomputed neighbour table of the four moves.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "drnsim/core/assert.h"
#include "drnsim/core/error.h"
#include "drnsim/scene/scene_spec.h"
#include "drnsim/scene/triangle_soup.h"

namespace drnsim::grid {

/// The four moves of a UAV, one cell each (docs/model.md §1).
enum class Action : uint8_t {
  kRight = 0,  ///< +x
  kLeft = 1,   ///< −x
  kUp = 2,     ///< +y
  kDown = 3,   ///< −y
};
inline constexpr int kNumActions = 4;

/// A cell's index: x + y · width, row 0 at the bottom (y = origin).
using CellId = int32_t;
inline constexpr CellId kNoCell = -1;

/// Immutable model: built once from the scene's triangle soup, then shared read-only across
/// threads (every method is const and thread-safe).
class NavigationGrid {
 public:
  /// Largest grid Build accepts (a guard against a Δ that is far too small for the scene):
  /// 4096 × 4096 cells, a 400 m square at 0.1 m. Building it takes ≈ 2 µs a cell (30 s for
  /// willowgarage at that count), and every cell costs ≈ 30 bytes here and more in a mission.
  static constexpr int64_t kMaxCells = int64_t{1} << 24;
  /// Relative slack when widening an extent to whole cells: ceil(q · (1 − kWidenSlack)) with
  /// q = extent / Δ, so that 10.0 / 0.5 gives 20 and a float-converted 1.1f / 0.1 gives 11
  /// (float vertex coordinates carry ≈ 6e-8 relative error). At most 1e-6 × the extent is
  /// left outside the grid.
  static constexpr double kWidenSlack = 1e-6;

  /// An empty grid (no cells); use Build.
  NavigationGrid() = default;

  /// Builds the grid of `spec` over `soup` for a UAV of radius `uav_radius_m` (docs/model.md §1).
  /// A cell is occupied (m_j = 1) iff
  ///  - some triangle meets the interior of the cell's box [x0,x1]×[y0,y1]×[h−r, h+r]
  ///    (BoxTriangleOverlap: geometry that only touches the box, such as a wall face or a
  ///    zero-thickness wall lying on a cell boundary, does not occupy it), or
  ///  - the box lies inside a closed solid without any triangle entering it (a cell filled by
  ///    a wall box whose faces lie on the cell's boundaries, as plans are built): the rays
  ///    from a probe point of the cell along +x, −x, +y and −y all have a winding number ≥ 1.
  ///    Solids must be closed and outward-oriented (as plan extrusion and AddBox make them)
  ///    and may overlap; inward-facing closed surfaces (rooms) and open surfaces (lone quads,
  ///    window panes) do not fill cells, or
  ///  - its x–y rectangle lies outside the soup's x–y bounding box (sharing at most its
  ///    border): cells outside the scene are occupied.
  ///
  /// Footprint: the origin is `spec.bounds_min_m`, else the soup's x–y minimum corner rounded
  /// to the nearest multiple of `spec.bounds_snap_m` (when > 0); the far corner is
  /// `spec.bounds_max_m`, else the soup's x–y maximum corner rounded the same way, widened to
  /// whole cells (see kWidenSlack). Rounding may leave up to bounds_snap_m / 2 of geometry
  /// outside the grid's rectangle.
  ///
  /// Throws InputError (naming `spec.ref`'s file, line and key) when cell_m is not > 0, the
  /// altitude or a bound is not finite, bounds_min ≥ bounds_max in x or y, uav_radius_m is
  /// not > 0, the footprint is empty (no bounds and no geometry) or the grid would have more
  /// than kMaxCells cells.
  static NavigationGrid Build(const scene::TriangleSoup& soup, const scene::GridSpec& spec,
                              double uav_radius_m);

  int width() const { return width_; }
  int height() const { return height_; }
  int num_cells() const { return width_ * height_; }
  double cell_m() const { return cell_m_; }
  double altitude_m() const { return altitude_m_; }
  double uav_radius_m() const { return uav_radius_m_; }
  /// Lower-left corner of cell (0, 0), metres.
  Eigen::Vector2d origin_m() const { return origin_m_; }

  /// Whether `c` names a cell of this grid.
  bool valid(CellId c) const { return c >= 0 && c < num_cells(); }
  /// The cell at column x, row y; kNoCell outside the grid.
  CellId Id(int x, int y) const {
    return x >= 0 && x < width_ && y >= 0 && y < height_ ? x + y * width_ : kNoCell;
  }
  /// (column x, row y) of a valid cell.
  Eigen::Vector2i Coords(CellId c) const {
    DRNSIM_ASSERT(valid(c));
    return {c % width_, c / width_};
  }
  /// Centre of a valid cell's box, z = the flight altitude.
  Eigen::Vector3d Centre_m(CellId c) const;
  /// The cell containing (x_m, y_m) (cells are half-open [x0, x1) × [y0, y1)); kNoCell
  /// outside the grid.
  CellId CellAt(double x_m, double y_m) const;

  /// Ground truth m_j of a valid cell.
  bool occupied(CellId c) const {
    DRNSIM_ASSERT(valid(c));
    return occupancy_[static_cast<size_t>(c)] != 0;
  }
  /// m_j for every cell (0 or 1), indexed by CellId: row-major from row 0 (bottom).
  const std::vector<uint8_t>& occupancy() const { return occupancy_; }
  /// The free cells, ascending ids.
  const std::vector<CellId>& free_cells() const { return free_cells_; }

  /// The cell one move away from a valid cell; kNoCell past the grid edge (whether or not
  /// the target is occupied — that is the caller's concern).
  CellId Neighbour(CellId c, Action a) const {
    DRNSIM_ASSERT(valid(c));
    return neighbours_[static_cast<size_t>(c) * kNumActions + static_cast<size_t>(a)];
  }

  /// The box whose overlap with geometry defines m_j: [x0,x1]×[y0,y1]×[h−r, h+r].
  scene::Aabb CellBox(CellId c) const;

 private:
  /// m_j = 1 for cells whose box some triangle enters (BoxTriangleOverlap).
  void MarkSurfaces(const scene::TriangleSoup& soup, const std::vector<Eigen::Vector3d>& vertices);
  /// m_j = 1 for cells inside closed, outward-oriented solids (see Build).
  void MarkSolids(const scene::TriangleSoup& soup, const std::vector<Eigen::Vector3d>& vertices);

  int width_ = 0;
  int height_ = 0;
  double cell_m_ = 0.0;
  double altitude_m_ = 0.0;
  /// Touching tolerance of this grid (m): kBoxTriangleTouchTolerance_m plus the rounding of
  /// float vertex coordinates at the scene's scale, so that a face meant to lie on a cell
  /// boundary (a plan's wall at origin + kΔ) but rounded a fraction of an ulp into the
  /// neighbour still counts as touching it.
  double touch_tolerance_m_ = 0.0;
  double uav_radius_m_ = 0.0;
  Eigen::Vector2d origin_m_{0.0, 0.0};
  std::vector<uint8_t> occupancy_;
  std::vector<CellId> free_cells_;
  std::vector<CellId> neighbours_;  ///< kNumActions per cell
};

}  // namespace drnsim::grid
