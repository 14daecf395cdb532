// The collision checker against independent re-checks: culling never changes an answer (all pairs
// through FCL with no culling), the step check is sound against dense sampling and refuses to step
// through a 2 mm plate that endpoint checks miss, answers do not depend on call history, per-link
// clearances, objects and the allowed-collision matrix. (The contract every backend shares is
// conformance_test.cpp.)
#include <gtest/gtest.h>

#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include <limits>
#include <memory>
#include <random>

#include "fcl_geometry.hpp"  // src/collision's private FCL geometry factory
#include "support/independent_check.hpp"
#include "support/test_paths.hpp"
#include "telegrasp/collision/collision_checker.hpp"
#include "telegrasp/model/random_actuators.hpp"
#include "telegrasp/planning/transition_planner.hpp"

namespace telegrasp {
namespace {

// Brute force on a separate path: every non-allowed shape pair, FCL distance, no culling.
struct BruteForce {
  explicit BruteForce(const HandModel& m, const AllowedCollisions& acm) : model(m), allowed(acm), data(m) {
    for (const auto& s : m.collision) objects.push_back(std::make_unique<fcl::CollisionObjectd>(make_fcl_geometry(s)));
  }
  double min_distance(const Eigen::VectorXd& a) {
    actuators_to_joints(model, a, data);
    forward_kinematics(model, data);
    for (size_t k = 0; k < model.collision.size(); ++k) {
      const auto& s = model.collision[k];
      objects[k]->setTransform(to_fcl(data.X_BL[static_cast<size_t>(s.link)] * s.X_LS));
    }
    double best = 1e9;
    for (size_t i = 0; i < objects.size(); ++i)
      for (size_t j = i + 1; j < objects.size(); ++j) {
        const int la = model.collision[i].link, lb = model.collision[j].link;
        if (la == lb || allowed.allowed(la, lb)) continue;
        const auto& si = model.collision[i];
        const auto& sj = model.collision[j];
        double d;
        if (si.kind == CollisionShape::Kind::kBox && sj.kind == CollisionShape::Kind::kBox) {
          d = box_distance(data.X_BL[static_cast<size_t>(si.link)] * si.X_LS, si.box_size,
                           data.X_BL[static_cast<size_t>(sj.link)] * sj.X_LS, sj.box_size);
        } else if ((si.kind == CollisionShape::Kind::kCapsule && sj.kind == CollisionShape::Kind::kBox) ||
                   (si.kind == CollisionShape::Kind::kBox && sj.kind == CollisionShape::Kind::kCapsule)) {
          // Dense sampling of the capsule's axis against the box (FCL's GJK is tens of µm off here).
          const auto& cap = si.kind == CollisionShape::Kind::kCapsule ? si : sj;
          const auto& box = si.kind == CollisionShape::Kind::kCapsule ? sj : si;
          const Pose Xc = data.X_BL[static_cast<size_t>(cap.link)] * cap.X_LS;
          const Pose Xb = data.X_BL[static_cast<size_t>(box.link)] * box.X_LS;
          d = 1e9;
          for (int k = 0; k <= 2000; ++k) {
            const Eigen::Vector3d p = Xc.p + (k / 2000.0 - 0.5) * cap.length * Xc.R.col(2);
            const Eigen::Vector3d r = Xb.R.transpose() * (p - Xb.p);
            d = std::min(d, (r.cwiseAbs() - 0.5 * box.box_size).cwiseMax(0.0).norm());
          }
          d = std::max(0.0, d - cap.radius);
        } else {
          fcl::DistanceRequestd req;
          fcl::DistanceResultd res;
          d = std::max(fcl::distance(objects[i].get(), objects[j].get(), req, res), 0.0);  // capsules, spheres: exact
        }
        best = std::min(best, d);
      }
    return best;
  }
  const HandModel& model;
  const AllowedCollisions& allowed;
  KinematicsData data;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
};

Eigen::VectorXd random_config(const HandModel& m, std::mt19937_64& rng) { return random_actuators(m, rng); }

class CheckerTest : public ::testing::TestWithParam<std::string> {};

TEST_P(CheckerTest, CullingNeverChangesTheAnswer) {
  // Contact against FCL's own collide (exact box–box intersection, ODE's dBoxBox), every pair, no
  // culling; distances against an independent brute force over every pair with the same exact
  // primitive distances (so culling, ordering and early exits are what is checked).
  const HandModel m = test::bundled(GetParam());
  const AllowedCollisions acm = compute_allowed_collisions(m);
  CollisionChecker cc(m, acm);
  test::IndependentCheck collide(m, acm);
  BruteForce bf(m, acm);
  std::mt19937_64 rng(3);
  int collisions = 0;
  for (int n = 0; n < 600; ++n) {
    const Eigen::VectorXd a = random_config(m, rng);
    const bool touching = collide.collides(a);
    cc.set_configuration(a);
    EXPECT_EQ(cc.in_collision(0.0), touching) << n;
    // The brute force samples capsule axes every 1/2000 of their length, so it may only be higher,
    // by at most that spacing.
    const double d = bf.min_distance(a);
    cc.set_configuration(a);
    const double ours = cc.query(0.0).min_distance_m;
    EXPECT_LE(ours, d + 1e-9) << n;
    EXPECT_GE(ours, d - 2e-5) << n;
    for (double margin : {0.0, 0.002}) {
      cc.set_configuration(a);
      if (std::abs(d - margin) > 1e-5) {
        EXPECT_EQ(cc.in_collision(margin), d <= margin) << n << " margin " << margin << " brute " << d;
      }
    }
    collisions += touching;
  }
  EXPECT_GT(collisions, 20);  // the sample has both outcomes
  EXPECT_LT(collisions, 580);
}

TEST(BoxDistance, ExactAgainstDenseSurfaceSamplingAndFclIntersection) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1), size(0.005, 0.05);
  int separated = 0;
  for (int n = 0; n < 300; ++n) {
    Pose A, B;
    A.R = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
    B.R = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
    A.p.setZero();
    B.p = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.05;
    const Eigen::Vector3d sa(size(rng), size(rng), size(rng)), sb(size(rng), size(rng), size(rng));
    const double d = box_distance(A, sa, B, sb);
    // FCL's collide decides intersection exactly for boxes.
    CollisionShape box_a, box_b;
    box_a.box_size = sa;
    box_b.box_size = sb;
    fcl::CollisionObjectd oa(make_fcl_geometry(box_a)), ob(make_fcl_geometry(box_b));
    oa.setTransform(to_fcl(A));
    ob.setTransform(to_fcl(B));
    fcl::CollisionRequestd req;
    fcl::CollisionResultd res;
    const bool hit = fcl::collide(&oa, &ob, req, res) > 0;
    EXPECT_EQ(hit, d == 0.0) << n << " d " << d;
    if (d == 0.0) continue;
    ++separated;
    // Dense sampling of A's surface: min point-to-box distance is an upper bound within the grid.
    double sampled = 1e9;
    const int g = 40;
    for (int face = 0; face < 6; ++face)
      for (int i = 0; i <= g; ++i)
        for (int j = 0; j <= g; ++j) {
          Eigen::Vector3d q;
          const int ax = face / 2;
          q[ax] = (face % 2 ? 0.5 : -0.5) * sa[ax];
          q[(ax + 1) % 3] = (i / double(g) - 0.5) * sa[(ax + 1) % 3];
          q[(ax + 2) % 3] = (j / double(g) - 0.5) * sa[(ax + 2) % 3];
          const Eigen::Vector3d p = A.R * q;
          const Eigen::Vector3d r = B.R.transpose() * (p - B.p);
          sampled = std::min(sampled, (r.cwiseAbs() - 0.5 * sb).cwiseMax(0.0).norm());
        }
    EXPECT_LE(d, sampled + 1e-12) << n;
    EXPECT_GE(d, sampled - 0.05 * 0.5 / g * 1.5) << n;  // within the sampling grid's spacing
  }
  EXPECT_GT(separated, 100);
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

// Results do not depend on call history: the same queries, run on a fresh checker in one order and on
// another after unrelated queries and in the reverse order, give bit-identical answers (minimum
// distance, closest pair, step-check verdict, safe fraction, blocking pair, advances).
struct HistoryRecord {
  double min_distance;
  int closest_a, closest_b;
  bool step_safe;
  double reached, start_clearance, motion_bound;
  int advances, blocking_a, blocking_b;
  bool operator==(const HistoryRecord&) const = default;
};

TEST_P(CheckerTest, ResultsDoNotDependOnCallHistory) {
  const HandModel m = test::bundled(GetParam());
  const AllowedCollisions acm = compute_allowed_collisions(m);
  std::mt19937_64 rng(21);
  std::vector<Eigen::VectorXd> from, to;
  {
    CollisionChecker probe(m, acm);
    while (from.size() < 400) {
      const Eigen::VectorXd a0 = random_actuators(m, rng);
      probe.set_configuration(a0);
      if (probe.in_collision(0.001)) continue;
      from.push_back(a0);
      to.push_back(a0 + 0.3 * (random_actuators(m, rng) - a0));
    }
  }
  auto run = [&](CollisionChecker& cc, size_t i) {
    cc.set_configuration(from[i]);
    const CollisionQuery q = cc.query(0.001);
    const StepCheck s = cc.check_step(from[i], to[i], 0.001, 60);
    return HistoryRecord{q.min_distance_m,    q.closest_a,      q.closest_b, s.safe,       s.reached,
                         s.start_clearance_m, s.motion_bound_m, s.advances,  s.blocking_a, s.blocking_b};
  };
  CollisionChecker forward(m, acm), shuffled(m, acm);
  std::vector<HistoryRecord> in_order;
  for (size_t i = 0; i < from.size(); ++i) in_order.push_back(run(forward, i));
  // Unrelated queries first: random configurations and steps (many of them blocked).
  for (int k = 0; k < 300; ++k) {
    const Eigen::VectorXd a = random_actuators(m, rng), b = random_actuators(m, rng);
    shuffled.set_configuration(a);
    (void)shuffled.query(0.0);
    (void)shuffled.check_step(a, b, 0.002, 40);
  }
  int blocked = 0;
  for (size_t n = from.size(); n-- > 0;) {
    const HistoryRecord r = run(shuffled, n);
    EXPECT_TRUE(r == in_order[n]) << "query " << n << ": reached " << r.reached << " vs " << in_order[n].reached << ", distance "
                                  << r.min_distance << " vs " << in_order[n].min_distance;
    blocked += !r.step_safe;
  }
  EXPECT_GT(blocked, 10);  // the queries include blocked steps (where the safe fraction is computed)
}

// The per-link clearance query against its definition: one checker per link in which every pair not
// involving the link is allowed (what the regression suite forged before): the same distances bit
// for bit, with a pair of that distance involving the link; pair_distance agrees with both.
TEST_P(CheckerTest, LinkClearancesAreOneCheckerPerLinkInOnePass) {
  const HandModel m = test::bundled(GetParam());
  const AllowedCollisions acm = compute_allowed_collisions(m);
  CollisionChecker cc(m, acm);
  const int nl = static_cast<int>(m.links.size());
  std::vector<std::unique_ptr<CollisionChecker>> per_link(static_cast<size_t>(nl));
  for (int l = 0; l < nl; ++l) {
    AllowedCollisions only = acm;
    for (int x = 0; x < nl; ++x)
      for (int y = x + 1; y < nl; ++y)
        if (x != l && y != l && !acm.allowed(x, y)) only.entries.push_back({x, y, AllowedCollisions::Reason::kAlways});
    auto c = std::make_unique<CollisionChecker>(m, only);
    if (c->num_tested_pairs() > 0) per_link[static_cast<size_t>(l)] = std::move(c);
  }
  std::mt19937_64 rng(12);
  std::vector<LinkClearance> clear;
  int touching = 0;
  for (int n = 0; n < 200; ++n) {
    const Eigen::VectorXd a = random_config(m, rng);
    cc.set_configuration(a);
    cc.link_clearances(clear);
    ASSERT_EQ(clear.size(), m.links.size());
    const CollisionQuery q = cc.query(0.0);
    double least = std::numeric_limits<double>::infinity();
    for (int l = 0; l < nl; ++l) {
      const LinkClearance& c = clear[static_cast<size_t>(l)];
      CollisionChecker* ref = per_link[static_cast<size_t>(l)].get();
      if (!ref) {
        EXPECT_EQ(c.min_distance_m, std::numeric_limits<double>::infinity()) << m.links[static_cast<size_t>(l)].name;
        EXPECT_EQ(c.closest_a, -1);
        continue;
      }
      ref->set_configuration(a);
      EXPECT_EQ(c.min_distance_m, ref->query(0.0).min_distance_m) << n << " " << m.links[static_cast<size_t>(l)].name;
      EXPECT_TRUE(c.closest_a == l || c.closest_b == l) << n;
      EXPECT_LT(c.closest_a, c.closest_b);
      EXPECT_EQ(cc.pair_distance(c.closest_a, c.closest_b), c.min_distance_m) << n;
      EXPECT_EQ(cc.pair_distance(c.closest_b, c.closest_a), c.min_distance_m) << n;
      least = std::min(least, c.min_distance_m);
    }
    EXPECT_EQ(least, q.min_distance_m) << n;  // the hand's clearance is the least link clearance
    touching += q.min_distance_m == 0.0;
  }
  EXPECT_GT(touching, 10);                                                     // contacts included
  EXPECT_EQ(cc.pair_distance(0, 0), std::numeric_limits<double>::infinity());  // not a tested pair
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

// The step check bounds motion up to the next coupling knot with that piece's own (tighter) slopes.
// Here finger A's joint_1 creeps over its first piece (0.1 rad over 140 counts) and then turns fast
// (1.1 rad over 10 counts); a plate where the fast piece takes the fingertip must stop a step that
// starts on the slow piece: a bound that carried the slow piece's slope past the knot would let it through.
TEST(StepCheck, RefusesAPlateJustBeyondACouplingKnot) {
  HandModel m = test::bundled("robotiq_3f");
  Coupling& c = m.couplings[static_cast<size_t>(m.find_q("finger_middle_joint_1"))];
  c.a_knots = {0.0, 140.0, 150.0};
  c.q_knots = {0.0, 0.1, 1.2};
  const AllowedCollisions acm = compute_allowed_collisions(m);
  CollisionChecker cc(m, acm);
  KinematicsData d(m);
  const int A = m.find_actuator("finger_a");
  const int tip = m.find_fingertip("finger_a");
  Eigen::VectorXd a0 = m.modes[static_cast<size_t>(m.find_mode("basic"))].ready, a1 = a0, ak = a0, ak2 = a0;
  a0[A] = 100;
  a1[A] = 150;
  ak[A] = 145;
  ak2[A] = 145.5;
  update_kinematics(m, ak, d);
  const Eigen::Vector3d pk = d.p_BF[static_cast<size_t>(tip)];
  update_kinematics(m, ak2, d);
  const Eigen::Vector3d dir = (d.p_BF[static_cast<size_t>(tip)] - pk).normalized();
  CollisionShape plate;
  plate.kind = CollisionShape::Kind::kBox;
  plate.box_size = Eigen::Vector3d(0.012, 0.012, 0.002);
  Pose X;
  X.R = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), dir).toRotationMatrix();
  X.p = pk;
  cc.add_object("plate", plate, X);
  EXPECT_FALSE((cc.set_configuration(a0), cc.in_collision(0.0)));
  EXPECT_FALSE((cc.set_configuration(a1), cc.in_collision(0.0)));
  bool hit = false;
  for (int k = 0; k <= 500; ++k) hit |= (cc.set_configuration(a0 + (k / 500.0) * (a1 - a0)), cc.in_collision(0.0));
  ASSERT_TRUE(hit);
  const StepCheck s = cc.check_step(a0, a1, 0.0, 400);
  EXPECT_FALSE(s.safe);
  EXPECT_LT(s.reached, (145.0 - 100.0) / 50.0);  // stopped before the plate
  cc.remove_objects();
  EXPECT_TRUE(cc.check_step(a0, a1, 0.0, 400).safe);
}

TEST(CollisionChecker, ANanOrNegativeMarginIsNeverSafe) {
  const HandModel m = test::bundled("robotiq_3f");
  const AllowedCollisions acm = compute_allowed_collisions(m);
  CollisionChecker cc(m, acm);
  const Eigen::VectorXd a = m.modes[0].ready;
  cc.set_configuration(a);
  EXPECT_TRUE(cc.in_collision(NAN));
  EXPECT_TRUE(cc.in_collision(-0.01));
  EXPECT_FALSE(cc.check_step(a, a, NAN).safe);
  EXPECT_FALSE(cc.check_step(a, a, -0.01).safe);
  EXPECT_TRUE(cc.check_step(a, a, 0.001).safe);
  PlanOptions bad;
  bad.margin_m = NAN;
  EXPECT_THROW(TransitionPlanner(m, acm, bad), std::invalid_argument);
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
  EXPECT_TRUE(acm.allowed(link("finger_1_link_1"), link("finger_1_link_2")));        // adjacent
  EXPECT_TRUE(acm.allowed(link("palm"), link("finger_1_link_0")));                   // adjacent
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
