// Collision checking of a hand (FCL 0.7 narrow phase): self-collision, environment and grasped-object
// shapes; discrete checks with a margin, minimum distance and closest pair, and a continuous check of
// the step between two consecutive commands with a conservative-advancement guarantee.
//
// Frames: every pose is in the hand's base frame B. Units: m. Configurations are actuator values in
// the actuation file's units (the coupling gives the joints).
//
// Pairs tested: every pair of shapes on different links whose link pair is not in the allowed-collision
// matrix, and every (object, link shape) pair unless the object allows that link to touch it. Culling
// is a bounding-sphere test per pair (centre and radius of each shape about its frame origin): at the
// ~15 shapes of a gripper a broadphase tree does not pay (docs/collision.md has the measurements). FCL
// computes the exact distance (capsules, spheres, boxes, cylinders, meshes) for the survivors.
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
// piece bound's advance is capped at the knot) and is
// accepted only if it reaches s = 1 within max_advances; so no point of any link can have crossed
// into another link or object along the step — whatever the sampling, a 2 mm plate cannot be jumped.
//
// Set-up allocates; set_configuration, in_collision, query and check_step do not (FCL's capsule, sphere
// and box paths included; tests/collision counts) and never throw.
#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "telegrasp/kinematics/kinematics.hpp"
#include "telegrasp/model/hand_model.hpp"

namespace telegrasp {

/// Link pairs that are never checked against each other, each with the reason.
struct AllowedCollisions {
  enum class Reason { kAdjacent, kDefault, kAlways };
  struct Entry {
    int link_a, link_b;  ///< link indices, link_a < link_b
    Reason reason;
  };
  std::vector<Entry> entries;
  bool allowed(int link_a, int link_b) const;
  static const char* to_string(Reason r);
};

struct AllowedCollisionOptions {
  int samples = 4000;            ///< random configurations (uniform in actuator space)
  double always_fraction = 0.95; ///< a pair in contact in at least this fraction is "always" allowed
  double default_margin_m = 0.001; ///< "in contact at the default configuration" means closer than this
  std::uint64_t seed = 1;
};

/// MoveIt setup assistant's rule: adjacent links (joint parent–child, and links joined only through
/// fixed joints), pairs in contact at the default configuration (home actuators; closer than
/// default_margin_m, so the planning margin does not make the home pose invalid), and pairs in
/// contact in nearly every sampled configuration. Pairs that merely never collide are NOT allowed.
AllowedCollisions compute_allowed_collisions(const HandModel& model, const AllowedCollisionOptions& options = {});

struct CollisionQuery {
  bool collision = false;        ///< some tested pair closer than the margin
  double min_distance_m = 0.0;   ///< over tested pairs; 0 when touching or penetrating
  int closest_a = -1, closest_b = -1;  ///< link indices of the closest pair (−1 − object id for objects)
  static constexpr int kMaxReported = 16;
  int num_colliding = 0;         ///< pairs closer than the margin (the first kMaxReported listed)
  std::array<std::pair<int, int>, kMaxReported> colliding{};
};

struct StepCheck {
  bool safe = false;             ///< the whole step keeps every tested pair farther apart than the margin
  double reached = 0.0;          ///< fraction of the step proven safe (1 when safe)
  double start_clearance_m = 0.0;  ///< a lower bound on the smallest pair distance at a0 (m)
  double motion_bound_m = 0.0;   ///< largest pair displacement bound over the whole step (m)
  int advances = 0;
  int blocking_a = -1, blocking_b = -1;  ///< the pair that stopped the step (links, −1 − id for objects)
};

/// Exact distance between two boxes (full edge lengths size_A, size_B, posed in a common frame); 0 when
/// they intersect. The checker's own box narrow phase (FCL 0.7's GJK box distance is not accurate
/// enough near contact: upstream fcl#508).
double box_distance(const Pose& X_A, const Eigen::Vector3d& size_A, const Pose& X_B, const Eigen::Vector3d& size_B);

class CollisionChecker {
 public:
  CollisionChecker(const HandModel& model, const AllowedCollisions& allowed);
  ~CollisionChecker();
  CollisionChecker(const CollisionChecker&) = delete;
  CollisionChecker& operator=(const CollisionChecker&) = delete;

  /// An environment or grasped-object shape, posed in B (shape.link is ignored). touch_allowed: links
  /// that may touch it (a grasped object against the fingers holding it). Returns the object id.
  int add_object(const std::string& name, const CollisionShape& shape, const Pose& X_BO,
                 const std::vector<int>& touch_allowed = {});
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
  /// Conservative-advancement check of the straight step a0 → a1 (leaves the configuration at a1 when
  /// safe, else at the last proven-safe point).
  StepCheck check_step(const Eigen::Ref<const Eigen::VectorXd>& a0, const Eigen::Ref<const Eigen::VectorXd>& a1,
                       double margin_m = 0.0, int max_advances = 24);
  /// Every colliding pair (report indices) at the current configuration; allocates (for analysis and set-up).
  void colliding_pairs(std::vector<std::pair<int, int>>& out, double margin_m = 0.0);
  /// Shorthand: configuration valid (collision-free with margin and inside the actuator limits).
  bool valid(const Eigen::Ref<const Eigen::VectorXd>& a, double margin_m);

  const HandModel& model() const { return *model_; }
  /// Link or object name for a pair index as reported above.
  std::string body_name(int index) const;
  int num_tested_pairs() const;

 private:
  struct Impl;
  const HandModel* model_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace telegrasp
