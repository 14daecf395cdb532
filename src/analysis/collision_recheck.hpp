// (private to telegrasp::analysis) The validator's self-collision re-check on the independent FCL path
// (IndependentCollisionCheck, with the allowed pairs the service's checker uses by default): at one
// configuration, and densely along the straight motion between two; every configuration checked is
// counted in the report.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>

#include "telegrasp/collision/collision_checker.hpp"
#include "telegrasp/collision/independent_check.hpp"

namespace telegrasp::analysis_detail {

class CollisionRecheck {
 public:
  /// `configurations_checked` is incremented per check (it and the model must outlive this).
  CollisionRecheck(const HandModel& model, double margin_m, std::size_t& configurations_checked);

  /// The check at actuators a.
  IndependentResult at(const Eigen::VectorXd& a);
  /// The samples a0 + s·(a1 − a0) at s = k/n, k = 1 … n−1 (both ends excluded), stopping at the first
  /// collision: the worst (a collision beats a margin violation, then the smaller distance) and its s
  /// in s_worst (0 when nothing was found or n ≤ 1).
  IndependentResult between(const Eigen::VectorXd& a0, const Eigen::VectorXd& a1, int n, double& s_worst);
  /// "link_a – link_b interpenetrate" or "link_a – link_b 0.8 mm apart".
  std::string pair_text(const IndependentResult& r) const;

 private:
  AllowedCollisions allowed_;
  IndependentCollisionCheck check_;
  std::size_t& count_;
};

}  // namespace telegrasp::analysis_detail
