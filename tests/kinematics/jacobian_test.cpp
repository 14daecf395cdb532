// Fingertip Jacobians and the coupling Jacobian against central finite differences.
#include <gtest/gtest.h>

#include <random>

#include "support/test_paths.hpp"
#include "telegrasp/kinematics/kinematics.hpp"
#include "telegrasp/model/random_actuators.hpp"

namespace telegrasp {
namespace {

class FingertipJacobian : public ::testing::TestWithParam<std::string> {};

TEST_P(FingertipJacobian, JointJacobianMatchesCentralDifferences) {
  const HandModel m = test::bundled(GetParam());
  KinematicsData d(m), dp(m), dm(m);
  std::mt19937 rng(11);
  const double h = 1e-6;
  for (int trial = 0; trial < 200; ++trial) {
    for (int i = 0; i < m.num_q(); ++i) {
      const Joint& j = m.joints[m.q_joint[i]];
      d.q[i] = std::uniform_real_distribution<double>(j.lower + 2 * h, j.upper - 2 * h)(rng);
    }
    forward_kinematics(m, d);
    fingertip_jacobians(m, d);
    for (int i = 0; i < m.num_q(); ++i) {
      dp.q = d.q;
      dm.q = d.q;
      dp.q[i] += h;
      dm.q[i] -= h;
      forward_kinematics(m, dp);
      forward_kinematics(m, dm);
      for (int f = 0; f < m.num_fingertips(); ++f) {
        const Eigen::Vector3d fd = (dp.p_BF[f] - dm.p_BF[f]) / (2 * h);
        EXPECT_LT((fd - d.J_q.block<3, 1>(3 * f, i)).norm(), 1e-7) << m.fingertips[f].name << " q" << i;
      }
    }
  }
}

TEST_P(FingertipJacobian, ActuatorJacobianAndCouplingMatchCentralDifferences) {
  const HandModel m = test::bundled(GetParam());
  KinematicsData d(m), dp(m), dm(m);
  std::mt19937 rng(12);
  int checked = 0;
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::VectorXd a(m.num_actuators());
    a = random_actuators(m, rng);
    update_kinematics(m, a, d);
    const Eigen::MatrixXd C = coupling_jacobian(m, d);
    for (int i = 0; i < m.num_actuators(); ++i) {
      const double h = 1e-6 * (m.actuators[i].max - m.actuators[i].min);
      Eigen::VectorXd ap = a, am = a;
      ap[i] += h;
      am[i] -= h;
      actuators_to_joints(m, ap, dp);
      actuators_to_joints(m, am, dm);
      // Skip a coupling kink (a knot or a joint limit) inside the stencil: one-sided slopes differ there.
      const Eigen::VectorXd fd_q = (dp.q - dm.q) / (2 * h);
      const Eigen::VectorXd one_side = (dp.q - d.q) / h;
      if ((fd_q - one_side).cwiseAbs().maxCoeff() > 1e-6 * std::max(1.0, one_side.cwiseAbs().maxCoeff())) continue;
      EXPECT_LT((fd_q - C.col(i)).cwiseAbs().maxCoeff(), 1e-6) << m.actuators[i].name;
      forward_kinematics(m, dp);
      forward_kinematics(m, dm);
      for (int f = 0; f < m.num_fingertips(); ++f) {
        const Eigen::Vector3d fd = (dp.p_BF[f] - dm.p_BF[f]) / (2 * h);
        EXPECT_LT((fd - d.J_a.block<3, 1>(3 * f, i)).norm(), 1e-6 * std::max(1.0, fd.norm())) << m.fingertips[f].name;
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 150 * m.num_actuators());
  // J_a = J_q · C everywhere.
  EXPECT_LT((d.J_a - d.J_q * coupling_jacobian(m, d)).norm(), 1e-12);
}

INSTANTIATE_TEST_SUITE_P(BundledHands, FingertipJacobian, ::testing::Values("robotiq_3f", "schunk_svh", "human_hand", "haptic_3f"));

}  // namespace
}  // namespace telegrasp
