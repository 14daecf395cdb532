// The supervisor's invariant, as a seeded property test: random operator targets (reachable, colliding
// and out of range) in streams of varied length with mode changes; every emitted command and every
// step between commands re-checked with an independent dense check (FCL with its own culling): zero
// collisions, limits and speed limits always kept. TELEGRASP_PROPERTY_TARGETS sets the count (CI:
// 10,000; the "full" ctest label runs 100,000).
#include <gtest/gtest.h>

#include <cstdlib>
#include <random>

#include "support/independent_check.hpp"
#include "support/reference_collision.hpp"
#include "support/test_paths.hpp"
#include "telegrasp/planning/supervisor.hpp"

namespace telegrasp {
namespace {

int target_count() {
  const char* env = std::getenv("TELEGRASP_PROPERTY_TARGETS");
  return env ? std::max(1, std::atoi(env)) : 10000;
}

class SupervisorProperty : public ::testing::TestWithParam<std::string> {};

TEST_P(SupervisorProperty, NeverEmitsACollidingCommandOrStep) {
  const HandModel m = test::bundled(GetParam());
  const AllowedCollisions acm = compute_allowed_collisions(m);
  TransitionPlanner planner(m, acm);
  ModeRoadmap roadmap(planner);
  TransitionSupervisor sup(roadmap, planner);
  test::IndependentCheck independent(m, acm);
  // Where ../shared is present, every 20th command is also checked against the upstream meshes.
  std::unique_ptr<test::ReferenceCollision> meshes;
  if (!test::shared_dir().empty()) meshes = std::make_unique<test::ReferenceCollision>(GetParam(), test::shared_dir(), m);
  KinematicsData kd(m);
  long mesh_checks = 0, mesh_collisions = 0;
  std::mt19937_64 rng(std::hash<std::string>{}(GetParam()) ^ 0x5eed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int nm = static_cast<int>(m.modes.size());
  int mode = m.find_mode("basic");
  ASSERT_TRUE(sup.reset(roadmap.ready(mode), mode, 0.0));
  const double dt = 0.001;  // nominal tick
  double t = 0.0;
  long ticks = 0, held = 0, limited = 0, transitions = 0, refused = 0, collisions = 0, limit_violations = 0;
  const int targets = target_count();
  int done = 0;
  Eigen::VectorXd target(m.num_actuators()), prev = sup.command();
  while (done < targets) {
    const int stream = 20 + static_cast<int>(u(rng) * 180);
    for (int k = 0; k < stream && done < targets; ++k, ++done) {
      if (u(rng) < 0.05) mode = static_cast<int>(u(rng) * nm) % nm;  // the operator switches mode
      const Mode& md = m.modes[static_cast<size_t>(mode)];
      const double kind = u(rng);
      for (int i = 0; i < target.size(); ++i) {
        const Actuator& act = m.actuators[static_cast<size_t>(i)];
        if (kind < 0.5) target[i] = md.ready[i] + u(rng) * (act.max - act.min) * md.closing[i];     // along the mode
        else if (kind < 0.9) target[i] = act.min + u(rng) * (act.max - act.min);                    // anywhere
        else target[i] = act.min - 0.5 * (act.max - act.min) + 2.0 * u(rng) * (act.max - act.min);  // out of range
      }
      if (kind > 0.97) target[0] = NAN;
      const int hold = 1 + static_cast<int>(u(rng) * 8);
      for (int h = 0; h < hold; ++h) {
        // Irregular ticks: 0.5–2 ms, and now and then a 20 ms stall.
        const double step_dt = u(rng) < 0.01 ? 0.02 : dt * (0.5 + 1.5 * u(rng));
        t += step_dt;
        const SupervisorOutput& out = sup.tick(t, target, mode);
        ++ticks;
        held += out.held;
        limited += out.limited;
        transitions += out.planned && !out.plan_failed;
        refused += out.plan_failed;
        const Eigen::VectorXd& c = sup.command();
        for (int i = 0; i < c.size(); ++i) {
          const Actuator& act = m.actuators[static_cast<size_t>(i)];
          const bool bad = !std::isfinite(c[i]) || c[i] < act.min - 1e-9 || c[i] > act.max + 1e-9 ||
                           std::abs(c[i] - prev[i]) > act.max_speed * step_dt * (1 + 1e-9) + 1e-12;
          limit_violations += bad;
        }
        // Dense re-check of the step from the previous command.
        if ((c - prev).squaredNorm() > 0) {
          for (int s = 1; s <= 4; ++s)
            if (independent.collides(prev + (s / 4.0) * (c - prev))) {
              ++collisions;
              break;
            }
        }
        if (meshes && ticks % 20 == 0) {
          actuators_to_joints(m, c, kd);
          meshes->set_joints(kd.q);
          bool hit = false;
          for (int la = 0; la < static_cast<int>(m.links.size()) && !hit; ++la)
            for (int lb = la + 1; lb < static_cast<int>(m.links.size()) && !hit; ++lb)
              if (!acm.allowed(la, lb) && meshes->collide(la, lb)) hit = true;
          ++mesh_checks;
          mesh_collisions += hit;
        }
        prev = c;
      }
    }
  }
  EXPECT_EQ(mesh_collisions, 0) << "of " << mesh_checks << " commands checked against the upstream meshes";
  std::printf(
      "%s: %d targets, %ld ticks, %ld transitions (%ld refused), %ld held, %ld limited, %ld collisions, %ld limit violations, "
      "%ld mesh checks\n",
      GetParam().c_str(), targets, ticks, transitions, refused, held, limited, collisions, limit_violations, mesh_checks);
  EXPECT_EQ(collisions, 0);
  EXPECT_EQ(limit_violations, 0);
  EXPECT_GT(transitions, targets / 100);  // mode changes were exercised
  EXPECT_GT(limited, 0);                  // and blocked steps
}

INSTANTIATE_TEST_SUITE_P(Hands, SupervisorProperty, ::testing::Values("robotiq_3f", "schunk_svh"));

TEST(Supervisor, AModeChangeWithTheHandClosedAvoidsTheStraightCollision) {
  const HandModel m = test::bundled("robotiq_3f");
  const AllowedCollisions acm = compute_allowed_collisions(m);
  TransitionPlanner planner(m, acm);
  ModeRoadmap roadmap(planner);
  TransitionSupervisor sup(roadmap, planner);
  test::IndependentCheck independent(m, acm);
  const int basic = m.find_mode("basic"), pinch = m.find_mode("pinch");
  ASSERT_TRUE(sup.reset(roadmap.closed(basic), basic, 0.0));
  // The operator switches to pinch with the hand still closed: the target is pinch closed.
  const Eigen::VectorXd target = roadmap.closed(pinch);
  double t = 0.0;
  bool saw_transition = false, saw_blend = false;
  Eigen::VectorXd prev = sup.command();
  for (int k = 0; k < 4000; ++k) {
    t += 0.001;
    const SupervisorOutput& out = sup.tick(t, target, pinch);
    saw_transition |= out.state == SupervisorState::kTransition;
    saw_blend |= out.state == SupervisorState::kBlending;
    for (int q = 1; q <= 4; ++q) EXPECT_FALSE(independent.collides(prev + (q / 4.0) * (sup.command() - prev)));
    prev = sup.command();
  }
  EXPECT_TRUE(saw_transition);
  EXPECT_TRUE(saw_blend);
  EXPECT_EQ(sup.output().state, SupervisorState::kTracking);
  // The straight change would have collided; the emitted commands did not (checked above).
  bool straight_collides = false;
  for (int k = 0; k <= 200; ++k)
    straight_collides |= independent.collides(roadmap.closed(basic) + (k / 200.0) * (target - roadmap.closed(basic)));
  EXPECT_TRUE(straight_collides);
  EXPECT_LT((sup.command() - target).norm(), 1.0);  // and reached the operator
}

}  // namespace
}  // namespace telegrasp

namespace telegrasp {
namespace {

TEST(Supervisor, AHeldObjectIsTouchedButNotCrushedAndBlocksModeChanges) {
  const HandModel m = test::bundled("robotiq_3f");
  const AllowedCollisions acm = compute_allowed_collisions(m);
  TransitionPlanner planner(m, acm);
  ModeRoadmap roadmap(planner);
  TransitionSupervisor sup(roadmap, planner);
  const int basic = m.find_mode("basic");
  KinematicsData d(m);
  // Close on nothing until the fingertips are near the grasp centre, then put a ball there.
  Eigen::VectorXd a = roadmap.ready(basic);
  ASSERT_TRUE(sup.reset(a, basic, 0.0));
  Eigen::VectorXd half = a;
  half.head<3>().setConstant(60.0);
  update_kinematics(m, half, d);
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (int f = 0; f < 3; ++f) centre += d.p_BF[static_cast<size_t>(f)] / 3.0;
  double r = 1e9;
  for (int f = 0; f < 3; ++f) r = std::min(r, (d.p_BF[static_cast<size_t>(f)] - centre).norm());
  CollisionShape ball;
  ball.kind = CollisionShape::Kind::kSphere;
  ball.radius = 0.8 * r;
  Pose X;
  X.p = centre;
  ASSERT_TRUE(sup.hold_object(ball, X, 0.002));
  // The operator squeezes hard: target fully closed.
  Eigen::VectorXd squeeze = a;
  squeeze.head<3>().setConstant(255.0);
  double t = 0.0;
  for (int k = 0; k < 3000; ++k) sup.tick(t += 0.001, squeeze, basic);
  // The fingers stopped at the object: none passed through its shrunk interior, and they did close.
  CollisionChecker probe(m, acm);
  CollisionShape inner = ball;
  inner.radius = ball.radius - 0.002;
  probe.add_object("inner", inner, X);
  probe.set_configuration(sup.command());
  EXPECT_FALSE(probe.in_collision(0.0));
  EXPECT_GT(sup.command().head<3>().maxCoeff(), 20.0);
  EXPECT_LT(sup.command().head<3>().maxCoeff(), 250.0);
  // A mode change while holding is refused (it would have to open the grasp), and the new mode's
  // target is not followed: the hand holds.
  const Eigen::VectorXd before = sup.command();
  for (int k = 0; k < 500; ++k) {
    const SupervisorOutput& out = sup.tick(t += 0.001, roadmap.ready(m.find_mode("pinch")), m.find_mode("pinch"));
    EXPECT_TRUE(out.refused_holding);
    EXPECT_EQ(out.mode, basic);
  }
  EXPECT_EQ(sup.command(), before);
  // An environment obstacle survives holding and releasing.
  const int wall = planner.checker().add_object("wall", ball, Pose{});  // an environment obstacle
  (void)wall;
  const int objects_before = planner.checker().num_objects();
  sup.release_object();
  EXPECT_EQ(planner.checker().num_objects(), objects_before);  // ids stay; the held one is marked removed
  EXPECT_EQ(planner.checker().object_name(wall), "wall");
  EXPECT_FALSE(sup.holding());
  planner.checker().remove_object(wall);
  // Contacts only (where the pads meet the ball's surface): the envelope they bound.
  std::vector<Eigen::Vector3d> contacts;
  update_kinematics(m, sup.command(), d);
  for (int f = 0; f < 3; ++f) contacts.push_back(centre + ball.radius * (d.p_BF[static_cast<size_t>(f)] - centre).normalized());
  EXPECT_TRUE(sup.hold_contacts(contacts, 0.004));
  EXPECT_TRUE(sup.holding());
  sup.tick(t += 0.001, squeeze, basic);
  probe.set_configuration(sup.command());
  EXPECT_FALSE(probe.in_collision(0.0));
  EXPECT_FALSE(sup.hold_contacts({Eigen::Vector3d(NAN, 0, 0)}));
}

}  // namespace
}  // namespace telegrasp
