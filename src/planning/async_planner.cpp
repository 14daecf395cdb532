#include "telegrasp/planning/async_planner.hpp"

#include <chrono>

namespace telegrasp {

AsyncTransitionPlanner::AsyncTransitionPlanner(HandModelPtr model, const AllowedCollisions& allowed, const PlanOptions& plan,
                                               const RoadmapOptions& roadmap, ResultHook hook)
    : hook_(std::move(hook)) {
  const auto t0 = std::chrono::steady_clock::now();
  planner_ = std::make_unique<TransitionPlanner>(std::move(model), allowed, plan);
  roadmap_ = std::make_unique<ModeRoadmap>(*planner_, roadmap);
  build_time_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  from_ = goal_ = Eigen::VectorXd::Zero(planner_->model_ptr()->num_actuators());
  thread_ = std::thread([this] { run(); });
}

AsyncTransitionPlanner::~AsyncTransitionPlanner() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    running_ = false;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

bool AsyncTransitionPlanner::request(std::uint64_t id, const Eigen::VectorXd& from, const Eigen::VectorXd& goal, int tag) noexcept {
  if (from.size() != from_.size() || goal.size() != goal_.size()) return false;
  std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return false;
  from_ = from;
  goal_ = goal;
  pending_id_ = id;
  pending_tag_ = tag;
  pending_ = true;
  lock.unlock();
  wake_.notify_one();
  return true;
}

bool AsyncTransitionPlanner::poll(std::uint64_t& id, PlanResult& out) noexcept {
  std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock() || !done_) return false;
  id = done_id_;
  std::swap(out.status, result_.status);
  out.reason.swap(result_.reason);
  out.trajectory.waypoints.swap(result_.trajectory.waypoints);
  out.trajectory.times_s.swap(result_.trajectory.times_s);
  std::swap(out.trajectory.min_clearance_m, result_.trajectory.min_clearance_m);
  std::swap(out.planning_time_s, result_.planning_time_s);
  std::swap(out.segment_checks, result_.segment_checks);
  done_ = false;
  return true;
}

void AsyncTransitionPlanner::run() {
  Eigen::VectorXd from, goal;
  while (true) {
    std::uint64_t id = 0;
    int tag = -1;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return pending_ || !running_; });
      if (!running_) return;
      from = from_;
      goal = goal_;
      id = pending_id_;
      tag = pending_tag_;
      pending_ = false;
    }
    PlanResult r;
    try {
      r = roadmap_->transition(from, goal);
    } catch (const std::exception& e) {
      r = PlanResult{};
      r.reason = std::string("planner error: ") + e.what();
    }
    if (hook_) {
      try {
        hook_(id, tag, from, goal, r);
      } catch (...) {
        // A failing hook (e.g. the log) must not end the planning thread.
      }
    }
    ++plans_;
    std::lock_guard<std::mutex> lock(mutex_);
    if (pending_) continue;  // superseded while planning: the newer request is planned next
    result_ = std::move(r);
    done_id_ = id;
    done_ = true;
  }
}

}  // namespace telegrasp
