// Seed 000 eqs. 4–7: A·θ_M = q_F from the maximal-closure echo θ_M = [204 142 138 59].
#include <gtest/gtest.h>

#include "support/test_paths.hpp"
#include "telegrasp/kinematics/kinematics.hpp"
#include "telegrasp/kinematics/robotiq_linear_map.hpp"

namespace telegrasp {
namespace {

TEST(RobotiqLinearMap, ReproducesTheClosureEchoAndInvertsOnItsRange) {
  const HandModel m = test::bundled("robotiq_3f");
  const RobotiqLinearMap map(m);
  const Eigen::Vector4d echo(204, 142, 138, 59);
  KinematicsData d(m);
  actuators_to_joints(m, echo, d);
  const auto q = map.joints(echo);
  for (int i = 0; i < 11; ++i) EXPECT_NEAR(q[i], d.q[map.q_index()[i]], 1e-12) << RobotiqLinearMap::joint_names()[i];
  // Block structure: each joint moves with one motor at most. Finger C's echo (138) is still in phase 1,
  // where joint_2 has not started, so the linear map can never move C's middle phalanx (its row is zero).
  for (int i = 0; i < 11; ++i) EXPECT_LE((map.A().row(i).array() != 0).count(), 1);
  EXPECT_EQ(map.A().row(9).norm(), 0.0);  // finger_1_joint_2
  EXPECT_GT(map.A().row(5).norm(), 0.0);  // finger_2_joint_2: B's echo 142 is just into phase 3
  // A⁺ recovers any θ (A has full column rank).
  const Eigen::Vector4d theta(30, 200, 90, 140);
  EXPECT_LT((map.motors(map.joints(theta)) - theta).norm(), 1e-9);
  // Known values: finger A at 204 counts is in phase 3: joint_1 at its limit, joint_2 = (204−140)·π/200.
  EXPECT_NEAR(q[0], 1.2218, 1e-12);
  EXPECT_NEAR(q[1], 64 * 1.5708 / 100, 1e-12);
}

// Why the driver does not use it: mid-stroke the linear map misplaces the fingertip by millimetres (about 9 mm at worst).
TEST(RobotiqLinearMap, DeviatesFromTheFreeMotionModelMidStroke) {
  const HandModel m = test::bundled("robotiq_3f");
  const RobotiqLinearMap map(m);
  KinematicsData free_motion(m), linear(m);
  double worst = 0.0;
  for (double g = 0; g <= 204; g += 4) {
    const Eigen::Vector4d theta(g, g * 142 / 204, g * 138 / 204, 132.3);
    update_kinematics(m, theta, free_motion);
    const auto q = map.joints(Eigen::Vector4d(theta[0], theta[1], theta[2], 59));
    linear.q = free_motion.q;
    for (int i = 0; i < 11; ++i)
      if (RobotiqLinearMap::joint_names()[i].rfind("palm", 0) != 0) linear.q[map.q_index()[i]] = q[i];
    forward_kinematics(m, linear);
    worst = std::max(worst, (linear.p_BF[0] - free_motion.p_BF[0]).norm());
  }
  RecordProperty("worst_tip_error_m", std::to_string(worst));
  EXPECT_GT(worst, 0.005);
  EXPECT_LT(worst, 0.2);
}

}  // namespace
}  // namespace telegrasp
