#include "telegrasp/planning/supervisor.hpp"

#include "telegrasp/planning/async_planner.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace telegrasp {

const char* to_string(SupervisorState s) {
  switch (s) {
    case SupervisorState::kTracking: return "tracking";
    case SupervisorState::kTransition: return "transition";
    case SupervisorState::kBlending: return "blending";
  }
  return "?";
}

TransitionSupervisor::TransitionSupervisor(ModeRoadmap& roadmap, TransitionPlanner& planner, const SupervisorOptions& options)
    : roadmap_(&roadmap), planner_(&planner), cc_(&planner.checker()), model_(planner.model_ptr()), options_(options) {
  if (!(options.margin_m >= 0.0 && options.margin_m <= 0.1))
    throw std::invalid_argument("supervisor margin: expected 0..0.1 m, got " + std::to_string(options.margin_m));
  if (!(options.blend_s >= 0.0 && options.blend_s <= 10.0))
    throw std::invalid_argument("supervisor blend_s: expected 0..10 s, got " + std::to_string(options.blend_s));
  if (options.slide_bisections < 0 || options.slide_bisections > 30 || options.step_advances < 1 || options.step_advances > 1000)
    throw std::invalid_argument("supervisor slide_bisections 0..30 and step_advances 1..1000 expected");
  const int na = model_->num_actuators();
  command_ = model_->home_actuators();
  proposal_ = command_;
  step_ = Eigen::VectorXd::Zero(na);
  target_ = command_;
  goal_ = command_;
  blocked_goal_ = command_;
}

bool TransitionSupervisor::reset(const Eigen::VectorXd& a, int mode, double t) {
  if (!planner_->refuse(a, "start").empty()) return false;
  command_ = a;
  mode_ = mode;
  t_last_ = t;
  started_ = true;
  blocked_ = false;
  out_ = SupervisorOutput{};
  out_.mode = mode;
  return true;
}

void TransitionSupervisor::trajectory_point(double s, Eigen::VectorXd& a) const {
  const auto& w = trajectory_.waypoints;
  const auto& ts = trajectory_.times_s;
  if (s <= 0.0 || w.size() < 2) {
    a = w.front();
    return;
  }
  if (s >= ts.back()) {
    a = w.back();
    return;
  }
  size_t k = 1;
  while (k + 1 < ts.size() && ts[k] < s) ++k;
  const double span = ts[k] - ts[k - 1];
  const double f = span > 0 ? (s - ts[k - 1]) / span : 1.0;
  a = w[k - 1] + f * (w[k] - w[k - 1]);
}

// One speed-limited, checked step toward target; slides to the farthest safe fraction when blocked.
void TransitionSupervisor::track(const Eigen::VectorXd& target, double dt) {
  const HandModel& m = *model_;
  bool rate_limited = false;
  for (int i = 0; i < m.num_actuators(); ++i) {
    const Actuator& act = m.actuators[static_cast<size_t>(i)];
    const double goal = std::isfinite(target[i]) ? std::clamp(target[i], act.min, act.max) : command_[i];
    const double lim = act.max_speed > 0 ? act.max_speed * dt : INFINITY;
    double d = goal - command_[i];
    if (std::abs(d) > lim) {
      d = std::copysign(lim, d);
      rate_limited = true;
    }
    step_[i] = d;
  }
  if (step_.cwiseAbs().maxCoeff() == 0.0) {
    out_.clearance_m = 0.0;
    blocked_ = false;
    return;
  }
  // A step held as blocked is re-proven at most every kBlockedRetry_s while the goal stays put (within
  // 0.5 % of each actuator's range): holding is safe, and re-proving the same blocked step (one check
  // and the bisections, each up to step_advances advances) every tick is the supervisor's costliest case.
  bool retry = false;  // the same blocked step, due for its periodic re-proof: one check, no bisection
  if (blocked_) {
    bool same = true;
    for (int i = 0; i < m.num_actuators() && same; ++i) {
      const Actuator& act = m.actuators[static_cast<size_t>(i)];
      same = std::abs((command_[i] + step_[i]) - blocked_goal_[i]) <= 0.005 * (act.max - act.min);
    }
    if (same && t_last_ - blocked_t_ < kBlockedRetry_s) {
      hold_blocked(blocked_a_, blocked_b_);
      return;
    }
    retry = same;
  }
  blocked_ = false;
  proposal_ = command_ + step_;
  StepCheck s = cc_->check_step(command_, proposal_, options_.margin_m, options_.step_advances);
  if (!s.safe && retry) {
    // Still blocked towards the same goal: hold again without the bisection (it found no safe fraction
    // last time and the goal has not moved).
    hold_blocked(s.blocking_a, s.blocking_b);
    return;
  }
  if (s.safe) {
    command_ = proposal_;
    out_.limited = rate_limited;
    out_.clearance_m = s.start_clearance_m;
    return;
  }
  // Blocked: the largest safe fraction (bisection on the step, each candidate proven safe).
  double lo = 0.0, hi = 1.0;
  for (int k = 0; k < options_.slide_bisections; ++k) {
    const double mid = 0.5 * (lo + hi);
    proposal_ = command_ + mid * step_;
    if (cc_->check_step(command_, proposal_, options_.margin_m, options_.step_advances).safe) lo = mid;
    else hi = mid;
  }
  out_.limited = true;
  out_.blocking_a = s.blocking_a;
  out_.blocking_b = s.blocking_b;
  if (lo > 0.0) {
    command_ += lo * step_;
    out_.reason = "sliding: the full step is blocked";
  } else {
    blocked_goal_ = command_ + step_;  // sized like command_: no allocation
    hold_blocked(s.blocking_a, s.blocking_b);
  }
}

// Holds the last command: the step toward blocked_goal_ is blocked by the pair (a, b).
void TransitionSupervisor::hold_blocked(int a, int b) {
  out_.limited = out_.held = true;
  out_.reason = "holding: the step is blocked";
  out_.blocking_a = blocked_a_ = a;
  out_.blocking_b = blocked_b_ = b;
  if (!blocked_) blocked_t_ = t_last_;
  blocked_ = true;
}

// A mode change's goal, into goal_: the operator's target in the new mode when it is valid, else the
// mode's ready pose.
void TransitionSupervisor::transition_goal(const Eigen::VectorXd& target, int mode) {
  goal_ = target;
  for (int i = 0; i < goal_.size(); ++i)
    goal_[i] = std::isfinite(goal_[i])
                   ? std::clamp(goal_[i], model_->actuators[static_cast<size_t>(i)].min, model_->actuators[static_cast<size_t>(i)].max)
                   : roadmap_->ready(mode)[i];
  if (!cc_->valid(goal_, options_.margin_m)) goal_ = roadmap_->ready(mode);
}

bool TransitionSupervisor::request_transition(const Eigen::VectorXd& target, int mode) {
  // Posted to the planning thread; the command is held meanwhile.
  transition_goal(target, mode);
  if (!async_->request(request_id_ + 1, command_, goal_, mode)) return false;  // busy this tick: ask again next tick
  awaiting_id_ = ++request_id_;
  awaiting_mode_ = mode;
  out_.planned = true;
  return true;
}

void TransitionSupervisor::poll_transition(double t) {
  std::uint64_t id = 0;
  if (awaiting_mode_ < 0 || !async_->poll(id, async_result_) || id != awaiting_id_) return;
  const int mode = awaiting_mode_;
  awaiting_mode_ = -1;
  // The command was held since the request, so the plan starts where the hand is.
  if (async_result_.status != PlanResult::Status::kSolved || async_result_.trajectory.waypoints.empty() ||
      (async_result_.trajectory.waypoints.front() - command_).cwiseAbs().maxCoeff() > 1e-9 * (1.0 + command_.cwiseAbs().maxCoeff())) {
    out_.plan_failed = out_.plan_refused = true;
    out_.reason = "transition refused by the planner";
    out_.plan_detail.swap(async_result_.reason);
    failed_mode_ = mode;
    failed_t_ = t;
    return;
  }
  trajectory_.waypoints.swap(async_result_.trajectory.waypoints);
  trajectory_.times_s.swap(async_result_.trajectory.times_s);
  trajectory_.min_clearance_m = async_result_.trajectory.min_clearance_m;
  t_transition_ = t;
  mode_ = mode;
  out_.state = SupervisorState::kTransition;
}

bool TransitionSupervisor::start_transition(const Eigen::VectorXd& target, int mode, double t) {
  out_.planned = true;
  transition_goal(target, mode);
  const PlanResult p = roadmap_->transition(command_, goal_);
  if (p.status != PlanResult::Status::kSolved) {
    out_.plan_failed = true;
    out_.reason = "transition refused by the planner";
    out_.plan_detail = "to mode " + model_->modes[static_cast<size_t>(mode)].name + ": " + p.reason;
    return false;
  }
  trajectory_ = p.trajectory;
  t_transition_ = t;
  mode_ = mode;
  out_.state = SupervisorState::kTransition;
  return true;
}

bool TransitionSupervisor::hold_object(const CollisionShape& shape, const Pose& X_BO, double allowance) {
  CollisionShape inner = shape;
  using K = CollisionShape::Kind;
  switch (shape.kind) {
    case K::kBox: inner.box_size = (shape.box_size.array() - 2 * allowance).max(1e-4).matrix(); break;
    case K::kSphere:
    case K::kCapsule:
    case K::kCylinder: inner.radius = std::max(1e-4, shape.radius - allowance); break;
    case K::kMesh: break;  // meshes are used as given
  }
  // Replace only the previous held object (environment obstacles stay); a refused object leaves the
  // previous one in place.
  blocked_ = false;  // the obstacles change: re-prove every step
  const int id = cc_->add_object("held object", inner, X_BO);
  cc_->set_configuration(command_);
  if (cc_->in_collision(options_.margin_m)) {  // within the margin already: every step would be refused
    cc_->remove_object(id);
    return false;
  }
  if (held_id_ >= 0) cc_->remove_object(held_id_);
  held_id_ = id;
  holding_ = true;
  // A transition in progress stops here: the grasp is not to be opened by it.
  if (out_.state == SupervisorState::kTransition) out_.state = SupervisorState::kTracking;
  return true;
}

bool TransitionSupervisor::hold_contacts(const std::vector<Eigen::Vector3d>& contacts, double allowance) {
  if (contacts.empty()) return false;
  for (const auto& c : contacts)
    if (!c.allFinite()) return false;
  // The sphere about the contacts' centroid that reaches the nearest contact: every contact point is
  // on or outside it, so the fingers holding the object are not inside it, and none may pass into it.
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& c : contacts) centre += c;
  centre /= static_cast<double>(contacts.size());
  double r = INFINITY;
  for (const auto& c : contacts) r = std::min(r, (c - centre).norm());
  if (contacts.size() < 2 || !(r > allowance)) return false;
  CollisionShape sphere;
  sphere.kind = CollisionShape::Kind::kSphere;
  sphere.radius = r;
  Pose X;
  X.p = centre;
  return hold_object(sphere, X, allowance);
}

void TransitionSupervisor::release_object() {
  if (held_id_ >= 0) cc_->remove_object(held_id_);
  held_id_ = -1;
  holding_ = false;
  blocked_ = false;
}

const SupervisorOutput& TransitionSupervisor::tick(double t, const Eigen::VectorXd& target, int mode) {
  const SupervisorState state = out_.state;
  out_.limited = out_.held = out_.planned = out_.plan_failed = out_.refused_holding = out_.plan_refused = false;
  out_.reason = "";
  out_.blocking_a = out_.blocking_b = -1;
  out_.state = state;
  if (!started_ || target.size() != command_.size() || !std::isfinite(t)) {
    out_.held = true;
    out_.reason = !started_ ? "not started" : "bad target (size or time)";
    return out_;
  }
  const double dt = std::clamp(t - t_last_, 0.0, 0.05);
  t_last_ = t;
  out_.awaiting_plan = false;
  if (async_) {
    poll_transition(t);
    if (awaiting_mode_ >= 0 && mode == mode_) awaiting_mode_ = -1;  // the operator went back: drop the request
    if (awaiting_mode_ >= 0 && mode == awaiting_mode_) {
      out_.awaiting_plan = out_.held = true;
      out_.reason = "waiting for the transition plan";
      out_.mode = mode_;
      return out_;
    }
  }
  if (mode != mode_ && mode >= 0 && mode < static_cast<int>(model_->modes.size())) {
    bool refused = false;
    if (holding_) {
      out_.refused_holding = true;
      out_.reason = "holding an object: release it before changing mode";
      refused = true;
    } else if (!roadmap_->mode_usable(mode)) {
      out_.plan_failed = true;
      out_.reason = "the mode has no collision-free ready pose";
      refused = true;
    } else if (mode == failed_mode_ && t - failed_t_ < kRetryAfter_s) {
      out_.plan_failed = true;
      out_.reason = "transition to this mode was refused recently; retrying shortly";
      refused = true;
    } else if (async_) {
      // Posted (or the slot was busy: posted next tick); the command is held until the plan arrives.
      request_transition(target, mode);
      out_.awaiting_plan = out_.held = true;
      out_.reason = "waiting for the transition plan";
      out_.mode = mode_;
      return out_;
    } else if (!start_transition(target, mode, t)) {
      failed_mode_ = mode;
      failed_t_ = t;
      refused = true;
    }
    if (refused) {
      // The target belongs to a mode the hand is not in: do not follow it; keep the last command.
      out_.state = state == SupervisorState::kTransition ? state : SupervisorState::kTracking;
      out_.mode = mode_;
      out_.held = true;
      return out_;
    }
  }
  out_.mode = mode_;
  switch (out_.state) {
    case SupervisorState::kTransition: {
      // Follow the timed trajectory through the same speed-limited, checked step as tracking: the
      // trajectory keeps the speed limits itself, but a held tick (a step that could not be re-proven)
      // must not turn into a jump on the next one.
      trajectory_point(t - t_transition_, target_);
      track(target_, dt);
      if (t - t_transition_ >= trajectory_.duration() &&
          (command_ - trajectory_.waypoints.back()).cwiseAbs().maxCoeff() <= 1e-6 * (1.0 + command_.cwiseAbs().maxCoeff())) {
        out_.state = SupervisorState::kBlending;
        t_blend_ = t;
      } else if (t - t_transition_ > 2.0 * trajectory_.duration() + 1.0) {
        // Stuck behind a step the checks keep refusing: give control back (tracking keeps every check).
        out_.state = SupervisorState::kBlending;
        t_blend_ = t;
        out_.reason = "transition abandoned: the trajectory could not be followed";
      }
      break;
    }
    case SupervisorState::kBlending:
      track(target, dt);
      if (t - t_blend_ >= options_.blend_s) out_.state = SupervisorState::kTracking;
      break;
    case SupervisorState::kTracking: track(target, dt); break;
  }
  return out_;
}

}  // namespace telegrasp
