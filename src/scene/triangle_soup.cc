#include "drnsim/scene/triangle_soup.h"

#include <Eigen/Geometry>

#include "drnsim/core/error.h"

namespace drnsim::scene {

Aabb TriangleSoup::Bounds() const {
  Aabb box;
  for (const auto& t : triangles)
    for (uint32_t i : t) box.Extend(vertices[i].cast<double>());
  return box;
}

MaterialId TriangleSoup::InternMaterial(const std::string& name) {
  for (size_t i = 0; i < material_names.size(); ++i)
    if (material_names[i] == name) return static_cast<MaterialId>(i);
  DRNSIM_DEMAND(material_names.size() < 65535);
  material_names.push_back(name);
  return static_cast<MaterialId>(material_names.size() - 1);
}

double TriangleDoubleArea(const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                          const Eigen::Vector3f& c) {
  Eigen::Vector3d ab = (b - a).cast<double>(), ac = (c - a).cast<double>();
  return ab.cross(ac).norm();
}

bool TriangleSoup::AddTriangle(const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                               const Eigen::Vector3f& c, MaterialId material, double min_area_m2) {
  if (0.5 * TriangleDoubleArea(a, b, c) <= min_area_m2) return false;
  DRNSIM_DEMAND(material < material_names.size());
  uint32_t base = static_cast<uint32_t>(vertices.size());
  vertices.push_back(a);
  vertices.push_back(b);
  vertices.push_back(c);
  triangles.push_back({base, base + 1, base + 2});
  triangle_material.push_back(material);
  return true;
}

void TriangleSoup::AddQuad(const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                           const Eigen::Vector3f& c, const Eigen::Vector3f& d,
                           MaterialId material) {
  DRNSIM_DEMAND(material < material_names.size());
  uint32_t base = static_cast<uint32_t>(vertices.size());
  vertices.insert(vertices.end(), {a, b, c, d});
  triangles.push_back({base, base + 1, base + 2});
  triangles.push_back({base, base + 2, base + 3});
  triangle_material.push_back(material);
  triangle_material.push_back(material);
}

void TriangleSoup::AddBox(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi,
                          MaterialId material) {
  auto P = [&](int i) {
    return Eigen::Vector3f(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(),
                           i & 4 ? hi.z() : lo.z());
  };
  // Faces with outward normals (counter-clockwise seen from outside).
  AddQuad(P(0), P(2), P(3), P(1), material);  // z-
  AddQuad(P(4), P(5), P(7), P(6), material);  // z+
  AddQuad(P(0), P(1), P(5), P(4), material);  // y-
  AddQuad(P(2), P(6), P(7), P(3), material);  // y+
  AddQuad(P(0), P(4), P(6), P(2), material);  // x-
  AddQuad(P(1), P(3), P(7), P(5), material);  // x+
}

void TriangleSoup::Append(const TriangleSoup& other) {
  std::vector<MaterialId> remap;
  for (const auto& n : other.material_names) remap.push_back(InternMaterial(n));
  uint32_t base = static_cast<uint32_t>(vertices.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  for (size_t t = 0; t < other.triangles.size(); ++t) {
    const auto& tri = other.triangles[t];
    triangles.push_back({tri[0] + base, tri[1] + base, tri[2] + base});
    triangle_material.push_back(remap[other.triangle_material[t]]);
  }
}

void TriangleSoup::CheckInvariants() const {
  DRNSIM_DEMAND(triangles.size() == triangle_material.size());
  for (const auto& t : triangles)
    for (uint32_t i : t) DRNSIM_DEMAND(i < vertices.size());
  for (MaterialId m : triangle_material) DRNSIM_DEMAND(m < material_names.size());
}

}  // namespace drnsim::scene
