// Transition planning: the seed's Medium Wrap → Palmar Pinch, every ordered mode pair from ready and
// closed on both hands, seeded random start/goal pairs, refusals; every path re-checked densely on an
// independent FCL path (finer than the planner's resolution).
#include <gtest/gtest.h>

#include <random>

#include "support/independent_check.hpp"
#include "support/test_paths.hpp"
#include "telegrasp/collision/collision_checker.hpp"
#include "telegrasp/planning/mode_roadmap.hpp"
#include "telegrasp/planning/transition_planner.hpp"

namespace telegrasp {
namespace {

// Dense re-check on an independent code path (FCL objects, FCL's AABBs and fcl::collide): 400
// samples per segment. The margin argument is kept for the call sites; contact is what is checked.
int dense_collisions(const HandModel& m, const AllowedCollisions& acm, const std::vector<Eigen::VectorXd>& path, double) {
  test::IndependentCheck check(m, acm);
  int bad = 0;
  for (size_t k = 1; k < path.size(); ++k)
    for (int s = 0; s <= 400; ++s) bad += check.collides(path[k - 1] + (s / 400.0) * (path[k] - path[k - 1])) ? 1 : 0;
  return bad;
}

TEST(TransitionPlanner, MediumWrapToPalmarPinchMustOpenTurnAndClose) {
  const HandModel m = test::bundled("robotiq_3f");
  const AllowedCollisions acm = compute_allowed_collisions(m);
  TransitionPlanner planner(m, acm);
  ModeRoadmap roadmap(planner);
  const int basic = m.find_mode("basic"), pinch = m.find_mode("pinch");
  // Medium wrap: basic mode closed; palmar pinch: pinch mode closed.
  const Eigen::VectorXd wrap = roadmap.closed(basic), palmar = roadmap.closed(pinch);
  ASSERT_GT(wrap[0], 60.0);
  ASSERT_GT(palmar[0], 60.0);
  // The straight change collides (turning the scissor with the fingers closed: A meets B and C).
  EXPECT_GT(dense_collisions(m, acm, {wrap, palmar}, 0.0), 0);
  const PlanResult p = planner.plan(wrap, palmar);
  ASSERT_EQ(p.status, PlanResult::Status::kSolved) << p.reason;
  EXPECT_EQ(dense_collisions(m, acm, p.trajectory.waypoints, 0.001), 0);
  EXPECT_GE(p.trajectory.waypoints.size(), 3u);
  // It opens on the way: some waypoint has finger A more open than both ends.
  double most_open = 255;
  for (const auto& w : p.trajectory.waypoints) most_open = std::min(most_open, w[0]);
  EXPECT_LT(most_open, std::min(wrap[0], palmar[0]) - 5.0);
  // Timed within the speed limits.
  for (size_t k = 1; k < p.trajectory.waypoints.size(); ++k) {
    const double dt = p.trajectory.times_s[k] - p.trajectory.times_s[k - 1];
    for (int i = 0; i < m.num_actuators(); ++i)
      EXPECT_LE(std::abs(p.trajectory.waypoints[k][i] - p.trajectory.waypoints[k - 1][i]),
                m.actuators[static_cast<size_t>(i)].max_speed * dt + 1e-9);
  }
  // The roadmap gives an equally safe transition.
  const PlanResult q = roadmap.transition(wrap, palmar);
  ASSERT_EQ(q.status, PlanResult::Status::kSolved) << q.reason;
  EXPECT_EQ(dense_collisions(m, acm, q.trajectory.waypoints, 0.001), 0);
}

class ModePairs : public ::testing::TestWithParam<std::string> {};

TEST_P(ModePairs, EveryOrderedPairFromReadyAndClosedIsSolvedAndDenselyClear) {
  const HandModel m = test::bundled(GetParam());
  const AllowedCollisions acm = compute_allowed_collisions(m);
  TransitionPlanner planner(m, acm);
  ModeRoadmap roadmap(planner);
  int pairs = 0;
  for (size_t a = 0; a < m.modes.size(); ++a)
    for (int from_closed = 0; from_closed < 2; ++from_closed)
      for (size_t b = 0; b < m.modes.size(); ++b) {
        ASSERT_TRUE(roadmap.mode_usable(static_cast<int>(a))) << m.modes[a].name;
        const Eigen::VectorXd from = from_closed ? roadmap.closed(static_cast<int>(a)) : roadmap.ready(static_cast<int>(a));
        for (const Eigen::VectorXd& to : {roadmap.ready(static_cast<int>(b)), roadmap.closed(static_cast<int>(b))}) {
          const PlanResult p = roadmap.transition(from, to);
          ASSERT_EQ(p.status, PlanResult::Status::kSolved)
              << m.modes[a].name << (from_closed ? ".closed" : ".ready") << " -> " << m.modes[b].name << ": " << p.reason;
          EXPECT_EQ(dense_collisions(m, acm, p.trajectory.waypoints, 0.001), 0);
          EXPECT_LT((p.trajectory.waypoints.front() - from).norm(), 1e-12);
          EXPECT_LT((p.trajectory.waypoints.back() - to).norm(), 1e-12);
          ++pairs;
        }
      }
  EXPECT_EQ(pairs, static_cast<int>(4 * m.modes.size() * m.modes.size()));
}

INSTANTIATE_TEST_SUITE_P(Hands, ModePairs, ::testing::Values("robotiq_3f", "schunk_svh"));

TEST(TransitionPlanner, RandomPairsAreSolvedOrRefusedAtOnce) {
  for (const char* robot : {"robotiq_3f", "schunk_svh"}) {
    const HandModel m = test::bundled(robot);
    const AllowedCollisions acm = compute_allowed_collisions(m);
    PlanOptions o;
    o.time_limit_s = 0.5;
    TransitionPlanner planner(m, acm, o);
    ModeRoadmap roadmap(planner);
    std::mt19937_64 rng(21);
    int solved = 0, refused = 0;
    for (int n = 0; n < 40; ++n) {
      Eigen::VectorXd a(m.num_actuators()), b(m.num_actuators());
      for (int i = 0; i < a.size(); ++i) {
        std::uniform_real_distribution<double> u(m.actuators[static_cast<size_t>(i)].min, m.actuators[static_cast<size_t>(i)].max);
        a[i] = u(rng);
        b[i] = u(rng);
      }
      const PlanResult p = roadmap.transition(a, b);
      if (p.status == PlanResult::Status::kSolved) {
        ++solved;
        EXPECT_EQ(dense_collisions(m, acm, p.trajectory.waypoints, 0.001), 0) << robot << " " << n;
      } else {
        ++refused;
        EXPECT_FALSE(p.reason.empty());
        // Refusals of colliding starts/goals are immediate, not time-outs.
        if (p.reason.find("start in collision") != std::string::npos || p.reason.find("goal in collision") != std::string::npos)
          EXPECT_LT(p.planning_time_s, 0.05) << p.reason;
        else EXPECT_LE(p.planning_time_s, o.time_limit_s + 0.5) << p.reason;
      }
    }
    EXPECT_GT(solved, 3) << robot;
    RecordProperty(std::string(robot) + "_solved", solved);
    RecordProperty(std::string(robot) + "_refused", refused);
  }
}

TEST(TransitionPlanner, ImpossibleRequestsAreRefusedWithTheReason) {
  const HandModel m = test::bundled("robotiq_3f");
  const AllowedCollisions acm = compute_allowed_collisions(m);
  TransitionPlanner planner(m, acm);
  const Eigen::VectorXd ready = m.modes[0].ready;
  Eigen::VectorXd out = ready;
  out[3] = 300;
  PlanResult p = planner.plan(ready, out);
  EXPECT_EQ(p.status, PlanResult::Status::kInfeasible);
  EXPECT_NE(p.reason.find("goal: scissor = 300 is outside [0, 255] counts"), std::string::npos) << p.reason;
  Eigen::VectorXd closed_crossed = ready;
  closed_crossed << 200, 200, 200, 250;  // fingers closed and turned to pinch: collides
  p = planner.plan(ready, closed_crossed);
  EXPECT_EQ(p.status, PlanResult::Status::kInfeasible);
  EXPECT_NE(p.reason.find("goal in collision"), std::string::npos) << p.reason;
  EXPECT_LT(p.planning_time_s, 0.05);
  Eigen::VectorXd nan = ready;
  nan[1] = NAN;
  p = planner.plan(nan, ready);
  EXPECT_NE(p.reason.find("start: finger_b is not finite"), std::string::npos) << p.reason;
}

}  // namespace
}  // namespace telegrasp
