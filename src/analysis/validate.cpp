// validate_session: a session log's records read into typed records, then the checks in their order
// (commands, transitions, holds), each in its own file.
#include "telegrasp/analysis/validate.hpp"

#include <chrono>

#include "actuator_limits.hpp"
#include "collision_recheck.hpp"
#include "command_check.hpp"
#include "hold_replay.hpp"
#include "problems.hpp"
#include "telegrasp/session/record_reader.hpp"
#include "transition_check.hpp"
#include "validation_input.hpp"

namespace telegrasp {

using namespace analysis_detail;

ValidationReport validate_session(const SessionLog& log, ValidationOptions options) {
  options.source = log.path.string();
  options.record_lines = log.record_lines;
  options.truncated = log.truncated;
  return validate_session(log.records, options);
}

ValidationReport validate_session(const std::vector<nlohmann::json>& records, const ValidationOptions& o) {
  const auto wall0 = std::chrono::steady_clock::now();
  ValidationReport R;
  R.records = records.size();
  R.truncated = o.truncated;
  const SessionRecords log = read_records(records, o.source, o.record_lines);
  const ValidationInput in = prepare_validation(log, o, R);
  ProblemLog problems(R, o);
  const ActuatorLimits limits(in.model, o);
  CollisionRecheck recheck(in.model, R.margin_m, R.configurations_checked);
  check_commands(in.commands, log, limits, recheck, problems, R);
  check_transitions(in.solved_plans, log, in.model.num_actuators(), limits, recheck, problems, R);
  if (o.check_holds) replay_holds(in, log, o, problems, R);
  R.validation_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return R;
}

}  // namespace telegrasp
