// An independent collision re-check for offline validation: the code path of the verdict shares
// nothing with CollisionChecker (the code under test) but the model, the kinematics and the
// allowed-collision list. Each collision primitive of the HandModel becomes its own FCL object (meshes
// a BVH of OBBRSS); per configuration the links are posed by telegrasp's FK, FCL computes each shape's
// AABB, every non-allowed pair of shapes on different links whose AABBs come within the margin gets
// fcl::collide (interpenetration or contact, FCL's exact box–box SAT) and, when not colliding and a
// margin is set, fcl::distance (libccd GJK) against the margin.
//
// Frames: the hand base B; lengths m; configurations in actuator units (used as given, not clamped:
// the couplings hold the joints at their limits beyond the knot tables). Distances are FCL's (libccd
// GJK for boxes and capsules: its accuracy near contact is what tests/collision/conformance_test
// measures); contact is FCL's exact collide. Results depend only on the configuration.
//
// The FCL objects come from the collision module's one FCL geometry factory (fcl_geometry.hpp).
//
// Not thread-safe (one per thread). Allocation-light but not real-time: an offline tool.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "telegrasp/collision/collision_checker.hpp"
#include "telegrasp/model/hand_model.hpp"

namespace telegrasp {

struct IndependentResult {
  bool collision = false;         ///< two non-allowed links touch or interpenetrate (distance <= 0)
  bool margin_violation = false;  ///< no collision, but some pair is closer than the margin
  /// Smallest distance over the pairs examined (m): < 0 is not reported (0 on collision); pairs the
  /// AABB cull rejected are farther than the margin, so +inf means "at least the margin".
  double min_distance_m = std::numeric_limits<double>::infinity();
  int link_a = -1, link_b = -1;  ///< the worst pair (colliding, else closest examined), link indices
};

class IndependentCollisionCheck {
 public:
  /// Throws ModelError for a negative or non-finite margin, a shape on a link out of range, or a mesh
  /// shape without loaded vertices.
  IndependentCollisionCheck(HandModelPtr model, const AllowedCollisions& allowed, double margin_m);
  /// Shares a copy of model.
  IndependentCollisionCheck(const HandModel& model, const AllowedCollisions& allowed, double margin_m)
      : IndependentCollisionCheck(share(model), allowed, margin_m) {}
  ~IndependentCollisionCheck();
  IndependentCollisionCheck(const IndependentCollisionCheck&) = delete;
  IndependentCollisionCheck& operator=(const IndependentCollisionCheck&) = delete;

  /// Full check at actuators a (collision first; then the margin, only when margin_m > 0).
  IndependentResult check(const Eigen::Ref<const Eigen::VectorXd>& a);
  /// Only "do two non-allowed links touch or interpenetrate" (early exit; cheaper).
  bool collides(const Eigen::Ref<const Eigen::VectorXd>& a);
  /// Whether a shape of link_a and one of link_b (a non-allowed pair) interpenetrate at actuators a.
  bool pair_collides(const Eigen::Ref<const Eigen::VectorXd>& a, int link_a, int link_b);
  /// Distance between links link_a and link_b (either order) at actuators a: 0 when a shape pair
  /// touches or interpenetrates (fcl::collide), else the smallest fcl::distance over their shape pairs
  /// (no culling); +infinity when the pair is not tested (allowed, the same link, no shapes).
  double pair_distance(const Eigen::Ref<const Eigen::VectorXd>& a, int link_a, int link_b);

  double margin_m() const { return margin_; }
  int num_pairs() const { return static_cast<int>(pairs_.size()); }
  const HandModel& model() const { return *model_; }
  std::string pair_name(int link_a, int link_b) const;

 private:
  IndependentResult run(const Eigen::Ref<const Eigen::VectorXd>& a, bool early_exit);
  void pose(const Eigen::Ref<const Eigen::VectorXd>& a);
  bool joins(int i, int j, int link_a, int link_b) const;
  struct Impl;
  HandModelPtr model_;
  double margin_;
  std::vector<std::pair<int, int>> pairs_;  // shape indices
  std::unique_ptr<Impl> impl_;
};

}  // namespace telegrasp
