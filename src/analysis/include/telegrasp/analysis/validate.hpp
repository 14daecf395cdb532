// Offline validation of a session log (issue 8, `telegrasp validate`): every command the service sent
// re-checked against the hand's limits, speed limits and — on a code path independent of the
// CollisionChecker that produced it (IndependentCollisionCheck) — for self-collision, at the commands
// and densely between them; every solved transition plan re-checked along its waypoints; holds that
// overlapped a transition replayed in Bullet. docs/session_log.md describes the checks and the figures.
//
// The log is read into the schema's typed records first (telegrasp/session/record_reader.hpp); the
// checks live beside validate.cpp, one file each: validation_input (header, hand, commands, holds,
// transitions), actuator_limits (limits, speed), collision_recheck (the independent check, dense along
// motions), command_check, transition_check, hold_replay; problems collects what they find.
#pragma once

#include <Eigen/Core>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "telegrasp/model/hand_model.hpp"
#include "telegrasp/session/records.hpp"
#include "telegrasp/session/session_log.hpp"

namespace telegrasp {

struct ValidationOptions {
  std::string source = "session";  ///< names the log in error messages
  /// 1-based line of each record (error messages say SOURCE:LINE); empty: record index + 1.
  std::vector<std::size_t> record_lines;
  bool truncated = false;             ///< copied into the report (the reader's flag)
  double limit_tolerance = 1e-9;      ///< × the actuator's range
  double speed_tolerance = 1e-3;      ///< relative, on max_speed·Δt (covers t rounded to µs) …
  double speed_tolerance_abs = 1e-9;  ///< … plus this × the actuator's range
  double dense_step = 0.005;          ///< fraction of an actuator's range between checked samples
  bool check_holds = true;            ///< replay holds that overlap a transition in Bullet
  double hold_slip_limit_m = 0.005;
  double hold_rotation_limit_rad = 5.0 * 3.14159265358979323846 / 180.0;
  double hold_settle_s = 0.3;  ///< the replay settles the grasp this long before and after the motion
  std::size_t max_first_problems = 20;
  std::size_t max_marks = 20000;  ///< problem times kept for the report
  /// Bundled hands are looked up here (empty: bundled_robots_dir()).
  std::string robots_dir;
};

struct ValidationProblem {
  double t = 0.0;
  std::string kind;  ///< collision, collision_between, margin, margin_between, limit, discontinuity, time,
                     ///< transition_collision, transition_limit, transition_margin, hold_lost
  std::string detail;
  double t_end = 0.0;  ///< the same problem on consecutive ticks forms one run: its last time
};

struct ValidationReport {
  std::string hand;                         ///< the hand's name
  std::string hand_spec;                    ///< as the header names it
  std::vector<std::string> actuator_names;  ///< the hand's, for the report
  std::vector<double> actuator_min, actuator_max;
  double margin_m = 0.0;
  double duration_s = 0.0;  ///< first to last tick
  std::size_t records = 0, ticks = 0, samples = 0;
  std::size_t commands = 0;                ///< tick commands checked
  std::size_t configurations_checked = 0;  ///< collision checks run (commands, dense samples, plans)
  std::size_t collisions = 0;              ///< commands in collision + motions between clear commands passing through one
  std::size_t margin_violations = 0;       ///< the same for "closer than margin_m" (not counting collisions)
  std::size_t limit_violations = 0;        ///< commands with an actuator outside [min, max] (or not finite)
  std::size_t lost_ticks = 0;              ///< gaps in the tick numbers: tick records lost on the way to the log
  std::size_t discontinuities = 0;         ///< tick pairs with an actuator faster than max_speed (or time going back)
  std::size_t transitions = 0;             ///< solved plans re-checked
  std::size_t transition_collisions = 0, transition_margin_violations = 0, transition_limit_violations = 0;
  std::size_t plans_refused = 0;
  std::size_t holds = 0;          ///< hold intervals in the log
  std::size_t holds_checked = 0;  ///< replayed in Bullet (they overlapped a transition)
  std::size_t holds_lost = 0;
  std::size_t hold_checks_failed = 0;  ///< hold_check records with held false (the service's own tests)
  bool truncated = false;
  double min_clearance_m = 0.0;               ///< smallest distance the independent check found at a command (inf: >= margin everywhere)
  std::map<std::string, std::size_t> events;  ///< event records by "what"
  std::vector<ValidationProblem> first_problems;
  std::vector<ValidationProblem> marks;  ///< every problem's time and kind (up to max_marks), for the report
  std::size_t problems = 0;              ///< total problems found
  double validation_s = 0.0;             ///< wall time of validate_session

  bool clean() const { return problems == 0; }
  /// The JSON the CLI prints (`telegrasp validate --json`).
  nlohmann::json to_json() const;
  /// A few lines for people; problems first and prominent.
  std::string to_text() const;
};

/// Validates the records of a session log. Throws SessionLogError "SOURCE:LINE: KIND.FIELD: why" for a
/// corrupt or unusable log: no header first, a wrong format, an unknown hand, a record that does not
/// follow the schema (a field missing or of the wrong type), a tick with the wrong number of actuators.
ValidationReport validate_session(const std::vector<nlohmann::json>& records, const ValidationOptions& options = {});
/// The same for a log read by read_session (source, lines and truncated taken from it).
ValidationReport validate_session(const SessionLog& log, ValidationOptions options = {});

/// The hand a header names (hand: a bundled name, or actuation: a path). Throws SessionLogError naming
/// `where` (the header's SOURCE:LINE).
HandModel load_session_hand(const HeaderRecord& header, const std::string& where, const std::string& robots_dir = {});
/// The same for a header record still in JSON (it must follow the schema).
HandModel load_session_hand(const nlohmann::json& header, const std::string& where, const std::string& robots_dir = {});

}  // namespace telegrasp
