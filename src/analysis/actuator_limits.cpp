#include "actuator_limits.hpp"

#include <algorithm>
#include <cmath>

#include "problems.hpp"

namespace telegrasp::analysis_detail {

ActuatorLimits::ActuatorLimits(const HandModel& model, const ValidationOptions& options) : model_(model), o_(options) {
  for (const auto& act : model.actuators) range_.push_back(std::max(act.max - act.min, 1e-12));
}

std::string ActuatorLimits::limit_problem(const Eigen::VectorXd& a) const {
  for (int k = 0; k < model_.num_actuators(); ++k) {
    const auto& act = model_.actuators[static_cast<std::size_t>(k)];
    const double tol = o_.limit_tolerance * range_[static_cast<std::size_t>(k)];
    if (!std::isfinite(a[k])) return act.name + " is not finite";
    if (a[k] < act.min - tol || a[k] > act.max + tol)
      return act.name + " = " + figure(a[k]) + " " + act.unit + " outside [" + figure(act.min) + ", " + figure(act.max) + "]";
  }
  return {};
}

std::string ActuatorLimits::speed_problem(const Eigen::VectorXd& a0, const Eigen::VectorXd& a1, double dt) const {
  for (int k = 0; k < model_.num_actuators(); ++k) {
    const auto& act = model_.actuators[static_cast<std::size_t>(k)];
    const double allowed_step =
        act.max_speed * dt * (1.0 + o_.speed_tolerance) + o_.speed_tolerance_abs * range_[static_cast<std::size_t>(k)];
    const double d = std::abs(a1[k] - a0[k]);
    if (d > allowed_step)
      return act.name + " moved " + figure(d) + " " + act.unit + " in " + figure(dt * 1e3, 4) + " ms (speed limit allows " +
             figure(act.max_speed * dt) + ")";
  }
  return {};
}

int ActuatorLimits::steps_between(const Eigen::VectorXd& a0, const Eigen::VectorXd& a1) const {
  double m = 0.0;
  for (int k = 0; k < model_.num_actuators(); ++k) m = std::max(m, std::abs(a1[k] - a0[k]) / range_[static_cast<std::size_t>(k)]);
  return static_cast<int>(std::ceil(m / o_.dense_step - 1e-12));
}

}  // namespace telegrasp::analysis_detail
