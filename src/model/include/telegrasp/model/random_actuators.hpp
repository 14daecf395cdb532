// A random actuator configuration: each actuator uniform within its limits.
#pragma once

#include <Eigen/Core>

#include "telegrasp/model/hand_model.hpp"
#include "telegrasp/util/random.hpp"

namespace telegrasp {

/// Actuator i drawn from std::uniform_real_distribution(min_i, max_i), in actuator order (the same draws
/// as the loops it replaces, so seeded tests keep their configurations).
template <class Urbg>
Eigen::VectorXd random_actuators(const HandModel& model, Urbg& rng) {
  Eigen::VectorXd lower(model.num_actuators()), upper(model.num_actuators());
  for (int i = 0; i < model.num_actuators(); ++i) {
    lower[i] = model.actuators[static_cast<size_t>(i)].min;
    upper[i] = model.actuators[static_cast<size_t>(i)].max;
  }
  return random_in_box(lower, upper, rng);
}

}  // namespace telegrasp
