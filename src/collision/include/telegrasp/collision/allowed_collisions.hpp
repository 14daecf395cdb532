// The allowed-collision matrix: link pairs a collision check never tests against each other.
//
// Contract: an entry (link_a < link_b, link indices of the HandModel) means "these two links may touch
// or interpenetrate; no check reports them": CollisionChecker, IndependentCollisionCheck and the
// Bullet distance query (sim/) all skip them. compute_allowed_collisions applies MoveIt setup
// assistant's rule, by sampling (deterministic for a given seed): adjacent links (parent–child through
// a movable joint, links joined by fixed joints taken as one), pairs in contact at the default (home)
// configuration — closer than default_margin_m (m), so the planning margin does not make the home pose
// invalid — and pairs in contact in at least always_fraction of the uniform samples. Pairs that merely
// never collide are NOT allowed (unlike MoveIt's "never" class): a check keeps proving them apart.
// Contact is decided by CollisionChecker at the configurations sampled (actuator values, the coupling
// gives the joints); nothing here is a geometric bound.
//
// Set-up only (allocates; a few hundred ms for 4,000 samples on the bundled hands).
#pragma once

#include <cstdint>
#include <vector>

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
  /// Whether the pair is allowed, in either order.
  bool allowed(int link_a, int link_b) const;
  static const char* to_string(Reason r);
};

struct AllowedCollisionOptions {
  int samples = 4000;               ///< random configurations (uniform in actuator space)
  double always_fraction = 0.95;    ///< a pair in contact in at least this fraction is "always" allowed
  double default_margin_m = 0.001;  ///< "in contact at the default configuration" means closer than this
  std::uint64_t seed = 1;
};

/// MoveIt setup assistant's rule: adjacent links (joint parent–child, and links joined only through
/// fixed joints), pairs in contact at the default configuration (home actuators; closer than
/// default_margin_m, so the planning margin does not make the home pose invalid), and pairs in
/// contact in nearly every sampled configuration. Pairs that merely never collide are NOT allowed.
/// Entries sorted by (link_a, link_b).
AllowedCollisions compute_allowed_collisions(const HandModel& model, const AllowedCollisionOptions& options = {});

}  // namespace telegrasp
