// (private to telegrasp::analysis) The re-check of every solved transition plan along its waypoints:
// limits at the waypoints, self-collision at them and densely along each segment between them.
#pragma once

#include <vector>

#include "actuator_limits.hpp"
#include "collision_recheck.hpp"
#include "problems.hpp"
#include "telegrasp/session/record_reader.hpp"

namespace telegrasp::analysis_detail {

/// Per solved plan (report.transitions counts them): a "transition_limit" problem when a waypoint is
/// outside the limits (not checked further), else the worst configuration at the waypoints and
/// between them (dense steps) gives a "transition_collision" or a "transition_margin" problem.
/// Throws SessionLogError "SOURCE:LINE: plan.waypoints[k]: …" for a waypoint of the wrong size.
void check_transitions(const std::vector<const Located<PlanRecord>*>& solved_plans, const SessionRecords& log, int num_actuators,
                       const ActuatorLimits& limits, CollisionRecheck& recheck, ProblemLog& problems, ValidationReport& report);

}  // namespace telegrasp::analysis_detail
