// (private to telegrasp::analysis) The limit and continuity checks of actuator vectors against the
// hand's actuation file: position limits, speed limits between two timed commands, and how finely a
// motion must be sampled for the dense collision re-check.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "telegrasp/analysis/validate.hpp"

namespace telegrasp::analysis_detail {

class ActuatorLimits {
 public:
  /// Keeps references to both (they must outlive this).
  ActuatorLimits(const HandModel& model, const ValidationOptions& options);

  /// Empty when every actuator is finite and inside [min − tol, max + tol] (tol = limit_tolerance ×
  /// range); else what is wrong with the first one that is not ("F1 = 300 counts outside [0, 255]").
  std::string limit_problem(const Eigen::VectorXd& a) const;
  /// Empty when, over dt ≥ 0 s, no actuator moved from a0 to a1 more than max_speed·dt·(1 +
  /// speed_tolerance) + speed_tolerance_abs × range; else what moved too fast (the first actuator).
  std::string speed_problem(const Eigen::VectorXd& a0, const Eigen::VectorXd& a1, double dt) const;
  /// Segments a0 → a1 must be cut into so that no actuator moves more than dense_step × its range
  /// within one (0 for a0 = a1).
  int steps_between(const Eigen::VectorXd& a0, const Eigen::VectorXd& a1) const;

 private:
  const HandModel& model_;
  const ValidationOptions& o_;
  std::vector<double> range_;  // max − min, at least 1e-12
};

}  // namespace telegrasp::analysis_detail
