// An independent collision re-check for property tests: the model's primitives as FCL objects, FCL's
// own AABBs for culling and fcl::collide for the narrow phase — none of CollisionChecker's code.
#pragma once

#include <Eigen/Core>
#include <memory>

#include "collision/collision_checker.hpp"

namespace telegrasp::test {

class IndependentCheck {
 public:
  IndependentCheck(const HandModel& model, const AllowedCollisions& allowed);
  ~IndependentCheck();
  /// True when any non-allowed pair of shapes on different links intersects at actuators a.
  bool collides(const Eigen::VectorXd& a);
  /// True when a shape of link_a and one of link_b intersect at actuators a.
  bool pair_collides(const Eigen::VectorXd& a, int link_a, int link_b);

 private:
  bool check(const Eigen::VectorXd& a, int link_a, int link_b);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace telegrasp::test
