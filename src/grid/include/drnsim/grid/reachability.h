// Which free cells the UAVs can reach (docs/grid.md, "Reachability"): the free cells split into
// the connected components of the move graph — two free cells are joined when the move between
// them is not blocked (traversability.h; the table is symmetric, so components are well defined)
// — and a cell is reachable when its component holds a UAV start. A target in a component
// without a start can never be found by flying to it; a house's outdoor cells or a sealed
// pocket of a hospital floor are such components.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "drnsim/grid/navigation_grid.h"
#include "drnsim/grid/traversability.h"

namespace drnsim::grid {

/// A component index per cell; immutable once computed.
struct Reachability {
  static constexpr int32_t kNoComponent = -1;
  /// Per CellId: the component of a free cell (0, 1, … in order of each component's lowest
  /// cell id), kNoComponent for an occupied cell.
  std::vector<int32_t> component;
  std::vector<int32_t> component_size;  ///< free cells per component
  /// Per component: 1 when it holds one of the starts given to ComputeReachability.
  std::vector<uint8_t> component_has_start;
  int num_reachable = 0;    ///< free cells in components with a start
  int num_unreachable = 0;  ///< the other free cells

  int num_components() const { return static_cast<int>(component_size.size()); }
  /// Whether free cell `c` lies in a component holding a start (false for occupied cells).
  bool reachable(CellId c) const {
    const int32_t k = component[static_cast<size_t>(c)];
    return k != kNoComponent && component_has_start[static_cast<size_t>(k)] != 0;
  }
  /// Whether a UAV starting at free cell `from` can fly to free cell `to`.
  bool Connected(CellId from, CellId to) const {
    const int32_t k = component[static_cast<size_t>(from)];
    return k != kNoComponent && k == component[static_cast<size_t>(to)];
  }
};

/// Per CellId, the fewest moves from the nearest of `sources` (free cells) to the cell along open
/// moves (breadth-first search); −1 for occupied cells and cells no source reaches. A mission
/// whose K is below a target's distance from every start can never find it in one episode.
std::vector<int32_t> MoveDistances(const NavigationGrid& grid, const Traversability& moves,
                                   std::span<const CellId> sources);

/// Components of `grid`'s free cells under `moves`, and which of them hold one of `starts`
/// (free cells of the grid). O(cells).
Reachability ComputeReachability(const NavigationGrid& grid, const Traversability& moves,
                                 std::span<const CellId> starts);

}  // namespace drnsim::grid
