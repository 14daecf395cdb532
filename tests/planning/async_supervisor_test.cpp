// Mode changes planned on the planning thread (AsyncTransitionPlanner): the supervisor holds its last
// command while the plan is pending, then follows it; no tick allocates (operator new and malloc
// counted on the tick's thread); every command and step between commands stays collision-free on the independent FCL path.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "support/alloc_counter.hpp"
#include "support/independent_check.hpp"
#include "support/test_paths.hpp"
#include "telegrasp/planning/async_planner.hpp"
#include "telegrasp/planning/supervisor.hpp"

namespace telegrasp {
namespace {

class AsyncSupervisor : public ::testing::TestWithParam<std::string> {};

TEST_P(AsyncSupervisor, HoldsWhilePlanningThenFollowsThePlanWithoutAllocating) {
  const HandModel m = test::bundled(GetParam());
  const AllowedCollisions acm = compute_allowed_collisions(m);
  TransitionPlanner planner(m, acm);
  ModeRoadmap roadmap(planner);
  AsyncTransitionPlanner async(m, acm);
  TransitionSupervisor sup(roadmap, planner);
  sup.use_async_planner(&async);
  test::IndependentCheck independent(m, acm);
  const int basic = m.find_mode("basic");
  ASSERT_GE(basic, 0);
  ASSERT_TRUE(sup.reset(roadmap.closed(basic), basic, 0.0));
  double t = 0.0;
  Eigen::VectorXd target = roadmap.closed(basic), prev = sup.command();
  // Warm up: a few ticks in the current mode (sizes settle).
  for (int k = 0; k < 10; ++k) sup.tick(t += 0.001, target, basic);
  int changes = 0, collisions = 0, awaited = 0, moved_while_waiting = 0;
  long allocations = 0;
  for (int mode = 0; mode < static_cast<int>(m.modes.size()); ++mode) {
    if (mode == sup.output().mode || !roadmap.mode_usable(mode)) continue;
    target = roadmap.closed(mode);
    bool arrived = false;
    for (int k = 0; k < 20000 && !arrived; ++k) {
      t += 0.001;
      prev = sup.command();
      long n = 0;
      {
        // The tick's own allocations (the planning thread allocates as it plans, concurrently).
        test::CountAllocations count(test::CountAllocations::Scope::kThisThread);
        const SupervisorOutput& out = sup.tick(t, target, mode);
        n = count.count();
        if (out.awaiting_plan) {
          ++awaited;
          moved_while_waiting += (sup.command() - prev).cwiseAbs().maxCoeff() > 0.0;
        }
      }
      allocations += n;
      collisions += independent.collides(sup.command());
      if ((sup.command() - prev).cwiseAbs().maxCoeff() > 0) collisions += independent.collides(0.5 * (sup.command() + prev));
      arrived = sup.output().mode == mode && sup.output().state == SupervisorState::kTracking &&
                (sup.command() - target).cwiseAbs().maxCoeff() < 1e-6 * (1 + target.cwiseAbs().maxCoeff());
      if (sup.output().awaiting_plan) std::this_thread::sleep_for(std::chrono::microseconds(200));  // let the planner run
    }
    EXPECT_TRUE(arrived) << GetParam() << " to mode " << m.modes[static_cast<size_t>(mode)].name;
    ++changes;
  }
  EXPECT_GT(changes, 1);
  EXPECT_GT(awaited, 0);  // the plans were not instantaneous: the supervisor held meanwhile
  EXPECT_EQ(moved_while_waiting, 0);
  EXPECT_EQ(collisions, 0);
  EXPECT_EQ(allocations, 0);
  EXPECT_GE(async.plans(), static_cast<std::uint64_t>(changes));
}

INSTANTIATE_TEST_SUITE_P(Hands, AsyncSupervisor, ::testing::Values("robotiq_3f", "schunk_svh"));

}  // namespace
}  // namespace telegrasp
