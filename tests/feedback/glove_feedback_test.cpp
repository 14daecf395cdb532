// Glove feedback: seed eq. 16 through the human-hand Jacobian with a damped pseudo-inverse, checked
// against an SVD computation of the same damped solution (an independent path), the undamped inverse
// recovered where the finger is well conditioned, bounded output at a straight finger, the joint
// correspondence from the tip, and vibration levels from the thresholds.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <random>

#include "support/alloc_counter.hpp"
#include "support/test_paths.hpp"
#include "telegrasp/feedback/glove_feedback.hpp"
#include "telegrasp/feedback/master_feedback.hpp"

namespace telegrasp {
namespace {

TEST(GloveFeedback, TheJointCorrespondenceRunsFromTheTip) {
  const HandModel robot = test::bundled("robotiq_3f"), human = test::bundled("human_hand");
  GloveFeedback g(robot, human);
  Eigen::VectorXd F_q = Eigen::VectorXd::Zero(robot.num_q());
  for (const char* n : {"finger_2_joint_3", "finger_2_joint_1", "palm_finger_2_joint"}) ASSERT_GE(robot.find_q(n), 0) << n;
  // Robotiq operator_fingers: index → finger_b (finger_2): its joint_3 ↔ index_dip, joint_2 ↔ pip,
  // joint_1 ↔ mcp, palm_finger_2_joint (scissor) ↔ abduction.
  F_q[robot.find_q("finger_2_joint_3")] = 1.0;
  F_q[robot.find_q("finger_2_joint_1")] = 2.0;
  F_q[robot.find_q("palm_finger_2_joint")] = 3.0;
  g.update(F_q, Eigen::VectorXd::Constant(human.num_q(), 0.3), 0.01);
  const auto& tau = g.operator_torques();
  EXPECT_DOUBLE_EQ(tau[human.find_q("index_dip")], 0.05);
  EXPECT_DOUBLE_EQ(tau[human.find_q("index_mcp")], 0.10);
  EXPECT_DOUBLE_EQ(tau[human.find_q("index_abduction")], 0.15);
  EXPECT_EQ(tau[human.find_q("index_pip")], 0.0);
  EXPECT_EQ(tau[human.find_q("middle_dip")], 0.0);
}

TEST(GloveFeedback, DampedPseudoInverseAgreesWithAnSvdAndRecoversWellConditionedForces) {
  const HandModel robot = test::bundled("robotiq_3f"), human = test::bundled("human_hand");
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  KinematicsData d(human);
  for (double damping : {0.01, 1e-7}) {
    GloveFeedbackOptions o;
    o.damping_m = damping;
    o.max_rate_n_per_s = 1e9;  // no rate limit here
    GloveFeedback g(robot, human, o);
    for (int n = 0; n < 20; ++n) {
      Eigen::VectorXd q(human.num_q());
      for (int i = 0; i < q.size(); ++i) {
        const Joint& j = human.joints[static_cast<size_t>(human.q_joint[static_cast<size_t>(i)])];
        q[i] = j.lower + (0.2 + 0.6 * (0.5 + 0.5 * U(rng))) * (j.upper - j.lower);  // away from the limits
      }
      Eigen::VectorXd F_q(robot.num_q());
      for (int i = 0; i < F_q.size(); ++i) F_q[i] = U(rng);
      g.update(F_q, q, 1.0);
      d.q = q;
      forward_kinematics(human, d);
      fingertip_jacobians(human, d);
      for (int k = 0; k < 3; ++k) {
        const int hf = g.human_fingertip_of(k);
        ASSERT_GE(hf, 0);
        const Eigen::MatrixXd J = d.J_q.block(3 * hf, 0, 3, human.num_q());
        const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeThinU | Eigen::ComputeThinV);
        Eigen::Vector3d F = Eigen::Vector3d::Zero();
        for (int i = 0; i < svd.singularValues().size(); ++i) {
          const double s = svd.singularValues()[i];
          F += s / (s * s + damping * damping) * svd.matrixU().col(i) * svd.matrixV().col(i).dot(g.operator_torques());
        }
        EXPECT_LT((g.forces_H()[static_cast<size_t>(k)] - F).norm(), 1e-6 * (1.0 + F.norm())) << "finger " << k << " config " << n;
      }
    }
  }
  // With negligible damping and torques that a fingertip force can produce (τ = J^T F), eq. 16 gives F back.
  GloveFeedbackOptions o;
  o.damping_m = 1e-7;
  o.max_rate_n_per_s = 1e9;
  o.scale = 1.0;
  GloveFeedback g(robot, human, o);
  Eigen::VectorXd q(human.num_q());  // 40 % into every joint's range: well conditioned
  for (int i = 0; i < q.size(); ++i) {
    const Joint& j = human.joints[static_cast<size_t>(human.q_joint[static_cast<size_t>(i)])];
    q[i] = j.lower + 0.4 * (j.upper - j.lower);
  }
  d.q = q;
  forward_kinematics(human, d);
  fingertip_jacobians(human, d);
  // Build F_q on the robot so that the index's τ_h equals J^T F_true over its four joints.
  const int hf = g.human_fingertip_of(1);
  const Eigen::Vector3d F_true(0.3, -0.5, 0.2);
  const Eigen::VectorXd tau = d.J_q.block(3 * hf, 0, 3, human.num_q()).transpose() * F_true;
  Eigen::VectorXd F_q = Eigen::VectorXd::Zero(robot.num_q());
  const char* rj[4] = {"palm_finger_2_joint", "finger_2_joint_1", "finger_2_joint_2", "finger_2_joint_3"};
  const char* hj[4] = {"index_abduction", "index_mcp", "index_pip", "index_dip"};
  for (int i = 0; i < 4; ++i) F_q[robot.find_q(rj[i])] = tau[human.find_q(hj[i])];
  g.update(F_q, q, 1.0);
  EXPECT_LT((g.forces_H()[1] - F_true).norm(), 1e-6);
}

TEST(GloveFeedback, AStraightFingerStaysBoundedAndLevelsFollowTheThresholds) {
  const HandModel robot = test::bundled("robotiq_3f"), human = test::bundled("human_hand");
  GloveFeedbackOptions o;
  o.max_rate_n_per_s = 1e9;
  GloveFeedback g(robot, human, o);
  Eigen::VectorXd F_q = Eigen::VectorXd::Zero(robot.num_q());
  F_q[robot.find_q("finger_2_joint_3")] = 2.0;  // torque at the dip of a straight finger
  g.update(F_q, Eigen::VectorXd::Zero(human.num_q()), 1.0);
  // |F| ≤ |τ| / (2λ): the damped inverse's bound (σ/(σ² + λ²) ≤ 1/(2λ)).
  EXPECT_LE(g.forces_H()[1].norm(), g.operator_torques().norm() / (2 * o.damping_m) + 1e-9);
  EXPECT_TRUE(g.forces_H()[1].allFinite());
  // Levels: the number of thresholds reached.
  const double mag = g.forces_H()[1].norm();
  int expected = 0;
  for (double th : o.levels_n) expected += mag >= th;
  EXPECT_EQ(g.levels()[1], expected);
  EXPECT_EQ(g.levels()[2], 0);
  // Rate limit: from zero, one 10 ms tick moves |F| by at most 1 N at 100 N/s.
  GloveFeedback slow(robot, human);
  slow.update(F_q, Eigen::VectorXd::Constant(human.num_q(), 0.4), 0.01);
  EXPECT_LE(slow.forces_H()[1].norm(), 1.0 + 1e-12);
  // NaN torques or angles: no force, no throw.
  GloveFeedback nan(robot, human);
  F_q[0] = std::nan("");
  nan.update(F_q, Eigen::VectorXd::Constant(human.num_q(), std::nan("")), 0.01);
  for (const auto& F : nan.forces_H()) EXPECT_EQ(F.norm(), 0.0);
  GloveFeedbackOptions bad;
  bad.levels_n = {1.0, 0.5};
  EXPECT_THROW(GloveFeedback(robot, human, bad), ModelError);
}

// The glove path per tick: the robot's J_c^T F_e at the measured configuration, then eq. 16 through the
// human-hand Jacobian — no heap allocation (operator new or malloc).
TEST(GloveFeedback, ATickAllocatesNothing) {
  const HandModel robot = test::bundled("robotiq_3f"), human = test::bundled("human_hand");
  GloveFeedback g(robot, human);
  KinematicsData kin(robot);
  std::vector<FingertipContact> contacts(robot.fingertips.size());
  for (size_t f = 0; f < contacts.size(); ++f) {
    contacts[f].contact = true;
    contacts[f].normal_force_n = 5.0 + static_cast<double>(f);
    contacts[f].p_L = robot.fingertips[f].p_LF;
  }
  std::vector<Eigen::Vector3d> F_e(contacts.size()), p_c(contacts.size());
  Eigen::VectorXd F_q(robot.num_q()), a = robot.modes[0].ready, q_h = Eigen::VectorXd::Constant(human.num_q(), 0.4);
  update_kinematics(robot, a, kin);
  contact_generalized_forces(robot, kin, contacts, F_e, p_c, F_q);
  g.update(F_q, q_h, 0.001);
  test::CountAllocations count;
  for (int k = 0; k < 100; ++k) {
    a[0] = 100 + k;
    q_h[3] = 0.3 + 0.002 * k;
    update_kinematics(robot, a, kin);
    contact_generalized_forces(robot, kin, contacts, F_e, p_c, F_q);
    g.update(F_q, q_h, 0.001);
  }
  EXPECT_EQ(count.count(), 0);
  EXPECT_GT(g.levels()[1], 0);
}

}  // namespace
}  // namespace telegrasp
