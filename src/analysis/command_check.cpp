#include "command_check.hpp"

#include <algorithm>
#include <limits>

namespace telegrasp::analysis_detail {

void check_commands(const std::vector<Command>& commands, const SessionRecords& log, const ActuatorLimits& limits,
                    CollisionRecheck& recheck, ProblemLog& P, ValidationReport& R) {
  R.min_clearance_m = std::numeric_limits<double>::infinity();
  const Command* prev = nullptr;       // the last command that was finite
  const Command* prev_tick = nullptr;  // the last tick, finite or not
  IndependentResult prev_result;
  for (std::size_t j = 0; j < commands.size(); ++j) {
    const Command& tk = commands[j];
    const long seq = static_cast<long>(j);
    auto at = [&] { return log.where(tk.record); };
    ++R.commands;
    // Time: one tick per period, strictly increasing. A tick at the time of the one before (a
    // duplicated record) or before it is a problem whatever its command.
    const bool time_ok = !prev_tick || tk.t > prev_tick->t;
    if (tk.t < 0.0) {  // before the session started: the first tick has no predecessor to be out of order with
      ++R.discontinuities;
      P.add(tk.t, "time", "negative time: t = " + figure(tk.t, 10) + " s (" + at() + "; t counts from the session's start)", seq);
    }
    if (!time_ok) {
      ++R.discontinuities;
      if (tk.t == prev_tick->t)
        P.add(tk.t, "time",
              "duplicated tick: t = " + figure(tk.t, 10) + " s again (" + at() + ", after " + log.where(prev_tick->record) + ")", seq);
      else
        P.add(tk.t, "time",
              "time went back " + figure((prev_tick->t - tk.t) * 1e3, 4) + " ms (" + at() + ", after " + log.where(prev_tick->record) + ")",
              seq);
    }
    // Lost records: the tick numbers of consecutive tick records must follow one another (a log that
    // has them; the ring between the tick and the writer counts what it drops, this sees it).
    if (prev_tick && prev_tick->index && tk.index && *tk.index > *prev_tick->index + 1) {
      ++R.lost_ticks;
      P.add(tk.t, "lost",
            std::to_string(*tk.index - *prev_tick->index - 1) + " tick record(s) missing between tick " +
                std::to_string(*prev_tick->index) + " and tick " + std::to_string(*tk.index) + " (" + log.where(prev_tick->record) +
                " .. " + at() + ")",
            seq);
    }
    prev_tick = &tk;
    const std::string lim = limits.limit_problem(tk.a);
    if (!lim.empty()) {
      ++R.limit_violations;
      P.add(tk.t, "limit", lim + " (" + at() + ")", seq);
    }
    if (!tk.a.allFinite()) continue;
    // Continuity against the previous finite command (a tick out of time order is reported above).
    if (prev && time_ok && tk.t > prev->t) {
      const double dt = tk.t - prev->t;
      if (const std::string jump = limits.speed_problem(prev->a, tk.a, dt); !jump.empty()) {
        ++R.discontinuities;
        P.add(tk.t, "discontinuity", jump + " (" + at() + ")", seq);
      }
    }
    // Collision at the command (the previous verdict reused for an identical command).
    const bool same = prev && prev->a == tk.a;
    const IndependentResult c = same ? prev_result : recheck.at(tk.a);
    R.min_clearance_m = std::min(R.min_clearance_m, c.collision ? 0.0 : c.min_distance_m);
    if (c.collision) {
      ++R.collisions;
      P.add(tk.t, "collision", recheck.pair_text(c) + " (" + at() + ")", seq);
    } else if (c.margin_violation) {
      ++R.margin_violations;
      P.add(tk.t, "margin", recheck.pair_text(c) + ", margin " + figure(R.margin_m * 1e3, 3) + " mm (" + at() + ")", seq);
    }
    // The motion from the previous command, densely when it is more than a small step.
    if (prev && !same) {
      const int n = limits.steps_between(prev->a, tk.a);
      if (n > 1) {
        double s = 0.0;
        const IndependentResult mid = recheck.between(prev->a, tk.a, n, s);
        const double t_mid = prev->t + s * (tk.t - prev->t);
        auto span = [&] { return " between the commands at " + log.where(prev->record) + " and " + at(); };
        if (mid.collision && !c.collision && !prev_result.collision) {
          ++R.collisions;
          P.add(t_mid, "collision_between", recheck.pair_text(mid) + span());
        } else if (mid.margin_violation && !c.collision && !c.margin_violation && !prev_result.collision && !prev_result.margin_violation) {
          ++R.margin_violations;
          P.add(t_mid, "margin_between", recheck.pair_text(mid) + span());
        }
      }
    }
    prev = &tk;
    prev_result = c;
  }
  if (!commands.empty()) R.duration_s = commands.back().t - commands.front().t;
}

}  // namespace telegrasp::analysis_detail
