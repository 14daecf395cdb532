// Uniform sampling of a box: a point with coordinate i uniform in [lower_i, upper_i].
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <random>

namespace telegrasp {

/// Draws coordinate i from std::uniform_real_distribution(lower[i], upper[i]) in index order (the same
/// draws as a hand-written loop with the same generator). Requires lower ≤ upper, equal sizes.
template <class Urbg>
Eigen::VectorXd random_in_box(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, Urbg& rng) {
  Eigen::VectorXd x(lower.size());
  for (Eigen::Index i = 0; i < lower.size(); ++i) x[i] = std::uniform_real_distribution<double>(lower[i], upper[i])(rng);
  return x;
}

}  // namespace telegrasp
