#include "drnsim/grid/move_resolution.h"

#include "drnsim/core/error.h"

namespace drnsim::grid {

int ResolvedMoves::num_refused() const {
  int n = 0;
  for (size_t i = 0; i < outcomes.size(); ++i) n += refused(i) ? 1 : 0;
  return n;
}

ResolvedMoves ResolveMoves(std::span<const CellId> current, std::span<const CellId> desired) {
  ResolvedMoves out;
  ResolveMoves(current, desired, out);
  return out;
}

void ResolveMoves(std::span<const CellId> current, std::span<const CellId> desired,
                  ResolvedMoves& out) {
  const size_t m = current.size();
  DRNSIM_DEMAND(desired.size() == m);
  for (size_t i = 0; i < m; ++i) {
    DRNSIM_DEMAND(current[i] >= 0 && desired[i] >= 0);
    for (size_t j = 0; j < i; ++j) DRNSIM_DEMAND(current[i] != current[j]);
  }
  out.cells.assign(current.begin(), current.end());
  out.outcomes.assign(m, MoveOutcome::kStayed);
  auto held_by_other = [&](size_t i, CellId cell) {
    for (size_t j = 0; j < m; ++j)
      if (j != i && current[j] == cell) return true;
    return false;
  };
  for (size_t i = 0; i < m; ++i) {  // rule 2: index order
    if (desired[i] == current[i]) continue;
    if (held_by_other(i, desired[i])) {  // rule 1
      out.outcomes[i] = MoveOutcome::kRefusedCellHeld;
      continue;
    }
    bool claimed = false;
    for (size_t j = 0; j < i; ++j)
      claimed = claimed || (out.outcomes[j] == MoveOutcome::kMoved && out.cells[j] == desired[i]);
    if (claimed) {
      out.outcomes[i] = MoveOutcome::kRefusedCellClaimed;
      continue;
    }
    out.outcomes[i] = MoveOutcome::kMoved;
    out.cells[i] = desired[i];
  }
  // Rule 3's claim, checked: distinct end cells, no swaps.
  for (size_t i = 0; i < m; ++i)
    for (size_t j = 0; j < i; ++j) {
      DRNSIM_DEMAND(out.cells[i] != out.cells[j]);
      DRNSIM_DEMAND(!(out.cells[i] == current[j] && out.cells[j] == current[i]));
    }
}

}  // namespace drnsim::grid
