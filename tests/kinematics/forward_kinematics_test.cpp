// Forward kinematics against closed forms from the seed papers and against the upstream descriptions.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "support/reference_models.hpp"
#include "support/test_paths.hpp"
#include "telegrasp/kinematics/kinematics.hpp"
#include "telegrasp/model/loader.hpp"
#include "telegrasp/model/random_actuators.hpp"

namespace telegrasp {
namespace {

using test::bundled;

// Seed 000 eq. 1: the planar Robotiq finger,
//   x = l0 + l1 C1 + l2 C12 + l3 C123,  y = −(l1 S1 + l2 S12 + l3 S123),  R = [[C123, S123], [−S123, C123]].
// Our URDF's finger lies in the x–y plane of link_0 with the proximal segment bent by −0.5105 rad (the
// (0.050, −0.028) joint offset) and the −0.52 rad frame twist at joint_2. The paper measures its angles the
// other way round (its rotation [[C, S], [−S, C]] is Rz(−q)), so its angles are ours negated plus those
// constant offsets, and its l3 is the distance from joint_3 to the pad centre.
TEST(ForwardKinematics, RobotiqFingerEqualsSeedEquation1) {
  const HandModel m = bundled("robotiq_3f");
  KinematicsData d(m);
  std::mt19937 rng(1);
  const double l0 = 0.020, l1 = std::hypot(0.050, 0.028), l2 = 0.039;
  const double beta1 = std::atan2(-0.028, 0.050);
  for (const char* finger : {"finger_a", "finger_b", "finger_c"}) {
    const int f = m.find_fingertip(finger);
    const Fingertip& tip = m.fingertips[f];
    const double l3 = std::hypot(tip.p_LF.x(), tip.p_LF.y());
    const double gamma = std::atan2(tip.p_LF.y(), tip.p_LF.x());
    const int link0 = m.find_link(m.links[tip.link].name.substr(0, m.links[tip.link].name.size() - 1) + "0");
    ASSERT_GE(link0, 0);
    const std::string pre = m.links[link0].name.substr(0, m.links[link0].name.size() - 6);  // "finger_x"
    for (int trial = 0; trial < 500; ++trial) {
      update_kinematics(m, random_actuators(m, rng), d);
      const double q1 = d.q[m.find_q(pre + "joint_1")], q2 = d.q[m.find_q(pre + "joint_2")], q3 = d.q[m.find_q(pre + "joint_3")];
      // Paper angles.
      const double qf1 = -(q1 + beta1);
      const double qf2 = -(q2 - 0.52 - beta1);
      const double qf3 = -(q3 + gamma);
      const double x = l0 + l1 * std::cos(qf1) + l2 * std::cos(qf1 + qf2) + l3 * std::cos(qf1 + qf2 + qf3);
      const double y = -l1 * std::sin(qf1) - l2 * std::sin(qf1 + qf2) - l3 * std::sin(qf1 + qf2 + qf3);
      const Eigen::Vector3d p_0F = d.X_BL[link0].inverse() * d.p_BF[f];
      EXPECT_NEAR(p_0F.x(), x, 1e-12);
      EXPECT_NEAR(p_0F.y(), y, 1e-12);
      EXPECT_NEAR(p_0F.z(), tip.p_LF.z(), 1e-12);
      // Orientation: eq. 1's tip frame is rotated by −(q_F11+q_F12+q_F13) about z; link_3's x axis is γ off
      // the segment to the pad, so it sits at −(q_F11+q_F12+q_F13) − γ in link_0's x–y plane.
      const Eigen::Matrix3d R_03 = d.X_BL[link0].R.transpose() * d.X_BL[tip.link].R;
      EXPECT_NEAR(std::remainder(std::atan2(R_03(1, 0), R_03(0, 0)) + (qf1 + qf2 + qf3) + gamma, 2 * M_PI), 0.0, 1e-12);
      EXPECT_NEAR(R_03(2, 2), 1.0, 1e-12);
    }
  }
}

// Seed 000 eq. 3, the human thumb, corrected: the printed matrix has R33 = 1, which makes its third
// column (−s1, c1, 1) non-unit, so it is not a rotation. The DH chain Rz(q11)·Rx(−π/2)·Rz(q12+q13+q14)
// that produces its other entries has R33 = 0; the position column is unchanged.
Eigen::Matrix4d thumb_eq3_corrected(double q1, double q2, double q3, double q4, double a2, double a3, double a4) {
  const double c1 = std::cos(q1), s1 = std::sin(q1);
  const double c234 = std::cos(q2 + q3 + q4), s234 = std::sin(q2 + q3 + q4);
  const double reach = a3 * std::cos(q2 + q3) + a2 * std::cos(q2) + a4 * c234;
  const double lift = a3 * std::sin(q2 + q3) + a2 * std::sin(q2) + a4 * s234;
  Eigen::Matrix4d T;
  T << c234 * c1, -s234 * c1, -s1, c1 * reach,  //
      c234 * s1, -s234 * s1, c1, s1 * reach,    //
      -s234, -c234, 0.0, -lift,                 // printed: (−s234, −c234, 1, ...)
      0, 0, 0, 1;
  return T;
}

TEST(ForwardKinematics, HumanThumbEqualsCorrectedSeedEquation3) {
  // The printed matrix is not a rotation; the corrected one is.
  Eigen::Matrix4d printed = thumb_eq3_corrected(0.3, 0.2, 0.1, 0.4, 0.05, 0.04, 0.03);
  printed(2, 2) = 1.0;
  EXPECT_GT((printed.topLeftCorner<3, 3>().transpose() * printed.topLeftCorner<3, 3>() - Eigen::Matrix3d::Identity()).norm(), 0.5);
  for (double hand_length : {0.19, 0.16, 0.22}) {
    LoadOptions opt;
    opt.hand_length = hand_length;
    const HandModel m = load_hand(test::robots_dir() / "human_hand" / "actuation.yaml", opt);
    KinematicsData d(m);
    const double a2 = 0.251 * hand_length, a3 = 0.196 * hand_length, a4 = 0.158 * hand_length;  // Buchholz 1992
    const int base = m.find_link("thumb_base");
    const int tip = m.find_fingertip("thumb");
    const int distal = m.fingertips[tip].link;
    std::mt19937 rng(2);
    for (int trial = 0; trial < 500; ++trial) {
      const Eigen::VectorXd a = random_actuators(m, rng);
      update_kinematics(m, a, d);
      const Eigen::Matrix4d T = thumb_eq3_corrected(a[m.find_actuator("thumb_cmc_abduction")], a[m.find_actuator("thumb_cmc_flexion")],
                                                    a[m.find_actuator("thumb_mcp")], a[m.find_actuator("thumb_ip")], a2, a3, a4);
      const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
      EXPECT_NEAR((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
      const Pose X_0B = d.X_BL[base].inverse();
      EXPECT_NEAR((X_0B * d.p_BF[tip] - T.topRightCorner<3, 1>()).norm(), 0.0, 1e-12);
      EXPECT_NEAR(((X_0B.R * d.X_BL[distal].R) - R).norm(), 0.0, 1e-12);
    }
  }
}

TEST(ForwardKinematics, HumanHandScalesWithHandLength) {
  const HandModel nominal = bundled("human_hand");
  LoadOptions opt;
  opt.hand_length = 0.15;
  const HandModel small = load_hand(test::robots_dir() / "human_hand" / "actuation.yaml", opt);
  const double s = 0.15 / *nominal.nominal_hand_length;
  KinematicsData d1(nominal), d2(small);
  std::mt19937 rng(3);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd a = random_actuators(nominal, rng);
    update_kinematics(nominal, a, d1);
    update_kinematics(small, a, d2);
    for (size_t l = 0; l < nominal.links.size(); ++l) EXPECT_NEAR((s * d1.X_BL[l].p - d2.X_BL[l].p).norm(), 0.0, 1e-14);
  }
  // Middle fingertip of the open hand sits about one hand length from the wrist crease.
  update_kinematics(nominal, nominal.home_actuators(), d1);
  EXPECT_NEAR(d1.p_BF[nominal.find_fingertip("middle")].norm(), 0.19, 0.005);
}

TEST(ForwardKinematics, HapticMasterFingertipsAreTheThimbleCoordinates) {
  const HandModel m = bundled("haptic_3f");
  KinematicsData d(m);
  std::mt19937 rng(4);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd a = random_actuators(m, rng);
    update_kinematics(m, a, d);
    for (int f = 0; f < m.num_fingertips(); ++f) {
      const auto& ws = *m.fingertips[f].workspace_B;
      const Eigen::Vector3d centre = 0.5 * (ws.first + ws.second);
      EXPECT_NEAR((d.p_BF[f] - centre - a.segment<3>(3 * f)).norm(), 0.0, 1e-14);
      EXPECT_TRUE((d.p_BF[f].array() >= ws.first.array() - 1e-12).all());
      EXPECT_TRUE((d.p_BF[f].array() <= ws.second.array() + 1e-12).all());
      // The Jacobian of a thimble w.r.t. its own three actuators is the identity.
    }
    EXPECT_NEAR((d.J_a.block<3, 3>(3, 3) - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-14);
  }
}

// Our URDFs against the upstream descriptions: every link frame, random joint values inside the limits.
void compare_with_reference(const HandModel& m, const urdf::ModelInterface& ref, int trials, unsigned seed) {
  KinematicsData d(m);
  std::mt19937 rng(seed);
  int compared = 0;
  for (int trial = 0; trial < trials; ++trial) {
    std::map<std::string, double> q;
    for (int i = 0; i < m.num_q(); ++i) {
      const Joint& j = m.joints[m.q_joint[i]];
      d.q[i] = std::uniform_real_distribution<double>(j.lower, j.upper)(rng);
      q[j.name] = d.q[i];
      const auto rj = ref.getJoint(j.name);
      ASSERT_TRUE(rj) << "upstream has no joint " << j.name;
      ASSERT_TRUE(rj->limits);
      EXPECT_DOUBLE_EQ(rj->limits->lower, j.lower) << j.name;
      EXPECT_DOUBLE_EQ(rj->limits->upper, j.upper) << j.name;
    }
    forward_kinematics(m, d);
    const auto X_ref = test::reference_fk(ref, m.base_link(), q);
    for (size_t l = 0; l < m.links.size(); ++l) {
      const auto it = X_ref.find(m.links[l].name);
      ASSERT_NE(it, X_ref.end()) << "upstream has no link " << m.links[l].name;
      EXPECT_LT((it->second.translation() - d.X_BL[l].p).norm(), 1e-6) << m.links[l].name;
      EXPECT_LT((it->second.linear() - d.X_BL[l].R).norm(), 1e-6) << m.links[l].name;
      ++compared;
    }
  }
  EXPECT_EQ(compared, trials * static_cast<int>(m.links.size()));
}

TEST(ForwardKinematics, RobotiqAgreesWithUpstreamDescription) {
  TELEGRASP_REQUIRE_SHARED(shared);
  const auto ref = test::reference_robotiq(shared);
  const HandModel m = bundled("robotiq_3f");
  EXPECT_EQ(ref->links_.size(), m.links.size());
  compare_with_reference(m, *ref, 1000, 5);
}

TEST(ForwardKinematics, SvhAgreesWithUpstreamDescription) {
  TELEGRASP_REQUIRE_SHARED(shared);
  const auto ref = test::reference_svh(shared);
  const HandModel m = bundled("schunk_svh");
  compare_with_reference(m, *ref, 1000, 6);
}

// The SVH coupling equals the upstream <mimic> multipliers, clamped at the coupled joint's own limit.
TEST(ForwardKinematics, SvhCouplingMatchesUpstreamMimicTags) {
  TELEGRASP_REQUIRE_SHARED(shared);
  const auto ref = test::reference_svh(shared);
  const HandModel m = bundled("schunk_svh");
  KinematicsData d(m);
  std::mt19937 rng(7);
  int mimics = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::VectorXd a = random_actuators(m, rng);
    actuators_to_joints(m, a, d);
    for (const auto& [name, joint] : ref->joints_) {
      if (joint->type == urdf::Joint::FIXED) continue;
      const int qi = m.find_q(name);
      ASSERT_GE(qi, 0) << name;
      double expected;
      if (joint->mimic) {
        const std::string channel = joint->mimic->joint_name.substr(std::string("right_hand_").size());
        expected = joint->mimic->multiplier * a[m.find_actuator(channel)] + joint->mimic->offset;
        ++mimics;
      } else {
        expected = a[m.find_actuator(name.substr(std::string("right_hand_").size()))];
      }
      expected = std::clamp(expected, joint->limits->lower, joint->limits->upper);
      EXPECT_NEAR(d.q[qi], expected, 1e-12) << name;
    }
  }
  EXPECT_EQ(mimics, 200 * 10);
}

// The Robotiq free-motion phases (robots/robotiq_3f/actuation.yaml), written out independently.
TEST(ForwardKinematics, RobotiqCouplingFollowsFreeMotionPhases) {
  const HandModel m = bundled("robotiq_3f");
  KinematicsData d(m);
  const double m1 = 1.2218 / 140, m2 = 1.5708 / 100;
  for (double g = 0; g <= 255; g += 0.25) {
    Eigen::VectorXd a(4);
    a << g, g, g, g;
    actuators_to_joints(m, a, d);
    const double t1 = std::clamp(std::min(m1 * g, 1.2218), 0.0495, 1.2218);
    const double t2 = std::clamp(g <= 140 ? 0.0 : m2 * (g - 140), 0.0, 1.5708);
    const double t3 = std::clamp(-m1 * g, -1.2217, -0.0523);
    for (const char* f : {"finger_1_", "finger_2_", "finger_middle_"}) {
      EXPECT_NEAR(d.q[m.find_q(std::string(f) + "joint_1")], t1, 1e-12) << g;
      EXPECT_NEAR(d.q[m.find_q(std::string(f) + "joint_2")], t2, 1e-12) << g;
      EXPECT_NEAR(d.q[m.find_q(std::string(f) + "joint_3")], t3, 1e-12) << g;
    }
    const double b = -0.192 + g * (0.192 + 0.1784) / 255;
    EXPECT_NEAR(d.q[m.find_q("palm_finger_2_joint")], b, 1e-12);
    EXPECT_NEAR(d.q[m.find_q("palm_finger_1_joint")], -b, 1e-12);
  }
}

}  // namespace
}  // namespace telegrasp
