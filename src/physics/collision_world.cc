#include "drnsim/physics/collision_world.h"

#include <btBulletCollisionCommon.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include "bullet_mesh.h"
#include "drnsim/core/error.h"

namespace drnsim::physics {

namespace {

btTransform Translation(const Eigen::Vector3d& p) {
  btTransform t;
  t.setIdentity();  // spheres do not rotate: identity basis everywhere
  t.setOrigin(ToBt(p));
  return t;
}

bool IsFinite(const Eigen::Vector3d& v) { return v.allFinite(); }

// Closest point to p on triangle abc (Ericson, Real-Time Collision Detection, §5.1.5), in double.
Eigen::Vector3d ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

// Finds the triangle closest to a sphere centre among those whose box overlaps the sphere's box.
// Lives on the caller's stack: one per query.
class ClosestTriangleCallback : public btTriangleCallback {
 public:
  explicit ClosestTriangleCallback(const Eigen::Vector3d& centre) : centre_(centre) {}
  void processTriangle(btVector3* triangle, int /*partId*/, int /*triangleIndex*/) override {
    const Eigen::Vector3d a = ToEigen(triangle[0]), b = ToEigen(triangle[1]),
                          c = ToEigen(triangle[2]);
    const Eigen::Vector3d q = ClosestPointOnTriangle(centre_, a, b, c);
    const double d = (centre_ - q).norm();
    if (d < distance_) {
      distance_ = d;
      point_ = q;
      face_normal_ = (b - a).cross(c - a);
    }
  }
  double distance() const { return distance_; }
  const Eigen::Vector3d& point() const { return point_; }
  const Eigen::Vector3d& face_normal() const { return face_normal_; }

 private:
  Eigen::Vector3d centre_;
  double distance_ = std::numeric_limits<double>::infinity();
  Eigen::Vector3d point_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d face_normal_ = Eigen::Vector3d::Zero();
};

}  // namespace

struct CollisionWorld::Impl {
  // ~Impl takes the objects out of the world first; members then go in reverse order.
  std::unique_ptr<btDefaultCollisionConfiguration> configuration;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<btCollisionWorld> world;
  std::unique_ptr<btTriangleMesh> mesh;                // null for an empty soup
  std::unique_ptr<btBvhTriangleMeshShape> mesh_shape;  // null for an empty soup
  std::unique_ptr<btCollisionObject> mesh_object;      // null for an empty soup
  std::vector<std::unique_ptr<btSphereShape>> uav_shapes;
  std::vector<std::unique_ptr<btCollisionObject>> uav_objects;
  std::vector<Eigen::Vector3d> uav_positions;  // in double, as given (Bullet keeps float)
  size_t num_triangles = 0;

  ~Impl() {
    if (world) {
      for (auto& o : uav_objects) world->removeCollisionObject(o.get());
      if (mesh_object) world->removeCollisionObject(mesh_object.get());
    }
  }

  // The triangle nearest to `centre` among those whose boxes meet the cube of half-side
  // `reach` around it (exact, in double). Read-only on the mesh: safe from several threads.
  ClosestTriangleCallback NearestTriangle(const Eigen::Vector3d& centre, double reach) const {
    ClosestTriangleCallback closest(centre);
    if (mesh_shape) {
      const Eigen::Vector3d pad = Eigen::Vector3d::Constant(reach);
      mesh_shape->processAllTriangles(&closest, ToBt(Eigen::Vector3d(centre - pad)),
                                      ToBt(Eigen::Vector3d(centre + pad)));
    }
    return closest;
  }
};

CollisionWorld::CollisionWorld(const scene::TriangleSoup& soup) : impl_(std::make_unique<Impl>()) {
  soup.CheckInvariants();
  Impl& m = *impl_;
  m.configuration = std::make_unique<btDefaultCollisionConfiguration>();
  m.dispatcher = std::make_unique<btCollisionDispatcher>(m.configuration.get());
  m.broadphase = std::make_unique<btDbvtBroadphase>();
  m.world = std::make_unique<btCollisionWorld>(m.dispatcher.get(), m.broadphase.get(),
                                               m.configuration.get());
  m.num_triangles = soup.num_triangles();
  if (soup.num_triangles() == 0) return;

  m.mesh = BuildBulletMesh(soup);  // Bullet's triangle i is the soup's triangle i
  m.mesh_shape = std::make_unique<btBvhTriangleMeshShape>(
      m.mesh.get(), /*useQuantizedAabbCompression=*/true, /*buildBvh=*/true);
  // No inflation of the geometry (see kMeshMargin_m): a sweep gives every triangle the mesh's
  // margin (btTriangleConvexcastCallback), so this is the margin the sweeps see.
  m.mesh_shape->setMargin(static_cast<btScalar>(kMeshMargin_m));

  m.mesh_object = std::make_unique<btCollisionObject>();
  m.mesh_object->setCollisionShape(m.mesh_shape.get());
  m.mesh_object->setWorldTransform(Translation(Eigen::Vector3d::Zero()));
  m.mesh_object->setCollisionFlags(btCollisionObject::CF_STATIC_OBJECT);
  m.mesh_object->setUserIndex(-1);  // the building
  // In the world for the dynamics to come; sweeps query it directly (see Sweep).
  m.world->addCollisionObject(m.mesh_object.get(), btBroadphaseProxy::StaticFilter,
                              btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter);
}

CollisionWorld::~CollisionWorld() = default;

size_t CollisionWorld::num_triangles() const { return impl_->num_triangles; }

SweepHit CollisionWorld::Sweep(const Eigen::Vector3d& from_m, const Eigen::Vector3d& to_m,
                               double radius_m) const {
  DRNSIM_DEMAND(IsFinite(from_m) && IsFinite(to_m));
  DRNSIM_DEMAND(std::isfinite(radius_m) && radius_m > 0);
  const Impl& m = *impl_;
  SweepHit result;
  if (!m.mesh_object) return result;

  const Eigen::Vector3d motion = to_m - from_m;
  const double length = motion.norm();

  // 1. Overlap of the start sphere, exact in double over the triangles near it.
  {
    const ClosestTriangleCallback closest = m.NearestTriangle(from_m, radius_m);
    if (closest.distance() < radius_m - kStartOverlapTolerance_m) {
      result.hit = true;
      result.fraction = 0.0;
      result.point_m = closest.point();
      Eigen::Vector3d n = from_m - closest.point();
      if (n.norm() > 1e-12) {
        n.normalize();
      } else {  // centre on the triangle: the face normal, facing against the motion
        n = closest.face_normal().normalized();
        if (length > 0 && n.dot(motion) > 0) n = -n;
      }
      result.normal = n;
      return result;
    }
  }
  // 2. Zero-length sweep: the overlap test was all there is to do.
  if (length < kMinSweepLength_m) return result;

  // 3. Bullet's convex cast against the one static object, without the broadphase (see the
  // thread-safety note in the header). Shape and callback are per call.
  btSphereShape sphere(static_cast<btScalar>(radius_m));
  const btTransform from = Translation(from_m), to = Translation(to_m);
  btCollisionWorld::ClosestConvexResultCallback callback(from.getOrigin(), to.getOrigin());
  btCollisionWorld::objectQuerySingle(&sphere, from, to, m.mesh_object.get(), m.mesh_shape.get(),
                                      m.mesh_object->getWorldTransform(), callback,
                                      /*allowedPenetration=*/0);
  if (!callback.hasHit()) return result;
  result.hit = true;
  result.fraction = std::clamp(static_cast<double>(callback.m_closestHitFraction), 0.0, 1.0);
  result.point_m = ToEigen(callback.m_hitPointWorld);
  Eigen::Vector3d n = ToEigen(callback.m_hitNormalWorld);
  result.normal =
      n.norm() > 0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d(-motion / length);
  return result;
}

int CollisionWorld::AddUav(const Eigen::Vector3d& position_m, double radius_m) {
  DRNSIM_DEMAND(IsFinite(position_m));
  DRNSIM_DEMAND(std::isfinite(radius_m) && radius_m > 0);
  Impl& m = *impl_;
  const int index = static_cast<int>(m.uav_objects.size());
  auto shape = std::make_unique<btSphereShape>(static_cast<btScalar>(radius_m));
  auto object = std::make_unique<btCollisionObject>();
  object->setCollisionShape(shape.get());
  object->setWorldTransform(Translation(position_m));
  object->setCollisionFlags(0);  // moves: neither static nor kinematic
  object->setUserIndex(index);
  // Only UAV–UAV pairs in Bullet's discrete pass (UavContacts computes the building exactly);
  // flight mode will widen the mask when the spheres become rigid bodies.
  m.world->addCollisionObject(object.get(), btBroadphaseProxy::DefaultFilter,
                              btBroadphaseProxy::DefaultFilter);
  m.uav_shapes.push_back(std::move(shape));
  m.uav_objects.push_back(std::move(object));
  m.uav_positions.push_back(position_m);
  return index;
}

int CollisionWorld::num_uavs() const { return static_cast<int>(impl_->uav_objects.size()); }

void CollisionWorld::SetUavPosition(int uav, const Eigen::Vector3d& position_m) {
  DRNSIM_DEMAND(uav >= 0 && uav < num_uavs());
  DRNSIM_DEMAND(IsFinite(position_m));
  Impl& m = *impl_;
  btCollisionObject* object = m.uav_objects[static_cast<size_t>(uav)].get();
  object->setWorldTransform(Translation(position_m));
  m.world->updateSingleAabb(object);
  m.uav_positions[static_cast<size_t>(uav)] = position_m;
}

Eigen::Vector3d CollisionWorld::UavPosition(int uav) const {
  DRNSIM_DEMAND(uav >= 0 && uav < num_uavs());
  return impl_->uav_positions[static_cast<size_t>(uav)];
}

std::vector<CollisionWorld::Contact> CollisionWorld::UavContacts() {
  Impl& m = *impl_;
  std::map<std::pair<int, int>, Contact> deepest;  // keyed, hence sorted, by (a, b)

  // UAV–UAV: Bullet's discrete collision detection (sphere–sphere is exact up to float).
  // Fresh contacts only: persistent manifolds would otherwise keep points from earlier
  // positions while they stay within the contact-breaking threshold.
  for (int i = 0; i < m.dispatcher->getNumManifolds(); ++i)
    m.dispatcher->getManifoldByIndexInternal(i)->clearManifold();
  m.world->performDiscreteCollisionDetection();
  for (int i = 0; i < m.dispatcher->getNumManifolds(); ++i) {
    const btPersistentManifold* manifold = m.dispatcher->getManifoldByIndexInternal(i);
    int a = manifold->getBody0()->getUserIndex();
    int b = manifold->getBody1()->getUserIndex();
    if (a < 0 || b < 0) continue;  // the building is handled below
    if (b < a) std::swap(a, b);
    for (int k = 0; k < manifold->getNumContacts(); ++k) {
      const btManifoldPoint& pt = manifold->getContactPoint(k);
      const double depth = -static_cast<double>(pt.getDistance());
      if (!(depth > 0)) continue;
      const Eigen::Vector3d point =
          0.5 * (ToEigen(pt.getPositionWorldOnA()) + ToEigen(pt.getPositionWorldOnB()));
      auto [it, inserted] = deepest.try_emplace({a, b}, Contact{a, b, point, depth});
      if (!inserted && depth > it->second.depth_m) it->second = Contact{a, b, point, depth};
    }
  }

  // UAV–building: the nearest triangle, exactly. Bullet's sphere–mesh manifold merges points
  // closer together than its contact-breaking threshold (≈ 0.02 · r) and keeps the last one
  // processed, not the deepest, which misreports depths where two triangles meet (measured:
  // 0.0499 instead of 0.05 m, and the point 1.4 mm off, on a quad's diagonal).
  for (int u = 0; u < num_uavs(); ++u) {
    const double r = m.uav_shapes[static_cast<size_t>(u)]->getRadius();
    const Eigen::Vector3d& c = m.uav_positions[static_cast<size_t>(u)];
    const ClosestTriangleCallback closest = m.NearestTriangle(c, r);
    const double depth = r - closest.distance();
    if (!(depth > 0)) continue;
    Eigen::Vector3d n = c - closest.point();  // from the building toward the centre
    n = n.norm() > 1e-12 ? Eigen::Vector3d(n.normalized()) : closest.face_normal().normalized();
    const Eigen::Vector3d point = 0.5 * (closest.point() + (c - r * n));
    deepest.emplace(std::make_pair(u, -1), Contact{u, -1, point, depth});
  }

  std::vector<Contact> out;
  out.reserve(deepest.size());
  for (auto& [key, contact] : deepest) out.push_back(contact);
  return out;
}

}  // namespace drnsim::physics
