#include "telegrasp/analysis/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

namespace telegrasp {
using nlohmann::json;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string esc(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string num(double v, int digits = 4) {
  if (!std::isfinite(v)) return std::isnan(v) ? "–" : (v > 0 ? "∞" : "−∞");
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string px(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

double jnum(const json& r, const char* key) {
  const auto it = r.find(key);
  return it != r.end() && it->is_number() ? it->get<double>() : kNaN;
}

const char* kColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b", "#e377c2", "#17becf", "#bcbd22", "#7f7f7f"};
std::string colour(std::size_t i) { return kColours[i % (sizeof kColours / sizeof kColours[0])]; }

std::string state_colour(const std::string& s) {
  if (s == "tracking") return "#b7e1b0";
  if (s == "transition") return "#ffc067";
  if (s == "blending") return "#fff09a";
  if (s == "frozen") return "#c8c8c8";
  if (s == "halted") return "#ff8a8a";
  return "#e0e0ff";
}

struct Series {
  std::string name;
  std::string colour;
  std::vector<double> t, v;
};

struct Run {
  double t0, t1;
  std::string label;
};

// One plot: time on x (t0…t1), its series as polylines, optional horizontal lines and bands, the
// problem marks as red spans.
class Plot {
 public:
  Plot(std::string title, std::string unit, double t0, double t1, int width, int height)
      : title_(std::move(title)), unit_(std::move(unit)), t0_(t0), t1_(t1 > t0 ? t1 : t0 + 1.0), w_(width), h_(height) {}
  void add(Series s) { series_.push_back(std::move(s)); }
  void hline(double y, const std::string& label, const std::string& c) { hlines_.push_back({y, label, c}); }
  void bands(const std::vector<Run>& runs, const std::map<std::string, std::string>& colours, double y0, double y1) {
    band_sets_.push_back({runs, colours, y0, y1});
  }
  void fixed_range(double lo, double hi) { lo_ = lo, hi_ = hi, fixed_ = true; }

  std::string svg(const std::vector<ValidationProblem>& marks, std::size_t max_points) const {
    // y range over the (finite) data and lines
    double lo = fixed_ ? lo_ : std::numeric_limits<double>::infinity(), hi = fixed_ ? hi_ : -lo;
    std::vector<Series> reduced;
    for (const Series& s : series_) {
      Series r{s.name, s.colour, {}, {}};
      downsample_minmax(s.t, s.v, max_points, r.t, r.v);
      if (!fixed_)
        for (double v : r.v)
          if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
      reduced.push_back(std::move(r));
    }
    if (!fixed_)
      for (const auto& l : hlines_) lo = std::min(lo, l.y), hi = std::max(hi, l.y);
    if (!(lo <= hi)) lo = 0.0, hi = 1.0;
    if (hi - lo < 1e-12) lo -= 0.5 * std::max(1e-9, std::abs(lo)), hi += 0.5 * std::max(1e-9, std::abs(hi));
    const double pad = fixed_ ? 0.0 : 0.05 * (hi - lo);
    lo -= pad, hi += pad;

    const double L = 70, Rm = 150, T = 22, B = 26;
    const double pw = w_ - L - Rm, ph = h_ - T - B;
    auto X = [&](double t) { return L + (t - t0_) / (t1_ - t0_) * pw; };
    auto Y = [&](double v) { return T + (hi - v) / (hi - lo) * ph; };
    std::ostringstream o;
    o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w_ << "\" height=\"" << h_ << "\" viewBox=\"0 0 " << w_ << " "
      << h_ << "\" font-family=\"sans-serif\" font-size=\"11\">\n";
    o << "<text x=\"" << L << "\" y=\"14\" font-size=\"13\" font-weight=\"bold\">" << esc(title_) << "</text>\n";
    o << "<rect x=\"" << L << "\" y=\"" << T << "\" width=\"" << px(pw) << "\" height=\"" << px(ph)
      << "\" fill=\"#fcfcfc\" stroke=\"#999\"/>\n";
    // bands (mode, state)
    for (const auto& bs : band_sets_) {
      for (const Run& r : bs.runs) {
        const auto c = bs.colours.find(r.label);
        const double x0 = X(r.t0), x1 = std::max(X(r.t1), x0 + 0.5);
        o << "<rect x=\"" << px(x0) << "\" y=\"" << px(Y(bs.y1)) << "\" width=\"" << px(x1 - x0) << "\" height=\""
          << px(Y(bs.y0) - Y(bs.y1)) << "\" fill=\"" << (c != bs.colours.end() ? c->second : "#ddd") << "\"><title>"
          << esc(r.label) << " " << num(r.t0, 6) << "–" << num(r.t1, 6) << " s</title></rect>\n";
      }
    }
    // problem marks
    for (const auto& m : marks) {
      const double x0 = X(m.t), x1 = std::max(X(std::max(m.t_end, m.t)), x0 + 1.0);
      o << "<rect x=\"" << px(x0) << "\" y=\"" << T << "\" width=\"" << px(x1 - x0) << "\" height=\"" << px(ph)
        << "\" fill=\"#e00\" fill-opacity=\"0.35\"><title>" << esc(m.kind) << " at " << num(m.t, 7) << " s</title></rect>\n";
    }
    // axes: 5 y ticks, ~8 x ticks
    for (int k = 0; k <= 4; ++k) {
      double v = lo + (hi - lo) * k / 4.0;
      if (std::abs(v) < 1e-6 * (hi - lo)) v = 0.0;
      o << "<line x1=\"" << L << "\" x2=\"" << px(L + pw) << "\" y1=\"" << px(Y(v)) << "\" y2=\"" << px(Y(v))
        << "\" stroke=\"#eee\"/><text x=\"" << L - 4 << "\" y=\"" << px(Y(v) + 4) << "\" text-anchor=\"end\">" << num(v, 3)
        << "</text>\n";
    }
    for (int k = 0; k <= 8; ++k) {
      const double t = t0_ + (t1_ - t0_) * k / 8.0;
      o << "<text x=\"" << px(X(t)) << "\" y=\"" << px(T + ph + 14) << "\" text-anchor=\"middle\">" << num(t, 4) << "</text>\n";
    }
    o << "<text x=\"" << px(L + pw) << "\" y=\"" << px(h_ - 2.0) << "\" text-anchor=\"end\">t (s)</text>\n";
    o << "<text x=\"12\" y=\"" << px(T + ph / 2) << "\" transform=\"rotate(-90 12 " << px(T + ph / 2)
      << ")\" text-anchor=\"middle\">" << esc(unit_) << "</text>\n";
    for (const auto& l : hlines_) {
      o << "<line x1=\"" << L << "\" x2=\"" << px(L + pw) << "\" y1=\"" << px(Y(l.y)) << "\" y2=\"" << px(Y(l.y)) << "\" stroke=\""
        << l.c << "\" stroke-dasharray=\"6 3\"/><text x=\"" << px(L + pw + 4) << "\" y=\"" << px(Y(l.y) + 4) << "\" fill=\"" << l.c
        << "\">" << esc(l.label) << "</text>\n";
    }
    // series
    int legend = 0;
    for (const Series& s : reduced) {
      std::ostringstream d;
      bool pen = false;
      for (std::size_t i = 0; i < s.t.size(); ++i) {
        if (!std::isfinite(s.v[i])) {
          pen = false;
          continue;
        }
        const double y = std::clamp(Y(s.v[i]), static_cast<double>(T), T + ph);
        d << (pen ? "L" : "M") << px(X(s.t[i])) << " " << px(y) << " ";
        pen = true;
      }
      if (!d.str().empty())
        o << "<path d=\"" << d.str() << "\" fill=\"none\" stroke=\"" << s.colour << "\" stroke-width=\"1.2\"/>\n";
      o << "<rect x=\"" << px(L + pw + 8) << "\" y=\"" << T + 4 + 14 * legend << "\" width=\"10\" height=\"3\" fill=\"" << s.colour
        << "\"/><text x=\"" << px(L + pw + 22) << "\" y=\"" << T + 9 + 14 * legend << "\">" << esc(s.name) << "</text>\n";
      ++legend;
    }
    for (const auto& bs : band_sets_) {
      std::vector<std::string> seen;
      for (const Run& r : bs.runs)
        if (std::find(seen.begin(), seen.end(), r.label) == seen.end()) seen.push_back(r.label);
      for (const auto& label : seen) {
        const auto c = bs.colours.find(label);
        o << "<rect x=\"" << px(L + pw + 8) << "\" y=\"" << T + 1 + 14 * legend << "\" width=\"10\" height=\"10\" fill=\""
          << (c != bs.colours.end() ? c->second : "#ddd") << "\"/><text x=\"" << px(L + pw + 22) << "\" y=\"" << T + 10 + 14 * legend
          << "\">" << esc(label) << "</text>\n";
        ++legend;
      }
    }
    o << "</svg>\n";
    return o.str();
  }

 private:
  struct HLine {
    double y;
    std::string label, c;
  };
  struct BandSet {
    std::vector<Run> runs;
    std::map<std::string, std::string> colours;
    double y0, y1;
  };
  std::string title_, unit_;
  double t0_, t1_;
  int w_, h_;
  std::vector<Series> series_;
  std::vector<HLine> hlines_;
  std::vector<BandSet> band_sets_;
  double lo_ = 0, hi_ = 1;
  bool fixed_ = false;
};

void extend_run(std::vector<Run>& runs, double t, const std::string& label) {
  if (!runs.empty() && runs.back().label == label) {
    runs.back().t1 = t;
    return;
  }
  if (!runs.empty()) runs.back().t1 = t;
  runs.push_back({t, t, label});
}

}  // namespace

void downsample_minmax(const std::vector<double>& t, const std::vector<double>& v, std::size_t max_points,
                       std::vector<double>& t_out, std::vector<double>& v_out) {
  t_out.clear();
  v_out.clear();
  const std::size_t n = std::min(t.size(), v.size());
  if (n <= max_points || max_points < 4) {
    t_out.assign(t.begin(), t.begin() + static_cast<std::ptrdiff_t>(n));
    v_out.assign(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(n));
    return;
  }
  const std::size_t buckets = max_points / 2;
  for (std::size_t b = 0; b < buckets; ++b) {
    const std::size_t i0 = b * n / buckets, i1 = (b + 1) * n / buckets;
    std::size_t imin = i0, imax = i0;
    bool gap = false, any = false;
    for (std::size_t i = i0; i < i1; ++i) {
      if (!std::isfinite(v[i])) {
        gap = true;
        continue;
      }
      if (!any || v[i] < v[imin]) imin = i;
      if (!any || v[i] > v[imax]) imax = i;
      any = true;
    }
    if (!any) {
      t_out.push_back(t[i0]);
      v_out.push_back(kNaN);
      continue;
    }
    const std::size_t first = std::min(imin, imax), second = std::max(imin, imax);
    t_out.push_back(t[first]);
    v_out.push_back(v[first]);
    if (second != first) {
      t_out.push_back(t[second]);
      v_out.push_back(v[second]);
    }
    if (gap) {  // keep the break visible
      t_out.push_back(t[second]);
      v_out.push_back(kNaN);
    }
  }
}

std::string session_report_html(const std::vector<json>& records, const ValidationReport& rep, const ReportOptions& opt) {
  // ---- extract the series ----
  Series area{"dÂ/dt", colour(0), {}, {}}, clearance{"clearance", colour(0), {}, {}};
  std::vector<Series> d(4), cmd(rep.actuator_names.size());
  for (std::size_t k = 0; k < d.size(); ++k) d[k] = {"d̂" + std::to_string(k), colour(k), {}, {}};
  for (std::size_t k = 0; k < cmd.size(); ++k) cmd[k] = {rep.actuator_names[k], colour(k), {}, {}};
  std::vector<Run> modes, states;
  std::vector<std::pair<double, std::string>> events, intents;
  double t_first = std::numeric_limits<double>::infinity(), t_last = -t_first;
  std::string started;
  for (const json& r : records) {
    if (!r.is_object()) continue;
    const std::string k = r.value("k", std::string());
    if (k == "header") {
      started = r.value("started_utc", std::string());
      continue;
    }
    const double t = jnum(r, "t");
    if (!std::isfinite(t)) continue;
    if (k == "tick") {
      t_first = std::min(t_first, t);
      t_last = std::max(t_last, t);
      area.t.push_back(t);
      area.v.push_back(jnum(r, "area_rate"));
      clearance.t.push_back(t);
      clearance.v.push_back(jnum(r, "clearance_m") * 1e3);
      const auto dh = r.find("d_hat");
      for (std::size_t q = 0; q < d.size(); ++q) {
        d[q].t.push_back(t);
        d[q].v.push_back(dh != r.end() && dh->is_array() && q < dh->size() && (*dh)[q].is_number() ? (*dh)[q].get<double>() * 1e3 : kNaN);
      }
      const auto a = r.find("a");
      for (std::size_t q = 0; q < cmd.size(); ++q) {
        const double span = rep.actuator_max[q] - rep.actuator_min[q];
        double v = a != r.end() && a->is_array() && q < a->size() && (*a)[q].is_number() ? (*a)[q].get<double>() : kNaN;
        if (span > 0) v = (v - rep.actuator_min[q]) / span;
        cmd[q].t.push_back(t);
        cmd[q].v.push_back(v);
      }
      extend_run(modes, t, r.value("mode", std::string("?")));
      extend_run(states, t, r.value("state", std::string("?")));
    } else if (k == "event") {
      events.emplace_back(t, r.value("what", std::string("?")) + ": " + r.value("detail", std::string()));
    } else if (k == "intent") {
      intents.emplace_back(t, r.value("event", std::string("?")) + " " + r.value("mode", std::string()));
    }
  }
  if (!(t_first <= t_last)) t_first = 0.0, t_last = 1.0;
  const int W = opt.width_px;

  std::map<std::string, std::string> mode_colours, state_colours;
  for (const Run& r : modes)
    if (!mode_colours.count(r.label)) mode_colours[r.label] = colour(mode_colours.size() + 1);
  for (const Run& r : states) state_colours[r.label] = state_colour(r.label);

  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" << esc(opt.title) << "</title>\n<style>"
    << "body{font-family:sans-serif;margin:20px;color:#222;max-width:" << W + 40 << "px}"
    << "table{border-collapse:collapse;margin:8px 0}td,th{border:1px solid #ccc;padding:3px 8px;text-align:left;font-size:13px}"
    << "th{background:#f0f0f0}.bad{background:#ffd6d6;font-weight:bold}.ok{background:#dff5dc}"
    << ".banner{padding:10px 14px;font-size:18px;font-weight:bold;margin:10px 0}"
    << "svg{display:block;margin:6px 0}</style></head><body>\n";
  h << "<h1>" << esc(opt.title) << "</h1>\n";
  if (rep.clean())
    h << "<div class=\"banner ok\">No problems found: no collisions, margin, limit or speed violations" << (rep.truncated ? " (log truncated)" : "")
      << "</div>\n";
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
  count("transitions re-checked", rep.transitions, false);
  count("transition collisions", rep.transition_collisions, true);
  count("transition margin violations", rep.transition_margin_violations, true);
  count("transition limit violations", rep.transition_limit_violations, true);
  count("plans refused", rep.plans_refused, false);
  count("holds", rep.holds, false);
  count("holds replayed", rep.holds_checked, false);
  count("holds lost", rep.holds_lost, true);
  count("hold checks failed (service)", rep.hold_checks_failed, true);
  row("smallest clearance at a command", std::isfinite(rep.min_clearance_m) ? num(rep.min_clearance_m * 1e3, 4) + " mm"
                                                                             : "≥ margin everywhere");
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
    Plot p("Mode and supervisor state", "", t_first, t_last, W, 130);
    p.fixed_range(0.0, 2.0);
    p.bands(modes, mode_colours, 1.05, 2.0);
    p.bands(states, state_colours, 0.0, 0.95);
    h << p.svg(rep.marks, mp);
  }
  {
    Plot p("Area derivative dÂ/dt", "dÂ/dt", t_first, t_last, W, 200);
    p.add(area);
    p.hline(0.0, "0", "#888");
    h << p.svg(rep.marks, mp);
  }
  {
    Plot p("Finger distances d̂0…d̂3", "mm", t_first, t_last, W, 200);
    for (auto& s : d) p.add(s);
    h << p.svg(rep.marks, mp);
  }
  {
    Plot p("Clearance (service's lower bound) and the margin", "mm", t_first, t_last, W, 200);
    p.add(clearance);
    p.hline(rep.margin_m * 1e3, "margin " + num(rep.margin_m * 1e3, 3) + " mm", "#d62728");
    h << p.svg(rep.marks, mp);
  }
  {
    Plot p("Commands (fraction of each actuator's range)", "a / range", t_first, t_last, W, 200);
    for (auto& s : cmd) p.add(s);
    p.hline(0.0, "min", "#888");
    p.hline(1.0, "max", "#888");
    h << p.svg(rep.marks, mp);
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
  const std::string html = session_report_html(records, report, options);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw SessionLogError(path.string() + ": cannot write the report");
  out << html;
  out.close();
  if (!out) throw SessionLogError(path.string() + ": cannot write the report");
}

}  // namespace telegrasp
