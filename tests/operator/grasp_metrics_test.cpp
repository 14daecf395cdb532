// Seed 001 eq. 1–3, the line-fit differentiator and the minimal enclosing sphere, against closed forms
// and brute force.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "support/test_paths.hpp"
#include "telegrasp/geometry/min_sphere.hpp"
#include "telegrasp/intent/line_fit_differentiator.hpp"
#include "telegrasp/model/grasp_taxonomy.hpp"
#include "telegrasp/operator/grasp_metrics.hpp"

#include <fstream>
#include <sstream>

#include <Eigen/Geometry>

namespace telegrasp {
namespace {

TEST(GraspMetrics, DistancesFollowEquationOneWithTheMidpoint) {
  const Eigen::Vector3d t(0.0, 0.0, 0.0), i(0.08, 0.01, 0.0), m(0.08, -0.02, 0.0);
  const GraspMetrics g = compute_grasp_metrics(t, i, m);
  EXPECT_NEAR(g.d[0], (0.5 * (i + m) - t).norm(), 1e-15);  // p_c = (p_m + p_i)/2, not their difference
  EXPECT_NEAR(g.d[1], 0.03, 1e-15);
  EXPECT_NEAR(g.d[2], i.norm(), 1e-15);
  EXPECT_NEAR(g.d[3], m.norm(), 1e-15);
  // Rigid motion of the hand changes nothing (the operator may grasp anywhere, in any orientation).
  const Eigen::Matrix3d R = Eigen::AngleAxisd(1.1, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d p(0.3, -0.2, 0.5);
  const GraspMetrics h = compute_grasp_metrics(R * t + p, R * i + p, R * m + p);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(h.d[static_cast<size_t>(k)], g.d[static_cast<size_t>(k)], 1e-14);
  EXPECT_NEAR(h.area, g.area, 1e-16);
}

TEST(GraspMetrics, HeronEqualsTheCrossProductAreaIncludingNeedles) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  for (int n = 0; n < 2000; ++n) {
    const Eigen::Vector3d a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
    // Every tenth triangle is a needle: c almost on the segment ab.
    Eigen::Vector3d c(u(rng), u(rng), u(rng));
    if (n % 10 == 0) c = a + 0.3 * (b - a) + Eigen::Vector3d(1e-6, 0, 0);
    const double cross = 0.5 * (b - a).cross(c - a).norm();
    const double heron = heron_area((b - a).norm(), (c - b).norm(), (a - c).norm());
    EXPECT_NEAR(heron, cross, 1e-12 + 1e-9 * cross) << n;
  }
  EXPECT_EQ(heron_area(1.0, 0.4, 0.5), 0.0);  // violates the triangle inequality: 0, not NaN
  EXPECT_NEAR(heron_area(1.0, 1.0, 1.0), std::sqrt(3.0) / 4.0, 1e-15);
}

TEST(LineFitDifferentiator, ExactOnStraightLinesWithIrregularTimesAndGaps) {
  LineFitDifferentiator<2> d(0.1);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> dt(0.0005, 0.012);
  double t = 0.0;
  for (int n = 0; n < 400; ++n) {
    t += dt(rng);
    if (n == 200) t += 0.04;  // a dropped burst
    d.push(t, {2.0 - 0.7 * t, 0.25});
    if (d.size() >= 2) {
      EXPECT_NEAR(d.slope(0), -0.7, 1e-9);
      EXPECT_NEAR(d.value(0), 2.0 - 0.7 * t, 1e-9);
      EXPECT_NEAR(d.slope(1), 0.0, 1e-12);
    }
  }
  EXPECT_TRUE(d.ready());
  EXPECT_LE(d.span(), 0.1 + 1e-12);
}

TEST(LineFitDifferentiator, AttenuatesTremorAndKeepsHandMotion) {
  // Uniform 1 kHz: the slope of sin(2πft) over a 100 ms window has gain 3(sin x − x cos x)/x³ with
  // x = π f W (the Lanczos differentiator); 1 Hz passes (> 0.98), 10 Hz tremor is cut to 0.30.
  auto gain = [](double f) {
    LineFitDifferentiator<1> d(0.1);
    double peak = 0.0;
    for (int n = 0; n < 3000; ++n) {
      const double t = n * 1e-3;
      d.push(t, {std::sin(2 * M_PI * f * t)});
      if (t > 1.0) peak = std::max(peak, std::abs(d.slope(0)));
    }
    return peak / (2 * M_PI * f);
  };
  auto theory = [](double f) {
    const double x = M_PI * f * 0.1;
    return 3 * (std::sin(x) - x * std::cos(x)) / (x * x * x);
  };
  EXPECT_NEAR(gain(1.0), theory(1.0), 0.01);
  EXPECT_GT(gain(1.0), 0.98);
  EXPECT_NEAR(gain(10.0), theory(10.0), 0.02);
  EXPECT_LT(gain(10.0), 0.32);
}

// Brute force: every 2-, 3- and 4-point support set's circumsphere; the smallest enclosing all.
Sphere brute_force(const std::vector<Eigen::Vector3d>& p) {
  Sphere best;
  const int n = static_cast<int>(p.size());
  if (n == 1) return sphere_through(p);
  for (int mask = 1; mask < (1 << n); ++mask) {
    std::vector<Eigen::Vector3d> s;
    for (int i = 0; i < n; ++i)
      if (mask & (1 << i)) s.push_back(p[static_cast<size_t>(i)]);
    if (s.size() < 2 || s.size() > 4) continue;
    const Sphere c = sphere_through(s);
    if (c.radius < 0) continue;
    bool all = true;
    for (const auto& q : p) all = all && (q - c.center).norm() <= c.radius * (1 + 1e-9) + 1e-12;
    if (all && (best.radius < 0 || c.radius < best.radius)) best = c;
  }
  return best;
}

TEST(MinEnclosingSphere, MatchesBruteForceOnRandomAndDegenerateSets) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  for (int trial = 0; trial < 3000; ++trial) {
    const int n = 1 + trial % 6;
    std::vector<Eigen::Vector3d> p;
    for (int i = 0; i < n; ++i) p.emplace_back(u(rng), u(rng), u(rng));
    if (trial % 7 == 1 && n >= 3) p[2] = 0.5 * (p[0] + p[1]);                               // collinear
    if (trial % 7 == 2 && n >= 4) p[3] = p[0] + 0.3 * (p[1] - p[0]) + 0.2 * (p[2] - p[0]);  // coplanar
    if (trial % 7 == 3 && n >= 2) p[1] = p[0];                                              // coincident
    const Sphere w = min_enclosing_sphere(p);
    const Sphere b = brute_force(p);
    ASSERT_GE(b.radius, 0.0);
    EXPECT_NEAR(w.radius, b.radius, 1e-9) << trial;
    for (const auto& q : p) EXPECT_LE((q - w.center).norm(), w.radius + 1e-9);
  }
}

TEST(MinEnclosingSphere, ClosedForms) {
  // Three fingertips on an equilateral triangle of side s: the circumcircle, radius s/√3.
  const double s = 0.06;
  std::vector<Eigen::Vector3d> tri{{0, 0, 0}, {s, 0, 0}, {s / 2, s * std::sqrt(3.0) / 2, 0}};
  EXPECT_NEAR(min_enclosing_sphere(tri).radius, s / std::sqrt(3.0), 1e-14);
  // Obtuse triangle: the longest side is the diameter.
  std::vector<Eigen::Vector3d> obtuse{{0, 0, 0}, {0.1, 0, 0}, {0.05, 0.01, 0}};
  const Sphere o = min_enclosing_sphere(obtuse);
  EXPECT_NEAR(o.radius, 0.05, 1e-14);
  EXPECT_NEAR((o.center - Eigen::Vector3d(0.05, 0, 0)).norm(), 0.0, 1e-14);
  // Regular tetrahedron of edge a: circumradius a·√(3/8).
  const double a = 0.05;
  std::vector<Eigen::Vector3d> tet{{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  for (auto& v : tet) v *= a / (2 * std::sqrt(2.0));
  EXPECT_NEAR(min_enclosing_sphere(tet).radius, a * std::sqrt(3.0 / 8.0), 1e-14);
}

TEST(GraspTaxonomy, TwelveGraspsInTableOneWithModes) {
  ASSERT_EQ(grasp_table().size(), 12u);
  int per_mode[5] = {};
  for (const auto& g : grasp_table()) ++per_mode[static_cast<int>(g.mode)];
  EXPECT_EQ(per_mode[static_cast<int>(ControlMode::kBasic)], 7);  // seed 001: "Basic covers 7 of the 12"
  EXPECT_EQ(per_mode[static_cast<int>(ControlMode::kPinch)], 3);
  EXPECT_EQ(per_mode[static_cast<int>(ControlMode::kScissor)], 1);
  EXPECT_EQ(per_mode[static_cast<int>(ControlMode::kRing)], 1);
  ASSERT_NE(find_grasp("tip_pinch"), nullptr);
  EXPECT_EQ(find_grasp("tip_pinch")->feix_id, 24);
  EXPECT_EQ(find_grasp("no_such_grasp"), nullptr);
  for (const auto& g : grasp_table()) {
    EXPECT_EQ(find_grasp(g.name), &g);
    for (char c : g.name)
      EXPECT_TRUE(std::islower(static_cast<unsigned char>(c)) || std::isdigit(static_cast<unsigned char>(c)) || c == '_') << g.name;
  }
  EXPECT_EQ(closing_metric(ControlMode::kBasic), 0);
  EXPECT_EQ(closing_metric(ControlMode::kPinch), 0);
  EXPECT_EQ(closing_metric(ControlMode::kScissor), 1);
  EXPECT_EQ(closing_metric(ControlMode::kRing), 3);
  EXPECT_EQ(parse_control_mode("ring"), ControlMode::kRing);
  EXPECT_FALSE(parse_control_mode("wide").has_value());
}

// Table 1's grasps carry the Feix (and, where there is one, Cutkosky) numbers whose names they are.
TEST(GraspTaxonomy, NamesAndNumbersAgreeWithTheReferenceTaxonomies) {
  TELEGRASP_REQUIRE_SHARED(shared);
  const auto path = shared / "reference/taxonomy/feix2016_grasp_taxonomy.csv";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " absent";
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);                                   // header: feix_id,name,type,opposition,thumb,vf1,vf2,vf3,cutkosky_id,...
  std::map<int, std::pair<std::string, std::string>> feix;  // id → snake name, cutkosky id
  while (std::getline(in, line)) {
    std::vector<std::string> c;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) c.push_back(cell);
    if (c.size() < 9) continue;
    std::string snake;
    for (char ch : c[1]) snake += (ch == ' ' || ch == '-') ? '_' : static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    feix[std::stoi(c[0])] = {snake, c[8]};
  }
  ASSERT_EQ(feix.size(), 33u);
  for (const auto& g : grasp_table()) {
    ASSERT_TRUE(feix.count(g.feix_id)) << g.name;
    EXPECT_EQ(feix[g.feix_id].first, g.name) << "Feix #" << g.feix_id;
    EXPECT_EQ(feix[g.feix_id].second, g.cutkosky_id ? std::to_string(g.cutkosky_id) : std::string()) << g.name;
  }
}

}  // namespace
}  // namespace telegrasp
