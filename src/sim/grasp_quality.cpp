#include "telegrasp/sim/grasp_quality.hpp"

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <limits>

namespace telegrasp {

double hull_origin_margin(const Eigen::MatrixXd& W) {
  const int d = static_cast<int>(W.rows());
  const int n = static_cast<int>(W.cols());
  if (d < 2 || n < d + 1 || !W.allFinite()) return 0.0;
  // qhull wants row-major points (coordT = double); Eigen's column-major d × n is exactly that.
  std::vector<coordT> pts(W.data(), W.data() + static_cast<size_t>(d) * static_cast<size_t>(n));
  qhT qh_qh;
  qhT* qh = &qh_qh;
  QHULL_LIB_CHECK
  qh_zero(qh, nullptr);
  // Qt: triangulated output; Qx exact pre-merges (default in 5-d and up) keep facets convex. Errors
  // (a flat, lower-dimensional set) come back as a non-zero exit code, not a message on stderr.
  char flags[] = "qhull Qt";
  FILE* devnull = std::fopen("/dev/null", "w");
  const int code = qh_new_qhull(qh, d, n, pts.data(), False, flags, nullptr, devnull);
  double margin = 0.0;
  if (code == 0) {
    margin = std::numeric_limits<double>::infinity();
    facetT* facet;
    FORALLfacets {
      // The facet's hyperplane n·x + offset = 0 with the hull on the side n·x + offset < 0; the origin
      // is inside iff every offset is negative, and its distance to the facet is −offset.
      margin = std::min(margin, -facet->offset);
    }
    if (!(margin > 0.0) || !std::isfinite(margin)) margin = 0.0;
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong, totlong;
  qh_memfreeshort(qh, &curlong, &totlong);
  if (devnull) std::fclose(devnull);
  return margin;
}

Eigen::MatrixXd contact_wrenches(const std::vector<GraspContact>& contacts, const Eigen::Vector3d& c, double rho, double mu,
                                 int cone_edges) {
  const int m = std::max(3, cone_edges);
  Eigen::MatrixXd W(6, static_cast<Eigen::Index>(contacts.size()) * m);
  const double inv_rho = rho > 0 ? 1.0 / rho : 1.0;
  for (size_t i = 0; i < contacts.size(); ++i) {
    const Eigen::Vector3d n = contacts[i].n.normalized();
    const Eigen::Vector3d t1 = n.unitOrthogonal(), t2 = n.cross(t1);
    for (int j = 0; j < m; ++j) {
      const double th = 2.0 * M_PI * j / m;
      const Eigen::Vector3d f = n + mu * (std::cos(th) * t1 + std::sin(th) * t2);
      const Eigen::Index col = static_cast<Eigen::Index>(i) * m + j;
      W.block<3, 1>(0, col) = f;
      W.block<3, 1>(3, col) = (contacts[i].p - c).cross(f) * inv_rho;
    }
  }
  return W;
}

double ferrari_canny_epsilon(const std::vector<GraspContact>& contacts, const Eigen::Vector3d& c, double rho, double mu, int cone_edges) {
  if (contacts.size() < 2) return 0.0;
  return hull_origin_margin(contact_wrenches(contacts, c, rho, mu, cone_edges));
}

}  // namespace telegrasp
