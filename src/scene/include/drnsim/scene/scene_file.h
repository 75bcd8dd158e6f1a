// Scene files: strict YAML → SceneSpec → TriangleSoup. Every key is documented in
// docs/scene-format.md; unknown keys, wrong types and bad values are InputErrors that name
// the file, the line, the key, the value and what was expected.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "drnsim/scene/geometry_report.h"
#include "drnsim/scene/scene_spec.h"
#include "drnsim/scene/triangle_soup.h"

namespace drnsim::scene {

/// A parsed scene with its imported geometry. Immutable once built (the model, not state).
struct Scene {
  SceneSpec spec;
  TriangleSoup soup;
  GeometryReport report;  ///< per mesh: unit and up axis applied, and why; warnings
};

/// Parses a scene file (no import). Relative paths resolve against the file's folder.
SceneSpec ParseSceneFile(const std::string& path);
/// Parses scene YAML held in memory; `file` names it in messages, `base_dir` resolves paths.
SceneSpec ParseSceneString(const std::string& yaml, const std::string& file,
                           const std::string& base_dir);

/// Imports every mesh and the SDF world and extrudes every plan of `spec` into one soup. Throws
/// InputError for a missing or unreadable mesh or world and for empty geometry. Warnings (an
/// SDF include that cannot be resolved, a mesh that looks like a side view) go to stderr, one
/// line each, and into `report` with what was applied to each mesh.
TriangleSoup BuildGeometry(const SceneSpec& spec, GeometryReport* report = nullptr);

/// ParseSceneFile + BuildGeometry. `path_or_name` is a file, or the name of a scene shipped in
/// scenes/ (e.g. "paper-single", the default scene).
Scene LoadScene(const std::string& path_or_name);

/// A folder that may hold the built-in scenes (DIR/scenes/NAME.yaml, their meshes in
/// DIR/assets), and why it is searched.
struct DataDir {
  std::filesystem::path path;
  std::string origin;  ///< "$DRNSIM_DATA_DIR", "the install prefix of /usr/bin/drnsim", …
};

/// The folders searched for built-in scene names, in this order (docs/scene-format.md,
/// "Built-in scenes"): $DRNSIM_DATA_DIR when set; share/drnsim of the install prefix that holds
/// the running binary (the executable, or the Python extension), found from where the binary
/// is now, so a moved prefix still works; and the folder compiled into the library — the
/// source tree for the build tree's libraries, <prefix>/share/drnsim for the installed ones.
/// Listed whether or not they exist; a folder found twice is listed once.
std::vector<DataDir> DataDirs();

/// Resolves a built-in scene name ("paper-single") to its file in the first of DataDirs() that
/// has it; returns the argument if it names an existing file. Throws InputError listing the
/// built-in names and every folder searched otherwise.
std::string ResolveScenePath(const std::string& path_or_name);

/// A scene as result files store it (config.yaml's `scene`), so that it resolves from any
/// working directory: a file — relative to `base_dir` first (e.g. the folder of the config or
/// sweep file that names it), then to the working directory, or absolute — becomes its absolute
/// path; a built-in name stays a name. Throws InputError (ResolveScenePath's) for neither.
std::string SceneReference(const std::string& path_or_name, const std::string& base_dir = "");

/// The default scene's name (docs/model.md §2).
inline constexpr const char* kDefaultSceneName = "paper-single";

}  // namespace drnsim::scene
