// The transition supervisor: between the mapping core and the hand, every tick.
//
// Within a mode it passes the operator's target only through steps that keep the speed limits and pass
// the discrete and continuous (conservative-advancement) checks; a step that does not is shortened to
// the farthest provably safe fraction along it (sliding up to the constraint), or the last safe
// command is held, and the reason is reported. On a mode change it holds, plans from the current
// command to the new mode (ModeRoadmap: the operator's target in the new mode when that is valid,
// else the mode's ready configuration), streams the planned trajectory at the tick rate (each step
// re-checked), then blends back to the operator's live target at the speed limits. A new mode request
// during a transition re-plans from the current command.
//
// Invariant: every command emitted is within the actuator limits, moves no actuator faster than its
// max_speed, and every step between consecutive commands has passed the step check with the margin.
// tick() allocates only when it plans inline (a mode change); tracking ticks allocate nothing. With an
// AsyncTransitionPlanner (use_async_planner; the service does this) a mode change posts a request to
// the planning thread and holds the last command until the plan arrives — no tick allocates or plans.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <string>

#include "telegrasp/planning/mode_roadmap.hpp"

namespace telegrasp {

struct SupervisorOptions {
  double margin_m = 0.001;   ///< clearance every command and step keeps
  double blend_s = 0.2;      ///< after a transition, time to hand control back to the operator
  int slide_bisections = 5;  ///< refinements of the safe fraction of a blocked step
  int step_advances = 24;    ///< conservative-advancement budget per tick step
};

enum class SupervisorState { kTracking, kTransition, kBlending };
const char* to_string(SupervisorState s);

struct SupervisorOutput {
  SupervisorState state = SupervisorState::kTracking;
  int mode = -1;                         ///< hand mode being executed
  bool limited = false;                  ///< the step was shortened (speed limit or a blocked step)
  bool held = false;                     ///< the last command was kept
  bool planned = false;                  ///< a transition was planned this tick
  bool plan_failed = false;              ///< the new mode could not be reached (holding in the old one)
  bool refused_holding = false;          ///< a mode change was refused because an object is held
  bool awaiting_plan = false;            ///< holding while the planning thread plans the mode change
  bool plan_refused = false;             ///< the planning thread's plan for a mode change arrived refused (this tick)
  const char* reason = "";               ///< why limited/held/failed ("" when tracking freely); static text, no allocation
  int blocking_a = -1, blocking_b = -1;  ///< the pair that blocked a step (CollisionChecker::body_name)
  std::string plan_detail;               ///< planner's reason when a transition was refused (set only when planning)
  double clearance_m = 0.0;              ///< lower bound on the clearance at the command
};

class TransitionSupervisor {
 public:
  TransitionSupervisor(ModeRoadmap& roadmap, TransitionPlanner& planner, const SupervisorOptions& options = {});

  /// Starts from a valid configuration in a hand mode. Returns false (and stays unstarted) when a is
  /// not valid.
  bool reset(const Eigen::VectorXd& a, int mode, double t);
  /// One tick at time t: the mapping core's target (actuator units) for hand mode `mode`.
  const SupervisorOutput& tick(double t, const Eigen::VectorXd& target, int mode);

  /// A held object (shape posed in B, from the grasp that was planned or configured): its interior,
  /// shrunk by contact_allowance_m, becomes an obstacle for every link, so fingers may touch and press
  /// the object that far but not pass into it (no crushing); mode changes are refused while holding
  /// (a transition would have to open the grasp: no dropping). Returns false when the current
  /// command already penetrates the shrunk object.
  bool hold_object(const CollisionShape& shape, const Pose& X_BO, double contact_allowance_m = 0.002);
  /// Nothing known but the contact points (tactile, B frame; at least two): the fingers may not pass
  /// through the envelope they bound — the sphere about their centroid reaching the nearest contact,
  /// shrunk by the allowance.
  bool hold_contacts(const std::vector<Eigen::Vector3d>& contacts_B, double contact_allowance_m = 0.002);
  void release_object();
  /// The operator holds an object whose shape is not known (the service: a pad presses on it): mode
  /// changes are refused until it is released (no dropping); no obstacle is added. Allocation-free.
  void set_holding(bool holding) { holding_ = holding || held_id_ >= 0; }
  /// Advances the supervisor's clock without moving (the service while frozen or halted), so the next
  /// tick's speed limit is for one period, not for the whole pause.
  void hold_time(double t) {
    if (std::isfinite(t)) t_last_ = t;
  }
  /// Plan mode changes on this planner's thread instead of inline (null: inline). Set before start.
  void use_async_planner(class AsyncTransitionPlanner* planner) { async_ = planner; }
  bool holding() const { return holding_; }

  const Eigen::VectorXd& command() const { return command_; }
  const SupervisorOutput& output() const { return out_; }
  bool started() const { return started_; }

 private:
  void track(const Eigen::VectorXd& target, double dt);
  bool start_transition(const Eigen::VectorXd& target, int mode, double t);
  void trajectory_point(double s, Eigen::VectorXd& a) const;

  ModeRoadmap* roadmap_;
  TransitionPlanner* planner_;
  CollisionChecker* cc_;
  HandModelPtr model_;
  SupervisorOptions options_;
  SupervisorOutput out_;
  Eigen::VectorXd command_, proposal_, step_, target_;
  bool started_ = false;
  double t_last_ = 0.0;
  int mode_ = -1;
  bool holding_ = false;
  int held_id_ = -1;        // object id of the held object in the checker
  int failed_mode_ = -1;    // last mode whose transition was refused …
  double failed_t_ = -1e9;  // … and when (re-planned only after kRetryAfter_s)
  static constexpr double kRetryAfter_s = 0.25;
  // The last fully blocked step (re-proven at most every kBlockedRetry_s while its goal stays put).
  bool blocked_ = false;
  double blocked_t_ = 0.0;
  Eigen::VectorXd blocked_goal_;
  int blocked_a_ = -1, blocked_b_ = -1;
  static constexpr double kBlockedRetry_s = 0.02;
  // Asynchronous planning (the service's planning thread).
  class AsyncTransitionPlanner* async_ = nullptr;
  int awaiting_mode_ = -1;
  std::uint64_t request_id_ = 0, awaiting_id_ = 0;
  PlanResult async_result_;
  Eigen::VectorXd goal_;
  bool request_transition(const Eigen::VectorXd& target, int mode);
  void transition_goal(const Eigen::VectorXd& target, int mode);
  void hold_blocked(int a, int b);
  void poll_transition(double t);
  // Transition in progress.
  Trajectory trajectory_;
  double t_transition_ = 0.0, t_blend_ = 0.0;
};

}  // namespace telegrasp
