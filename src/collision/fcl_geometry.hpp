// The one factory of FCL geometry for the project's collision shapes (a private header of the
// collision module: FCL stays out of the public headers). Used by CollisionChecker (cylinders, meshes
// and objects it hands to FCL), IndependentCollisionCheck, and the tests' FCL paths (tests/support's
// reference meshes, the brute force), so every FCL object is built the same way.
//
// Contract: the geometry is the shape in its own frame S (box: full edge lengths centred on S; sphere;
// cylinder and capsule along S's z, `length` the straight part, centred; mesh: the triangles as given,
// as a BVH of OBBRSS, vertices in S with the scale applied). Units m. A CollisionShape of kind
// kCapsule is FCL's capsule (hemispherical caps of the same radius). Throws ModelError for a mesh with
// no vertices or triangles (load the model with meshes).
#pragma once

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision_object.h>

#include <Eigen/Core>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "telegrasp/model/hand_model.hpp"

namespace telegrasp {

/// The FCL geometry of shape s; `what` names the shape in the error for an empty mesh.
std::shared_ptr<fcl::CollisionGeometryd> make_fcl_geometry(const CollisionShape& s, const std::string& what = "collision shape");

/// A triangle mesh as a BVH of OBBRSS (vertices in the mesh's frame, m).
std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> make_fcl_mesh(const std::vector<Eigen::Vector3d>& vertices,
                                                           const std::vector<std::array<int, 3>>& triangles);

/// Pose X as an FCL transform.
fcl::Transform3d to_fcl(const Pose& X);

}  // namespace telegrasp
