// (private to telegrasp::analysis) The replay in Bullet of every hold that overlapped a transition:
// did the object stay in the hand while the transition's commands played?
#pragma once

#include "problems.hpp"
#include "telegrasp/session/record_reader.hpp"
#include "validation_input.hpp"

namespace telegrasp::analysis_detail {

/// Per hold overlapping a transition (report.holds_checked): the object fixed at its logged pose while
/// the fingers close from the hand's home to the hold's command at their speed limits, settled,
/// released under gravity along the grasp's approach axis, settled; then the commands of the ticks in
/// the overlap at the physics step, settled again. A "hold_lost" problem when the object's centre of
/// mass moved more than hold_slip_limit_m or it turned more than hold_rotation_limit_rad (or the
/// replay failed). Throws SessionLogError "SOURCE:LINE: hold.…" for an object the header does not
/// describe or a command that is not finite.
void replay_holds(const ValidationInput& input, const SessionRecords& log, const ValidationOptions& options, ProblemLog& problems,
                  ValidationReport& report);

}  // namespace telegrasp::analysis_detail
