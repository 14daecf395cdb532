// Simulated TakkTile cells: the documented layout, 60 Hz sampling, zeroing and drift, and readings that
// follow the contact force Bullet computes at the pad (linear, zero for contacts on the back of the
// finger, clamped at the ADC's 1023).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "support/test_paths.hpp"
#include "telegrasp/kinematics/kinematics.hpp"
#include "telegrasp/model/loader.hpp"
#include "telegrasp/sim/sim_world.hpp"
#include "telegrasp/sim/tactile.hpp"

namespace telegrasp {
namespace {

class TactileHands : public ::testing::TestWithParam<std::string> {};

TEST_P(TactileHands, CellsAreASixMillimetreGridInThePadPlane) {
  const HandModel m = test::bundled(GetParam());
  TactileSim tac(m);
  for (int f = 0; f < m.num_fingertips(); ++f) {
    const Fingertip& tip = m.fingertips[static_cast<size_t>(f)];
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (int k = 0; k < kTactileCells; ++k) {
      const Eigen::Vector3d c = tac.cell_position_L(f, k);
      centre += c / kTactileCells;
      EXPECT_NEAR((c - tip.p_LF).dot(tip.n_L), 0.0, 1e-12) << tip.name << " c" << k << " is off the pad plane";
    }
    EXPECT_LT((centre - tip.p_LF).norm(), 1e-12);
    EXPECT_NEAR((tac.cell_position_L(f, 1) - tac.cell_position_L(f, 0)).norm(), 0.006, 1e-12);
    EXPECT_NEAR((tac.cell_position_L(f, 2) - tac.cell_position_L(f, 0)).norm(), 0.006, 1e-12);
    EXPECT_NEAR((tac.cell_position_L(f, 3) - tac.cell_position_L(f, 0)).norm(), 0.006 * std::sqrt(2.0), 1e-12);
    EXPECT_NEAR(tac.t1_L(f).dot(tip.n_L.normalized()), 0.0, 1e-12);
  }
}

INSTANTIATE_TEST_SUITE_P(Hands, TactileHands, ::testing::Values("robotiq_3f", "schunk_svh"));

TEST(Tactile, SamplesAtSixtyHertzAndZeroesWithOnlyNoiseAndDriftLeft) {
  const HandModel m = test::bundled("robotiq_3f");
  SimWorld sim(m);
  TactileOptions o;
  TactileSim tac(m, o);
  int frames = 0;
  const int per_s = static_cast<int>(std::lround(1.0 / sim.options().time_step_s));
  for (int k = 0; k < 2 * per_s; ++k) {
    sim.step();
    frames += tac.update(sim);
  }
  EXPECT_NEAR(frames, 120, 1);
  EXPECT_EQ(tac.frame().seq, static_cast<std::uint64_t>(frames));
  // Raw readings sit at the atmospheric baseline.
  for (const auto& cells : tac.frame().raw)
    for (int v : cells) EXPECT_NEAR(v, o.baseline_counts, o.baseline_spread_counts + 6.0);
  tac.zero();
  for (int f = 0; f < m.num_fingertips(); ++f)
    for (int k = 0; k < kTactileCells; ++k) EXPECT_EQ(tac.zeroed(f, k), 0);
  // 60 s later (no contact): the common ramp (0.05 counts/s → 3 counts) plus the random walk
  // (0.3 counts/√s → σ 2.3 counts per cell) plus noise; the mean over the 12 cells is the ramp ± 2.
  for (int k = 0; k < 60 * per_s; ++k) {
    sim.step();
    tac.update(sim);
  }
  double mean = 0.0;
  for (int f = 0; f < m.num_fingertips(); ++f)
    for (int k = 0; k < kTactileCells; ++k) mean += tac.zeroed(f, k) / 12.0;
  std::printf("mean zeroed drift after 60 s: %.2f counts (ramp %.2f)\n", mean, o.drift_counts_per_s * 60.0);
  EXPECT_NEAR(mean, o.drift_counts_per_s * 60.0, 2.5);
}

// A 5 mm ball in a guide along the pad normal pushed with a known force onto finger A's distal pad
// (or onto the back of the distal link) while the finger holds its position.
struct Press {
  double counts = 0.0, force_n = 0.0;
  int max_raw = 0;
};
Press press(double force_n, bool behind) {
  const HandModel m = test::bundled("robotiq_3f");
  const int A = m.find_actuator("finger_a");
  const int tipA = m.find_fingertip("finger_a");
  const Fingertip& tip = m.fingertips[static_cast<size_t>(tipA)];
  Eigen::VectorXd a = m.modes[static_cast<size_t>(m.find_mode("basic"))].ready;
  a[A] = 60;
  KinematicsData d(m);
  update_kinematics(m, a, d);
  const Pose& X_BL = d.X_BL[static_cast<size_t>(tip.link)];
  const Eigen::Vector3d n_B = X_BL.R * tip.n_L;
  SimOptions so;
  so.gravity_W.setZero();
  // The hand turned so that the pad normal is the world's z: the ball then runs in a guide along z
  // (a plunger), so it cannot roll off the pad.
  so.X_WB.R = Eigen::Quaterniond::FromTwoVectors(n_B, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  SimWorld sim(m, so);
  sim.reset_hand(a);
  const Eigen::Vector3d dir = so.X_WB.R * (behind ? -n_B : n_B);  // in W: from the pad (or back) towards the ball
  Pose X_ball;
  // Start 4 cm out along the line through the pad centre and come in 0.25 mm at a time until the ball
  // touches the link, then back off 0.25 mm.
  const Eigen::Vector3d p_tip = so.X_WB * d.p_BF[static_cast<size_t>(tipA)];
  X_ball.p = p_tip + 0.04 * dir;
  const int ball = sim.add_object(make_sphere("ball", 0.005, 0.02), X_ball);
  sim.set_object_guide(ball, false, false, true, false);
  for (double s = 0.04; s > 0.0; s -= 0.00025) {
    X_ball.p = p_tip + s * dir;
    sim.set_object_pose(ball, X_ball);
    if (sim.object_touches_hand(ball)) {
      X_ball.p = p_tip + (s + 0.00025) * dir;
      sim.set_object_pose(ball, X_ball);
      break;
    }
  }
  TactileSim tac(m);
  sim.step();
  tac.update(sim);
  tac.zero();
  sim.set_object_force(ball, -force_n * dir);
  Press out;
  const int per_s = static_cast<int>(std::lround(1.0 / sim.options().time_step_s));
  for (int k = 0; k < per_s; ++k) {
    sim.step();
    tac.update(sim);
  }
  for (int k = 0; k < kTactileCells; ++k) {
    out.counts += tac.zeroed(tipA, k);
    out.max_raw = std::max(out.max_raw, tac.frame().raw[static_cast<size_t>(tipA)][static_cast<size_t>(k)]);
  }
  for (const SimContact& c : sim.contacts())
    if (c.link == tip.link && c.object == ball) out.force_n += c.normal_force_n;
  std::printf("press %.2f N%s: %.1f zeroed counts, Bullet %.2f N on the distal link, max raw %d\n", force_n, behind ? " (behind)" : "",
              out.counts, out.force_n, out.max_raw);
  return out;
}

// The closed form needs a flat pad: a one-finger test hand whose distal link is a single box with its
// pad on the box's +y face. A ball in a guide along the pad normal is pushed onto the pad centre with F;
// in equilibrium the pad carries F, so the cells read counts_per_newton · F · 4 exp(−(3√2 mm)²/2σ²).
TEST(Tactile, AKnownForceOnAFlatPadCentreReadsTheClosedFormCounts) {
  const HandModel m = test::flat_pad_hand();
  for (double F : {0.5, 1.0, 2.0, 4.0}) {
    SimOptions so;
    so.gravity_W.setZero();
    so.X_WB.R = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    SimWorld sim(m, so);
    sim.reset_hand(Eigen::VectorXd::Constant(1, 0.005));
    Pose X;
    X.p = so.X_WB * Eigen::Vector3d(0, 0.005 + 0.03 + 0.005 + 0.0002, 0);  // 0.2 mm above the pad
    const int ball = sim.add_object(make_sphere("ball", 0.005, 0.02), X);
    sim.set_object_guide(ball, false, false, true, false);
    TactileSim tac(m);
    sim.step();
    tac.update(sim);
    tac.zero();
    sim.set_object_force(ball, Eigen::Vector3d(0, 0, -F));
    for (int k = 0; k < 250; ++k) {
      sim.step();
      tac.update(sim);
    }
    double counts = 0.0, bullet = 0.0;
    for (int k = 0; k < kTactileCells; ++k) counts += tac.zeroed(0, k);
    for (const SimContact& c : sim.contacts())
      if (c.link == m.fingertips[0].link && c.object == ball) bullet += c.normal_force_n;
    const TactileOptions& o = tac.options();
    const double expected =
        kTactileCells * o.counts_per_newton * F * std::exp(-2.0 * std::pow(0.5 * o.pitch_m, 2) / (2.0 * o.spread_m * o.spread_m));
    std::printf("flat pad %.1f N: %.1f zeroed counts (closed form %.1f), Bullet %.3f N\n", F, counts, expected, bullet);
    EXPECT_NEAR(bullet, F, 0.02 * F);
    EXPECT_NEAR(counts, expected, 0.1 * expected + 4.0);  // + noise of 4 cells in two frames
  }
}

TEST(Tactile, AContactOnTheBackOfTheFingerLeavesThePadCellsAtZero) {
  const Press p = press(2.0, true);
  EXPECT_GT(p.force_n, 1.0) << "the cube did not press on the back of the finger";
  EXPECT_LT(std::abs(p.counts), 12.0);  // noise only (4 cells, σ 1 count, plus drift)
}

TEST(Tactile, AHardPressSaturatesTheAdc) {
  const Press p = press(10.0, false);
  EXPECT_EQ(p.max_raw, 1023);
}

}  // namespace
}  // namespace telegrasp
