// Seed 001 eq. 1–3: finger distances, their per-operator normalisation and the triangle area.
//
// p_c is the midpoint of index and middle, (p_m + p_i)/2. The paper prints (p_m − p_i)/2, which is
// half the index→middle vector, not a point: d0 = |p_c − p_t| would then change with where the hand
// is in the workspace, which the paper's own argument for relative distances rules out (§3.1). The
// midpoint is the only reading under which d0 is "the thumb's distance to index and middle held side
// by side" that Basic and Pinch modes map.
#pragma once

#include <Eigen/Core>
#include <array>

namespace telegrasp {

inline constexpr int kNumGraspDistances = 4;  ///< d0, d1, d2, d3

struct GraspMetrics {
  std::array<double, kNumGraspDistances> d{};  ///< d0 = |p_c − p_t|, d1 = |p_m − p_i|, d2 = |p_i − p_t|, d3 = |p_m − p_t| (m)
  double area = 0.0;                           ///< area of the thumb–index–middle triangle (m²), eq. 3
};

/// Eq. 1 and eq. 3 from thumb, index and middle fingertip positions (any common frame, m).
GraspMetrics compute_grasp_metrics(const Eigen::Vector3d& p_t, const Eigen::Vector3d& p_i, const Eigen::Vector3d& p_m);

/// Heron's formula (eq. 3) for sides a, b, c, in Kahan's rearrangement that stays accurate for the
/// needle-like triangles of a closed hand; 0 when the sides violate the triangle inequality by rounding.
double heron_area(double a, double b, double c);

/// Eq. 2: (x − lo) / (hi − lo), not clamped (a value outside the calibrated range says so).
inline double normalise(double x, double lo, double hi) { return (x - lo) / (hi - lo); }

}  // namespace telegrasp
