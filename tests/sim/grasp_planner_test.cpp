// Grasp planning: shape classes from the object's extents, taxonomy candidates per class, and plans
// that Bullet validates (a can and a ball in the Robotiq, a ball in the SVH), with the scoring and
// validation budget reported.
#include <gtest/gtest.h>

#include <cstdio>

#include "support/test_paths.hpp"
#include "telegrasp/sim/grasp_planner.hpp"

namespace telegrasp {
namespace {

TEST(GraspPlanner, ShapeClassesFollowTheExtents) {
  EXPECT_EQ(classify_object(make_sphere("s", 0.03, 0.1)).shape_class, ShapeClass::kSphere);
  EXPECT_EQ(classify_object(make_cylinder("disk", 0.05, 0.01, 0.1)).shape_class, ShapeClass::kDisk);
  const ObjectShape can = classify_object(make_cylinder("can", 0.03, 0.15, 0.1));
  EXPECT_EQ(can.shape_class, ShapeClass::kLong);
  EXPECT_NEAR(can.extents_m[0], 0.15, 1e-9);
  EXPECT_NEAR(std::abs(can.X_OP.R.col(2).z()), 1.0, 1e-9) << "P's z is the long axis";
  EXPECT_EQ(classify_object(make_box("b", Eigen::Vector3d(0.08, 0.06, 0.05), 0.1)).shape_class, ShapeClass::kBox);
  // A box rotated in O is classified the same, with P's z along its longest edge.
  SimObject bar = make_box("bar", Eigen::Vector3d(0.2, 0.03, 0.02), 0.1);
  bar.pieces[0].X_LS.R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  const ObjectShape s = classify_object(bar);
  EXPECT_EQ(s.shape_class, ShapeClass::kLong);
  EXPECT_NEAR(std::abs(s.X_OP.R.col(2).dot(bar.pieces[0].X_LS.R.col(0))), 1.0, 1e-6);
  EXPECT_THROW(classify_object(SimObject{}), ModelError);
}

TEST(GraspPlanner, CandidatesComeFromTheTaxonomyForTheShape) {
  const HandModel m = test::bundled("robotiq_3f");
  const auto sphere = candidate_grasps(m, classify_object(make_sphere("s", 0.04, 0.1)));
  EXPECT_EQ(sphere.front(), "power_sphere");
  const auto can = candidate_grasps(m, classify_object(make_cylinder("can", 0.035, 0.15, 0.1)));
  EXPECT_NE(std::find(can.begin(), can.end(), "large_diameter"), can.end());
  const auto pen = candidate_grasps(m, classify_object(make_cylinder("pen", 0.005, 0.14, 0.01)));
  EXPECT_NE(std::find(pen.begin(), pen.end(), "small_diameter"), pen.end());
  EXPECT_NE(std::find(pen.begin(), pen.end(), "tip_pinch"), pen.end());
}

void print(const char* what, const GraspPlan& p) {
  std::printf(
      "%s: %s, %zu candidates, found %d: %s eps %.3f (%d fingers/palm), held %d slip %.2f mm; scoring %.3f s, validation %.3f s (%zu)\n",
      what, to_string(p.shape.shape_class), p.ranked.size(), p.found, p.best.grasp.c_str(), p.best.epsilon, p.best.touching_groups,
      p.best_report.held, p.best_report.slip_m * 1e3, p.scoring_wall_s, p.validation_wall_s, p.validated.size());
}

TEST(GraspPlanner, PlansACanAndABallThatBulletHolds) {
  const HandModel robotiq = test::bundled("robotiq_3f"), svh = test::bundled("schunk_svh");
  struct Case {
    const HandModel* m;
    SimObject o;
    const char* name;
  };
  const Case cases[] = {{&robotiq, make_cylinder("can", 0.033, 0.12, 0.3), "robotiq can"},
                        {&robotiq, make_sphere("ball", 0.035, 0.2), "robotiq ball"},
                        {&svh, make_sphere("ball", 0.032, 0.06), "svh ball"}};
  for (const Case& c : cases) {
    const GraspPlan p = plan_grasp(*c.m, c.o);
    print(c.name, p);
    EXPECT_TRUE(p.found) << c.name << ": " << p.reason;
    EXPECT_EQ(p.ranked.size(), 100u) << "the default budget";
    // The Robotiq's kinematic closing predicts the closure; on the SVH the held ball's predicted
    // contacts have epsilon 0 (fingers frozen at their first touch) and the unperturbed placement is
    // what the Bullet validation finds holding — the planner validates it for that reason.
    if (c.m == &robotiq) {
      EXPECT_GT(p.best.epsilon, 0.0);
    }
    EXPECT_TRUE(p.best_report.held);
    // Ranked by epsilon.
    for (size_t k = 1; k < p.ranked.size(); ++k) EXPECT_GE(p.ranked[k - 1].epsilon, p.ranked[k].epsilon);
    // The reported hand pose is in the object's own frame O (the planner works on the object re-framed
    // in its principal frame): the original object posed by X_OH⁻¹ occupies the same space in the hand
    // frame as the re-framed one the hold validated.
    const Pose X_HO_orig = p.best.X_OH.inverse();
    const SimObject& planned = p.best.hold.object;
    ASSERT_EQ(planned.pieces.size(), c.o.pieces.size());
    for (size_t k = 0; k < c.o.pieces.size(); ++k) {
      const Pose a = X_HO_orig * c.o.pieces[k].X_LS, b = p.best.hold.X_HO * planned.pieces[k].X_LS;
      EXPECT_LT((a.p - b.p).norm(), 1e-9);
      // Symmetric primitives may differ by a rotation about their own axis only.
      EXPECT_LT((a.R.col(2).cross(b.R.col(2))).norm(), 1e-9);
    }
  }
}

TEST(GraspPlanner, BadRequestsAreRefusedAndValidateZeroSaysSo) {
  const HandModel m = test::bundled("robotiq_3f");
  EXPECT_THROW(plan_grasp(m, make_sphere("s", 0.03, 0.0)), ModelError);
  GraspPlanOptions o;
  o.candidates = 0;
  EXPECT_THROW(plan_grasp(m, make_sphere("s", 0.03, 0.1), o), ModelError);
  o = GraspPlanOptions{};
  o.grasps = {"power_spear"};
  EXPECT_THROW(plan_grasp(m, make_sphere("s", 0.03, 0.1), o), ModelError);
  o = GraspPlanOptions{};
  o.validate = 0;
  const GraspPlan p = plan_grasp(m, make_sphere("s", 0.035, 0.1), o);
  EXPECT_FALSE(p.found);
  EXPECT_NE(p.reason.find("validate = 0"), std::string::npos) << p.reason;
  EXPECT_TRUE(p.validated.empty());
}

}  // namespace
}  // namespace telegrasp
