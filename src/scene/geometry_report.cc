#include "drnsim/scene/geometry_report.h"

#include <fmt/format.h>

namespace drnsim::scene {

std::string SideViewWarning(const std::string& what, const Aabb& bounds, double cell_m,
                            const std::string& up_axis_key) {
  if (bounds.empty()) return "";
  const Eigen::Vector3d e = bounds.extent();
  const char* why = nullptr;
  std::string detail;
  // docs/scene-format.md, "Up axis and units": a floor plan is wider and deeper than it is
  // tall; a building on its side is not, or is a sliver a few cells thin.
  if (e.z() > e.x() && e.z() > e.y()) {
    why = "taller than it is wide and deep";
  } else if (e.x() < 3 * cell_m || e.y() < 3 * cell_m) {
    why = "under 3 grid cells across in one horizontal direction";
  }
  if (!why) return "";
  return fmt::format(
      "{} looks like a side view ({}: extent {:.3f} x {:.3f} x {:.3f} m, grid cells of {} m): "
      "check its up axis, key '{}' (y or z)",
      what, why, e.x(), e.y(), e.z(), cell_m, up_axis_key);
}

}  // namespace drnsim::scene
