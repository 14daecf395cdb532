// Ferrari–Canny epsilon: the hull margin against closed forms (cubes, cross-polytopes, shifted and
// flat sets), against an independent dense support-function search, and the grasp metric's physics
// (two point contacts never close, friction makes three close, invariance to translation and scale).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "telegrasp/sim/grasp_quality.hpp"

namespace telegrasp {
namespace {

Eigen::MatrixXd cube_vertices(int d, double half, const Eigen::VectorXd& shift) {
  Eigen::MatrixXd W(d, 1 << d);
  for (int k = 0; k < (1 << d); ++k)
    for (int i = 0; i < d; ++i) W(i, k) = ((k >> i) & 1 ? half : -half) + shift[i];
  return W;
}

TEST(HullMargin, ClosedForms) {
  for (int d : {2, 3, 6}) {
    EXPECT_NEAR(hull_origin_margin(cube_vertices(d, 1.0, Eigen::VectorXd::Zero(d))), 1.0, 1e-9) << d;
    Eigen::VectorXd s = Eigen::VectorXd::Zero(d);
    s[0] = 0.5;
    EXPECT_NEAR(hull_origin_margin(cube_vertices(d, 1.0, s)), 0.5, 1e-9) << d;
    s[0] = 2.0;
    EXPECT_EQ(hull_origin_margin(cube_vertices(d, 1.0, s)), 0.0) << "the origin is outside";
    // Cross-polytope ±e_i: facets x·(±1,…,±1)/√d = 1/√d.
    Eigen::MatrixXd X(d, 2 * d);
    X << Eigen::MatrixXd::Identity(d, d), -Eigen::MatrixXd::Identity(d, d);
    EXPECT_NEAR(hull_origin_margin(X), 1.0 / std::sqrt(static_cast<double>(d)), 1e-9) << d;
  }
  // A flat set (all points in z = 0) has no interior in 3-d.
  Eigen::MatrixXd flat = cube_vertices(3, 1.0, Eigen::VectorXd::Zero(3));
  flat.row(2).setZero();
  EXPECT_EQ(hull_origin_margin(flat), 0.0);
  Eigen::MatrixXd nanset = cube_vertices(3, 1.0, Eigen::VectorXd::Zero(3));
  nanset(0, 0) = std::nan("");
  EXPECT_EQ(hull_origin_margin(nanset), 0.0);
}

// min over unit u of max_i u·w_i (the support function) is the inscribed radius: a dense random search
// with hill-climbing refinement, independent of qhull, from above.
double dense_margin(const Eigen::MatrixXd& W, std::mt19937& rng) {
  const int d = static_cast<int>(W.rows());
  std::normal_distribution<double> g;
  auto h = [&](const Eigen::VectorXd& u) { return (u.transpose() * W).maxCoeff(); };
  double best = 1e300;
  Eigen::VectorXd best_u(d);
  for (int k = 0; k < 200000; ++k) {
    Eigen::VectorXd u(d);
    for (int i = 0; i < d; ++i) u[i] = g(rng);
    u.normalize();
    const double v = h(u);
    if (v < best) best = v, best_u = u;
  }
  double step = 0.05;
  for (int it = 0; it < 20000; ++it) {
    Eigen::VectorXd u = best_u;
    for (int i = 0; i < d; ++i) u[i] += step * g(rng);
    u.normalize();
    const double v = h(u);
    if (v < best) best = v, best_u = u;
    else if (it % 200 == 199) step *= 0.7;
  }
  return best;
}

TEST(HullMargin, AgreesWithADenseSupportFunctionSearch) {
  std::mt19937 rng(5);
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 3; ++trial) {
    Eigen::MatrixXd W(6, 40);
    for (int c = 0; c < W.cols(); ++c)
      for (int r = 0; r < 6; ++r) W(r, c) = g(rng) + (r == 0 ? 0.2 : 0.0);
    const double q = hull_origin_margin(W);
    const double dense = dense_margin(W, rng);
    ASSERT_GT(q, 0.0);
    EXPECT_GE(dense, q - 1e-9) << "the inscribed ball cannot exceed any support value";
    EXPECT_LE(dense, q * 1.02) << "qhull " << q << " dense " << dense;
  }
}

std::vector<GraspContact> equator(int n, double radius, const Eigen::Vector3d& centre) {
  std::vector<GraspContact> out;
  for (int k = 0; k < n; ++k) {
    const double a = 2.0 * M_PI * k / n;
    const Eigen::Vector3d dir(std::cos(a), std::sin(a), 0.0);
    out.push_back({centre + radius * dir, -dir});
  }
  return out;
}

TEST(FerrariCanny, TwoPointContactsNeverCloseAndFrictionClosesThree) {
  const Eigen::Vector3d c = Eigen::Vector3d::Zero();
  EXPECT_EQ(ferrari_canny_epsilon(equator(2, 0.03, c), c, 0.03, 1.0), 0.0) << "no torque about the contact axis";
  EXPECT_EQ(ferrari_canny_epsilon(equator(3, 0.03, c), c, 0.03, 0.0), 0.0) << "frictionless normals through the centre";
  const double e3 = ferrari_canny_epsilon(equator(3, 0.03, c), c, 0.03, 0.3);
  const double e6 = ferrari_canny_epsilon(equator(3, 0.03, c), c, 0.03, 0.6);
  const double e10 = ferrari_canny_epsilon(equator(3, 0.03, c), c, 0.03, 1.0);
  EXPECT_GT(e3, 0.0);
  EXPECT_LT(e3, e6);
  EXPECT_LT(e6, e10);
  // Translation and scale (with ρ) leave it unchanged.
  const Eigen::Vector3d t(1.0, -2.0, 0.5);
  EXPECT_NEAR(ferrari_canny_epsilon(equator(3, 0.03, t), t, 0.03, 0.6), e6, 1e-9);
  EXPECT_NEAR(ferrari_canny_epsilon(equator(3, 0.06, c), c, 0.06, 0.6), e6, 1e-9);
  // A contact off the equator adds to the closure.
  auto four = equator(3, 0.03, c);
  four.push_back({Eigen::Vector3d(0, 0, 0.03), Eigen::Vector3d(0, 0, -1)});
  EXPECT_GT(ferrari_canny_epsilon(four, c, 0.03, 0.6), e6);
}

}  // namespace
}  // namespace telegrasp
