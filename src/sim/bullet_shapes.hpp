// The one factory of Bullet collision shapes for the project's collision primitives (a private header
// of the sim module: Bullet stays out of the public headers). Used by SimWorld (the hand's link
// compounds and the objects' pieces) and BulletPairDistance, so the distance query sees the very shapes
// the simulation collides.
//
// Contract: the shape in its own frame S, units m: a box of the full edge lengths, a sphere, a cylinder
// or capsule along S's z (`length` the straight part), a mesh as the convex hull of its vertices.
// Bullet's collision margin is kBulletShapeMargin on boxes, cylinders and hulls (included in their
// extents, so their edges and corners are rounded by it: a distance may come out up to (√3 − 1) times
// the margin per shape too large near a corner, never too small); spheres and capsules are exact (their
// margin is their radius). Throws ModelError (naming `where`) for a hull with fewer than 4 vertices.
#pragma once

#include <btBulletCollisionCommon.h>

#include <memory>
#include <string>

#include "telegrasp/model/hand_model.hpp"

namespace telegrasp {

/// m: Bullet's collision margin on every convex shape but spheres and capsules (its default 4 cm is hand-sized).
constexpr double kBulletShapeMargin = 0.0005;

/// The shape in Bullet units of 1/scale m (SimWorld: 1, metres; BulletPairDistance: 1000, millimetres,
/// where Bullet's absolute single-precision tolerances — tuned for metre-sized bodies — are fine enough
/// for a hand's centimetre-sized phalanges). Sizes and the margin are multiplied by scale.
std::unique_ptr<btCollisionShape> make_bt_shape(const CollisionShape& s, const std::string& where, double scale = 1.0);

}  // namespace telegrasp
