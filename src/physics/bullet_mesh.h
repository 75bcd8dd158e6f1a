// Private to the physics module: the one Bullet copy of the scene's triangle soup that both
// CollisionWorld (sweeps) and FlightWorld (dynamics) build, so that Bullet's triangle i is
// always the soup's triangle i; and the Eigen ↔ Bullet vector conversions both use.
#pragma once

#include <btBulletCollisionCommon.h>

#include <Eigen/Core>
#include <memory>

#include "drnsim/scene/triangle_soup.h"

namespace drnsim::physics {

inline btVector3 ToBt(const Eigen::Vector3d& v) {
  return btVector3(static_cast<btScalar>(v.x()), static_cast<btScalar>(v.y()),
                   static_cast<btScalar>(v.z()));
}
inline Eigen::Vector3d ToEigen(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

/// An indexed btTriangleMesh of `soup` (32-bit indices, 3-component vertices).
inline std::unique_ptr<btTriangleMesh> BuildBulletMesh(const scene::TriangleSoup& soup) {
  auto mesh = std::make_unique<btTriangleMesh>(/*use32bitIndices=*/true,
                                               /*use4componentVertices=*/false);
  mesh->preallocateVertices(static_cast<int>(soup.num_vertices()));
  mesh->preallocateIndices(static_cast<int>(3 * soup.num_triangles()));
  for (const auto& v : soup.vertices) mesh->findOrAddVertex(btVector3(v.x(), v.y(), v.z()), false);
  for (const auto& t : soup.triangles)
    mesh->addTriangleIndices(static_cast<int>(t[0]), static_cast<int>(t[1]),
                             static_cast<int>(t[2]));
  return mesh;
}

}  // namespace drnsim::physics
