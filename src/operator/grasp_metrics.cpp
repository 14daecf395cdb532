#include "telegrasp/operator/grasp_metrics.hpp"

#include <algorithm>
#include <cmath>

namespace telegrasp {

double heron_area(double a, double b, double c) {
  // Sort so that a ≥ b ≥ c, then A = ¼·sqrt((a+(b+c))(c−(a−b))(c+(a−b))(a+(b−c))).
  if (a < b) std::swap(a, b);
  if (b < c) std::swap(b, c);
  if (a < b) std::swap(a, b);
  const double p = (a + (b + c)) * (c - (a - b)) * (c + (a - b)) * (a + (b - c));
  return p > 0.0 ? 0.25 * std::sqrt(p) : 0.0;
}

GraspMetrics compute_grasp_metrics(const Eigen::Vector3d& p_t, const Eigen::Vector3d& p_i, const Eigen::Vector3d& p_m) {
  GraspMetrics m;
  const Eigen::Vector3d p_c = 0.5 * (p_m + p_i);
  m.d[0] = (p_c - p_t).norm();
  m.d[1] = (p_m - p_i).norm();
  m.d[2] = (p_i - p_t).norm();
  m.d[3] = (p_m - p_t).norm();
  m.area = heron_area(m.d[1], m.d[2], m.d[3]);
  return m;
}

}  // namespace telegrasp
