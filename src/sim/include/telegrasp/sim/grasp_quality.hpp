// Grasp quality: the Ferrari–Canny epsilon (L1 / Q1 metric) with qhull's reentrant C API.
//
// Contacts are point contacts with Coulomb friction μ, each friction cone linearised by m edges:
//   f_ij = n_i + μ (cos θ_j t1_i + sin θ_j t2_i),  θ_j = 2πj/m,
// with n_i the unit normal pushing into the object. Each edge is a unit-normal-force wrench
//   w_ij = [f_ij ; (p_i − c) × f_ij / ρ]
// about the object's centre of mass c, torques scaled by ρ (the object's largest distance from c, so
// forces and torques are commensurate and the metric does not change with the object's size). The
// grasp wrench space is the convex hull of all w_ij (the L1 grasp: total normal force 1); epsilon is
// the radius of the largest ball about the origin inside it — the smallest wrench of any direction the
// grasp can resist with unit total normal force — and 0 when the origin is not strictly inside
// (no force closure).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace telegrasp {

struct GraspContact {
  Eigen::Vector3d p;  ///< contact point (m), any frame shared with c
  Eigen::Vector3d n;  ///< unit normal pushing into the object
};

/// Radius of the largest origin-centred ball in the convex hull of the columns of W (d × N, d ≥ 2);
/// 0 when the hull is degenerate (lower-dimensional) or does not strictly contain the origin.
double hull_origin_margin(const Eigen::MatrixXd& W);

/// The wrenches w_ij above (6 × (contacts · cone_edges)).
Eigen::MatrixXd contact_wrenches(const std::vector<GraspContact>& contacts, const Eigen::Vector3d& c, double rho, double mu,
                                 int cone_edges = 8);

/// Ferrari–Canny epsilon of the contacts (unitless: forces per unit total normal force, torques / ρ).
double ferrari_canny_epsilon(const std::vector<GraspContact>& contacts, const Eigen::Vector3d& c, double rho, double mu,
                             int cone_edges = 8);

}  // namespace telegrasp
