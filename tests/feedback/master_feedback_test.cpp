// Contact forces to the 3-finger master: the generalised forces J_c^T F_e against central finite
// differences of the contact points through the forward kinematics (an independent path), and the
// master's forces against −scale · R_MB · F_e computed here, saturated and rate-limited.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "support/alloc_counter.hpp"
#include "support/test_paths.hpp"
#include "telegrasp/feedback/master_feedback.hpp"
#include "telegrasp/model/random_actuators.hpp"

namespace telegrasp {
namespace {

std::vector<FingertipContact> random_contacts(const HandModel& m, std::mt19937& rng, double f_max) {
  std::uniform_real_distribution<double> U(-0.004, 0.004), F(0.2, f_max);
  std::vector<FingertipContact> c(m.fingertips.size());
  for (size_t f = 0; f < c.size(); ++f) {
    const Fingertip& tip = m.fingertips[f];
    Eigen::Vector3d t1, t2;
    pad_axes(tip, t1, t2);
    c[f].contact = true;
    c[f].normal_force_n = F(rng);
    c[f].p_L = tip.p_LF + U(rng) * t1 + U(rng) * t2;
  }
  return c;
}

TEST(MasterFeedback, GeneralisedForcesMatchFiniteDifferencesOfTheContactPoints) {
  const HandModel robot = test::bundled("robotiq_3f"), master = test::bundled("haptic_3f");
  MasterFeedback fb(robot, master);
  std::mt19937 rng(4);
  KinematicsData d(robot);
  for (int n = 0; n < 50; ++n) {
    Eigen::VectorXd a(robot.num_actuators());
    a = random_actuators(robot, rng);
    const auto contacts = random_contacts(robot, rng, 40.0);
    fb.update(a, contacts, 0.001);
    // Independent: F_q,i = Σ_f F_e,f · ∂p_f/∂q_i by central differences of the FK.
    actuators_to_joints(robot, a, d);
    const Eigen::VectorXd q0 = d.q;
    Eigen::VectorXd expected = Eigen::VectorXd::Zero(robot.num_q());
    const double h = 1e-6;
    for (int i = 0; i < robot.num_q(); ++i) {
      Eigen::VectorXd qp = q0, qm = q0;
      qp[i] += h, qm[i] -= h;
      for (size_t f = 0; f < robot.fingertips.size(); ++f) {
        const int link = robot.fingertips[f].link;
        d.q = qp;
        forward_kinematics(robot, d);
        const Eigen::Vector3d pp = d.X_BL[static_cast<size_t>(link)] * contacts[f].p_L;
        d.q = qm;
        forward_kinematics(robot, d);
        const Eigen::Vector3d pm = d.X_BL[static_cast<size_t>(link)] * contacts[f].p_L;
        d.q = q0;
        forward_kinematics(robot, d);
        const Eigen::Vector3d F_e =
            contacts[f].normal_force_n * (d.X_BL[static_cast<size_t>(link)].R * robot.fingertips[f].n_L.normalized());
        expected[i] += F_e.dot((pp - pm) / (2 * h));
      }
    }
    ASSERT_LT((fb.generalized_forces() - expected).norm(), 1e-5 * (1.0 + expected.norm())) << "config " << n;
  }
}

TEST(MasterFeedback, TheMasterFeelsTheScaledSaturatedRateLimitedReaction) {
  const HandModel robot = test::bundled("robotiq_3f"), master = test::bundled("haptic_3f");
  MasterFeedbackOptions o;
  o.R_MB = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  MasterFeedback fb(robot, master, o);
  std::mt19937 rng(9);
  const Eigen::VectorXd a = robot.modes[0].ready;
  auto contacts = random_contacts(robot, rng, 50.0);
  contacts[1].normal_force_n = 200.0;  // beyond what the master renders: saturated at its 3 N
  for (int k = 0; k < 200; ++k) fb.update(a, contacts, 0.001);
  for (size_t f = 0; f < robot.fingertips.size(); ++f) {
    const int mf = fb.master_finger_of(static_cast<int>(f));
    ASSERT_GE(mf, 0);
    const double scale = master.fingertips[static_cast<size_t>(mf)].max_force / robot.fingertips[f].max_force;  // 3 / 60
    Eigen::Vector3d expected = -scale * (o.R_MB * fb.contact_forces_B()[f]);
    const double limit = master.fingertips[static_cast<size_t>(mf)].max_force;
    if (expected.norm() > limit) expected *= limit / expected.norm();
    EXPECT_LT((fb.forces_M()[static_cast<size_t>(mf)] - expected).norm(), 1e-9) << robot.fingertips[f].name;
    EXPECT_LE(fb.forces_M()[static_cast<size_t>(mf)].norm(), limit + 1e-12);
  }
  // A step to zero contact: each component moves by at most max_rate · dt per tick.
  const auto before = fb.forces_M();
  std::vector<FingertipContact> none(robot.fingertips.size());
  fb.update(a, none, 0.001);
  for (size_t k = 0; k < before.size(); ++k)
    EXPECT_LE((fb.forces_M()[k] - before[k]).cwiseAbs().maxCoeff(), o.max_rate_n_per_s * 0.001 + 1e-12);
  // NaN forces and a wrong-size contact list give no force, never a spike.
  MasterFeedback fresh(robot, master, o);
  auto bad = contacts;
  bad[0].normal_force_n = std::nan("");
  fresh.update(a, bad, 0.01);
  EXPECT_EQ(fresh.forces_M()[static_cast<size_t>(fresh.master_finger_of(0))].norm(), 0.0);
  fresh.update(a, std::vector<FingertipContact>(1), 0.01);
  for (const auto& F : fresh.forces_M()) EXPECT_EQ(F.norm(), 0.0);
  MasterFeedbackOptions not_rotation;
  not_rotation.R_MB = 2.0 * Eigen::Matrix3d::Identity();
  EXPECT_THROW(MasterFeedback(robot, master, not_rotation), ModelError);
  MasterFeedbackOptions short_inertia;
  short_inertia.inertia.resize(2);
  EXPECT_THROW(MasterFeedback(robot, master, short_inertia), ModelError);
}

// Seed eq. 12: the joints carry τ = G(q) − J_cᵀλ, λ = −F_e the force on the fingers; G from the URDF's
// inertials by default (or the given masses) for the configured gravity.
TEST(MasterFeedback, ReportsTheGravityTermAndTheJointLoad) {
  const HandModel robot = test::bundled("robotiq_3f"), master = test::bundled("haptic_3f");
  MasterFeedbackOptions o;
  o.gravity_B = Eigen::Vector3d(0, -9.81, 0);
  MasterFeedback fb(robot, master, o);
  std::mt19937 rng(4);
  const auto contacts = random_contacts(robot, rng, 20.0);
  const Eigen::VectorXd a = robot.modes[0].ready;
  fb.update(a, contacts, 0.01);
  KinematicsData d(robot);
  update_kinematics(robot, a, d);
  Eigen::VectorXd G(robot.num_q());
  gravity_generalized_forces(robot, d, urdf_inertia(robot), o.gravity_B, G);
  EXPECT_GT(G.norm(), 0.0);
  EXPECT_LT((fb.gravity_forces() - G).norm(), 1e-12);
  EXPECT_LT((fb.joint_torques() - (G + fb.generalized_forces())).norm(), 1e-12);
  EXPECT_GT(fb.generalized_forces().norm(), 0.0);
  o.inertia = collision_volume_inertia(robot, 1500.0, 0.005);
  MasterFeedback dense(robot, master, o);
  dense.update(a, contacts, 0.01);
  gravity_generalized_forces(robot, d, o.inertia, o.gravity_B, G);
  EXPECT_LT((dense.gravity_forces() - G).norm(), 1e-12);
}

TEST(MasterFeedback, ATickAllocatesNothing) {
  const HandModel robot = test::bundled("robotiq_3f"), master = test::bundled("haptic_3f");
  MasterFeedback fb(robot, master);
  std::mt19937 rng(2);
  const auto contacts = random_contacts(robot, rng, 30.0);
  Eigen::VectorXd a = robot.modes[0].ready;
  fb.update(a, contacts, 0.001);
  test::CountAllocations count;
  for (int k = 0; k < 100; ++k) {
    a[0] = 100 + k;
    fb.update(a, contacts, 0.001);
  }
  EXPECT_EQ(count.count(), 0);
}

}  // namespace
}  // namespace telegrasp
