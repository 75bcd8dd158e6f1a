#include "drnsim/grid/traversability.h"

#include <cmath>

#include "drnsim/core/error.h"

namespace drnsim::grid {
namespace {

Action Opposite(Action a) {
  switch (a) {
    case Action::kRight:
      return Action::kLeft;
    case Action::kLeft:
      return Action::kRight;
    case Action::kUp:
      return Action::kDown;
    case Action::kDown:
      return Action::kUp;
  }
  return a;  // unreachable
}

size_t Slot(CellId c, Action a) {
  return static_cast<size_t>(c) * kNumActions + static_cast<size_t>(a);
}

}  // namespace

Traversability::Traversability(const NavigationGrid& grid, const physics::CollisionWorld& world,
                               double uav_radius_m)
    : num_cells_(grid.num_cells()), uav_radius_m_(uav_radius_m) {
  DRNSIM_DEMAND(std::isfinite(uav_radius_m) && uav_radius_m > 0);
  // Everything starts blocked; only moves between two free cells can open.
  blocked_.assign(static_cast<size_t>(num_cells_) * kNumActions, 1);
  for (CellId c : grid.free_cells()) {
    // +x and +y reach the higher cell id: sweep those, mirror the answer to the neighbour.
    for (Action a : {Action::kRight, Action::kUp}) {
      const CellId n = grid.Neighbour(c, a);
      if (n == kNoCell || grid.occupied(n)) continue;
      const bool hit = world.Sweep(grid.Centre_m(c), grid.Centre_m(n), uav_radius_m).hit;
      blocked_[Slot(c, a)] = hit ? 1 : 0;
      blocked_[Slot(n, Opposite(a))] = hit ? 1 : 0;
      if (hit) num_blocked_between_free_ += 2;
    }
  }
}

bool Traversability::IsBlocked(CellId c, Action a) const {
  DRNSIM_DEMAND(c >= 0 && c < num_cells_);
  DRNSIM_DEMAND(static_cast<int>(a) < kNumActions);
  return blocked_[Slot(c, a)] != 0;
}

}  // namespace drnsim::grid
