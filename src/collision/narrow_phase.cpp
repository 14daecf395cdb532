// The checker's exact primitive distances and separation bounds (contract in narrow_phase.hpp).
#include "telegrasp/collision/narrow_phase.hpp"

#include <array>
#include <limits>
#include <utility>

namespace telegrasp {

double box_separation(const Eigen::Matrix3d& Ra, const Eigen::Vector3d& ha, const Eigen::Matrix3d& Rb, const Eigen::Vector3d& hb,
                      const Eigen::Vector3d& t) {
  double gap = -1e9;
  for (int axis = 0; axis < kBoxAxes; ++axis) gap = std::max(gap, box_axis_gap(Ra, ha, Rb, hb, t, axis));
  return gap;
}

double box_box_distance(const Eigen::Vector3d& ca, const Eigen::Matrix3d& Ra, const Eigen::Vector3d& ha, const Eigen::Vector3d& cb,
                        const Eigen::Matrix3d& Rb, const Eigen::Vector3d& hb) {
  std::array<Eigen::Vector3d, 8> va, vb;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d s((k & 1) ? 1.0 : -1.0, (k & 2) ? 1.0 : -1.0, (k & 4) ? 1.0 : -1.0);
    va[static_cast<size_t>(k)] = ca + Ra * s.cwiseProduct(ha);
    vb[static_cast<size_t>(k)] = cb + Rb * s.cwiseProduct(hb);
  }
  double d = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 8; ++k) {
    d = std::min(d, point_box_distance(va[static_cast<size_t>(k)], cb, Rb, hb));
    d = std::min(d, point_box_distance(vb[static_cast<size_t>(k)], ca, Ra, ha));
  }
  // Edges: vertex pairs differing in one bit; as (midpoint, half vector) for segment_distance.
  auto edges = [](const std::array<Eigen::Vector3d, 8>& v, std::array<std::pair<Eigen::Vector3d, Eigen::Vector3d>, 12>& e) {
    int n = 0;
    for (int k = 0; k < 8; ++k)
      for (int bit : {1, 2, 4})
        if (!(k & bit)) {
          const Eigen::Vector3d& a = v[static_cast<size_t>(k)];
          const Eigen::Vector3d& b = v[static_cast<size_t>(k | bit)];
          e[static_cast<size_t>(n++)] = {0.5 * (a + b), 0.5 * (b - a)};
        }
  };
  std::array<std::pair<Eigen::Vector3d, Eigen::Vector3d>, 12> ea, eb;
  edges(va, ea);
  edges(vb, eb);
  std::array<double, 12> la, lb;  // half lengths
  for (size_t k = 0; k < 12; ++k) la[k] = ea[k].second.norm(), lb[k] = eb[k].second.norm();
  for (size_t i = 0; i < 12; ++i)
    for (size_t j = 0; j < 12; ++j) {
      // Two edges whose midpoints are farther apart than d plus both half lengths cannot be closer
      // than d (triangle inequality): skipped, which leaves the minimum as it is.
      const double reach = d + la[i] + lb[j];
      if ((ea[i].first - eb[j].first).squaredNorm() > reach * reach) continue;
      d = std::min(d, segment_distance(ea[i].first, ea[i].second, eb[j].first, eb[j].second));
    }
  return d;
}

double segment_box_distance(const Eigen::Vector3d& c, const Eigen::Vector3d& u, const Eigen::Vector3d& cb, const Eigen::Matrix3d& Rb,
                            const Eigen::Vector3d& hb) {
  double lo = -1.0, hi = 1.0;
  for (int it = 0; it < 80; ++it) {
    const double m1 = lo + (hi - lo) / 3.0, m2 = hi - (hi - lo) / 3.0;
    if (point_box_distance(c + m1 * u, cb, Rb, hb) < point_box_distance(c + m2 * u, cb, Rb, hb)) hi = m2;
    else lo = m1;
  }
  return point_box_distance(c + 0.5 * (lo + hi) * u, cb, Rb, hb);
}

double box_distance(const Pose& X_A, const Eigen::Vector3d& size_A, const Pose& X_B, const Eigen::Vector3d& size_B) {
  const Eigen::Vector3d ha = 0.5 * size_A, hb = 0.5 * size_B;
  if (box_separation(X_A.R, ha, X_B.R, hb, X_B.p - X_A.p) <= 0.0) return 0.0;  // no separating axis: they intersect
  return box_box_distance(X_A.p, X_A.R, ha, X_B.p, X_B.R, hb);
}

}  // namespace telegrasp
