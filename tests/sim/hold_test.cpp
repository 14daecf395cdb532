// Hold validation: the procedure of src/sim/hold.hpp on primitive objects.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "support/test_paths.hpp"
#include "telegrasp/sim/hold.hpp"

namespace telegrasp {
namespace {

void print(const char* what, const HoldReport& r) {
  std::printf("%s: grasped %d held %d slip %.2f mm rot %.2f deg payload %.2f kg%s max force %.1f N sim %.1f s wall %.2f s %s\n", what,
              r.grasped, r.held, r.slip_m * 1e3, r.rotation_rad * 180 / M_PI, r.max_payload_kg, r.payload_at_cap ? " (cap)" : "",
              r.max_contact_force_n, r.sim_time_s, r.wall_time_s, r.reason.c_str());
  for (const HoldPhase& p : r.phases)
    std::printf("   %s slip %.2f mm rot %.2f deg\n", p.name.c_str(), p.slip_m * 1e3, p.rotation_rad * 180 / M_PI);
  for (size_t f = 0; f < r.finger_names.size(); ++f) std::printf("   %s: %d links\n", r.finger_names[f].c_str(), r.contacts_per_finger[f]);
}

TEST(Hold, RobotiqWrapsACanAndHoldsIt) {
  const HandModel m = test::bundled("robotiq_3f");
  const HoldCase c = make_hold_case(m, "medium_wrap", make_cylinder("can", 0.033, 0.12, 0.3));
  const HoldReport r = evaluate_hold(m, c);
  print("robotiq medium_wrap can", r);
  ASSERT_TRUE(r.grasped) << r.reason;
  EXPECT_TRUE(r.held) << r.reason;
  EXPECT_EQ(r.phases.size(), 7u);  // six gravity directions and the shake
  for (int f = 0; f < 3; ++f) EXPECT_GT(r.contacts_per_finger[static_cast<size_t>(f)], 0) << r.finger_names[static_cast<size_t>(f)];
  EXPECT_GT(r.max_payload_kg, 1.0) << "a wrap carries several times the can's 0.3 kg";
  EXPECT_GT(r.max_contact_force_n, 0.3 * 9.81 / 3.0);
  EXPECT_GT(r.sim_time_s, 7 * 2.0);
}

TEST(Hold, RobotiqHoldsABallInAPowerSphereGrasp) {
  const HandModel m = test::bundled("robotiq_3f");
  const HoldCase c = make_hold_case(m, "power_sphere", make_sphere("ball", 0.035, 0.2));
  HoldOptions o;
  o.load_test = false;
  const HoldReport r = evaluate_hold(m, c, o);
  print("robotiq power_sphere ball", r);
  EXPECT_TRUE(r.held) << r.reason;
}

TEST(Hold, SvhWrapsACanAndHoldsABall) {
  const HandModel m = test::bundled("schunk_svh");
  HoldOptions o;
  o.load_test = false;
  const HoldReport can = evaluate_hold(m, make_hold_case(m, "medium_wrap", make_cylinder("can", 0.03, 0.10, 0.2)), o);
  print("svh medium_wrap can", can);
  EXPECT_TRUE(can.held) << can.reason;
  const HoldReport ball = evaluate_hold(m, make_hold_case(m, "power_sphere", make_sphere("ball", 0.035, 0.2)), o);
  print("svh power_sphere ball", ball);
  EXPECT_TRUE(ball.held) << ball.reason;
}

// The same can at 200 kg (well beyond what friction at the fingers' force limits can carry): not held,
// and the report says in which phase it went.
TEST(Hold, AFarTooHeavyCanIsNotHeld) {
  const HandModel m = test::bundled("robotiq_3f");
  const HoldCase c = make_hold_case(m, "medium_wrap", make_cylinder("can", 0.033, 0.12, 200.0));
  HoldOptions o;
  o.load_test = false;
  const HoldReport r = evaluate_hold(m, c, o);
  print("robotiq medium_wrap 200 kg can", r);
  EXPECT_TRUE(r.grasped);
  EXPECT_FALSE(r.held);
  EXPECT_GT(r.slip_m, o.slip_limit_m);
  EXPECT_NE(r.reason.find("gravity"), std::string::npos) << r.reason;
}

TEST(Hold, OutOfRangeObjectsAndOptionsAreRefused) {
  const HandModel m = test::bundled("robotiq_3f");
  SimWorld sim(m);
  EXPECT_THROW(sim.add_object(make_sphere("s", -0.03, 0.1), Pose{}), ModelError);
  EXPECT_THROW(sim.add_object(make_box("b", Eigen::Vector3d(0.05, 0.0, 0.05), 0.1), Pose{}), ModelError);
  EXPECT_THROW(sim.add_object(make_cylinder("c", 0.03, 1e6, 0.1), Pose{}), ModelError);
  EXPECT_THROW(sim.add_object(make_sphere("s", 0.03, 1e-300), Pose{}), ModelError);
  SimObject hull;
  hull.name = "hull";
  CollisionShape s;
  s.kind = CollisionShape::Kind::kMesh;
  s.vertices_S = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.01, 0, 0), Eigen::Vector3d(0, 0.01, 0), Eigen::Vector3d(0, 0, 1e20)};
  hull.pieces.push_back(s);
  EXPECT_THROW(sim.add_object(hull, Pose{}), ModelError);
  const HoldCase c = make_hold_case(m, "medium_wrap", make_cylinder("can", 0.033, 0.12, 0.3));
  HoldOptions o;
  o.g_mps2 = 0.0;  // would never load the object: refused, not a hang
  EXPECT_THROW(evaluate_hold(m, c, o), ModelError);
  o = HoldOptions{};
  o.slip_limit_m = std::nan("");
  EXPECT_THROW(evaluate_hold(m, c, o), ModelError);
  o = HoldOptions{};
  o.sim.X_WB.p = Eigen::Vector3d(0.1, 0, 0);  // the hold works in the hand's base frame
  EXPECT_THROW(evaluate_hold(m, c, o), ModelError);
}

TEST(Hold, MalformedCasesAreRefusedWithTheReason) {
  const HandModel m = test::bundled("robotiq_3f");
  HoldCase c = make_hold_case(m, "medium_wrap", make_cylinder("can", 0.033, 0.12, 0.3));
  HoldCase wrong = c;
  wrong.a_close.resize(2);
  EXPECT_THROW(evaluate_hold(m, wrong), ModelError);
  wrong = c;
  wrong.a_open[0] = std::nan("");
  EXPECT_THROW(evaluate_hold(m, wrong), ModelError);
  wrong = c;
  wrong.object.mass_kg = 0.0;
  EXPECT_THROW(evaluate_hold(m, wrong), ModelError);
  try {
    make_hold_case(m, "power_spear", c.object);
    ADD_FAILURE() << "an unknown grasp was accepted";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("power_spear"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("power_sphere"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace telegrasp
