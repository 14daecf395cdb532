#include "telegrasp/geometry/min_sphere.hpp"

#include <Eigen/Dense>
#include <array>
#include <cmath>

namespace telegrasp {

Sphere sphere_through(std::span<const Eigen::Vector3d> s) {
  Sphere out;
  const size_t n = s.size();
  if (n == 0) return out;
  const Eigen::Vector3d& a = s[0];
  if (n == 1) {
    out.center = a;
    out.radius = 0.0;
    return out;
  }
  if (n == 2) {
    out.center = 0.5 * (s[0] + s[1]);
    out.radius = 0.5 * (s[1] - s[0]).norm();
    return out;
  }
  // Centre x = a + Σ λ_k u_k in the affine hull, with (x − a)·u_j = |u_j|²/2 for every u_j = s_j − a.
  const int m = static_cast<int>(n) - 1;  // 2 or 3
  Eigen::Matrix3d G = Eigen::Matrix3d::Identity();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  std::array<Eigen::Vector3d, 3> u;
  for (int j = 0; j < m; ++j) u[static_cast<size_t>(j)] = s[static_cast<size_t>(j) + 1] - a;
  double scale = 0.0;
  for (int j = 0; j < m; ++j) {
    for (int k = 0; k < m; ++k) G(j, k) = u[static_cast<size_t>(j)].dot(u[static_cast<size_t>(k)]);
    rhs[j] = 0.5 * G(j, j);
    scale = std::max(scale, G(j, j));
  }
  if (scale <= 0.0) return out;
  double det = 0.0;
  Eigen::Vector3d lambda = Eigen::Vector3d::Zero();
  if (m == 2) {
    const Eigen::Matrix2d G2 = G.topLeftCorner<2, 2>();
    det = G2.determinant();
    if (std::abs(det) <= 1e-12 * scale * scale) return out;
    lambda.head<2>() = G2.inverse() * rhs.head<2>();
  } else {
    det = G.determinant();
    if (std::abs(det) <= 1e-12 * scale * scale * scale) return out;
    lambda = G.partialPivLu().solve(rhs);
  }
  Eigen::Vector3d x = a;
  for (int j = 0; j < m; ++j) x += lambda[j] * u[static_cast<size_t>(j)];
  out.center = x;
  out.radius = (x - a).norm();
  return out;
}

namespace {

// Smallest sphere with the r points of R on its boundary and containing them; for degenerate support
// sets (collinear, coplanar) the smallest over the subsets that still contains all of R.
Sphere trivial(const std::array<Eigen::Vector3d, 4>& R, int r) {
  Sphere best = sphere_through(std::span<const Eigen::Vector3d>(R.data(), static_cast<size_t>(r)));
  if (best.radius >= 0.0 || r <= 2) return best;
  // Degenerate: try every proper subset of size ≥ 2.
  best.radius = -1.0;
  std::array<Eigen::Vector3d, 4> sub;
  for (int mask = 1; mask < (1 << r) - 1; ++mask) {
    int k = 0;
    for (int i = 0; i < r; ++i)
      if (mask & (1 << i)) sub[static_cast<size_t>(k++)] = R[static_cast<size_t>(i)];
    if (k < 2) continue;
    const Sphere c = sphere_through(std::span<const Eigen::Vector3d>(sub.data(), static_cast<size_t>(k)));
    if (c.radius < 0.0) continue;
    bool all = true;
    for (int i = 0; i < r && all; ++i) all = c.contains(R[static_cast<size_t>(i)], 1e-9);
    if (all && (best.radius < 0.0 || c.radius < best.radius)) best = c;
  }
  return best;
}

Sphere welzl(std::array<Eigen::Vector3d, kMinSphereMaxPoints>& P, int n, std::array<Eigen::Vector3d, 4>& R, int r) {
  if (n == 0 || r == 4) return trivial(R, r);
  const Eigen::Vector3d p = P[static_cast<size_t>(n) - 1];
  Sphere d = welzl(P, n - 1, R, r);
  if (d.radius >= 0.0 && d.contains(p, 1e-10)) return d;
  R[static_cast<size_t>(r)] = p;
  d = welzl(P, n - 1, R, r + 1);
  // Move to front: points that forced the boundary are tried first by later calls.
  for (int i = n - 1; i > 0; --i) std::swap(P[static_cast<size_t>(i)], P[static_cast<size_t>(i) - 1]);
  P[0] = p;
  return d;
}

}  // namespace

Sphere min_enclosing_sphere(std::span<const Eigen::Vector3d> points) {
  const int n = static_cast<int>(std::min<size_t>(points.size(), kMinSphereMaxPoints));
  std::array<Eigen::Vector3d, kMinSphereMaxPoints> P;
  for (int i = 0; i < n; ++i) P[static_cast<size_t>(i)] = points[static_cast<size_t>(i)];
  std::array<Eigen::Vector3d, 4> R;
  return welzl(P, n, R, 0);
}

}  // namespace telegrasp
