// (private to telegrasp::analysis) From a session's typed records to what the checks work on: the hand
// the header names, the header's objects as simulation objects, the commands (actuator vectors of the
// hand's size), the hold intervals, the transition intervals and the solved plans; the report's
// counts that need no checking (samples, events, refused plans, failed hold checks) on the way.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "telegrasp/analysis/validate.hpp"
#include "telegrasp/session/record_reader.hpp"
#include "telegrasp/sim/sim_world.hpp"
#include "telegrasp/util/pose.hpp"

namespace telegrasp::analysis_detail {

/// A tick's command.
struct Command {
  std::size_t record = 0;  ///< index in the log
  double t = 0.0;
  Eigen::VectorXd a;                   ///< the hand's actuators (NaN where the log has null)
  bool transition = false;             ///< the supervisor was streaming a plan
  std::optional<std::uint64_t> index;  ///< the tick's number when the log has it
};

/// A time interval [t0, t1] (s).
struct Interval {
  double t0, t1;
  bool overlaps(double a, double b) const { return t0 <= b && a <= t1; }
};

/// A hold: from an active hold record to the next inactive one for the same object (or the end).
struct HoldInterval {
  std::size_t record = 0;  ///< the active record's index
  std::string object, grasp;
  double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
  Eigen::VectorXd a;  ///< the command at the start
};

/// A header object, ready for the simulation.
struct HeaderObject {
  SimObject object;
  Pose X_BO;
};

struct ValidationInput {
  HandModel model;
  std::map<std::string, HeaderObject> objects;  ///< by name
  std::vector<Command> commands;                ///< in file order
  std::vector<HoldInterval> holds;
  std::vector<Interval> transitions;                     ///< solved plans' [t, t + duration], then runs of transition ticks
  std::vector<const Located<PlanRecord>*> solved_plans;  ///< into the SessionRecords given
};

/// Checks the header's meaning (margin in [0, 0.1) m, a known hand, objects with their dimensions and
/// rotation matrices) and every command's and hold's actuator count against the hand, and fills the
/// report's hand, margin, actuators and plain counts (ticks, samples, holds, plans refused, hold
/// checks failed, events). Throws SessionLogError "SOURCE:LINE: KIND.FIELD: why".
ValidationInput prepare_validation(const SessionRecords& log, const ValidationOptions& options, ValidationReport& report);

/// `values` as the hand's actuator vector; throws "WHERE: FIELD: expected N actuator values (the hand's), got M".
Eigen::VectorXd hand_actuators(const std::vector<double>& values, int na, const std::string& where, const std::string& field);

}  // namespace telegrasp::analysis_detail
