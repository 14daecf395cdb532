// An independent collision re-check for property tests: the project's IndependentCollisionCheck (the
// model's primitives as FCL objects, FCL's AABBs for culling, fcl::collide for the narrow phase — none of
// CollisionChecker's code), behind the tests' long-standing interface.
#pragma once

#include <Eigen/Core>
#include <memory>

#include "telegrasp/collision/collision_checker.hpp"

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
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace telegrasp::test
