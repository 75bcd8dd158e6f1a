#include "drnsim/scene/mesh_export.h"

#include <fmt/format.h>

#include <sstream>

#include "drnsim/core/io.h"

namespace drnsim::scene {

std::string ObjText(const TriangleSoup& soup, const std::string& header_comment) {
  std::string out;
  std::istringstream comment(header_comment);
  for (std::string line; std::getline(comment, line);) out += "# " + line + "\n";
  // Shortest round-trip float formatting keeps plan coordinates (0.5, 9.5, ...) exact.
  for (const auto& v : soup.vertices) out += fmt::format("v {} {} {}\n", v.x(), v.y(), v.z());
  for (size_t m = 0; m < soup.material_names.size(); ++m) {
    bool any = false;
    for (size_t t = 0; t < soup.num_triangles(); ++t) {
      if (soup.triangle_material[t] != m) continue;
      if (!any) out += fmt::format("usemtl {}\n", soup.material_names[m]);
      any = true;
      const auto& tri = soup.triangles[t];
      out += fmt::format("f {} {} {}\n", tri[0] + 1, tri[1] + 1, tri[2] + 1);
    }
  }
  return out;
}

void WriteObj(const TriangleSoup& soup, const std::string& path,
              const std::string& header_comment) {
  WriteFileAtomic(path, ObjText(soup, header_comment));
}

}  // namespace drnsim::scene
