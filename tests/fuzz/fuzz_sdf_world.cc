// libFuzzer target: an arbitrary SDF world file through libsdformat and drnsim's SDF import
// (src/scene/sdf_import.cc): includes resolved in a model folder of one small model
// (model://thing; the TurtleBot3 house's 186 KB model takes seconds under the sanitizers), poses
// composed, primitives tessellated and the soup's invariants checked. Mesh geometries are
// resolved but not imported (an assimp import per input would be far too slow; the mesh
// reader is fuzzed through the scene files' own path). An InputError (bad SDF, no triangle)
// is a normal outcome; a crash, a hang or any other exception is a bug. docs/fuzzing.md.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "drnsim/scene/sdf_import.h"
#include "fuzz_support.h"

namespace {

// TMP/models/thing: a box model for model:// includes to find.
const std::string& ModelDir() {
  static const std::string dir = [] {
    const auto d = drnsim::fuzz::TempDir() / "models";
    std::filesystem::create_directories(d / "thing");
    drnsim::fuzz::WriteFile(d / "thing" / "model.config",
                            "<?xml version='1.0'?><model><name>thing</name>"
                            "<sdf version='1.8'>model.sdf</sdf></model>\n");
    drnsim::fuzz::WriteFile(
        d / "thing" / "model.sdf",
        "<?xml version='1.0'?><sdf version='1.8'><model name='thing'><static>true</static>"
        "<link name='l'><pose>0 0 0.5 0 0 0.3</pose><collision name='c'><geometry><box>"
        "<size>1 2 1</size></box></geometry></collision></link></model></sdf>\n");
    return d.string();
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  drnsim::fuzz::Run([&] {
    const auto path = drnsim::fuzz::TempDir() / "fuzz.world";
    drnsim::fuzz::WriteFile(path, text);
    drnsim::scene::SdfWorldSource src;
    src.path = path.string();
    src.model_paths = {ModelDir()};
    src.ref = {"fuzz.yaml", 1, "geometry.sdf_world"};
    drnsim::scene::SdfImportOptions options;
    options.import_meshes = false;
    options.env_model_paths = std::vector<std::string>{};  // not the machine's
    drnsim::scene::TriangleSoup soup;
    soup.InternMaterial("default");
    drnsim::scene::GeometryReport report;
    drnsim::scene::ImportSdfWorld(src, soup, report, options);
    soup.CheckInvariants();
  });
  return 0;
}
