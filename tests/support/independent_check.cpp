#include "support/independent_check.hpp"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>

#include <vector>

#include "kinematics/kinematics.hpp"

namespace telegrasp::test {

struct IndependentCheck::Impl {
  Impl(const HandModel& m, const AllowedCollisions& a) : model(m), acm(a), data(m) {}
  const HandModel& model;
  AllowedCollisions acm;
  KinematicsData data;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
};

IndependentCheck::IndependentCheck(const HandModel& model, const AllowedCollisions& allowed)
    : impl_(std::make_unique<Impl>(model, allowed)) {
  for (const auto& s : model.collision) {
    std::shared_ptr<fcl::CollisionGeometryd> g;
    switch (s.kind) {
      case CollisionShape::Kind::kBox: g = std::make_shared<fcl::Boxd>(s.box_size); break;
      case CollisionShape::Kind::kSphere: g = std::make_shared<fcl::Sphered>(s.radius); break;
      case CollisionShape::Kind::kCapsule: g = std::make_shared<fcl::Capsuled>(s.radius, s.length); break;
      case CollisionShape::Kind::kCylinder: g = std::make_shared<fcl::Cylinderd>(s.radius, s.length); break;
      case CollisionShape::Kind::kMesh: throw std::invalid_argument("IndependentCheck: primitives only");
    }
    impl_->objects.push_back(std::make_unique<fcl::CollisionObjectd>(g));
  }
}

IndependentCheck::~IndependentCheck() = default;

bool IndependentCheck::collides(const Eigen::VectorXd& a) { return check(a, -1, -1); }

bool IndependentCheck::pair_collides(const Eigen::VectorXd& a, int link_a, int link_b) { return check(a, link_a, link_b); }

// Any non-allowed pair of shapes on different links (only the links x, y when x >= 0) intersecting.
bool IndependentCheck::check(const Eigen::VectorXd& a, int x, int y) {
  Impl& I = *impl_;
  actuators_to_joints(I.model, a, I.data);
  forward_kinematics(I.model, I.data);
  for (size_t k = 0; k < I.model.collision.size(); ++k) {
    const auto& s = I.model.collision[k];
    const Pose X = I.data.X_BL[static_cast<size_t>(s.link)] * s.X_LS;
    fcl::Transform3d T = fcl::Transform3d::Identity();
    T.linear() = X.R;
    T.translation() = X.p;
    I.objects[k]->setTransform(T);
    I.objects[k]->computeAABB();
  }
  for (size_t i = 0; i < I.objects.size(); ++i)
    for (size_t j = i + 1; j < I.objects.size(); ++j) {
      const int la = I.model.collision[i].link, lb = I.model.collision[j].link;
      if (la == lb || I.acm.allowed(la, lb)) continue;
      if (x >= 0 && !((la == x && lb == y) || (la == y && lb == x))) continue;
      if (!I.objects[i]->getAABB().overlap(I.objects[j]->getAABB())) continue;
      fcl::CollisionRequestd req;
      fcl::CollisionResultd res;
      if (fcl::collide(I.objects[i].get(), I.objects[j].get(), req, res) > 0) return true;
    }
  return false;
}

}  // namespace telegrasp::test
