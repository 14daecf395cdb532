// Bullet's pair distances over a hand's collision primitives: the simulator's narrow phase as a
// collision backend (checked against the same contract as CollisionChecker and
// IndependentCollisionCheck by tests/collision/conformance_test).
//
// Each collision primitive is the Bullet shape SimWorld collides (bullet_shapes.hpp: the same factory,
// the same 0.5 mm collision margin on boxes), posed by telegrasp's forward kinematics; a pair's signed
// distance is Bullet's GJK–EPA solver (btGjkEpaSolver2: GJK when apart, EPA when penetrating) on the
// two convex shapes, computed in millimetre units (Bullet's absolute single-precision tolerances are
// tuned for metre-sized bodies: in metres both of its convex distance solvers came out millimetres off
// on the bundled hands' phalanges). SimWorld::link_pair_distance asks the world's compound colliders
// instead, which gives no distance for separated boxes (Bullet's box–box algorithm reports contacts).
//
// Contract: frames — the hand's base B; units m; configurations in actuator units (clamped to the
// limits). Signed: < 0 the penetration depth, > 0 the separation. Tested pairs: shapes on different
// links whose link pair is not allowed. Accuracy: boxes and cylinders have edges and corners rounded by
// the margin, so a distance can be up to ~0.37 mm per shape too large near a corner, never smaller than
// the true one beyond Bullet's single-precision rounding (~1e-6 m); spheres and capsules are exact.
// Results depend only on the configuration (no cached simplex between calls).
//
// Not real-time and not thread-safe (one per thread).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "telegrasp/collision/allowed_collisions.hpp"
#include "telegrasp/model/hand_model.hpp"

namespace telegrasp {

struct BulletDistanceResult {
  double distance_m = 0.0;       ///< signed; +infinity when nothing is tested
  int link_a = -1, link_b = -1;  ///< the closest pair, link_a < link_b (−1 when nothing is tested)
};

class BulletPairDistance {
 public:
  /// Throws ModelError for a shape on a link out of range or an unusable mesh.
  BulletPairDistance(const HandModel& model, const AllowedCollisions& allowed);
  ~BulletPairDistance();
  BulletPairDistance(const BulletPairDistance&) = delete;
  BulletPairDistance& operator=(const BulletPairDistance&) = delete;

  /// Poses every shape for actuator values a (clamped to the actuator limits).
  void set_configuration(const Eigen::Ref<const Eigen::VectorXd>& a);
  /// Signed distance between links a and b (either order; the same value); +infinity when the pair is
  /// not tested (allowed, the same link, a link without shapes).
  double pair_distance(int link_a, int link_b);
  /// The smallest signed distance over the tested pairs, and that pair.
  BulletDistanceResult min_distance();
  /// Some tested pair touching or penetrating (signed distance <= 0).
  bool in_collision();
  int num_tested_pairs() const;  ///< shape pairs
  const HandModel& model() const { return model_; }

 private:
  struct Impl;
  const HandModel& model_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace telegrasp
