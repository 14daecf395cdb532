// The Bullet world: the hand multibody agrees with the project's kinematics, motors track the coupled
// targets within their torque limits, the Robotiq's under-actuation wraps a finger around an
// obstacle, and a grasped cylinder stays still under gravity.
#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "support/test_paths.hpp"
#include "telegrasp/kinematics/kinematics.hpp"
#include "telegrasp/model/random_actuators.hpp"
#include "telegrasp/sim/hold.hpp"
#include "telegrasp/sim/sim_world.hpp"

namespace telegrasp {
namespace {

class SimHands : public ::testing::TestWithParam<std::string> {};

// Bullet's link frames (Featherstone forward kinematics from the multibody built from the URDF)
// equal the project's FK composed with the hand's base pose, on random configurations.
TEST_P(SimHands, LinkFramesMatchTheProjectKinematics) {
  const HandModel m = test::bundled(GetParam());
  SimOptions o;
  o.X_WB.R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  o.X_WB.p = Eigen::Vector3d(0.1, -0.2, 0.3);
  SimWorld sim(m, o);
  KinematicsData d(m);
  std::mt19937_64 rng(3);
  for (int n = 0; n < 50; ++n) {
    const Eigen::VectorXd a = random_actuators(m, rng);
    sim.reset_hand(a);
    update_kinematics(m, a, d);
    for (size_t l = 0; l < m.links.size(); ++l) {
      const Pose X_WL = o.X_WB * d.X_BL[l];
      const Pose S = sim.link_pose(static_cast<int>(l));
      ASSERT_LT((S.p - X_WL.p).norm(), 1e-6) << m.links[l].name << " config " << n;
      ASSERT_LT((S.R - X_WL.R).norm(), 1e-6) << m.links[l].name << " config " << n;
    }
  }
}

// In free space the motors bring every joint to its coupled target (the SVH's couplings hold).
TEST_P(SimHands, MotorsTrackTheCoupledTargetsInFreeSpace) {
  const HandModel m = test::bundled(GetParam());
  SimWorld sim(m);
  std::mt19937_64 rng(4);
  KinematicsData d(m);
  Eigen::VectorXd q, qd;
  for (int n = 0; n < 5; ++n) {
    const Eigen::VectorXd a = random_actuators(m, rng);
    sim.command(a);
    sim.step(static_cast<int>(1.0 / sim.options().time_step_s));
    actuators_to_joints(m, a, d);
    sim.joint_state(q, qd);
    for (int i = 0; i < m.num_q(); ++i) {
      EXPECT_NEAR(q[i], d.q[i], 0.02) << m.joints[static_cast<size_t>(m.q_joint[static_cast<size_t>(i)])].name;
      EXPECT_LT(std::abs(qd[i]), 0.05);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Hands, SimHands, ::testing::Values("robotiq_3f", "schunk_svh"));

// Seed 000 / Robotiq: a finger wraps. A static post stops finger A's proximal phalanx half way; the
// actuator keeps closing; the proximal joint stays at the post while the middle and distal joints
// close beyond what free motion gives them (in free motion joint_2 stays at 0 below 140 counts).
TEST(SimRobotiq, ABlockedProximalPhalanxHandsItsTravelToTheNextJoints) {
  const HandModel m = test::bundled("robotiq_3f");
  const int A = m.find_actuator("finger_a");
  const int q1 = m.find_q("finger_middle_joint_1"), q2 = m.find_q("finger_middle_joint_2"), q3 = m.find_q("finger_middle_joint_3");
  Eigen::VectorXd a = m.modes[static_cast<size_t>(m.find_mode("basic"))].ready;
  // Where the proximal link is at 50 counts: a post just in front of it.
  KinematicsData d(m);
  Eigen::VectorXd a_block = a;
  a_block[A] = 50;
  update_kinematics(m, a_block, d);
  const int link2 = m.find_link("finger_middle_link_2");
  SimWorld sim(m);
  sim.set_gravity(Eigen::Vector3d::Zero());
  // The post: a thin static box at the middle link's origin at 50 counts (the proximal phalanx's tip).
  Pose X_post;
  X_post.p = d.X_BL[static_cast<size_t>(link2)].p + Eigen::Vector3d(-0.012, 0.0, 0.0);
  const int post = sim.add_object(make_box("post", Eigen::Vector3d(0.01, 0.01, 0.06), 0.0), X_post);
  (void)post;
  a[A] = 130;  // still phase 1: free motion would keep joint_2 at 0
  sim.command(a);
  sim.step(static_cast<int>(2.0 / sim.options().time_step_s));
  Eigen::VectorXd q, qd;
  sim.joint_state(q, qd);
  KinematicsData free(m);
  actuators_to_joints(m, a, free);
  EXPECT_LT(q[q1], free.q[q1] - 0.2) << "the proximal joint is stopped by the post";
  // The middle joint took up travel (free motion leaves it at 0) until its phalanx met the post too.
  EXPECT_GT(q[q2], 0.15) << "the middle joint took up the travel";
  EXPECT_GT(q[q3], free.q[q3] + 0.2) << "the distal joint no longer counter-rotates";
  // Without the post the same command is free motion.
  SimWorld clear(m);
  clear.set_gravity(Eigen::Vector3d::Zero());
  clear.command(a);
  clear.step(static_cast<int>(2.0 / clear.options().time_step_s));
  clear.joint_state(q, qd);
  EXPECT_NEAR(q[q1], free.q[q1], 0.03);
  EXPECT_NEAR(q[q2], free.q[q2], 0.03);
}

// The can (r 33 mm, 0.3 kg, friction as given; < 0: the sim's) placed by make_hold_case for medium wrap
// and closed on with gravity off: the command ramps over 1 s (the actuators' 255 counts/s), then 0.5 s
// to settle.
struct CanInHand {
  HandModel model = test::bundled("robotiq_3f");
  HoldCase hold;
  std::unique_ptr<SimWorld> sim;
  int can = -1;
  int per_s = 0;
};
std::unique_ptr<CanInHand> close_on_can(double friction) {
  auto h = std::make_unique<CanInHand>();
  SimObject can = make_cylinder("can", 0.033, 0.12, 0.3);
  can.friction = friction;
  h->hold = make_hold_case(h->model, "medium_wrap", can);
  h->sim = std::make_unique<SimWorld>(h->model);
  SimWorld& sim = *h->sim;
  const HoldCase& c = h->hold;
  sim.set_gravity(Eigen::Vector3d::Zero());
  sim.reset_hand(c.a_open);
  h->can = sim.add_object(c.object, c.X_HO);
  h->per_s = static_cast<int>(std::lround(1.0 / sim.options().time_step_s));
  for (int k = 1; k <= h->per_s; ++k) {
    sim.command(c.a_open + (c.a_close - c.a_open) * (static_cast<double>(k) / h->per_s));
    sim.step();
  }
  sim.step(h->per_s / 2);
  return h;
}

// A can (r 33 mm, 0.3 kg) closed on in medium wrap (placed by make_hold_case: axis across the fingers'
// closing plane, touching the palm), then gravity along its axis (friction alone holds it) for 2 s.
struct HoldRun {
  double slip_m = 0.0, rotation_rad = 0.0, max_speed_mps = 0.0, max_step_speed_mps = 0.0, wander_m = 0.0;
  int contacts = 0;
};
HoldRun hold_cylinder(double friction = -1.0) {
  const auto h = close_on_can(friction);
  SimWorld& sim = *h->sim;
  const HoldCase& c = h->hold;
  const int cyl = h->can, per_s = h->per_s;
  HoldRun r;
  for (const SimContact& k : sim.contacts()) r.contacts += k.object == cyl && k.link >= 0;
  sim.set_gravity(-9.81 * c.X_HO.R.col(2));
  const Pose X0 = sim.object_pose(cyl);
  sim.step(per_s);
  const Eigen::Vector3d p_mid = sim.object_pose(cyl).p;
  // Speed over 20 ms windows (what a camera or the tactile sensors at 60 Hz would see) and the largest
  // single-step velocity (Bullet's per-step velocity, which carries solver noise).
  const int window = std::max(1, static_cast<int>(std::lround(0.02 / sim.options().time_step_s)));
  Eigen::Vector3d p_window = p_mid;
  for (int k = 1; k <= per_s; ++k) {
    sim.step();
    r.max_step_speed_mps = std::max(r.max_step_speed_mps, sim.object_velocity(cyl).norm());
    r.wander_m = std::max(r.wander_m, (sim.object_pose(cyl).p - p_mid).norm());
    if (k % window == 0) {
      r.max_speed_mps = std::max(r.max_speed_mps, (sim.object_pose(cyl).p - p_window).norm() / 0.02);
      p_window = sim.object_pose(cyl).p;
    }
  }
  const Pose X1 = sim.object_pose(cyl);
  r.slip_m = (X1.p - X0.p).norm();
  r.rotation_rad = Eigen::AngleAxisd(X0.R.transpose() * X1.R).angle();
  std::printf(
      "hold: %d contacts, slip %.2f mm, rotation %.2f deg, max speed %.2f mm/s (20 ms windows; per step %.1f), wander over the last s %.3f "
      "mm\n",
      r.contacts, 1e3 * r.slip_m, r.rotation_rad * 180 / M_PI, 1e3 * r.max_speed_mps, 1e3 * r.max_step_speed_mps, 1e3 * r.wander_m);
  return r;
}

// Held: slip < 5 mm and rotation < 5° over 2 s (the criterion).
TEST(SimRobotiq, AWrappedCylinderIsHeldUnderGravity) {
  const HoldRun r = hold_cylinder();
  EXPECT_GT(r.contacts, 2);
  EXPECT_LT(r.slip_m, 0.005);
  EXPECT_LT(r.rotation_rad, 5.0 * M_PI / 180.0);
}

// No creep, no jitter: over the last second the held can stays within 0.1 mm of where it was and its
// speed over 20 ms windows stays below 2 mm/s (measured at 4 ms / 15 iterations: 0.078 mm and
// 0.14 mm/s, per-step velocity 0.1 mm/s). Without friction anchors the can wandered 0.4 mm with 27 mm/s
// spikes at 1 kHz and 30 iterations.
TEST(SimRobotiq, AWellHeldCylinderDoesNotJitter) {
  const HoldRun r = hold_cylinder();
  EXPECT_LT(r.max_speed_mps, 0.002);
  EXPECT_LT(r.wander_m, 0.0001);
}

// Friction, not the wrap, holds the can along its axis: the axial load at which it starts to slide
// (1 mm) grows with the friction coefficient — a slippery can (0.2) gives way at well under half the
// load of the rubber-on-plastic one (1.0). (The anchors keep sticking contacts still; they add no
// friction beyond the Coulomb cone.)
double axial_capacity_n(double friction) {
  const auto h = close_on_can(friction);
  SimWorld& sim = *h->sim;
  const HoldCase& c = h->hold;
  const int cyl = h->can, per_s = h->per_s;
  const Eigen::Vector3d axis = c.X_HO.R.col(2);
  const Eigen::Vector3d p0 = sim.object_com(cyl);
  double F = 0.0;
  while (F < 2000.0) {
    F += 100.0 / per_s;  // 100 N/s
    sim.set_object_force(cyl, -F * axis);
    sim.step();
    if ((sim.object_com(cyl) - p0).norm() > 0.001) break;
  }
  std::printf("friction %.2f: the can slides at %.1f N along its axis\n", friction, F);
  return F;
}

TEST(SimRobotiq, AxialHoldingCapacityGrowsWithFriction) {
  const double grippy = axial_capacity_n(1.0), slippery = axial_capacity_n(0.2);
  EXPECT_GT(grippy, 10.0 * 0.3 * 9.81);
  EXPECT_LT(slippery, 0.5 * grippy);
}

}  // namespace
}  // namespace telegrasp
