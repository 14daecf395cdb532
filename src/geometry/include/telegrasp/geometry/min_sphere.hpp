// Smallest enclosing sphere of a few points (the contact sphere of seed 000 §III, step 1).
//
// Exact (up to rounding) by Welzl's recursion on at most kMaxPoints points: expected O(n), and for
// the 3–5 fingertips of a hand a few dozen flops. No library in Debian offers it short of CGAL, whose
// Min_sphere_d brings a multi-precision kernel and allocation into a 1 kHz loop; for n ≤ 8 in 3-D the
// recursion below is short, allocation-free and tested against brute force over every support set.
#pragma once

#include <Eigen/Core>
#include <span>

namespace telegrasp {

struct Sphere {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< m, in the points' frame
  double radius = -1.0;                              ///< m; −1 for the empty set
  bool contains(const Eigen::Vector3d& p, double slack = 1e-12) const { return (p - center).norm() <= radius + slack * (1.0 + radius); }
};

inline constexpr int kMinSphereMaxPoints = 8;

/// Smallest sphere enclosing points (1 ≤ size ≤ kMinSphereMaxPoints; more are ignored). Points must be
/// finite. Coincident, collinear and coplanar sets are handled. Allocation-free, never throws.
Sphere min_enclosing_sphere(std::span<const Eigen::Vector3d> points);

/// The smallest sphere with every one of the 1–4 support points on its surface (circumsphere of the
/// set, centre in their affine hull); radius −1 when the set is degenerate (collinear 3, coplanar 4).
Sphere sphere_through(std::span<const Eigen::Vector3d> support);

}  // namespace telegrasp
