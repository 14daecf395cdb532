// IK round trips on seeded random reachable targets, limits and coupling respected, unreachable targets.
#include <gtest/gtest.h>

#include <random>

#include "support/test_paths.hpp"
#include "telegrasp/kinematics/ik.hpp"
#include "telegrasp/model/random_actuators.hpp"

namespace telegrasp {
namespace {

constexpr int kTrials = 10000;
constexpr double kResidual = 1e-4;  // 0.1 mm

void expect_within_limits(const HandModel& m, const Eigen::VectorXd& a) {
  KinematicsData d(m);
  actuators_to_joints(m, a, d);
  for (int i = 0; i < m.num_actuators(); ++i) {
    ASSERT_GE(a[i], m.actuators[i].min);
    ASSERT_LE(a[i], m.actuators[i].max);
  }
  for (int i = 0; i < m.num_q(); ++i) {
    const Joint& j = m.joints[m.q_joint[i]];
    ASSERT_GE(d.q[i], j.lower - 1e-12) << j.name;
    ASSERT_LE(d.q[i], j.upper + 1e-12) << j.name;
  }
}

// Robotiq: per finger, the scissor given (as the mode gives it), 10,000 random targets.
TEST(FingerIk, RobotiqRoundTripsRandomReachableTargets) {
  const HandModel m = test::bundled("robotiq_3f");
  std::vector<FingerIk> iks;
  for (const char* f : {"finger_a", "finger_b", "finger_c"}) iks.emplace_back(m, m.find_fingertip(f), m.find_actuator(f));
  KinematicsData d(m), check(m);
  std::mt19937 rng(31);
  int solved = 0, total = 0;
  double worst = 0.0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const Eigen::VectorXd truth = random_actuators(m, rng);
    update_kinematics(m, truth, d);
    const auto& ik = iks[trial % 3];
    Eigen::VectorXd a = truth;
    a[ik.actuator()] = std::uniform_real_distribution<double>(0, 255)(rng);  // forget the answer
    const IkResult r = ik.solve(d.p_BF[ik.fingertip()], a, {kResidual, 60});
    ++total;
    if (r.status == IkStatus::kSolved) ++solved;
    worst = std::max(worst, r.residual_m);
    // The reported residual is the true distance of the returned configuration.
    update_kinematics(m, a, check);
    EXPECT_NEAR((check.p_BF[ik.fingertip()] - d.p_BF[ik.fingertip()]).norm(), r.residual_m, 1e-12);
    for (int i = 0; i < 4; ++i) {
      if (i != ik.actuator()) {
        EXPECT_EQ(a[i], truth[i]);  // the other actuators are untouched
      }
    }
    if (trial % 100 == 0) expect_within_limits(m, a);
  }
  RecordProperty("worst_residual_m", std::to_string(worst));
  EXPECT_GE(solved, 0.999 * total) << "worst residual " << worst;
}

TEST(FingerIk, RobotiqReportsUnreachableTargets) {
  const HandModel m = test::bundled("robotiq_3f");
  const FingerIk ik(m, m.find_fingertip("finger_a"), m.find_actuator("finger_a"));
  Eigen::VectorXd a = m.modes[m.find_mode("basic")].ready;
  // A point 5 cm off the finger's plane cannot be reached by a one-motor finger.
  KinematicsData d(m);
  Eigen::VectorXd closed = a;
  closed[0] = 120;
  update_kinematics(m, closed, d);
  const Eigen::Vector3d off_plane = d.p_BF[m.find_fingertip("finger_a")] + Eigen::Vector3d(0, 0, 0.05);
  IkResult r = ik.solve(off_plane, a);
  EXPECT_EQ(r.status, IkStatus::kUnreachable);
  EXPECT_NEAR(r.residual_m, 0.05, 1e-3);  // the closest point is the in-plane projection
  expect_within_limits(m, a);
  // Far away: unreachable, answer still inside the limits.
  r = ik.solve(Eigen::Vector3d(3, 3, 3), a);
  EXPECT_EQ(r.status, IkStatus::kUnreachable);
  expect_within_limits(m, a);
  // Non-finite: invalid, actuators untouched.
  const Eigen::VectorXd before = a;
  r = ik.solve(Eigen::Vector3d(NAN, 0, 0), a);
  EXPECT_EQ(r.status, IkStatus::kInvalidInput);
  EXPECT_EQ(a, before);
}

TEST(FingerIk, RejectsAnActuatorThatDoesNotDriveTheTipAlone) {
  const HandModel m = test::bundled("robotiq_3f");
  // The scissor drives the top of finger B's chain, not its end.
  EXPECT_THROW(FingerIk(m, m.find_fingertip("finger_b"), m.find_actuator("scissor")), ModelError);
  EXPECT_THROW(FingerIk(m, m.find_fingertip("finger_a"), m.find_actuator("finger_b")), ModelError);
}

// SVH: whole hand over the 9 channels, 3 to 5 fingertip targets from one random configuration.
TEST(HandIk, SvhRoundTripsRandomReachableTargets) {
  const HandModel m = test::bundled("schunk_svh");
  HandIk ik(m);
  KinematicsData d(m), check(m);
  std::mt19937 rng(32);
  int solved = 0;
  double worst = 0.0;
  std::vector<IkTarget> targets;
  const Eigen::VectorXd home = m.home_actuators();
  for (int trial = 0; trial < kTrials; ++trial) {
    const Eigen::VectorXd truth = random_actuators(m, rng);
    update_kinematics(m, truth, d);
    const int count = 3 + trial % 3;
    std::vector<int> tips{0, 1, 2, 3, 4};
    std::shuffle(tips.begin(), tips.end(), rng);
    targets.clear();
    for (int k = 0; k < count; ++k) targets.push_back({tips[k], d.p_BF[tips[k]]});
    Eigen::VectorXd a = home;
    const IkResult r = ik.solve(targets, a, {kResidual, 60});
    if (r.status == IkStatus::kSolved) ++solved;
    worst = std::max(worst, r.residual_m);
    update_kinematics(m, a, check);
    double err = 0.0;
    for (const auto& t : targets) err = std::max(err, (check.p_BF[t.fingertip] - t.p_BF).norm());
    EXPECT_NEAR(err, r.residual_m, 1e-12);
    if (trial % 100 == 0) expect_within_limits(m, a);
  }
  RecordProperty("solved", solved);
  EXPECT_GE(solved, 0.999 * kTrials) << "worst residual " << worst;
}

TEST(HandIk, SvhReportsUnreachableTargets) {
  const HandModel m = test::bundled("schunk_svh");
  HandIk ik(m);
  Eigen::VectorXd a = m.home_actuators();
  std::vector<IkTarget> targets{{m.find_fingertip("index"), {0.0, 0.0, 0.5}}, {m.find_fingertip("thumb"), {0.0, 0.0, 0.0}}};
  const IkResult r = ik.solve(targets, a);
  EXPECT_EQ(r.status, IkStatus::kUnreachable);
  EXPECT_GT(r.residual_m, 0.2);
  expect_within_limits(m, a);
  targets[0].p_BF.y() = INFINITY;
  const Eigen::VectorXd before = a;
  EXPECT_EQ(ik.solve(targets, a).status, IkStatus::kInvalidInput);
  EXPECT_EQ(a, before);
  targets[0] = {99, {0, 0, 0}};
  EXPECT_EQ(ik.solve(targets, a).status, IkStatus::kInvalidInput);
}

TEST(HandIk, HoldsActuatorsThatAreNotFree) {
  const HandModel m = test::bundled("schunk_svh");
  HandIk ik(m);
  KinematicsData d(m);
  std::mt19937 rng(33);
  const Eigen::VectorXd truth = random_actuators(m, rng);
  update_kinematics(m, truth, d);
  std::vector<IkTarget> targets;
  for (int f = 0; f < 5; ++f) targets.push_back({f, d.p_BF[f]});
  Eigen::VectorXd a = m.home_actuators();
  const int spread = m.find_actuator("Finger_Spread");
  a[spread] = truth[spread];
  bool free[9];
  for (int i = 0; i < 9; ++i) free[i] = i != spread;
  const IkResult r = ik.solve(targets, a, {}, std::span<const bool>(free, 9));
  EXPECT_EQ(r.status, IkStatus::kSolved);
  EXPECT_EQ(a[spread], truth[spread]);
}

// The dispatcher: Robotiq with the scissor fixed takes the 1-D path and agrees with the whole-hand LM.
TEST(SolveIk, RobotiqPerFingerAndWholeHandAgree) {
  const HandModel m = test::bundled("robotiq_3f");
  KinematicsData d(m), check(m);
  std::mt19937 rng(34);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::VectorXd truth = random_actuators(m, rng);
    update_kinematics(m, truth, d);
    std::vector<IkTarget> targets;
    for (int f = 0; f < 3; ++f) targets.push_back({f, d.p_BF[f]});
    Eigen::VectorXd a = m.home_actuators();
    a[3] = truth[3];
    bool fixed_scissor[4] = {true, true, true, false};
    const IkResult r1 = solve_ik(m, targets, a, std::span<const bool>(fixed_scissor, 4), {kResidual, 60});
    EXPECT_EQ(r1.status, IkStatus::kSolved);
    Eigen::VectorXd b = m.home_actuators();
    const IkResult r2 = solve_ik(m, targets, b, {}, {kResidual, 60});
    EXPECT_EQ(r2.status, IkStatus::kSolved) << trial;
    update_kinematics(m, b, check);
    for (int f = 0; f < 3; ++f) EXPECT_LT((check.p_BF[f] - d.p_BF[f]).norm(), kResidual);
  }
}

}  // namespace
}  // namespace telegrasp
