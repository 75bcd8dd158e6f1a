// Writes a soup as a Wavefront OBJ (one group per material), so plan-made scenes can ship as
// meshes that go through the full assimp → Embree → Bullet path (spec §2).
#pragma once

#include <string>

#include "drnsim/scene/triangle_soup.h"

namespace drnsim::scene {

/// OBJ text of `soup`: vertices in metres, z up, faces grouped by `usemtl <material>`.
std::string ObjText(const TriangleSoup& soup, const std::string& header_comment);
/// ObjText written atomically to `path`.
void WriteObj(const TriangleSoup& soup, const std::string& path, const std::string& header_comment);

}  // namespace drnsim::scene
