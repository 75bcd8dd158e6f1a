// What the import did to each mesh (unit, up axis, and why) and the warnings it found, so that
// `drnsim scene info` can show them (docs/scene-format.md, "Up axis and units").
#pragma once

#include <string>
#include <vector>

#include "drnsim/scene/triangle_soup.h"

namespace drnsim::scene {

/// One imported mesh file: what was applied to it, and why.
struct MeshImportInfo {
  std::string path;         ///< the mesh file
  std::string key;          ///< the scene key that names it ("geometry.meshes[0].file")
  std::string up_axis_key;  ///< the scene key that overrides its up axis
  double unit_m = 1.0;      ///< metres per file unit applied: the file's unit × unit_scale
  std::string unit_why;     ///< "COLLADA <unit meter=\"0.0254\">", "no unit in the format", …
  char up_axis = 'z';       ///< the file's up axis as read: 'x', 'y' or 'z'
  std::string up_why;       ///< "COLLADA <up_axis>Z_UP</up_axis>", "scene: up_axis: z", …
  size_t triangles = 0;     ///< triangles kept
  Aabb bounds;              ///< of those triangles, in the scene (metres, z up)
};

/// Everything BuildGeometry tells besides the soup.
struct GeometryReport {
  std::vector<MeshImportInfo> meshes;  ///< geometry.meshes in order, then the SDF world's meshes
  std::vector<std::string> warnings;   ///< each one line, without a "warning:" prefix
  size_t sdf_triangles = 0;            ///< triangles of the SDF world (meshes and primitives)
  size_t sdf_primitives = 0;           ///< box, cylinder, sphere and plane shapes tessellated
};

/// The side-view check of docs/scene-format.md ("Up axis and units"): a building read with
/// the wrong up axis stands on its side, taller than it is wide or deep, or so thin in one
/// horizontal direction that the grid has fewer than 3 cells across it. Returns the warning
/// (naming `up_axis_key`), or "" when `bounds` looks like a floor plan.
std::string SideViewWarning(const std::string& what, const Aabb& bounds, double cell_m,
                            const std::string& up_axis_key);

}  // namespace drnsim::scene
