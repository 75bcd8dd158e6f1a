// Gazebo SDF worlds into the soup through libsdformat (docs/scene-format.md,
// "geometry.sdf_world"): includes resolved against model paths, poses composed world ← model ←
// link ← collision/visual, primitives tessellated, meshes through ImportMesh. SDFormat stays
// out of this header: it is a PRIVATE dependency of the scene module.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "drnsim/scene/geometry_report.h"
#include "drnsim/scene/scene_spec.h"
#include "drnsim/scene/triangle_soup.h"

namespace drnsim::scene {

/// Sides of a tessellated cylinder and slices of a sphere (stacks: half as many): the chord of
/// a 32-gon is within 0.5 % of the radius, far below a grid cell for furniture and pillars.
inline constexpr int kSdfRoundSides = 32;

struct SdfImportOptions {
  /// false: mesh geometries are resolved but not read (the scene fuzzer: an assimp import per
  /// input would be far too slow); primitives are still tessellated.
  bool import_meshes = true;
  /// Folders searched after `model_paths`; absent = $GAZEBO_MODEL_PATH (':'-separated).
  std::optional<std::vector<std::string>> env_model_paths;
};

/// The folders `model://` resolves in, in order: `source.model_paths`, then $GAZEBO_MODEL_PATH.
std::vector<std::string> SdfModelPaths(const SdfWorldSource& source,
                                       const SdfImportOptions& options = {});

/// Appends the world's geometry to `soup`; returns the number of triangles added. A URI that
/// cannot be resolved (a Fuel URL offline, a missing model) and an unsupported geometry are
/// warnings in `report` (never a download); an SDF file libsdformat refuses, a bad size or
/// pose, and a world without a single triangle are InputErrors naming the file and key.
size_t ImportSdfWorld(const SdfWorldSource& source, TriangleSoup& soup, GeometryReport& report,
                      const SdfImportOptions& options = {});

}  // namespace drnsim::scene
