// The FCL geometry factory (contract in fcl_geometry.hpp).
#include "fcl_geometry.hpp"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>

namespace telegrasp {

std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> make_fcl_mesh(const std::vector<Eigen::Vector3d>& vertices,
                                                           const std::vector<std::array<int, 3>>& triangles) {
  auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  std::vector<fcl::Triangle> tris;
  tris.reserve(triangles.size());
  for (const auto& t : triangles)
    tris.emplace_back(static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]), static_cast<std::size_t>(t[2]));
  bvh->beginModel(static_cast<int>(tris.size()), static_cast<int>(vertices.size()));
  bvh->addSubModel(vertices, tris);
  bvh->endModel();
  return bvh;
}

std::shared_ptr<fcl::CollisionGeometryd> make_fcl_geometry(const CollisionShape& s, const std::string& what) {
  using K = CollisionShape::Kind;
  switch (s.kind) {
    case K::kBox: return std::make_shared<fcl::Boxd>(s.box_size);
    case K::kSphere: return std::make_shared<fcl::Sphered>(s.radius);
    case K::kCylinder: return std::make_shared<fcl::Cylinderd>(s.radius, s.length);
    case K::kCapsule: return std::make_shared<fcl::Capsuled>(s.radius, s.length);
    case K::kMesh:
      if (s.vertices_S.empty() || s.triangles.empty())
        throw ModelError(what + " (" + s.mesh_uri + "): mesh has no loaded vertices (load the model with meshes)");
      return make_fcl_mesh(s.vertices_S, s.triangles);
  }
  throw ModelError(what + ": unknown collision shape kind");
}

fcl::Transform3d to_fcl(const Pose& X) {
  fcl::Transform3d T = fcl::Transform3d::Identity();
  T.linear() = X.R;
  T.translation() = X.p;
  return T;
}

}  // namespace telegrasp
