#include "drnsim/scene/scene_spec.h"

#include "drnsim/core/error.h"

namespace drnsim::scene {

const MaterialSpec& SceneSpec::Material(const std::string& material_name) const {
  const MaterialSpec* fallback = nullptr;
  for (const auto& m : materials) {
    if (m.name == material_name) return m;
    if (m.name == "default") fallback = &m;
  }
  DRNSIM_DEMAND(fallback != nullptr);
  return *fallback;
}

}  // namespace drnsim::scene
