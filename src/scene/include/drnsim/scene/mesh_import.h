// assimp import into the soup: metres, z up, node transforms applied, degenerate triangles
// dropped (docs/scene-format.md, "meshes").
#pragma once

#include "drnsim/scene/scene_spec.h"
#include "drnsim/scene/triangle_soup.h"

namespace drnsim::scene {

/// Imports one mesh file and appends its triangles to `soup` with `mesh.material`.
/// Returns the number of triangles added. Throws InputError naming the file and key.
size_t ImportMesh(const MeshSource& mesh, TriangleSoup& soup);

}  // namespace drnsim::scene
