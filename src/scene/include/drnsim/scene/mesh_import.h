// assimp import into the soup: metres, z up, node transforms applied, degenerate triangles
// dropped (docs/scene-format.md, "meshes").
#pragma once

#include "drnsim/scene/geometry_report.h"
#include "drnsim/scene/scene_spec.h"
#include "drnsim/scene/triangle_soup.h"

namespace drnsim::scene {

/// Imports one mesh file and appends its triangles to `soup` with `mesh.material`.
/// Returns the number of triangles added. Throws InputError naming the file and key when the
/// mesh cannot be read, when a file it opens is not a regular file of at most
/// kMaxMeshFileBytes (core/io.h), when the file's unit is not positive and finite, or when a
/// vertex, in metres in the scene, is not finite or farther than kMaxCoordinate_m from the
/// origin.
/// `info`, when given, receives the unit and up axis applied and why (geometry_report.h).
size_t ImportMesh(const MeshSource& mesh, TriangleSoup& soup, MeshImportInfo* info = nullptr);

}  // namespace drnsim::scene
