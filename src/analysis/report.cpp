#include "telegrasp/analysis/report.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "markup.hpp"
#include "telegrasp/analysis/svg_plot.hpp"
#include "telegrasp/session/record_reader.hpp"
#include "telegrasp/util/output_file.hpp"

namespace telegrasp {
using nlohmann::json;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string esc(const std::string& s) { return analysis_detail::escape_markup(s); }
std::string num(double v, int digits = 4) { return analysis_detail::markup_number(v, digits); }

std::string state_colour(const std::string& s) {
  if (s == "tracking") return "#b7e1b0";
  if (s == "transition") return "#ffc067";
  if (s == "blending") return "#fff09a";
  if (s == "frozen") return "#c8c8c8";
  if (s == "halted") return "#ff8a8a";
  return "#e0e0ff";
}

// Extends the last run to t, or starts a new one when the label changes.
void extend_run(std::vector<PlotSpan>& runs, double t, const std::string& label) {
  if (!runs.empty() && runs.back().label == label) {
    runs.back().t1 = t;
    return;
  }
  if (!runs.empty()) runs.back().t1 = t;
  runs.push_back({t, t, label});
}

}  // namespace

std::string session_report_html(const std::vector<json>& records, const ValidationReport& rep, const ReportOptions& opt) {
  const SessionRecords log = read_records(records, opt.source);
  // ---- the series ----
  PlotSeries area{"dÂ/dt", plot_colour(0), {}, {}}, clearance{"clearance", plot_colour(0), {}, {}};
  std::vector<PlotSeries> d(4), cmd(rep.actuator_names.size());
  for (std::size_t k = 0; k < d.size(); ++k) d[k] = {"d̂" + std::to_string(k), plot_colour(k), {}, {}};
  for (std::size_t k = 0; k < cmd.size(); ++k) cmd[k] = {rep.actuator_names[k], plot_colour(k), {}, {}};
  std::vector<PlotSpan> modes, states;
  std::vector<std::pair<double, std::string>> events, intents;
  double t_first = std::numeric_limits<double>::infinity(), t_last = -t_first;
  const std::string& started = log.header.started_utc;
  for (const auto& [index, tick] : log.ticks) {
    const double t = tick.t;
    t_first = std::min(t_first, t);
    t_last = std::max(t_last, t);
    area.t.push_back(t);
    area.v.push_back(tick.area_rate);
    clearance.t.push_back(t);
    clearance.v.push_back(tick.clearance_m * 1e3);
    for (std::size_t q = 0; q < d.size(); ++q) {
      d[q].t.push_back(t);
      d[q].v.push_back(tick.d_hat[q] * 1e3);
    }
    for (std::size_t q = 0; q < cmd.size(); ++q) {
      const double span = rep.actuator_max[q] - rep.actuator_min[q];
      double v = q < tick.a.size() ? tick.a[q] : kNaN;
      if (span > 0) v = (v - rep.actuator_min[q]) / span;
      cmd[q].t.push_back(t);
      cmd[q].v.push_back(v);
    }
    extend_run(modes, t, tick.mode);
    extend_run(states, t, tick.state);
  }
  for (const auto& [index, event] : log.events) events.emplace_back(event.t, event.what + ": " + event.detail);
  for (const auto& [index, intent] : log.intents) intents.emplace_back(intent.t, intent.event + " " + intent.mode);
  if (!(t_first <= t_last)) t_first = 0.0, t_last = 1.0;
  const int W = opt.width_px;

  std::map<std::string, std::string> mode_colours, state_colours;
  for (const PlotSpan& r : modes)
    if (!mode_colours.count(r.label)) mode_colours[r.label] = plot_colour(mode_colours.size() + 1);
  for (const PlotSpan& r : states) state_colours[r.label] = state_colour(r.label);
  std::vector<PlotSpan> marks;
  for (const ValidationProblem& p : rep.marks) marks.push_back({p.t, p.t_end, p.kind});

  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" << esc(opt.title) << "</title>\n<style>"
    << "body{font-family:sans-serif;margin:20px;color:#222;max-width:" << W + 40 << "px}"
    << "table{border-collapse:collapse;margin:8px 0}td,th{border:1px solid #ccc;padding:3px 8px;text-align:left;font-size:13px}"
    << "th{background:#f0f0f0}.bad{background:#ffd6d6;font-weight:bold}.ok{background:#dff5dc}"
    << ".banner{padding:10px 14px;font-size:18px;font-weight:bold;margin:10px 0}"
    << "svg{display:block;margin:6px 0}</style></head><body>\n";
  h << "<h1>" << esc(opt.title) << "</h1>\n";
  if (rep.clean())
    h << "<div class=\"banner ok\">No problems found: no collisions, margin, limit or speed violations"
      << (rep.truncated ? " (log truncated)" : "") << "</div>\n";
  else
    h << "<div class=\"banner bad\">" << rep.problems << " problem" << (rep.problems == 1 ? "" : "s")
      << " found — marked in red on the plots below</div>\n";

  auto row = [&](const std::string& name, const std::string& value, bool bad = false) {
    h << "<tr><th>" << esc(name) << "</th><td" << (bad ? " class=\"bad\"" : "") << ">" << esc(value) << "</td></tr>\n";
  };
  auto count = [&](const std::string& name, std::size_t n, bool problem) { row(name, std::to_string(n), problem && n > 0); };
  h << "<table>\n";
  row("hand", rep.hand);
  if (!started.empty()) row("started (UTC)", started);
  row("duration", num(rep.duration_s, 6) + " s");
  row("records", std::to_string(rep.records) + " (" + std::to_string(rep.ticks) + " ticks, " + std::to_string(rep.samples) + " samples)");
  row("margin", num(rep.margin_m * 1e3, 4) + " mm");
  row("truncated", rep.truncated ? "yes (a torn last record was dropped)" : "no", false);
  count("commands checked", rep.commands, false);
  count("configurations checked (independent FCL)", rep.configurations_checked, false);
  count("collisions", rep.collisions, true);
  count("margin violations", rep.margin_violations, true);
  count("limit violations", rep.limit_violations, true);
  count("discontinuities", rep.discontinuities, true);
  count("lost tick records", rep.lost_ticks, true);
  count("transitions re-checked", rep.transitions, false);
  count("transition collisions", rep.transition_collisions, true);
  count("transition margin violations", rep.transition_margin_violations, true);
  count("transition limit violations", rep.transition_limit_violations, true);
  count("plans refused", rep.plans_refused, false);
  count("holds", rep.holds, false);
  count("holds replayed", rep.holds_checked, false);
  count("holds lost", rep.holds_lost, true);
  count("hold checks failed (service)", rep.hold_checks_failed, true);
  row("smallest clearance at a command",
      std::isfinite(rep.min_clearance_m) ? num(rep.min_clearance_m * 1e3, 4) + " mm" : "≥ margin everywhere");
  std::string ev;
  for (const auto& [k, n] : rep.events) ev += (ev.empty() ? "" : ", ") + k + " × " + std::to_string(n);
  row("events", ev.empty() ? "none" : ev, false);
  row("validation time", num(rep.validation_s, 3) + " s");
  h << "</table>\n";

  if (!rep.first_problems.empty()) {
    h << "<h2>First problems</h2>\n<table><tr><th>t (s)</th><th>kind</th><th>detail</th></tr>\n";
    for (const auto& p : rep.first_problems)
      h << "<tr><td>" << num(p.t, 9) << "</td><td class=\"bad\">" << esc(p.kind) << "</td><td>" << esc(p.detail) << "</td></tr>\n";
    h << "</table>\n";
  }

  const std::size_t mp = opt.max_points;
  {
    SvgPlot p("Mode and supervisor state", "", t_first, t_last, W, 130);
    p.fixed_range(0.0, 2.0);
    p.bands(modes, mode_colours, 1.05, 2.0);
    p.bands(states, state_colours, 0.0, 0.95);
    h << p.svg(marks, mp);
  }
  {
    SvgPlot p("Area derivative dÂ/dt", "dÂ/dt", t_first, t_last, W, 200);
    p.add(area);
    p.hline(0.0, "0", "#888");
    h << p.svg(marks, mp);
  }
  {
    SvgPlot p("Finger distances d̂0…d̂3", "mm", t_first, t_last, W, 200);
    for (auto& s : d) p.add(s);
    h << p.svg(marks, mp);
  }
  {
    SvgPlot p("Clearance (service's lower bound) and the margin", "mm", t_first, t_last, W, 200);
    p.add(clearance);
    p.hline(rep.margin_m * 1e3, "margin " + num(rep.margin_m * 1e3, 3) + " mm", "#d62728");
    h << p.svg(marks, mp);
  }
  {
    SvgPlot p("Commands (fraction of each actuator's range)", "a / range", t_first, t_last, W, 200);
    for (auto& s : cmd) p.add(s);
    p.hline(0.0, "min", "#888");
    p.hline(1.0, "max", "#888");
    h << p.svg(marks, mp);
  }
  if (!events.empty() || !intents.empty()) {
    h << "<h2>Events and intents</h2>\n<table><tr><th>t (s)</th><th>what</th></tr>\n";
    std::size_t shown = 0;
    for (const auto& lst : {&events, &intents})
      for (const auto& [t, what] : *lst) {
        if (++shown > 200) break;
        h << "<tr><td>" << num(t, 9) << "</td><td>" << esc(what) << "</td></tr>\n";
      }
    if (shown > 200) h << "<tr><td colspan=\"2\">… " << (events.size() + intents.size() - 200) << " more</td></tr>\n";
    h << "</table>\n";
  }
  h << "<p style=\"color:#888;font-size:12px\">Generated by telegrasp validate. Collisions are re-checked by an independent FCL "
       "path (not the service's collision checker); red spans mark every problem found.</p>\n</body></html>\n";
  return h.str();
}

void write_session_report(const std::filesystem::path& path, const std::vector<json>& records, const ValidationReport& report,
                          const ReportOptions& options) {
  write_output_file(path, session_report_html(records, report, options));
}

}  // namespace telegrasp
