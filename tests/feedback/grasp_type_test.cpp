// Power or precision from where and which way the pads press (seed 001, Basic mode): the rule on
// synthetic contacts, and in Bullet — the taxonomy's grasps closed on objects held in place, read through
// the simulated TakkTile cells and the estimator, classified at the configuration Bullet reports.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "support/test_paths.hpp"
#include "telegrasp/feedback/grasp_type.hpp"
#include "telegrasp/sim/hold.hpp"
#include "telegrasp/sim/sim_world.hpp"
#include "telegrasp/sim/tactile.hpp"

namespace telegrasp {
namespace {

FingertipContact pressing(const HandModel& m, int f, double force_n) {
  FingertipContact c;
  c.contact = true;
  c.normal_force_n = force_n;
  c.p_L = m.fingertips[static_cast<size_t>(f)].p_LF;
  return c;
}

// The pad normal of fingertip f in B at the configuration, from the link pose (test's own path).
double pad_dot_palm(const HandModel& m, const KinematicsData& d, int f) {
  const Fingertip& tip = m.fingertips[static_cast<size_t>(f)];
  const Eigen::Vector3d p0 = d.X_BL[static_cast<size_t>(tip.link)] * tip.p_LF;
  const Eigen::Vector3d p1 = d.X_BL[static_cast<size_t>(tip.link)] * (tip.p_LF + 0.01 * tip.n_L.normalized());
  return (p1 - p0).normalized().dot(m.palm.n_B.normalized());
}

TEST(GraspType, ForceWeightedPadDirectionAgainstThePalm) {
  for (const char* hand : {"robotiq_3f", "schunk_svh"}) {
    const HandModel m = test::bundled(hand);
    const GraspTypeClassifier g(m);
    KinematicsData d(m);
    update_kinematics(m, m.modes[0].ready, d);
    const int nf = m.num_fingertips();
    std::vector<FingertipContact> c(static_cast<size_t>(nf));
    EXPECT_EQ(g.classify(d, c), ContactGrasp::kNone) << hand;
    EXPECT_TRUE(std::isnan(g.palm_press(d, c)));
    c[0] = pressing(m, 0, 3.0);
    c[1] = pressing(m, 1, 1.0);
    const double expect = (3.0 * pad_dot_palm(m, d, 0) + 1.0 * pad_dot_palm(m, d, 1)) / 4.0;
    EXPECT_NEAR(g.palm_press(d, c), expect, 1e-12) << hand;
    EXPECT_EQ(g.classify(d, c), expect <= -0.5 ? ContactGrasp::kPower : ContactGrasp::kPrecision);
    // The threshold decides: just below and just above the measured value.
    GraspTypeOptions lo, hi;
    lo.press_cos = std::max(-0.999, expect - 0.01);
    hi.press_cos = std::min(0.999, expect + 0.01);
    EXPECT_EQ(GraspTypeClassifier(m, lo).classify(d, c), ContactGrasp::kPrecision) << hand;
    EXPECT_EQ(GraspTypeClassifier(m, hi).classify(d, c), ContactGrasp::kPower) << hand;
    // Weak, released, NaN and non-contacts do not count.
    c[1].normal_force_n = 0.1;
    EXPECT_NEAR(g.palm_press(d, c), pad_dot_palm(m, d, 0), 1e-12);
    c[1].normal_force_n = std::nan("");
    EXPECT_NEAR(g.palm_press(d, c), pad_dot_palm(m, d, 0), 1e-12);
    c[0].contact = false;
    EXPECT_EQ(g.classify(d, c), ContactGrasp::kNone);
  }
  GraspTypeOptions bad;
  bad.press_cos = -1.0;
  EXPECT_THROW(GraspTypeClassifier(test::bundled("robotiq_3f"), bad), ModelError);
  EXPECT_THROW(GraspTypeClassifier(test::bundled("human_hand")), ModelError);  // no palm declared
}

struct Case {
  const char* hand;
  const char* grasp;
  SimObject object;
  ContactGrasp expect;
};

// Close the grasp on the object held still, zero the cells just before, read them for 2 s.
double press_in_bullet(const HandModel& m, const Case& c, ContactGrasp& out) {
  const HoldCase hc = make_hold_case(m, c.grasp, c.object);
  SimWorld sim(m);
  SimObject fixed = hc.object;
  fixed.mass_kg = 0.0;  // static: the grasp closes on it where it was placed
  sim.add_object(fixed, hc.X_HO);
  sim.reset_hand(hc.a_open);
  TactileSim cells(m);
  TactileEstimator estimator(m);
  const GraspTypeClassifier classifier(m);
  for (int i = 0; i < 25; ++i) sim.step(), cells.update(sim);
  estimator.zero(cells.frame().raw);
  sim.command(hc.a_close);
  for (int i = 0; i < 500; ++i) {
    sim.step();
    if (cells.update(sim)) estimator.update(sim.time_s(), cells.frame().seq, cells.frame().raw);
    estimator.tick(sim.time_s());
  }
  KinematicsData d(m);
  Eigen::VectorXd qd;
  sim.joint_state(d.q, qd);
  forward_kinematics(m, d);
  out = classifier.classify(d, estimator.contacts());
  return classifier.palm_press(d, estimator.contacts());
}

TEST(GraspType, TheTaxonomysGraspsInBulletThroughTheSimulatedCells) {
  const HandModel robotiq = test::bundled("robotiq_3f"), svh = test::bundled("schunk_svh");
  const Case cases[] = {
      {"robotiq_3f", "medium_wrap", make_cylinder("can", 0.035, 0.12, 0.3), ContactGrasp::kPower},
      {"robotiq_3f", "large_diameter", make_cylinder("can", 0.045, 0.12, 0.3), ContactGrasp::kPower},
      {"robotiq_3f", "power_sphere", make_sphere("ball", 0.03, 0.1), ContactGrasp::kPower},
      {"robotiq_3f", "power_disk", make_cylinder("disk", 0.05, 0.02, 0.1), ContactGrasp::kPower},
      {"robotiq_3f", "precision_sphere", make_sphere("ball", 0.035, 0.05), ContactGrasp::kPrecision},
      {"robotiq_3f", "precision_disk", make_cylinder("disk", 0.05, 0.02, 0.1), ContactGrasp::kPrecision},
      {"robotiq_3f", "prismatic_2_finger", make_box("plank", {0.02, 0.1, 0.1}, 0.1), ContactGrasp::kPrecision},
      {"schunk_svh", "medium_wrap", make_cylinder("can", 0.03, 0.12, 0.3), ContactGrasp::kPower},
      {"schunk_svh", "palmar_pinch", make_sphere("ball", 0.025, 0.05), ContactGrasp::kPrecision},
      {"schunk_svh", "precision_disk", make_cylinder("disk", 0.04, 0.02, 0.1), ContactGrasp::kPrecision},
      {"schunk_svh", "tip_pinch", make_sphere("ball", 0.02, 0.05), ContactGrasp::kPrecision},
  };
  for (const Case& c : cases) {
    const HandModel& m = std::string(c.hand) == "robotiq_3f" ? robotiq : svh;
    ContactGrasp got = ContactGrasp::kNone;
    const double press = press_in_bullet(m, c, got);
    std::printf("%-10s %-18s press %+.2f -> %s\n", c.hand, c.grasp, press, to_string(got));
    EXPECT_EQ(got, c.expect) << c.hand << " " << c.grasp << " press " << press;
  }
}

}  // namespace
}  // namespace telegrasp
