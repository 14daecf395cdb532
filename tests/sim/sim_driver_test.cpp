// The simulated gripper behind the driver interface: it paces the world in real time, publishes state
// at its rate and tactile frames at 60 Hz, follows commands (clamped, NaN-safe), refuses wrong sizes
// as a latched fault, and reads a finger stopped by an object below its command.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "support/test_paths.hpp"
#include "telegrasp/kinematics/kinematics.hpp"
#include "telegrasp/sim/sim_driver.hpp"

namespace telegrasp {
namespace {

TEST(SimDriver, RunsInRealTimeAtItsRateAndFollowsCommands) {
  const HandModel m = test::bundled("robotiq_3f");
  SimDriverOptions o;
  o.rate_hz = 100.0;
  SimHandDriver drv(m, SimOptions{}, o);
  HandDriverState s;
  EXPECT_FALSE(drv.read_state(s)) << "no state before start";
  drv.start();
  EXPECT_THROW(drv.world(), DriverError);
  Eigen::VectorXd a = m.modes[0].ready;
  a[0] = 200;
  a[1] = 300;           // clamped to 255
  a[2] = std::nan("");  // keeps the previous value (home 0)
  drv.command(a);
  const auto t0 = std::chrono::steady_clock::now();
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ASSERT_TRUE(drv.read_state(s));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_NEAR(s.t_s, wall, 0.15) << "simulated time keeps to the wall clock";
  EXPECT_NEAR(static_cast<double>(s.seq), 100.0 * s.t_s, 3.0);
  EXPECT_NEAR(static_cast<double>(s.tactile_seq), 60.0 * s.t_s, 3.0);
  EXPECT_TRUE(s.ready);
  EXPECT_FALSE(s.fault);
  // In free space the joints reach the coupled (clamped, NaN-kept) command: 1.5 s covers the 1 s
  // full-range stroke. Finger A's position reads back (200 counts is in phase 2, where the joints
  // identify it); finger B's 255 lies where every joint is already at a limit, so it reads back as
  // the first count of that flat stretch.
  Eigen::VectorXd expected = a;
  expected[1] = 255;
  expected[2] = 0;
  KinematicsData d(m);
  actuators_to_joints(m, expected, d);
  ASSERT_EQ(s.q.size(), m.num_q());
  for (int i = 0; i < m.num_q(); ++i)
    EXPECT_NEAR(s.q[i], d.q[i], 0.03) << m.joints[static_cast<size_t>(m.q_joint[static_cast<size_t>(i)])].name;
  EXPECT_NEAR(s.actuators[0], 200.0, 3.0);
  EXPECT_NEAR(s.actuators[2], 0.0, 3.0);
  actuators_to_joints(m, s.actuators, d);
  for (int i = 0; i < m.num_q(); ++i) EXPECT_NEAR(s.q[i], d.q[i], 0.03) << "the read-back actuators reproduce the joints";
  EXPECT_EQ(s.tactile_raw.size(), static_cast<size_t>(m.num_fingertips()));
  // A wrong-size command is refused and latched.
  drv.command(Eigen::VectorXd::Zero(2));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(drv.read_state(s));
  EXPECT_TRUE(s.fault);
  ASSERT_EQ(drv.faults().size(), 1u);
  EXPECT_NE(drv.faults()[0].find("expected 4"), std::string::npos) << drv.faults()[0];
  const auto t_stop = std::chrono::steady_clock::now();
  drv.stop();
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t_stop).count(), 0.1) << "stop() returns promptly";
  ASSERT_TRUE(drv.read_state(s));
  const std::uint64_t seq = s.seq;
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(drv.read_state(s));
  EXPECT_EQ(s.seq, seq) << "no state after stop()";
  // Options out of range are refused.
  SimDriverOptions bad;
  bad.real_time_factor = 1e-6;
  EXPECT_THROW(SimHandDriver(m, SimOptions{}, bad), ModelError);
  bad = SimDriverOptions{};
  bad.rate_hz = 0.0;
  EXPECT_THROW(SimHandDriver(m, SimOptions{}, bad), ModelError);
}

TEST(SimDriver, AFingerStoppedByAnObjectReadsBelowItsCommand) {
  const HandModel m = test::bundled("robotiq_3f");
  SimDriverOptions o;
  o.real_time_factor = 0.0;  // as fast as it steps
  SimHandDriver drv(m, SimOptions{}, o);
  drv.world().set_gravity(Eigen::Vector3d::Zero());
  Pose X;
  X.p = Eigen::Vector3d(0.0, 0.09, 0.0);
  drv.world().add_object(make_cylinder("post", 0.03, 0.2, 0.0), X);  // static
  drv.start();
  Eigen::VectorXd a = m.modes[0].ready;
  for (int i = 0; i < 3; ++i) a[i] = 255;
  drv.command(a);
  HandDriverState s;
  for (int k = 0; k < 2000 && !(drv.read_state(s) && s.t_s > 2.0); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  drv.stop();
  ASSERT_GT(s.t_s, 2.0);
  for (int i = 0; i < 3; ++i) EXPECT_LT(s.actuators[i], 230.0) << m.actuators[static_cast<size_t>(i)].name;
}

}  // namespace
}  // namespace telegrasp
