// The gravity term G(q) of seed eqs. 12–13: against central differences of the potential
// V_g = −Σ m_l p_l(q)·g, the URDF inertials as loaded, and Bullet's joint torques holding a hand still.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "support/test_paths.hpp"
#include "telegrasp/kinematics/kinematics.hpp"
#include "telegrasp/sim/sim_world.hpp"

namespace telegrasp {
namespace {

double potential(const HandModel& m, const KinematicsData& d, const std::vector<LinkInertia>& inertia, const Eigen::Vector3d& g_B) {
  double v = 0.0;
  for (size_t l = 0; l < m.links.size(); ++l) v -= inertia[l].mass_kg * (d.X_BL[l] * inertia[l].com_L).dot(g_B);
  return v;
}

Eigen::VectorXd random_q(const HandModel& m, std::mt19937& rng, double margin) {
  Eigen::VectorXd q(m.num_q());
  for (int i = 0; i < m.num_q(); ++i) {
    const Joint& j = m.joints[static_cast<size_t>(m.q_joint[static_cast<size_t>(i)])];
    q[i] = std::uniform_real_distribution<double>(j.lower + margin, j.upper - margin)(rng);
  }
  return q;
}

class Gravity : public ::testing::TestWithParam<std::string> {};

TEST_P(Gravity, EqualsCentralDifferencesOfThePotential) {
  const HandModel m = test::bundled(GetParam());
  for (const auto& inertia : {collision_volume_inertia(m, 1500.0, 0.005), urdf_inertia(m)}) {
    bool massive = false;  // the operator models' URDFs declare no inertials
    for (size_t l = 1; l < inertia.size(); ++l) massive |= inertia[l].mass_kg > 0;
    KinematicsData d(m), dp(m), dm(m);
    std::mt19937 rng(21);
    const double h = 1e-6;
    Eigen::VectorXd G(m.num_q());
    for (int trial = 0; trial < 50; ++trial) {
      const Eigen::Vector3d g_B = 9.81 * Eigen::Vector3d::Random().normalized();
      d.q = random_q(m, rng, 2 * h);
      forward_kinematics(m, d);
      gravity_generalized_forces(m, d, inertia, g_B, G);
      double scale = 0.0;
      for (int i = 0; i < m.num_q(); ++i) {
        dp.q = d.q, dm.q = d.q;
        dp.q[i] += h, dm.q[i] -= h;
        forward_kinematics(m, dp);
        forward_kinematics(m, dm);
        const double fd = (potential(m, dp, inertia, g_B) - potential(m, dm, inertia, g_B)) / (2 * h);
        EXPECT_NEAR(G[i], fd, 1e-7 + 1e-6 * std::abs(fd)) << m.joints[m.q_joint[i]].name;
        scale = std::max(scale, std::abs(fd));
      }
      if (massive) EXPECT_GT(scale, 0.0);  // the hand has mass and it matters somewhere
      else EXPECT_EQ(G.norm(), 0.0);
    }
  }
}

// A rotation of gravity by 180° flips G; with no gravity or no mass G is zero.
TEST_P(Gravity, IsLinearInGravityAndMass) {
  const HandModel m = test::bundled(GetParam());
  auto inertia = collision_volume_inertia(m, 1500.0, 0.005);
  KinematicsData d(m);
  std::mt19937 rng(5);
  d.q = random_q(m, rng, 0.0);
  forward_kinematics(m, d);
  const Eigen::Vector3d g(0.3, -9.0, 2.0);
  Eigen::VectorXd G1(m.num_q()), G2(m.num_q()), G0(m.num_q());
  gravity_generalized_forces(m, d, inertia, g, G1);
  gravity_generalized_forces(m, d, inertia, -2.0 * g, G2);
  EXPECT_LT((G2 + 2.0 * G1).norm(), 1e-12 * (1 + G1.norm()));
  gravity_generalized_forces(m, d, inertia, Eigen::Vector3d::Zero(), G0);
  EXPECT_EQ(G0.norm(), 0.0);
  for (auto& li : inertia) li.mass_kg = 0.0;
  gravity_generalized_forces(m, d, inertia, g, G0);
  EXPECT_EQ(G0.norm(), 0.0);
  gravity_generalized_forces(m, d, {}, g, G0);  // no entries: massless
  EXPECT_EQ(G0.norm(), 0.0);
}

INSTANTIATE_TEST_SUITE_P(Hands, Gravity, ::testing::Values("robotiq_3f", "schunk_svh", "human_hand", "haptic_3f"));

TEST(Gravity, UrdfInertialsAreLoaded) {
  const HandModel m = test::bundled("robotiq_3f");
  const int l = m.find_link("finger_1_link_1");
  ASSERT_GE(l, 0);
  EXPECT_DOUBLE_EQ(m.links[static_cast<size_t>(l)].inertia.mass_kg, 0.15);  // robots/robotiq_3f/robotiq_3f.urdf
  EXPECT_DOUBLE_EQ(m.links[0].inertia.mass_kg, 1.3);
  // The bundled URDFs put each centre of mass at the volume-weighted centre of the link's collision
  // primitives (robots/README.md): the loader reads <inertial><origin>.
  for (const char* hand : {"robotiq_3f", "schunk_svh"}) {
    const HandModel h = test::bundled(hand);
    const auto dense = collision_volume_inertia(h, 1.0, 0.0);
    int with_mass = 0;
    for (size_t k = 0; k < h.links.size(); ++k) {
      if (h.links[k].inertia.mass_kg <= 0) continue;
      ++with_mass;
      EXPECT_LT((h.links[k].inertia.com_L - dense[k].com_L).norm(), 2e-5) << hand << " " << h.links[k].name;
    }
    EXPECT_GT(with_mass, 10) << hand;
  }
}

// Bullet holds the hand still against gravity by its motors: at rest the torque each joint's motor
// (and limit) applies is G(q) of the links Bullet built (eq. 12 with λ = 0), for gravity along
// several directions of the hand's base frame, at the configuration Bullet reports.
class GravityInBullet : public ::testing::TestWithParam<std::string> {};

TEST_P(GravityInBullet, MotorTorquesAtRestEqualTheGravityTerm) {
  const HandModel m = test::bundled(GetParam());
  KinematicsData d(m);
  Eigen::VectorXd G(m.num_q()), q, qd;
  // Part-way closed: every joint off its limits, no finger touching another.
  Eigen::VectorXd a = m.home_actuators();
  for (int i = 0; i < a.size(); ++i) a[i] += 0.3 * (m.actuators[static_cast<size_t>(i)].max - a[i]);
  const Eigen::Vector3d dirs[] = {{0, 0, -1}, {0, -1, 0}, {1, 0, 0}, Eigen::Vector3d(-1, 1, -1).normalized()};
  int compared = 0;
  for (const Eigen::Vector3d& dir : dirs) {
    SimOptions o;
    o.gravity_W = 9.81 * dir;  // X_WB is the identity: g_B = g_W
    SimWorld sim(m, o);
    sim.reset_hand(a);
    sim.step(static_cast<int>(1.0 / o.time_step_s));
    sim.joint_state(q, qd);
    ASSERT_LT(qd.cwiseAbs().maxCoeff(), 1e-3) << "not at rest";
    d.q = q;
    forward_kinematics(m, d);
    gravity_generalized_forces(m, d, sim.link_inertia(), o.gravity_W, G);
    const double scale = G.cwiseAbs().maxCoeff();
    ASSERT_GT(scale, 1e-4);
    double worst = 0.0;
    for (int i = 0; i < m.num_q(); ++i) worst = std::max(worst, std::abs(sim.joint_torque(i) - G[i]) / scale);
    std::printf("%s g %s: max|G| %.4g N·m, worst |tau - G| / max|G| = %.2g\n", GetParam().c_str(),
                (std::to_string(dir.x()) + "," + std::to_string(dir.y()) + "," + std::to_string(dir.z())).c_str(), scale, worst);
    for (int i = 0; i < m.num_q(); ++i) {
      EXPECT_NEAR(sim.joint_torque(i), G[i], 1e-3 * scale + 1e-6) << m.joints[m.q_joint[i]].name << " g " << dir.transpose();
      ++compared;
    }
  }
  EXPECT_EQ(compared, 4 * m.num_q());
}

INSTANTIATE_TEST_SUITE_P(Hands, GravityInBullet, ::testing::Values("robotiq_3f", "schunk_svh"));

}  // namespace
}  // namespace telegrasp
