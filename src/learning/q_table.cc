#include "drnsim/learning/q_table.h"

#include <algorithm>
#include <limits>

namespace drnsim::learning {

QTable::QTable(int num_tasks, int num_states) : num_tasks_(num_tasks), num_states_(num_states) {
  DRNSIM_DEMAND(num_tasks >= 1 && num_states >= 1);
  values_.assign(static_cast<size_t>(num_tasks) * static_cast<size_t>(num_states) * kNumActions,
                 0.0);
}

double QTable::MaxQ(TaskId task, StateId state) const {
  const auto r = row(task, state);
  double m = r[0];
  for (int a = 1; a < kNumActions; ++a) m = std::max(m, r[a]);
  return m;
}

double QTable::MaxQ(TaskId task, StateId state, ActionMask allowed) const {
  const auto r = row(task, state);
  double m = -std::numeric_limits<double>::infinity();
  for (int a = 0; a < kNumActions; ++a) {
    if (Allowed(allowed, a)) m = std::max(m, r[a]);
  }
  return m;
}

void QTable::SetZero() { std::fill(values_.begin(), values_.end(), 0.0); }

}  // namespace drnsim::learning
