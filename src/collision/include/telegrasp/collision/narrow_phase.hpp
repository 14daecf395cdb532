// The narrow phase of CollisionChecker: exact distances between the collision primitives it decides
// itself (boxes, capsules, spheres) and the separation bounds it culls with. Pure functions of their
// arguments (no state, no allocation, no FCL).
//
// Frames: every argument is posed in one common frame (the checker uses the hand's base frame B); a
// box is its centre c, its axes (the columns of R, orthonormal) and its half extents h; a segment is
// its midpoint and half vector (the points c + s·u, s ∈ [−1, 1]); a capsule or sphere is a segment
// (a sphere's has u = 0) swept by a radius. Units: m.
//
// Exact (to rounding): segment_distance, point_box_distance, box_box_distance (for disjoint boxes),
// box_distance; segment_box_distance to ~1e-12 of the segment length (a ternary search on a convex
// function). Conservative — never more than the true distance, so a positive value proves the shapes
// apart and culling by it never changes an answer: box_axis_gap (the gap between the projections on one
// of the 15 separating axes of two boxes) and box_separation (the largest of them; exactly > 0 iff the
// boxes are disjoint). For an oriented box enclosing another shape they bound that shape's distance
// from below too.
//
// FCL 0.7's GJK distance is not used for boxes: it can come out millimetres too large near contact
// (upstream fcl#508), which would let a step check pass a pair inside the margin.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "telegrasp/util/pose.hpp"

namespace telegrasp {

/// Distance between the segments p ± u and q ± v (Ericson, Real-Time Collision Detection 5.1.9).
inline double segment_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& u, const Eigen::Vector3d& q, const Eigen::Vector3d& v) {
  // Parametrise as P(s) = p − u + s·2u, s ∈ [0, 1].
  const Eigen::Vector3d p1 = p - u, d1 = 2 * u, q1 = q - v, d2 = 2 * v, r = p1 - q1;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0, t = 0;
  if (a <= 1e-18 && e <= 1e-18) return r.norm();
  if (a <= 1e-18) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= 1e-18) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > 1e-18 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p1 + s * d1) - (q1 + t * d2)).norm();
}

/// Distance from point p to the box (c, R, h); 0 inside.
inline double point_box_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& c, const Eigen::Matrix3d& R, const Eigen::Vector3d& h) {
  const Eigen::Vector3d q = R.transpose() * (p - c);
  return (q.cwiseAbs() - h).cwiseMax(0.0).norm();
}

/// Number of separating axes of two boxes: A's 3 face normals, B's 3, the 9 edge cross products.
constexpr int kBoxAxes = 15;

/// Gap between the projections of boxes A (axes Ra, half extents ha) and B (Rb, hb) on separating axis
/// `axis` (0–2: A's axes, 3–5: B's, 6–14: A's axis (axis − 6)/3 × B's axis (axis − 6)%3), t = c_B − c_A.
/// A lower bound on the distance between the boxes; −1e9 for a degenerate (parallel-edge) cross product.
inline double box_axis_gap(const Eigen::Matrix3d& Ra, const Eigen::Vector3d& ha, const Eigen::Matrix3d& Rb, const Eigen::Vector3d& hb,
                           const Eigen::Vector3d& t, int axis) {
  Eigen::Vector3d L;
  if (axis < 3) {
    L = Ra.col(axis);
  } else if (axis < 6) {
    L = Rb.col(axis - 3);
  } else {
    L = Ra.col((axis - 6) / 3).cross(Rb.col((axis - 6) % 3));
    const double n = L.norm();
    if (n < 1e-9) return -1e9;
    L /= n;
  }
  const double ra = ha.x() * std::abs(L.dot(Ra.col(0))) + ha.y() * std::abs(L.dot(Ra.col(1))) + ha.z() * std::abs(L.dot(Ra.col(2)));
  const double rb = hb.x() * std::abs(L.dot(Rb.col(0))) + hb.y() * std::abs(L.dot(Rb.col(1))) + hb.z() * std::abs(L.dot(Rb.col(2)));
  return std::abs(L.dot(t)) - ra - rb;
}

/// The largest box_axis_gap over the 15 axes: > 0 exactly when the boxes are disjoint (the
/// separating-axis theorem), and never more than their distance.
double box_separation(const Eigen::Matrix3d& Ra, const Eigen::Vector3d& ha, const Eigen::Matrix3d& Rb, const Eigen::Vector3d& hb,
                      const Eigen::Vector3d& t);

/// Exact distance between two DISJOINT boxes: the closest points of two disjoint convex polyhedra lie on
/// a vertex–face or edge–edge pair, so the minimum over the 16 vertex-to-box and the 144 edge–edge
/// distances is the distance (edge pairs whose midpoints are too far apart to beat the least so far are
/// skipped). (For intersecting boxes the value is meaningless: test box_separation.)
double box_box_distance(const Eigen::Vector3d& ca, const Eigen::Matrix3d& Ra, const Eigen::Vector3d& ha, const Eigen::Vector3d& cb,
                        const Eigen::Matrix3d& Rb, const Eigen::Vector3d& hb);

/// Distance from the segment c ± u to the box (cb, Rb, hb); 0 when they meet. The point–box distance is
/// convex along the segment: a ternary search to ~1e-12 of the segment length.
double segment_box_distance(const Eigen::Vector3d& c, const Eigen::Vector3d& u, const Eigen::Vector3d& cb, const Eigen::Matrix3d& Rb,
                            const Eigen::Vector3d& hb);

/// Exact distance between two boxes (full edge lengths size_A, size_B, posed in a common frame); 0 when
/// they intersect.
double box_distance(const Pose& X_A, const Eigen::Vector3d& size_A, const Pose& X_B, const Eigen::Vector3d& size_B);

}  // namespace telegrasp
