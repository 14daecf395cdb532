// Collision-free motion between two actuator configurations of a hand: OMPL 1.5 planning in actuator
// space, path simplification, a dense re-check of every segment with the conservative-advancement step
// check, and time parameterisation within the actuators' speed limits.
//
// Plan space: each actuator normalised to [0, 1] over its limits (so the OMPL resolution means the
// same fraction of travel for Robotiq counts and SVH radians). A state is valid when the coupled joint
// configuration keeps every tested pair (CollisionChecker) farther apart than the margin. Impossible
// requests — start or goal outside the limits, not finite, or in collision — are refused at once
// with the reason, never by running into the time limit.
//
// Timing: every segment runs at constant actuator velocity, as fast as the slowest actuator allows
// (duration = max_i |Δa_i| / max_speed_i); the actuation files give speed limits, not acceleration
// limits, and the drivers ramp. OMPL headers stay inside transition_planner.cpp.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "telegrasp/collision/collision_checker.hpp"
#include "telegrasp/model/hand_model.hpp"

namespace telegrasp {

struct PlanOptions {
  double margin_m = 0.001;    ///< clearance every state and segment keeps (m)
  double time_limit_s = 1.0;  ///< OMPL solve budget
  double resolution = 0.005;  ///< OMPL state validity resolution (fraction of the normalised space)
  std::uint64_t seed = 1;     ///< OMPL RNG seed (plans are reproducible)
  bool simplify = true;
};

struct Trajectory {
  std::vector<Eigen::VectorXd> waypoints;  ///< actuator values, first = start, last = goal
  std::vector<double> times_s;             ///< arrival time at each waypoint (times_s[0] = 0)
  double min_clearance_m = 0.0;            ///< smallest pair distance at the waypoints (m)
  double duration() const { return times_s.empty() ? 0.0 : times_s.back(); }
};

struct PlanResult {
  enum class Status { kSolved, kInfeasible };
  Status status = Status::kInfeasible;
  std::string reason;  ///< why infeasible (empty when solved)
  Trajectory trajectory;
  double planning_time_s = 0.0;
  int segment_checks = 0;  ///< conservative-advancement checks run on the final path
};
const char* to_string(PlanResult::Status s);

/// Constant-velocity timing at the actuators' speed limits (see above).
void time_parameterize(const HandModel& model, Trajectory& t);

class TransitionPlanner {
 public:
  TransitionPlanner(HandModelPtr model, const AllowedCollisions& allowed, const PlanOptions& options = {});
  /// Shares a copy of model.
  TransitionPlanner(const HandModel& model, const AllowedCollisions& allowed, const PlanOptions& options = {})
      : TransitionPlanner(share(model), allowed, options) {}
  ~TransitionPlanner();
  /// The hand planned for (shared with everything built on this planner).
  const HandModelPtr& model_ptr() const { return model_; }

  /// Why a configuration cannot be a start or goal ("" when it can): limits, finiteness, collision.
  std::string refuse(const Eigen::VectorXd& a, const char* role);
  /// OMPL RRTConnect from → to (straight segment first when it is already safe).
  PlanResult plan(const Eigen::VectorXd& from, const Eigen::VectorXd& to);
  /// Checks every segment of the path with the step check; true when all are safe.
  bool verify(const std::vector<Eigen::VectorXd>& path, int* checks = nullptr);

  CollisionChecker& checker() { return checker_; }
  const PlanOptions& options() const { return options_; }

 private:
  HandModelPtr model_;
  CollisionChecker checker_;
  PlanOptions options_;
  struct Ompl;
  std::unique_ptr<Ompl> ompl_;
};

}  // namespace telegrasp
