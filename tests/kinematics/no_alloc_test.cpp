// FK, Jacobians and IK allocate nothing after set-up: counted by replacing global operator new and
// malloc (Eigen's storage).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>

#include "support/alloc_counter.hpp"
#include "support/test_paths.hpp"
#include "telegrasp/kinematics/ik.hpp"
#include "telegrasp/kinematics/kinematics.hpp"
#include "telegrasp/model/random_actuators.hpp"

namespace telegrasp {
namespace {

using test::CountAllocations;

TEST(KinematicsNoAlloc, CountingWorks) {
  CountAllocations guard;
  std::vector<double> v(100, 1.0);  // a real allocation the compiler may not elide
  const long seen = guard.count();
  EXPECT_EQ(seen, 1);
  EXPECT_EQ(v[99], 1.0);
  Eigen::VectorXd e = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(v.size()), 2.0);  // std::malloc
  EXPECT_EQ(guard.count(), 2);
  EXPECT_EQ(e[99], 2.0);
}

class KinematicsNoAlloc : public ::testing::TestWithParam<std::string> {};

TEST_P(KinematicsNoAlloc, ForwardKinematicsJacobiansAndIk) {
  const HandModel m = test::bundled(GetParam());
  KinematicsData d(m);
  HandIk hand_ik(m);
  std::vector<IkTarget> targets(m.fingertips.size());
  std::mt19937 rng(21);
  std::vector<Eigen::VectorXd> samples;
  for (int k = 0; k < 50; ++k) {
    Eigen::VectorXd a(m.num_actuators());
    a = random_actuators(m, rng);
    samples.push_back(a);
  }
  const Eigen::VectorXd home = m.home_actuators();
  Eigen::VectorXd x = home;
  std::vector<FingerIk> finger_iks;
  if (GetParam() == "robotiq_3f")
    for (const char* f : {"finger_a", "finger_b", "finger_c"}) finger_iks.emplace_back(m, m.find_fingertip(f), m.find_actuator(f));
  CountAllocations guard;
  for (const auto& a : samples) {
    update_kinematics(m, a, d);
    for (int f = 0; f < m.num_fingertips(); ++f) targets[f] = {f, d.p_BF[f]};
    x = home;
    hand_ik.solve(targets, x);
    for (const auto& ik : finger_iks) {
      x = a;
      ik.solve(d.p_BF[ik.fingertip()], x);
    }
    // Bad input on the tick: a status, no allocation, no throw.
    targets[0].p_BF.x() = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(hand_ik.solve(targets, x).status, IkStatus::kInvalidInput);
  }
  EXPECT_EQ(guard.count(), 0);
}

INSTANTIATE_TEST_SUITE_P(BundledHands, KinematicsNoAlloc, ::testing::Values("robotiq_3f", "schunk_svh", "human_hand", "haptic_3f"));

}  // namespace
}  // namespace telegrasp
