#include "drnsim/learning/reward.h"

#include <fmt/format.h>

#include <cmath>

#include "drnsim/core/error.h"

namespace drnsim::learning {

void RewardParams::Validate() const {
  const std::pair<const char*, double> fields[] = {
      {"eta", eta}, {"xi1", xi1}, {"xi2", xi2}, {"obstacle_penalty", obstacle_penalty}};
  for (const auto& [key, v] : fields) {
    if (!std::isfinite(v)) ThrowInputError("", 0, key, fmt::format("{}", v), "a finite number");
  }
}

}  // namespace drnsim::learning
