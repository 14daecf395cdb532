#include "telegrasp/analysis/validate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "telegrasp/collision/collision_checker.hpp"
#include "telegrasp/model/loader.hpp"
#include "telegrasp/collision/independent_check.hpp"
#include "telegrasp/sim/hold.hpp"
#include "telegrasp/sim/sim_world.hpp"

namespace telegrasp {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string fmt(double v, int digits = 6) {
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

// Record access with errors that name SOURCE:LINE and the field.
struct Where {
  const ValidationOptions& o;
  std::string at(std::size_t i) const {
    const std::size_t line = i < o.record_lines.size() ? o.record_lines[i] : i + 1;
    return o.source + ":" + std::to_string(line);
  }
  [[noreturn]] void fail(std::size_t i, const std::string& kind, const std::string& field, const std::string& why) const {
    throw SessionLogError(at(i) + ": " + kind + "." + field + ": " + why);
  }
};

double number_or_nan(const json& v) { return v.is_number() ? v.get<double>() : kNaN; }

double get_number(const Where& w, std::size_t i, const json& r, const std::string& kind, const char* field) {
  const auto it = r.find(field);
  if (it == r.end() || !it->is_number()) w.fail(i, kind, field, "expected a number");
  return it->get<double>();
}

// An actuator vector: exactly n entries, numbers or null (null = not finite, e.g. a NaN the service logged).
void get_actuators(const Where& w, std::size_t i, const json& v, int n, const std::string& kind, const std::string& field,
                   Eigen::VectorXd& out) {
  if (!v.is_array()) w.fail(i, kind, field, "expected an array of " + std::to_string(n) + " actuator values");
  if (static_cast<int>(v.size()) != n)
    w.fail(i, kind, field, "expected " + std::to_string(n) + " actuator values (the hand's), got " + std::to_string(v.size()));
  out.resize(n);
  for (int k = 0; k < n; ++k) {
    const json& e = v[static_cast<std::size_t>(k)];
    if (!e.is_number() && !e.is_null())
      w.fail(i, kind, field + "[" + std::to_string(k) + "]", "expected a number");
    out[k] = number_or_nan(e);
  }
}

Pose get_pose(const Where& w, std::size_t i, const json& v, const std::string& field) {
  Pose X;
  if (!v.is_object()) w.fail(i, "header", field, "expected {\"p\": [3], \"R\": [9]}");
  const auto p = v.find("p");
  if (p == v.end() || !p->is_array() || p->size() != 3) w.fail(i, "header", field + ".p", "expected 3 numbers");
  for (int k = 0; k < 3; ++k) {
    const json& e = (*p)[static_cast<std::size_t>(k)];
    if (!e.is_number()) w.fail(i, "header", field + ".p", "expected 3 numbers");
    X.p[k] = e.get<double>();
  }
  const auto R = v.find("R");
  if (R != v.end()) {
    if (!R->is_array() || R->size() != 9) w.fail(i, "header", field + ".R", "expected 9 numbers (row-major)");
    for (int k = 0; k < 9; ++k) {
      const json& e = (*R)[static_cast<std::size_t>(k)];
      if (!e.is_number()) w.fail(i, "header", field + ".R", "expected 9 numbers (row-major)");
      X.R(k / 3, k % 3) = e.get<double>();
    }
    if (!((X.R.transpose() * X.R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-6) || X.R.determinant() < 0)
      w.fail(i, "header", field + ".R", "not a rotation matrix");
  }
  return X;
}

struct Tick {
  std::size_t record = 0;
  double t = 0.0;
  Eigen::VectorXd a;
  bool transition = false;
};

struct Interval {
  double t0, t1;
  bool overlaps(double a, double b) const { return t0 <= b && a <= t1; }
};

struct Hold {
  std::size_t record;
  std::string object, grasp;
  double t0, t1 = kInf;
  Eigen::VectorXd a;
};

struct HeaderObject {
  SimObject object;
  Pose X_BO;
};

// Collects problems: counts, the first N (runs of the same kind on consecutive ticks once) and marks.
class Problems {
 public:
  Problems(ValidationReport& r, const ValidationOptions& o) : r_(r), o_(o) {}
  // `seq`: the tick index for per-tick kinds (consecutive ticks of one kind form one run), else -1.
  void add(double t, const std::string& kind, const std::string& detail, long seq = -1) {
    ++r_.problems;
    auto& last = last_seq_[kind];
    const bool continues = seq >= 0 && last.first >= 0 && seq == last.first + 1;
    last.first = seq;
    if (continues) {
      if (last.second < r_.marks.size()) r_.marks[last.second].t_end = t;
      return;
    }
    if (r_.first_problems.size() < o_.max_first_problems) r_.first_problems.push_back({t, kind, detail, t});
    if (r_.marks.size() < o_.max_marks) {
      last.second = r_.marks.size();
      r_.marks.push_back({t, kind, {}, t});
    } else {
      last.second = std::numeric_limits<std::size_t>::max();
    }
  }

 private:
  ValidationReport& r_;
  const ValidationOptions& o_;
  std::map<std::string, std::pair<long, std::size_t>> last_seq_;
};

}  // namespace

HandModel load_session_hand(const json& header, const std::string& where, const std::string& robots_dir) {
  try {
    if (const auto it = header.find("actuation"); it != header.end()) {
      if (!it->is_string()) throw SessionLogError(where + ": header.actuation: expected a path string");
      const fs::path p = it->get<std::string>();
      if (!fs::exists(p)) throw SessionLogError(where + ": header.actuation: " + p.string() + ": no such actuation file");
      return load_hand(p);
    }
    const auto it = header.find("hand");
    if (it == header.end() || !it->is_string() || it->get_ref<const std::string&>().empty())
      throw SessionLogError(where + ": header.hand: expected a bundled hand name (or \"actuation\": path)");
    const std::string name = it->get<std::string>();
    const fs::path dir = robots_dir.empty() ? bundled_robots_dir() : fs::path(robots_dir);
    const fs::path file = dir / name / "actuation.yaml";
    if (name.find('/') != std::string::npos || name == "." || name == ".." || !fs::exists(file)) {
      std::string names;
      if (robots_dir.empty())
        for (const auto& n : bundled_robot_names()) names += (names.empty() ? "" : ", ") + n;
      throw SessionLogError(where + ": header.hand: unknown hand '" + name + "'" +
                            (names.empty() ? std::string() : " (bundled: " + names + ")"));
    }
    return load_hand(file);
  } catch (const ModelError& e) {
    throw SessionLogError(where + ": header: cannot load the hand: " + e.what());
  }
}

ValidationReport validate_session(const SessionLog& log, ValidationOptions options) {
  options.source = log.path.string();
  options.record_lines = log.record_lines;
  options.truncated = log.truncated;
  return validate_session(log.records, options);
}

ValidationReport validate_session(const std::vector<json>& records, const ValidationOptions& o) {
  const auto wall0 = std::chrono::steady_clock::now();
  const Where w{o};
  ValidationReport R;
  R.records = records.size();
  R.truncated = o.truncated;
  Problems P(R, o);

  // ---- header ----
  if (records.empty()) throw SessionLogError(o.source + ": no records (a session log starts with a header)");
  const json& header = records.front();
  if (!header.is_object() || header.value("k", std::string()) != "header")
    throw SessionLogError(w.at(0) + ": the first record is not a header (not a session log?)");
  if (header.value("format", std::string()) != kSessionFormat)
    w.fail(0, "header", "format", "expected \"" + std::string(kSessionFormat) + "\"");
  R.margin_m = get_number(w, 0, header, "header", "margin_m");
  if (!(R.margin_m >= 0.0 && R.margin_m < 0.1)) w.fail(0, "header", "margin_m", "expected a margin in [0, 0.1) m");
  R.hand_spec = header.contains("actuation") ? header["actuation"].dump() : header.value("hand", std::string());
  const HandModel model = load_session_hand(header, w.at(0), o.robots_dir);
  R.hand = model.name;
  const int na = model.num_actuators();
  for (const auto& act : model.actuators) {
    R.actuator_names.push_back(act.name);
    R.actuator_min.push_back(act.min);
    R.actuator_max.push_back(act.max);
  }

  std::map<std::string, HeaderObject> objects;
  if (const auto it = header.find("objects"); it != header.end() && !it->is_null()) {
    if (!it->is_array()) w.fail(0, "header", "objects", "expected an array");
    for (std::size_t k = 0; k < it->size(); ++k) {
      const json& ob = (*it)[k];
      const std::string f = "objects[" + std::to_string(k) + "]";
      if (!ob.is_object() || !ob.contains("name") || !ob["name"].is_string()) w.fail(0, "header", f + ".name", "expected a string");
      const std::string name = ob["name"].get<std::string>();
      const std::string shape = ob.value("shape", std::string());
      const double mass = ob.contains("mass") && ob["mass"].is_number() ? ob["mass"].get<double>() : 0.1;
      auto num = [&](const char* field) {
        if (!ob.contains(field) || !ob[field].is_number() || !(ob[field].get<double>() > 0))
          w.fail(0, "header", f + "." + field, "expected a positive number");
        return ob[field].get<double>();
      };
      HeaderObject h;
      if (shape == "cylinder") h.object = make_cylinder(name, num("radius"), num("length"), mass);
      else if (shape == "sphere") h.object = make_sphere(name, num("radius"), mass);
      else if (shape == "box") {
        const json& s = ob.contains("size") ? ob["size"] : json();
        if (!s.is_array() || s.size() != 3 || !s[0].is_number() || !s[1].is_number() || !s[2].is_number())
          w.fail(0, "header", f + ".size", "expected 3 positive numbers");
        h.object = make_box(name, Eigen::Vector3d(s[0].get<double>(), s[1].get<double>(), s[2].get<double>()), mass);
      } else {
        w.fail(0, "header", f + ".shape", "expected cylinder, sphere or box, got '" + shape + "'");
      }
      h.X_BO = ob.contains("X_BO") ? get_pose(w, 0, ob["X_BO"], f + ".X_BO") : Pose{};
      objects[name] = std::move(h);
    }
  }

  // ---- pass 1: collect ----
  std::vector<Tick> ticks;
  std::vector<Hold> holds;
  std::vector<Interval> transitions;
  std::vector<std::pair<std::size_t, double>> solved_plans;  // record, t
  for (std::size_t i = 1; i < records.size(); ++i) {
    const json& r = records[i];
    if (!r.is_object() || !r.contains("k") || !r["k"].is_string()) throw SessionLogError(w.at(i) + ": record without \"k\"");
    const std::string& k = r["k"].get_ref<const std::string&>();
    if (k == "header") throw SessionLogError(w.at(i) + ": a second header");
    if (k == "summary") continue;
    const double t = get_number(w, i, r, k, "t");
    if (k == "tick") {
      Tick tk;
      tk.record = i;
      tk.t = t;
      const auto a = r.find("a");
      if (a == r.end()) w.fail(i, k, "a", "missing");
      get_actuators(w, i, *a, na, k, "a", tk.a);
      if (const auto s = r.find("state"); s != r.end() && s->is_string()) tk.transition = s->get_ref<const std::string&>() == "transition";
      ticks.push_back(std::move(tk));
    } else if (k == "sample") {
      ++R.samples;
    } else if (k == "plan") {
      const std::string status = r.value("status", std::string());
      if (status == "solved") {
        solved_plans.emplace_back(i, t);
        double dur = 0.0;
        if (const auto ts = r.find("times_s"); ts != r.end() && ts->is_array() && !ts->empty() && ts->back().is_number())
          dur = std::max(0.0, ts->back().get<double>());
        transitions.push_back({t, t + dur});
      } else if (status == "refused") {
        ++R.plans_refused;
      } else {
        w.fail(i, k, "status", "expected \"solved\" or \"refused\"");
      }
    } else if (k == "hold") {
      const auto act = r.find("active");
      if (act == r.end() || !act->is_boolean()) w.fail(i, k, "active", "expected true or false");
      const std::string obj = r.value("object", std::string());
      if (act->get<bool>()) {
        Hold h;
        h.record = i;
        h.object = obj;
        h.grasp = r.value("grasp", std::string());
        h.t0 = t;
        if (const auto a = r.find("a"); a != r.end()) get_actuators(w, i, *a, na, k, "a", h.a);
        else w.fail(i, k, "a", "missing");
        holds.push_back(std::move(h));
      } else {
        for (auto it = holds.rbegin(); it != holds.rend(); ++it)
          if (it->object == obj && it->t1 == kInf) {
            it->t1 = t;
            break;
          }
      }
    } else if (k == "hold_check") {
      if (const auto h = r.find("held"); h != r.end() && h->is_boolean() && !h->get<bool>()) ++R.hold_checks_failed;
    } else if (k == "event") {
      ++R.events[r.value("what", std::string("?"))];
    }
    // intent, feedback and unknown kinds: nothing to check (forward compatible)
  }
  R.ticks = ticks.size();
  R.holds = holds.size();
  // Transition intervals from the ticks' state as well (runs of "transition").
  for (std::size_t j = 0; j < ticks.size();) {
    if (!ticks[j].transition) {
      ++j;
      continue;
    }
    const double t0 = ticks[j].t;
    while (j < ticks.size() && ticks[j].transition) ++j;
    transitions.push_back({t0, ticks[j - 1].t});
  }

  const AllowedCollisions allowed = compute_allowed_collisions(model);
  IndependentCollisionCheck check(model, allowed, R.margin_m);

  std::vector<double> range(static_cast<std::size_t>(na));
  for (int k = 0; k < na; ++k) {
    const auto& act = model.actuators[static_cast<std::size_t>(k)];
    range[static_cast<std::size_t>(k)] = std::max(act.max - act.min, 1e-12);
  }
  auto limit_problem = [&](const Eigen::VectorXd& a) -> std::string {
    for (int k = 0; k < na; ++k) {
      const auto& act = model.actuators[static_cast<std::size_t>(k)];
      const double tol = o.limit_tolerance * range[static_cast<std::size_t>(k)];
      if (!std::isfinite(a[k])) return act.name + " is not finite";
      if (a[k] < act.min - tol || a[k] > act.max + tol)
        return act.name + " = " + fmt(a[k]) + " " + act.unit + " outside [" + fmt(act.min) + ", " + fmt(act.max) + "]";
    }
    return {};
  };
  auto steps_between = [&](const Eigen::VectorXd& a0, const Eigen::VectorXd& a1) {
    double m = 0.0;
    for (int k = 0; k < na; ++k) m = std::max(m, std::abs(a1[k] - a0[k]) / range[static_cast<std::size_t>(k)]);
    return static_cast<int>(std::ceil(m / o.dense_step - 1e-12));
  };
  auto run_check = [&](const Eigen::VectorXd& a) {
    ++R.configurations_checked;
    return check.check(a);
  };
  auto pair_text = [&](const IndependentResult& c) {
    std::string text = check.pair_name(c.link_a, c.link_b);
    if (c.collision) {
      text += " interpenetrate";
    } else {
      text += ' ';
      text += fmt(c.min_distance_m * 1e3, 3);
      text += " mm apart";
    }
    return text;
  };
  // Densely along a0 → a1 (exclusive of both ends): the worst sample (collision beats margin).
  auto check_between = [&](const Eigen::VectorXd& a0, const Eigen::VectorXd& a1, int n, double& s_worst) {
    IndependentResult worst;
    s_worst = 0.0;
    Eigen::VectorXd a(na);
    for (int k = 1; k < n; ++k) {
      const double s = static_cast<double>(k) / n;
      a = a0 + s * (a1 - a0);
      const IndependentResult c = run_check(a);
      const bool better = (c.collision && !worst.collision) ||
                          (c.collision == worst.collision && c.min_distance_m < worst.min_distance_m);
      if (better) {
        worst = c;
        s_worst = s;
      }
      if (c.collision) break;
    }
    return worst;
  };

  // ---- pass 2: the commands ----
  R.min_clearance_m = kInf;
  const Tick* prev = nullptr;  // the last tick with a finite command
  IndependentResult prev_result;
  for (std::size_t j = 0; j < ticks.size(); ++j) {
    const Tick& tk = ticks[j];
    const long seq = static_cast<long>(j);
    ++R.commands;
    const std::string lim = limit_problem(tk.a);
    if (!lim.empty()) {
      ++R.limit_violations;
      P.add(tk.t, "limit", lim + " (" + w.at(tk.record) + ")", seq);
    }
    if (!tk.a.allFinite()) continue;
    // Continuity against the previous finite command.
    if (prev) {
      const double dt = tk.t - prev->t;
      if (dt < 0.0) {
        ++R.discontinuities;
        P.add(tk.t, "time", "time went back " + fmt(-dt * 1e3, 4) + " ms (" + w.at(tk.record) + ")", seq);
      } else {
        std::string jump;
        for (int k = 0; k < na && jump.empty(); ++k) {
          const auto& act = model.actuators[static_cast<std::size_t>(k)];
          const double allowed_step = act.max_speed * dt * (1.0 + o.speed_tolerance) + o.speed_tolerance_abs * range[static_cast<std::size_t>(k)];
          const double d = std::abs(tk.a[k] - prev->a[k]);
          if (d > allowed_step)
            jump = act.name + " moved " + fmt(d) + " " + act.unit + " in " + fmt(dt * 1e3, 4) + " ms (speed limit allows " +
                   fmt(act.max_speed * dt) + ")";
        }
        if (!jump.empty()) {
          ++R.discontinuities;
          P.add(tk.t, "discontinuity", jump + " (" + w.at(tk.record) + ")", seq);
        }
      }
    }
    // Collision at the command (the previous result reused for an identical command).
    const bool same = prev && prev->a == tk.a;
    const IndependentResult c = same ? prev_result : run_check(tk.a);
    R.min_clearance_m = std::min(R.min_clearance_m, c.collision ? 0.0 : c.min_distance_m);
    if (c.collision) {
      ++R.collisions;
      P.add(tk.t, "collision", pair_text(c) + " (" + w.at(tk.record) + ")", seq);
    } else if (c.margin_violation) {
      ++R.margin_violations;
      P.add(tk.t, "margin", pair_text(c) + ", margin " + fmt(R.margin_m * 1e3, 3) + " mm (" + w.at(tk.record) + ")", seq);
    }
    // The motion from the previous command, densely when it is more than a small step.
    if (prev && !same) {
      const int n = steps_between(prev->a, tk.a);
      if (n > 1) {
        double s = 0.0;
        const IndependentResult mid = check_between(prev->a, tk.a, n, s);
        const double t_mid = prev->t + s * (tk.t - prev->t);
        if (mid.collision && !c.collision && !prev_result.collision) {
          ++R.collisions;
          P.add(t_mid, "collision_between", pair_text(mid) + " between the commands at " + w.at(prev->record) + " and " + w.at(tk.record));
        } else if (mid.margin_violation && !c.collision && !c.margin_violation && !prev_result.collision &&
                   !prev_result.margin_violation) {
          ++R.margin_violations;
          P.add(t_mid, "margin_between", pair_text(mid) + " between the commands at " + w.at(prev->record) + " and " + w.at(tk.record));
        }
      }
    }
    prev = &tk;
    prev_result = c;
  }
  if (!ticks.empty()) R.duration_s = ticks.back().t - ticks.front().t;

  // ---- pass 3: the solved plans, densely along their waypoints ----
  for (const auto& [i, t] : solved_plans) {
    const json& r = records[i];
    const auto wp = r.find("waypoints");
    if (wp == r.end() || !wp->is_array()) w.fail(i, "plan", "waypoints", "expected an array of actuator vectors");
    std::vector<Eigen::VectorXd> pts(wp->size());
    for (std::size_t k = 0; k < wp->size(); ++k)
      get_actuators(w, i, (*wp)[k], na, "plan", "waypoints[" + std::to_string(k) + "]", pts[k]);
    ++R.transitions;
    const std::string what = r.value("from_mode", std::string("?")) + " → " + r.value("to_mode", std::string("?"));
    std::string lim;
    for (std::size_t k = 0; k < pts.size() && lim.empty(); ++k) {
      lim = limit_problem(pts[k]);
      if (!lim.empty()) lim = "waypoint " + std::to_string(k) + ": " + lim;
    }
    if (!lim.empty()) {
      ++R.transition_limit_violations;
      P.add(t, "transition_limit", what + ": " + lim + " (" + w.at(i) + ")");
      continue;
    }
    IndependentResult worst;
    std::size_t worst_seg = 0;
    for (std::size_t k = 0; k < pts.size() && !worst.collision; ++k) {
      const IndependentResult c = run_check(pts[k]);
      if ((c.collision && !worst.collision) || c.min_distance_m < worst.min_distance_m) worst = c, worst_seg = k;
      if (k + 1 < pts.size()) {
        const int n = steps_between(pts[k], pts[k + 1]);
        double s = 0.0;
        const IndependentResult mid = n > 1 ? check_between(pts[k], pts[k + 1], n, s) : IndependentResult{};
        if ((mid.collision && !worst.collision) || (!worst.collision && mid.min_distance_m < worst.min_distance_m))
          worst = mid, worst_seg = k;
      }
    }
    if (worst.collision) {
      ++R.transition_collisions;
      P.add(t, "transition_collision", what + ": " + pair_text(worst) + " at segment " + std::to_string(worst_seg) + " (" + w.at(i) + ")");
    } else if (worst.margin_violation) {
      ++R.transition_margin_violations;
      P.add(t, "transition_margin", what + ": " + pair_text(worst) + " at segment " + std::to_string(worst_seg) + " (" + w.at(i) + ")");
    }
  }

  // ---- pass 4: holds that overlap a transition, replayed in Bullet ----
  if (o.check_holds) {
    for (const Hold& h : holds) {
      double t_end = -kInf, t_begin = kInf;
      for (const Interval& iv : transitions)
        if (iv.overlaps(h.t0, h.t1)) {
          t_begin = std::min(t_begin, std::max(iv.t0, h.t0));
          t_end = std::max(t_end, std::min(iv.t1, h.t1));
        }
      if (!(t_end >= t_begin)) continue;
      const auto ob = objects.find(h.object);
      if (ob == objects.end()) w.fail(h.record, "hold", "object", "'" + h.object + "' is not among the header's objects");
      if (!h.a.allFinite()) w.fail(h.record, "hold", "a", "not finite");
      ++R.holds_checked;
      // The replay: the object fixed at its logged pose while the fingers close from the hand's home
      // to the hold's command, then released under gravity pulling it out of the hand (the approach
      // axis) and settled; then the commands of the ticks in the transition; then settled again.
      std::string verdict;
      try {
        SimWorld sim(model);
        sim.set_gravity(Eigen::Vector3d::Zero());
        const Eigen::VectorXd a_open = model.home_actuators();
        sim.reset_hand(a_open);
        const int obj = sim.add_object(ob->second.object, ob->second.X_BO);
        sim.set_object_guide(obj, false, false, false, false);
        const double dt = sim.options().time_step_s;
        double ramp_s = 0.0;
        for (int k = 0; k < na; ++k) {
          const double v = model.actuators[static_cast<std::size_t>(k)].max_speed;
          if (v > 0) ramp_s = std::max(ramp_s, std::abs(h.a[k] - a_open[k]) / v);
        }
        const int n_ramp = std::max(1, static_cast<int>(std::ceil(ramp_s / dt)));
        for (int k = 1; k <= n_ramp; ++k) {
          sim.command(a_open + (h.a - a_open) * (static_cast<double>(k) / n_ramp));
          sim.step();
        }
        const int n_settle = std::max(1, static_cast<int>(std::lround(o.hold_settle_s / dt)));
        sim.step(n_settle);
        sim.set_object_guide(obj, true, true, true, true);
        sim.set_gravity(9.81 * grasp_approach(model, h.a));
        sim.step(n_settle);
        const Pose X0 = sim.object_pose(obj);
        const Eigen::Vector3d c0 = sim.object_com(obj);
        // The ticks of the transition while holding, at the physics step.
        double sim_t = t_begin;
        for (const Tick& tk : ticks) {
          if (tk.t < t_begin || tk.t > t_end || !tk.a.allFinite()) continue;
          sim.command(tk.a);
          while (sim_t + dt <= tk.t) {
            sim.step();
            sim_t += dt;
          }
        }
        sim.step(n_settle);
        const Pose X1 = sim.object_pose(obj);
        const double slip = (sim.object_com(obj) - c0).norm();
        const double cosang = std::clamp(((X0.R.transpose() * X1.R).trace() - 1.0) / 2.0, -1.0, 1.0);
        const double rot = std::acos(cosang);
        if (!(slip <= o.hold_slip_limit_m) || !(rot <= o.hold_rotation_limit_rad))
          verdict = "slip " + fmt(slip * 1e3, 3) + " mm, rotation " + fmt(rot * 180.0 / M_PI, 3) + " deg";
      } catch (const ModelError& e) {
        verdict = std::string("replay failed: ") + e.what();
      }
      if (!verdict.empty()) {
        ++R.holds_lost;
        P.add(t_begin, "hold_lost", h.object + " (" + h.grasp + ") during the transition: " + verdict + " (" + w.at(h.record) + ")");
      }
    }
  }

  R.validation_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return R;
}

json ValidationReport::to_json() const {
  json j;
  j["hand"] = hand;
  j["margin_m"] = margin_m;
  j["duration_s"] = duration_s;
  j["records"] = records;
  j["ticks"] = ticks;
  j["samples"] = samples;
  j["commands"] = commands;
  j["configurations_checked"] = configurations_checked;
  j["collisions"] = collisions;
  j["margin_violations"] = margin_violations;
  j["limit_violations"] = limit_violations;
  j["discontinuities"] = discontinuities;
  j["transitions"] = transitions;
  j["transition_collisions"] = transition_collisions;
  j["transition_margin_violations"] = transition_margin_violations;
  j["transition_limit_violations"] = transition_limit_violations;
  j["plans_refused"] = plans_refused;
  j["holds"] = holds;
  j["holds_checked"] = holds_checked;
  j["holds_lost"] = holds_lost;
  j["hold_checks_failed"] = hold_checks_failed;
  j["truncated"] = truncated;
  j["min_clearance_m"] = std::isfinite(min_clearance_m) ? json(min_clearance_m) : json(nullptr);
  j["events"] = json::object();
  for (const auto& [k, n] : events) j["events"][k] = n;
  j["problems"] = problems;
  j["clean"] = clean();
  j["first_problems"] = json::array();
  for (const auto& p : first_problems) j["first_problems"].push_back({{"t", p.t}, {"kind", p.kind}, {"detail", p.detail}});
  j["validation_s"] = validation_s;
  return j;
}

std::string ValidationReport::to_text() const {
  std::ostringstream s;
  auto line = [&](const char* name, std::size_t n) {
    if (n > 0) s << "  " << name << ": " << n << "\n";
  };
  if (!clean()) {
    s << "*** PROBLEMS FOUND: " << problems << " ***\n";
    line("collisions", collisions);
    line("margin violations", margin_violations);
    line("limit violations", limit_violations);
    line("discontinuities", discontinuities);
    line("transition collisions", transition_collisions);
    line("transition margin violations", transition_margin_violations);
    line("transition limit violations", transition_limit_violations);
    line("holds lost", holds_lost);
    s << "first problems:\n";
    for (const auto& p : first_problems) s << "  t=" << fmt(p.t, 9) << " s  " << p.kind << ": " << p.detail << "\n";
  } else {
    s << "OK: no collisions, margin, limit or speed violations found\n";
  }
  s << "hand " << hand << ", margin " << fmt(margin_m * 1e3, 3) << " mm, " << fmt(duration_s, 6) << " s, " << records
    << " records (" << ticks << " ticks, " << samples << " samples)" << (truncated ? ", TRUNCATED (torn last record dropped)" : "")
    << "\n";
  s << "commands " << commands << ", configurations checked " << configurations_checked << ", transitions " << transitions
    << " (refused " << plans_refused << "), holds " << holds << " (replayed " << holds_checked << ", lost " << holds_lost << ")\n";
  if (std::isfinite(min_clearance_m)) s << "smallest clearance at a command: " << fmt(min_clearance_m * 1e3, 4) << " mm\n";
  if (!events.empty()) {
    s << "events:";
    for (const auto& [k, n] : events) s << " " << k << "×" << n;
    s << "\n";
  }
  s << "validated in " << fmt(validation_s, 3) << " s\n";
  return s.str();
}

}  // namespace telegrasp
