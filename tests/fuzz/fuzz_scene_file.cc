// libFuzzer target: the scene-file reader (src/scene, ParseSceneString) on arbitrary YAML,
// then the geometry of its inline or file ASCII plans (ParseAsciiPlan + ExtrudePlan through
// BuildGeometry, with the soup's invariants checked). Meshes, SDF worlds and ROS maps are
// parsed as entries but not imported: a mesh import per input would be far too slow (SDF
// worlds have their own target, fuzz_sdf_world). The scene file
// sits in TMP/scenes/ with TMP/assets a link to the repository's assets/, so the relative
// paths of the shipped scenes (../assets/...) resolve as in scenes/. docs/fuzzing.md.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>

#include "drnsim/scene/scene_file.h"
#include "fuzz_support.h"

namespace {

const std::filesystem::path& ScenesDir() {
  static const std::filesystem::path dir = [] {
    const auto& tmp = drnsim::fuzz::TempDir();
    std::filesystem::create_directory(tmp / "scenes");
    std::filesystem::create_directory_symlink(DRNSIM_SOURCE_DIR "/assets", tmp / "assets");
    return tmp / "scenes";
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  drnsim::fuzz::Run([&] {
    const auto& dir = ScenesDir();
    drnsim::scene::SceneSpec spec =
        drnsim::scene::ParseSceneString(text, (dir / "scene.yaml").string(), dir.string());
    spec.meshes.clear();
    spec.sdf_world.reset();  // its import is fuzz_sdf_world's (seconds per input here)
    std::erase_if(spec.plans, [](const drnsim::scene::PlanSource& p) {
      return p.kind != drnsim::scene::PlanSource::Kind::kAscii;
    });
    if (!spec.plans.empty()) drnsim::scene::BuildGeometry(spec);
  });
  return 0;
}
