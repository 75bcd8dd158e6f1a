#include "drnsim/grid/reachability.h"

#include <deque>

#include "drnsim/core/assert.h"

namespace drnsim::grid {

std::vector<int32_t> MoveDistances(const NavigationGrid& grid, const Traversability& moves,
                                   std::span<const CellId> sources) {
  DRNSIM_DEMAND(moves.num_cells() == grid.num_cells());
  std::vector<int32_t> steps(static_cast<size_t>(grid.num_cells()), -1);
  std::deque<CellId> queue;
  for (const CellId s : sources) {
    DRNSIM_DEMAND(grid.valid(s) && !grid.occupied(s));
    if (steps[static_cast<size_t>(s)] == 0) continue;
    steps[static_cast<size_t>(s)] = 0;
    queue.push_back(s);
  }
  while (!queue.empty()) {
    const CellId c = queue.front();
    queue.pop_front();
    for (int a = 0; a < kNumActions; ++a) {
      const auto action = static_cast<Action>(a);
      if (moves.IsBlocked(c, action)) continue;
      const CellId n = grid.Neighbour(c, action);
      if (steps[static_cast<size_t>(n)] >= 0) continue;
      steps[static_cast<size_t>(n)] = steps[static_cast<size_t>(c)] + 1;
      queue.push_back(n);
    }
  }
  return steps;
}

Reachability ComputeReachability(const NavigationGrid& grid, const Traversability& moves,
                                 std::span<const CellId> starts) {
  DRNSIM_DEMAND(moves.num_cells() == grid.num_cells());
  Reachability r;
  r.component.assign(static_cast<size_t>(grid.num_cells()), Reachability::kNoComponent);
  std::vector<CellId> frontier;
  for (const CellId seed : grid.free_cells()) {
    if (r.component[static_cast<size_t>(seed)] != Reachability::kNoComponent) continue;
    const auto k = static_cast<int32_t>(r.component_size.size());
    int32_t size = 0;
    frontier.assign(1, seed);
    r.component[static_cast<size_t>(seed)] = k;
    while (!frontier.empty()) {
      const CellId c = frontier.back();
      frontier.pop_back();
      ++size;
      for (int a = 0; a < kNumActions; ++a) {
        const auto action = static_cast<Action>(a);
        if (moves.IsBlocked(c, action)) continue;  // grid edge, occupied or swept into geometry
        const CellId n = grid.Neighbour(c, action);
        if (r.component[static_cast<size_t>(n)] != Reachability::kNoComponent) continue;
        r.component[static_cast<size_t>(n)] = k;
        frontier.push_back(n);
      }
    }
    r.component_size.push_back(size);
  }
  r.component_has_start.assign(r.component_size.size(), 0);
  for (const CellId s : starts) {
    DRNSIM_DEMAND(grid.valid(s) && !grid.occupied(s));
    r.component_has_start[static_cast<size_t>(r.component[static_cast<size_t>(s)])] = 1;
  }
  for (size_t k = 0; k < r.component_size.size(); ++k)
    (r.component_has_start[k] ? r.num_reachable : r.num_unreachable) += r.component_size[k];
  return r;
}

}  // namespace drnsim::grid
