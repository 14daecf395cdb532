// Tactile cells → contact: the closed-form inverse of the documented cell model (location and force
// from synthetic counts), the Bullet validation (a known force pressed on a fingertip pad comes
// back from the simulated TakkTile readings within 10 %), and bad readings that are flagged and never
// become a force spike.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>

#include "support/alloc_counter.hpp"
#include "support/test_paths.hpp"
#include "telegrasp/feedback/tactile_estimator.hpp"
#include "telegrasp/model/loader.hpp"
#include "telegrasp/sim/sim_world.hpp"
#include "telegrasp/sim/tactile.hpp"

namespace telegrasp {
namespace {

// Counts the documented model gives for a point contact (u1, u2) with force F, computed here.
std::array<int, 4> model_counts(const TactileCalibration& c, double u1, double u2, double F, int base) {
  std::array<int, 4> r{};
  const double h = 0.5 * c.pitch_m;
  for (int k = 0; k < 4; ++k) {
    const double d1 = u1 - ((k & 1) ? h : -h), d2 = u2 - ((k & 2) ? h : -h);
    r[static_cast<size_t>(k)] =
        base + static_cast<int>(std::lround(c.counts_per_newton * F * std::exp(-(d1 * d1 + d2 * d2) / (2 * c.spread_m * c.spread_m))));
  }
  return r;
}

TEST(TactileEstimator, InvertsTheCellModelInClosedForm) {
  const HandModel m = test::bundled("robotiq_3f");
  TactileEstimator est(m);
  const TactileCalibration& c = est.calibration();
  std::vector<std::array<int, 4>> raw(3, {500, 510, 490, 505});
  est.zero(raw);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> U(-0.004, 0.004), Fd(0.5, 5.0);
  double worst_u = 0.0, worst_f = 0.0;
  for (int n = 0; n < 500; ++n) {
    const double u1 = U(rng), u2 = U(rng), F = Fd(rng);
    raw[1] = model_counts(c, u1, u2, F, 0);
    for (int k = 0; k < 4; ++k) raw[1][static_cast<size_t>(k)] += (k == 0 ? 500 : k == 1 ? 510 : k == 2 ? 490 : 505);
    est.update(1.0 + n / 60.0, static_cast<std::uint64_t>(n + 1), raw);
    const FingertipContact& o = est.contacts()[1];
    ASSERT_TRUE(o.contact);
    worst_u = std::max(worst_u, (o.u_m - Eigen::Vector2d(u1, u2)).norm());
    worst_f = std::max(worst_f, std::abs(o.estimate_n - F) / F);
  }
  std::printf("closed-form inverse over 500 contacts (counts rounded): location error <= %.3f mm, force error <= %.2f %%\n", worst_u * 1e3,
              worst_f * 100);
  EXPECT_LT(worst_u, 0.0005);
  EXPECT_LT(worst_f, 0.05);
  // The untouched fingertips report no contact.
  EXPECT_FALSE(est.contacts()[0].contact);
  EXPECT_EQ(est.contacts()[0].normal_force_n, 0.0);
}

// The validation: a ball in a guide pushed with F onto the pad at (u1, u2); the simulated
// TakkTile frames (noise, drift, baseline offsets included) go through the estimator with the fixed
// default calibration.
TEST(TactileEstimator, AForcePressedOnAPadInBulletComesBackWithinTenPercent) {
  const HandModel m = test::flat_pad_hand();
  // Pressed at the pad centre. (Off the centre — e.g. 2 N at (2, −1.5) mm — Bullet's manifold keeps a
  // second anchored point and reports 4.6 N on the pad for the 2 N applied, so the applied force is no
  // longer what the pad carries; the estimator then reads 2.57 N between the two.)
  // Below ~1 N the single-frame zeroing noise (σ 1 count per cell, plus drift) is more than 10 %: 0.5 N
  // reads 0.57 N.
  for (const Eigen::Vector3d& c : {Eigen::Vector3d(0, 0, 1.0), Eigen::Vector3d(0, 0, 2.0), Eigen::Vector3d(0, 0, 3.0)}) {
    const double u1 = c.x(), u2 = c.y(), F = c.z();
    SimOptions so;
    so.gravity_W.setZero();
    so.X_WB.R = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    SimWorld sim(m, so);
    sim.reset_hand(Eigen::VectorXd::Constant(1, 0.005));
    TactileSim tac(m);
    TactileEstimator est(m);
    // The pad point (u1, u2) in the link frame, then in W; the ball 0.2 mm above it.
    const Eigen::Vector3d p_L = m.fingertips[0].p_LF + u1 * tac.t1_L(0) + u2 * tac.t2_L(0);
    Pose X;
    X.p = so.X_WB * (Eigen::Vector3d(0, 0.005, 0) + p_L + Eigen::Vector3d(0, 0.005 + 0.0002, 0));
    const int ball = sim.add_object(make_sphere("ball", 0.005, 0.02), X);
    sim.set_object_guide(ball, false, false, true, false);
    sim.step();
    tac.update(sim);
    est.zero(tac.frame().raw);
    sim.set_object_force(ball, Eigen::Vector3d(0, 0, -F));
    for (int k = 0; k < 250; ++k) {
      sim.step();
      if (tac.update(sim)) est.update(tac.frame().t, tac.frame().seq, tac.frame().raw);
    }
    const FingertipContact& o = est.contacts()[0];
    double bullet = 0.0;
    int points = 0;
    for (const SimContact& k : sim.contacts())
      if (k.object == ball && k.link == m.fingertips[0].link) bullet += k.normal_force_n, ++points;
    std::printf(
        "pressed %.1f N at (%.1f, %.1f) mm: estimate %.3f N at (%.2f, %.2f) mm, output %.3f N, flags %u; Bullet %.3f N on %d points\n", F,
        u1 * 1e3, u2 * 1e3, o.estimate_n, o.u_m.x() * 1e3, o.u_m.y() * 1e3, o.normal_force_n, o.flags, bullet, points);
    ASSERT_TRUE(o.contact);
    EXPECT_NEAR(o.estimate_n, F, 0.1 * F);
    EXPECT_NEAR(o.normal_force_n, F, 0.1 * F);
    EXPECT_LT((o.u_m - Eigen::Vector2d(u1, u2)).norm(), 0.0007);
    EXPECT_EQ(o.flags, 0u);
  }
}

TEST(TactileEstimator, BadReadingsAreFlaggedAndNeverAForceSpike) {
  const HandModel m = test::bundled("robotiq_3f");
  TactileCalibration cal;
  TactileEstimator est(m, cal);
  std::vector<std::array<int, 4>> raw(3, {800, 800, 800, 800});
  // Not zeroed yet: no force.
  est.update(0.0, 1, raw);
  EXPECT_TRUE(est.contacts()[0].flags & kTactileNotZeroed);
  est.zero(raw);
  double t = 0.0;
  std::uint64_t seq = 1;
  auto frame = [&](const std::array<int, 4>& tip0) {
    raw[0] = tip0;
    t += 1.0 / 60.0;
    est.update(t, ++seq, raw);
    return est.contacts()[0];
  };
  // A steady 2 N contact at the centre, reached at the rate limit (200 N/s: 3.3 N per frame).
  const auto press = model_counts(cal, 0, 0, 2.0, 800);
  FingertipContact o;
  for (int k = 0; k < 10; ++k) o = frame(press);
  EXPECT_NEAR(o.normal_force_n, 2.0, 0.1);
  // One frame of a 1e6-count glitch: invalid, and the output only moves by the rate limit (down, to 0).
  o = frame({800, 1000000, 800, 800});
  EXPECT_TRUE(o.flags & kTactileInvalid);
  EXPECT_FALSE(o.contact);
  EXPECT_GE(o.normal_force_n, 2.0 - cal.max_force_rate_n_per_s / 60.0 - 1e-9);
  EXPECT_LE(o.normal_force_n, 2.0);
  // A sudden 60 N reading (saturating): flagged, and the output climbs at most 3.3 N per frame.
  const double before = frame(press).normal_force_n;
  o = frame(model_counts(cal, 0, 0, 60.0, 800));
  for (int v : raw[0]) EXPECT_LE(v, 1023 + 2000);  // the synthetic counts exceed the ADC…
  raw[0] = {1023, 1023, 1023, 1023};               // …so clamp them as the ADC would
  o = frame(raw[0]);
  EXPECT_TRUE(o.flags & kTactileSaturated);
  EXPECT_LE(o.normal_force_n - before, 2 * cal.max_force_rate_n_per_s / 60.0 + 1e-9);
  // A frame gap is flagged stale.
  for (int k = 0; k < 20; ++k) o = frame(press);
  seq += 5;
  o = frame(press);
  EXPECT_TRUE(o.flags & kTactileStale);
  // No frames for 0.5 s: stale, and the output decays to 0 at the rate limit.
  est.tick(t + 0.5);
  EXPECT_TRUE(est.contacts()[0].flags & kTactileStale);
  EXPECT_EQ(est.contacts()[0].normal_force_n, 0.0);
  // A stuck cell: c3 frozen while the others change for 40 frames is left out, the estimate goes on.
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> F(1.0, 3.0);
  for (int k = 0; k < 40; ++k) {
    auto r = model_counts(cal, 0.001, -0.001, F(rng), 800);
    r[3] = 850;
    o = frame(r);
  }
  EXPECT_TRUE(o.flags & kTactileStuckCell);
  EXPECT_TRUE(o.contact);
  EXPECT_GT(o.estimate_n, 0.5);
  // A wrong-size frame: invalid on every fingertip.
  est.update(t + 1.0, seq + 1, std::vector<std::array<int, 4>>(2));
  for (const auto& c : est.contacts()) EXPECT_TRUE(c.flags & kTactileInvalid);
  TactileCalibration bad;
  bad.counts_per_newton = 0;
  EXPECT_THROW(TactileEstimator(m, bad), ModelError);
}

// The estimator runs on the tick: no heap allocation per frame (operator new counted).
TEST(TactileEstimator, AnUpdateAllocatesNothing) {
  const HandModel m = test::bundled("robotiq_3f");
  TactileEstimator est(m);
  std::vector<std::array<int, 4>> raw(3, {800, 800, 800, 800});
  est.zero(raw);
  raw[0] = model_counts(est.calibration(), 0.001, 0.0, 2.0, 800);
  est.update(0.01, 1, raw);
  test::CountAllocations count;
  for (int k = 0; k < 100; ++k) {
    raw[1][static_cast<size_t>(k % 4)] = 800 + k;
    est.update(0.02 + k / 60.0, static_cast<std::uint64_t>(k + 2), raw);
  }
  est.tick(10.0);
  EXPECT_EQ(count.count(), 0);
}

}  // namespace
}  // namespace telegrasp
