// (private to telegrasp::analysis) The re-check of every command the hand received, in order: its
// limits, its speed against the previous finite command, self-collision at the command, and
// self-collision densely along the motion from the previous command.
#pragma once

#include <vector>

#include "actuator_limits.hpp"
#include "collision_recheck.hpp"
#include "problems.hpp"
#include "telegrasp/session/record_reader.hpp"
#include "validation_input.hpp"

namespace telegrasp::analysis_detail {

/// Per command: a limit violation ("limit") when outside the limits or not finite (a non-finite one is
/// checked no further); against the previous finite command a discontinuity ("time" when t went back,
/// else "discontinuity" when an actuator beat its speed limit); at the command a "collision" or,
/// failing that, a "margin" violation (an identical command reuses the previous verdict); along the
/// motion from the previous command, when it spans more than one dense step, a "collision_between"
/// (or "margin_between") found between two commands that are themselves clear (or within the margin).
/// Fills report.commands, the counts of those problems, min_clearance_m and duration_s.
void check_commands(const std::vector<Command>& commands, const SessionRecords& log, const ActuatorLimits& limits,
                    CollisionRecheck& recheck, ProblemLog& problems, ValidationReport& report);

}  // namespace telegrasp::analysis_detail
