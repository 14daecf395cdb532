// Grasp-force limiting: a fingertip at the object's force limit stops its finger closing further, over
// the limit it opens a little (opening always passes), the other fingers are untouched, NaN commands
// hold the measured value.
#include <gtest/gtest.h>

#include <cmath>

#include "support/test_paths.hpp"
#include "telegrasp/feedback/grasp_force_limiter.hpp"

namespace telegrasp {
namespace {

TEST(GraspForceLimiter, AFingerAtTheLimitStopsClosingAndMayOpen) {
  const HandModel m = test::bundled("robotiq_3f");
  GraspForceLimiter lim(m, 10.0, 0.1);
  std::vector<FingertipContact> c(3);
  c[0].normal_force_n = 9.5;  // finger A at 95 % of the 10 N limit (≥ 90 %: limited)
  c[1].normal_force_n = 5.0;  // finger B below
  const Eigen::VectorXd measured = (Eigen::VectorXd(4) << 120, 120, 120, 132.3).finished();
  Eigen::VectorXd out(4);
  // Closing all three: A is held at its measured value, B and C close.
  EXPECT_TRUE(lim.limit((Eigen::VectorXd(4) << 200, 200, 200, 132.3).finished(), measured, c, out));
  EXPECT_EQ(out[0], 120.0);
  EXPECT_EQ(out[1], 200.0);
  EXPECT_EQ(out[2], 200.0);
  EXPECT_EQ(out[3], 132.3);
  // Over the limit (11 N): A opens by 0.2 % of its 255-count range from where it is.
  c[0].normal_force_n = 11.0;
  lim.limit((Eigen::VectorXd(4) << 200, 200, 200, 132.3).finished(), measured, c, out);
  EXPECT_NEAR(out[0], 120.0 - 0.002 * 255.0, 1e-12);
  c[0].normal_force_n = 9.5;
  // Opening A passes.
  EXPECT_FALSE(lim.limit((Eigen::VectorXd(4) << 80, 200, 200, 132.3).finished(), measured, c, out));
  EXPECT_EQ(out[0], 80.0);
  // NaN command values hold the measured value.
  lim.limit((Eigen::VectorXd(4) << std::nan(""), 200, 200, 132.3).finished(), measured, c, out);
  EXPECT_EQ(out[0], 120.0);
  // Raising the limit releases it.
  GraspForceLimiter high(m, 50.0);
  EXPECT_FALSE(high.limit((Eigen::VectorXd(4) << 200, 200, 200, 132.3).finished(), measured, c, out));
  EXPECT_EQ(out[0], 200.0);
  EXPECT_THROW(GraspForceLimiter(m, 0.0), ModelError);
  EXPECT_THROW(GraspForceLimiter(m, 10.0, 1.0), ModelError);
}

TEST(GraspForceLimiter, SvhFlexionChannelsAreTheOnesLimited) {
  const HandModel m = test::bundled("schunk_svh");
  GraspForceLimiter lim(m, 4.0, 0.0);
  std::vector<FingertipContact> c(m.fingertips.size());
  c[static_cast<size_t>(m.find_fingertip("index"))].normal_force_n = 4.0;
  const Eigen::VectorXd measured = Eigen::VectorXd::Constant(m.num_actuators(), 0.3);
  const Eigen::VectorXd cmd = Eigen::VectorXd::Constant(m.num_actuators(), 0.6);
  Eigen::VectorXd out(m.num_actuators());
  EXPECT_TRUE(lim.limit(cmd, measured, c, out));
  EXPECT_EQ(out[m.find_actuator("Index_Finger_Proximal")], 0.3);
  EXPECT_EQ(out[m.find_actuator("Index_Finger_Distal")], 0.3);
  EXPECT_EQ(out[m.find_actuator("Middle_Finger_Proximal")], 0.6);
  EXPECT_EQ(out[m.find_actuator("Thumb_Flexion")], 0.6);
}

}  // namespace
}  // namespace telegrasp
