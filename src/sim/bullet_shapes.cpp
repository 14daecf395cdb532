// The Bullet shape factory (contract in bullet_shapes.hpp).
#include "bullet_shapes.hpp"

namespace telegrasp {

namespace {
btVector3 to_bt(const Eigen::Vector3d& v) {
  return btVector3(static_cast<btScalar>(v.x()), static_cast<btScalar>(v.y()), static_cast<btScalar>(v.z()));
}
}  // namespace

std::unique_ptr<btCollisionShape> make_bt_shape(const CollisionShape& s, const std::string& where, double scale) {
  std::unique_ptr<btCollisionShape> out;
  const auto f = [&](double v) { return static_cast<btScalar>(scale * v); };
  switch (s.kind) {
    case CollisionShape::Kind::kBox: out = std::make_unique<btBoxShape>(to_bt(0.5 * scale * s.box_size)); break;
    case CollisionShape::Kind::kSphere: out = std::make_unique<btSphereShape>(f(s.radius)); break;
    case CollisionShape::Kind::kCylinder:
      out = std::make_unique<btCylinderShapeZ>(to_bt(scale * Eigen::Vector3d(s.radius, s.radius, 0.5 * s.length)));
      break;
    case CollisionShape::Kind::kCapsule: out = std::make_unique<btCapsuleShapeZ>(f(s.radius), f(s.length)); break;
    case CollisionShape::Kind::kMesh: {
      if (s.vertices_S.size() < 4) throw ModelError(where + ": a convex piece needs at least 4 vertices");
      auto hull = std::make_unique<btConvexHullShape>();
      for (const auto& v : s.vertices_S) hull->addPoint(to_bt(scale * v), false);
      hull->recalcLocalAabb();
      hull->optimizeConvexHull();
      out = std::move(hull);
      break;
    }
  }
  if (s.kind != CollisionShape::Kind::kSphere && s.kind != CollisionShape::Kind::kCapsule) out->setMargin(f(kBulletShapeMargin));
  return out;
}

}  // namespace telegrasp
