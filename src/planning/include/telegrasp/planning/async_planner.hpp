// Transition planning off the control tick (issue 8): a planning thread with its own collision checker,
// OMPL planner and mode roadmap (never shared with the tick's checker), behind a one-slot request and a
// one-slot result. The tick posts a request (from, goal; the latest replaces any pending one) and polls
// for the result; both calls are try-lock, allocation-free once the vectors are sized, and never block
// or throw. The supervisor holds its last command while a plan is pending, so the plan's start is
// still where the hand is when it arrives.
#pragma once

#include <Eigen/Core>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>

#include "telegrasp/planning/mode_roadmap.hpp"

namespace telegrasp {

class AsyncTransitionPlanner {
 public:
  /// Called on the planning thread with every finished plan (for the session log): request id, from,
  /// goal and the result. May allocate; must not block long.
  using ResultHook =
      std::function<void(std::uint64_t id, int tag, const Eigen::VectorXd& from, const Eigen::VectorXd& goal, const PlanResult& result)>;

  /// Builds the thread's planner and roadmap (≈ 0.1 s per hand) and starts the thread.
  AsyncTransitionPlanner(HandModelPtr model, const AllowedCollisions& allowed, const PlanOptions& plan = {},
                         const RoadmapOptions& roadmap = {}, ResultHook hook = {});
  /// Shares a copy of model.
  AsyncTransitionPlanner(const HandModel& model, const AllowedCollisions& allowed, const PlanOptions& plan = {},
                         const RoadmapOptions& roadmap = {}, ResultHook hook = {})
      : AsyncTransitionPlanner(share(model), allowed, plan, roadmap, std::move(hook)) {}
  ~AsyncTransitionPlanner();
  AsyncTransitionPlanner(const AsyncTransitionPlanner&) = delete;
  AsyncTransitionPlanner& operator=(const AsyncTransitionPlanner&) = delete;

  /// Posts a request (latest wins); tag is handed back to the hook (the supervisor: the target mode).
  /// False when the slot is momentarily busy or sizes are wrong: retry.
  bool request(std::uint64_t id, const Eigen::VectorXd& from, const Eigen::VectorXd& goal, int tag = -1) noexcept;
  /// The finished result, if any, swapped into out (out's previous buffers go back to the thread).
  bool poll(std::uint64_t& id, PlanResult& out) noexcept;
  std::uint64_t plans() const { return plans_.load(); }
  double build_time_s() const { return build_time_s_; }

 private:
  void run();

  std::unique_ptr<TransitionPlanner> planner_;
  std::unique_ptr<ModeRoadmap> roadmap_;
  ResultHook hook_;
  double build_time_s_ = 0.0;
  std::thread thread_;
  std::atomic<bool> running_{true};
  std::atomic<std::uint64_t> plans_{0};
  std::mutex mutex_;
  std::condition_variable wake_;
  bool pending_ = false, done_ = false;
  std::uint64_t pending_id_ = 0, done_id_ = 0;
  int pending_tag_ = -1;
  Eigen::VectorXd from_, goal_;
  PlanResult result_;
};

}  // namespace telegrasp
