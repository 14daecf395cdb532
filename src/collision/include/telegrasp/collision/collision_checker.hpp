// Collision checking of a hand: self-collision, environment and grasped-object shapes; discrete checks
// with a margin, minimum distance and closest pair, per-link clearances, and a continuous check of the
// step between two consecutive commands with a conservative-advancement guarantee.
//
// Frames: every pose is in the hand's base frame B. Units: m. Configurations are actuator values in
// the actuation file's units (the coupling gives the joints); set_configuration clamps them to the
// actuator limits.
//
// Pairs tested: every pair of shapes on different links whose link pair is not in the allowed-collision
// matrix (allowed_collisions.hpp), and every (object, link shape) pair unless the object allows that
// link to touch it. Distances are exact (to rounding): boxes, capsules and spheres by the narrow phase
// (narrow_phase.hpp), cylinders and meshes by FCL 0.7; 0 when touching or interpenetrating (no
// penetration depth). Culling never changes an answer: each pair is skipped only on a lower bound of
// its distance (the two links' bounding spheres, then the shapes' — for two capsules the exact segment
// distance less the radii, otherwise the separating-axis gaps of the shapes' oriented bounding boxes).
// At ~15–35 shapes a broadphase tree does not pay (docs/collision.md has the measurements).
//
// Results are independent of call history: every answer is a function of the current configuration,
// the objects and the arguments only. (A per-pair hint — the separating axis that last proved the pair
// apart — is tried first in the bound search; it decides how soon a bound beyond the caller's threshold
// is found, never the value returned: see lower_bound in collision_checker.cpp.)
//
// Continuous check (check_step): along the straight actuator-space step a0 → a1, the displacement of
// any point of link L is at most  Σ_j |Δa_act(j)|·s_j·R_jL  (s_j the largest coupling slope of joint j
// over the actuator interval considered, R_jL a bound on the distance from joint j's axis to any point
// of L over all configurations: the sum of the joint offsets between j and L plus L's geometry radius;
// prismatic joints move points by |Δq|). Two such bounds are kept from the current point s: one over
// the rest of the step, and a tighter one up to the next coupling knot any moving joint reaches
// (the couplings are piecewise linear, so within a piece each joint turns at a constant rate).
// A pair's distance can shrink by at most the sum of its two links' bounds. Starting at s = 0, the
// step advances by (d_pair − margin)/bound_pair for the tightest pair (conservative advancement; the
// piece bound's advance is capped at the knot) and is accepted only if it reaches s = 1 within
// max_advances; so no point of any link can have crossed into another link or object along the step —
// whatever the sampling, a 2 mm plate cannot be jumped. Conservative: "safe" is a proof; "not safe"
// may be a step that was in fact clear.
//
// Set-up allocates; set_configuration, in_collision, query, pair_distance, link_clearances (with a
// vector already sized) and check_step do not (FCL's capsule, sphere and box paths included) and never
// throw. Not thread-safe: one checker per thread.
#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "telegrasp/collision/allowed_collisions.hpp"
#include "telegrasp/collision/narrow_phase.hpp"
#include "telegrasp/kinematics/kinematics.hpp"
#include "telegrasp/model/hand_model.hpp"

namespace telegrasp {

struct CollisionQuery {
  bool collision = false;              ///< some tested pair closer than the margin
  double min_distance_m = 0.0;         ///< over tested pairs; 0 when touching or penetrating (and when nothing is tested)
  int closest_a = -1, closest_b = -1;  ///< report indices of the closest pair, closest_a < closest_b (links; −1 − id for objects)
  static constexpr int kMaxReported = 16;
  int num_colliding = 0;  ///< pairs closer than the margin (the first kMaxReported listed)
  std::array<std::pair<int, int>, kMaxReported> colliding{};
};

/// The clearance of one link: the smallest distance over the tested pairs that involve it.
struct LinkClearance {
  double min_distance_m = 0.0;         ///< 0 when touching or penetrating; +infinity when the link has no tested pair
  int closest_a = -1, closest_b = -1;  ///< that pair's report indices (closest_a < closest_b; one is the link); −1 when none
};

struct StepCheck {
  bool safe = false;               ///< the whole step keeps every tested pair farther apart than the margin
  double reached = 0.0;            ///< fraction of the step proven safe (1 when safe)
  double start_clearance_m = 0.0;  ///< a lower bound on the smallest pair distance at a0 (m)
  double motion_bound_m = 0.0;     ///< largest pair displacement bound over the whole step (m)
  int advances = 0;
  int blocking_a = -1, blocking_b = -1;  ///< the pair that stopped the step (links, −1 − id for objects)
};

class CollisionChecker {
 public:
  CollisionChecker(HandModelPtr model, const AllowedCollisions& allowed);
  /// Shares a copy of model.
  CollisionChecker(const HandModel& model, const AllowedCollisions& allowed) : CollisionChecker(share(model), allowed) {}
  ~CollisionChecker();
  CollisionChecker(const CollisionChecker&) = delete;
  CollisionChecker& operator=(const CollisionChecker&) = delete;

  /// An environment or grasped-object shape, posed in B (shape.link is ignored). touch_allowed: links
  /// that may touch it (a grasped object against the fingers holding it). Returns the object id.
  int add_object(const std::string& name, const CollisionShape& shape, const Pose& X_BO, const std::vector<int>& touch_allowed = {});
  void set_object_pose(int id, const Pose& X_BO);
  void remove_object(int id);  ///< ids of the other objects stay valid
  void remove_objects();
  int num_objects() const;
  const std::string& object_name(int id) const;

  /// Poses every link shape for actuator values a (clamped to the actuator limits).
  void set_configuration(const Eigen::Ref<const Eigen::VectorXd>& a);
  /// Poses every link shape for joint values q directly (bypassing the coupling; for analysis).
  void set_joints(const Eigen::Ref<const Eigen::VectorXd>& q);
  /// Any tested pair closer than margin_m at the current configuration (early exit).
  bool in_collision(double margin_m = 0.0);
  /// Minimum distance, closest pair and colliding pairs at the current configuration.
  CollisionQuery query(double margin_m = 0.0);
  /// The distance between bodies a and b (report indices: links, −1 − id for objects) at the current
  /// configuration, the same in either order; 0 when touching; +infinity when the pair is not tested
  /// (allowed, the same link, a link without shapes, an object the link may touch).
  double pair_distance(int body_a, int body_b);
  /// Per link (out[l] for link l; out is resized to the number of links): the smallest distance over
  /// the tested pairs involving it, with that pair, at the current configuration. One pass over the
  /// pairs: each pair's exact distance is computed at most once, and only if it could lower the
  /// clearance of one of its two links.
  void link_clearances(std::vector<LinkClearance>& out);
  /// Conservative-advancement check of the straight step a0 → a1 (leaves the configuration at a1 when
  /// safe, else at the last proven-safe point).
  StepCheck check_step(const Eigen::Ref<const Eigen::VectorXd>& a0, const Eigen::Ref<const Eigen::VectorXd>& a1, double margin_m = 0.0,
                       int max_advances = 24);
  /// Every colliding pair (report indices) at the current configuration; allocates (for analysis and set-up).
  void colliding_pairs(std::vector<std::pair<int, int>>& out, double margin_m = 0.0);
  /// Shorthand: configuration valid (collision-free with margin and inside the actuator limits).
  bool valid(const Eigen::Ref<const Eigen::VectorXd>& a, double margin_m);

  const HandModel& model() const { return *model_; }
  const HandModelPtr& model_ptr() const { return model_; }
  /// Link or object name for a pair index as reported above.
  std::string body_name(int index) const;
  int num_tested_pairs() const;

 private:
  struct Impl;
  HandModelPtr model_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace telegrasp
