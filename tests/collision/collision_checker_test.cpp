// The collision checker against independent re-checks: culling never changes an answer (all pairs
// through FCL with no culling), the step check is sound against dense sampling and refuses to step
// through a 2 mm plate that endpoint checks miss, objects and the allowed-collision matrix.
#include <gtest/gtest.h>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include <random>

#include "collision/collision_checker.hpp"
#include "support/test_paths.hpp"

namespace telegrasp {
namespace {

// Brute force on a separate path: every non-allowed shape pair, FCL distance, no culling.
struct BruteForce {
  explicit BruteForce(const HandModel& m, const AllowedCollisions& acm) : model(m), allowed(acm), data(m) {
    for (const auto& s : m.collision) {
      std::shared_ptr<fcl::CollisionGeometryd> g;
      switch (s.kind) {
        case CollisionShape::Kind::kBox: g = std::make_shared<fcl::Boxd>(s.box_size); break;
        case CollisionShape::Kind::kSphere: g = std::make_shared<fcl::Sphered>(s.radius); break;
        case CollisionShape::Kind::kCapsule: g = std::make_shared<fcl::Capsuled>(s.radius, s.length); break;
        case CollisionShape::Kind::kCylinder: g = std::make_shared<fcl::Cylinderd>(s.radius, s.length); break;
        case CollisionShape::Kind::kMesh: break;
      }
      objects.push_back(std::make_unique<fcl::CollisionObjectd>(g));
    }
  }
  double min_distance(const Eigen::VectorXd& a) {
    actuators_to_joints(model, a, data);
    forward_kinematics(model, data);
    for (size_t k = 0; k < model.collision.size(); ++k) {
      const auto& s = model.collision[k];
      const Pose X = data.X_BL[static_cast<size_t>(s.link)] * s.X_LS;
      fcl::Transform3d T = fcl::Transform3d::Identity();
      T.linear() = X.R;
      T.translation() = X.p;
      objects[k]->setTransform(T);
    }
    double best = 1e9;
    for (size_t i = 0; i < objects.size(); ++i)
      for (size_t j = i + 1; j < objects.size(); ++j) {
        const int la = model.collision[i].link, lb = model.collision[j].link;
        if (la == lb || allowed.allowed(la, lb)) continue;
        fcl::DistanceRequestd req;
        fcl::DistanceResultd res;
        const double d = fcl::distance(objects[i].get(), objects[j].get(), req, res);
        best = std::min(best, std::max(d, 0.0));
      }
    return best;
  }
  const HandModel& model;
  const AllowedCollisions& allowed;
  KinematicsData data;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
};

Eigen::VectorXd random_config(const HandModel& m, std::mt19937_64& rng) {
  Eigen::VectorXd a(m.num_actuators());
  for (int i = 0; i < a.size(); ++i)
    a[i] = std::uniform_real_distribution<double>(m.actuators[static_cast<size_t>(i)].min, m.actuators[static_cast<size_t>(i)].max)(rng);
  return a;
}

class CheckerTest : public ::testing::TestWithParam<std::string> {};

TEST_P(CheckerTest, CullingNeverChangesTheAnswer) {
  const HandModel m = test::bundled(GetParam());
  const AllowedCollisions acm = compute_allowed_collisions(m);
  CollisionChecker cc(m, acm);
  BruteForce bf(m, acm);
  std::mt19937_64 rng(3);
  int collisions = 0;
  for (int n = 0; n < 600; ++n) {
    const Eigen::VectorXd a = random_config(m, rng);
    const double d = bf.min_distance(a);
    for (double margin : {0.0, 0.002}) {
      cc.set_configuration(a);
      EXPECT_EQ(cc.in_collision(margin), d <= margin) << n << " margin " << margin << " brute " << d;
    }
    cc.set_configuration(a);
    const CollisionQuery q = cc.query(0.0);
    EXPECT_NEAR(q.min_distance_m, d, 1e-6) << n;
    collisions += d <= 0.0;
  }
  EXPECT_GT(collisions, 20);  // the sample has both outcomes
  EXPECT_LT(collisions, 580);
}

TEST_P(CheckerTest, ASafeStepIsCollisionFreeAtEveryDenseSample) {
  const HandModel m = test::bundled(GetParam());
  const AllowedCollisions acm = compute_allowed_collisions(m);
  CollisionChecker cc(m, acm);
  BruteForce bf(m, acm);
  std::mt19937_64 rng(8);
  int safe = 0, tried = 0;
  while (tried < 80) {
    const Eigen::VectorXd a0 = random_config(m, rng);
    cc.set_configuration(a0);
    if (cc.in_collision(0.001)) continue;
    Eigen::VectorXd a1 = a0 + 0.15 * (random_config(m, rng) - a0);
    ++tried;
    const StepCheck s = cc.check_step(a0, a1, 0.001, 200);
    if (!s.safe) continue;
    ++safe;
    for (int k = 0; k <= 40; ++k) ASSERT_GT(bf.min_distance(a0 + (k / 40.0) * (a1 - a0)), 0.001 - 1e-9) << tried << " " << k;
  }
  EXPECT_GT(safe, 25);
}

INSTANTIATE_TEST_SUITE_P(Hands, CheckerTest, ::testing::Values("robotiq_3f", "schunk_svh"));

TEST(StepCheck, RefusesToStepThroughATwoMillimetrePlate) {
  const HandModel m = test::bundled("robotiq_3f");
  const AllowedCollisions acm = compute_allowed_collisions(m);
  CollisionChecker cc(m, acm);
  KinematicsData d(m);
  const int A = m.find_actuator("finger_a");
  const int tip = m.find_fingertip("finger_a");
  Eigen::VectorXd a0 = m.modes[static_cast<size_t>(m.find_mode("basic"))].ready, a1 = a0;
  a0[A] = 40;
  a1[A] = 90;
  update_kinematics(m, a0, d);
  const Eigen::Vector3d p0 = d.p_BF[static_cast<size_t>(tip)];
  update_kinematics(m, a1, d);
  const Eigen::Vector3d p1 = d.p_BF[static_cast<size_t>(tip)];
  // A 2 mm plate across the fingertip's path, half way, 12 mm square, normal along the motion.
  CollisionShape plate;
  plate.kind = CollisionShape::Kind::kBox;
  plate.box_size = Eigen::Vector3d(0.012, 0.012, 0.002);
  Pose X;
  X.R = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), (p1 - p0).normalized()).toRotationMatrix();
  X.p = 0.5 * (p0 + p1);
  cc.add_object("plate", plate, X);
  // Both ends are clear: a check that only samples the commands passes the step...
  EXPECT_FALSE((cc.set_configuration(a0), cc.in_collision(0.0)));
  EXPECT_FALSE((cc.set_configuration(a1), cc.in_collision(0.0)));
  bool hit = false;
  for (int k = 0; k <= 100; ++k) hit |= (cc.set_configuration(a0 + (k / 100.0) * (a1 - a0)), cc.in_collision(0.0));
  ASSERT_TRUE(hit);  // ...but the finger passes through the plate
  const StepCheck s = cc.check_step(a0, a1, 0.0, 200);
  EXPECT_FALSE(s.safe);
  EXPECT_TRUE(s.blocking_a < 0 || s.blocking_b < 0);  // the plate (an object) blocked it
  EXPECT_LT(s.reached, 1.0);
  // Without the plate the same step is safe.
  cc.remove_objects();
  EXPECT_TRUE(cc.check_step(a0, a1, 0.0, 200).safe);
}

TEST(CollisionChecker, ObjectsAndAllowedTouch) {
  const HandModel m = test::bundled("robotiq_3f");
  const AllowedCollisions acm = compute_allowed_collisions(m);
  CollisionChecker cc(m, acm);
  const Eigen::VectorXd a = m.modes[static_cast<size_t>(m.find_mode("basic"))].ready;
  cc.set_configuration(a);
  ASSERT_FALSE(cc.in_collision(0.0));
  CollisionShape ball;
  ball.kind = CollisionShape::Kind::kSphere;
  ball.radius = 0.2;  // engulfs the hand
  cc.add_object("ball", ball, Pose{});
  EXPECT_TRUE(cc.in_collision(0.0));
  const CollisionQuery q = cc.query(0.0);
  EXPECT_TRUE(q.collision);
  EXPECT_EQ(cc.body_name(q.colliding[0].first < 0 ? q.colliding[0].first : q.colliding[0].second), "object:ball");
  // A held object may touch the links listed.
  cc.remove_objects();
  std::vector<int> all_links;
  for (size_t l = 0; l < m.links.size(); ++l) all_links.push_back(static_cast<int>(l));
  cc.add_object("held", ball, Pose{}, all_links);
  EXPECT_FALSE(cc.in_collision(0.0));
}

TEST(AllowedCollisions, AdjacentAndDefaultPairsAndNothingElse) {
  const HandModel m = test::bundled("robotiq_3f");
  const AllowedCollisions acm = compute_allowed_collisions(m);
  auto link = [&](const char* n) { return m.find_link(n); };
  EXPECT_TRUE(acm.allowed(link("finger_1_link_1"), link("finger_1_link_2")));  // adjacent
  EXPECT_TRUE(acm.allowed(link("palm"), link("finger_1_link_0")));             // adjacent
  EXPECT_FALSE(acm.allowed(link("finger_1_link_3"), link("finger_middle_link_3")));  // A against C: checked
  EXPECT_FALSE(acm.allowed(link("finger_1_link_3"), link("finger_2_link_3")));       // B against C: checked
  // Every "default" pair is within 1 mm at home, checked with only the adjacent pairs allowed.
  AllowedCollisions adjacent;
  int defaults = 0;
  for (const auto& e : acm.entries) {
    EXPECT_LT(e.link_a, e.link_b);
    if (e.reason == AllowedCollisions::Reason::kAdjacent) adjacent.entries.push_back(e);
    defaults += e.reason == AllowedCollisions::Reason::kDefault;
  }
  CollisionChecker cc(m, adjacent);
  cc.set_configuration(m.home_actuators());
  std::vector<std::pair<int, int>> close;
  cc.colliding_pairs(close, 0.001);
  for (const auto& e : acm.entries) {
    if (e.reason != AllowedCollisions::Reason::kDefault) continue;
    EXPECT_NE(std::find(close.begin(), close.end(), std::make_pair(e.link_a, e.link_b)), close.end())
          << m.links[static_cast<size_t>(e.link_a)].name << " - " << m.links[static_cast<size_t>(e.link_b)].name;
  }
  EXPECT_EQ(static_cast<int>(close.size()), defaults);
}

}  // namespace
}  // namespace telegrasp
