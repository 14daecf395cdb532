// The collision regression suite: corpus, metrics, golden comparison, sharding, merge, JUnit XML
// (see regress.hpp and docs/regress.md).
#include "telegrasp/regress/regress.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <limits>
#include <set>
#include <sstream>

#include "telegrasp/collision/collision_checker.hpp"
#include "telegrasp/intent/intent_detector.hpp"
#include "telegrasp/intent/intent_evaluation.hpp"
#include "telegrasp/pipeline/teleop_pipeline.hpp"
#include "telegrasp/operator/simulated_operator.hpp"
#include "telegrasp/mapping/mapper.hpp"
#include "telegrasp/model/loader.hpp"
#include "telegrasp/planning/mode_roadmap.hpp"
#include "telegrasp/planning/supervisor.hpp"
#include "telegrasp/planning/transition_planner.hpp"

namespace telegrasp {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr const char* kGoldenFormat = "telegrasp-regress-golden/1";
constexpr const char* kResultsFormat = "telegrasp-regress-results/1";
constexpr double kTick_s = 0.001;        // supervisor tick in the sessions (1 kHz)
constexpr double kSessionTail_s = 0.5;   // ticks after the last sample (the hand settles)
constexpr double kSpeedSlack = 1e-6;     // relative slack on the per-tick speed limit (rounding)
constexpr double kMarginSlack_m = 1e-9;  // distances are exact; this is rounding only

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string fmt(double v) {
  std::ostringstream s;
  s << std::setprecision(6) << v;
  return s.str();
}

std::string value_text(const json& v) {
  if (v.is_number()) return fmt(v.get<double>());
  if (v.is_string()) return "'" + v.get<std::string>() + "'";
  return v.dump();
}

double round_sig(double x, int digits) {
  if (x == 0.0 || !std::isfinite(x)) return x;
  std::ostringstream s;
  s << std::setprecision(digits) << x;
  return std::stod(s.str());
}

/// A non-negative decimal integer (digits only), or nullopt.
std::optional<long> parse_index(const std::string& s) {
  if (s.empty() || s.size() > 9) return std::nullopt;
  long v = 0;
  for (char ch : s) {
    if (ch < '0' || ch > '9') return std::nullopt;
    v = v * 10 + (ch - '0');
  }
  return v;
}

long env_integer(const EnvLookup& getenv, const char* name) {
  const char* v = getenv(name);
  const std::string s = v ? v : "";
  const auto n = parse_index(s);
  if (!n) throw RegressInputError(std::string(name) + ": expected a non-negative integer, got '" + s + "'");
  return *n;
}

bool env_set(const EnvLookup& getenv, const char* name) {
  const char* v = getenv(name);
  return v && *v;
}

std::string describe_shard(const ShardSpec& s) {
  return std::to_string(s.index) + "/" + std::to_string(s.count) + (s.source == "none" ? "" : " (from " + s.source + ")");
}

/// Normalised actuator-space distance between two configurations.
double normalised_distance(const HandModel& m, const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  double s = 0.0;
  for (int i = 0; i < m.num_actuators(); ++i) {
    const Actuator& act = m.actuators[static_cast<size_t>(i)];
    const double range = act.max - act.min;
    const double d = range > 0.0 ? (b[i] - a[i]) / range : 0.0;
    s += d * d;
  }
  return std::sqrt(s);
}

std::string xml_escape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char ch : s) {
    switch (ch) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      case '\n': out += "&#10;"; break;
      case '\t': out += "&#9;"; break;
      default:
        if (static_cast<unsigned char>(ch) < 0x20) out += ' ';  // not allowed in XML 1.0
        else out += ch;
    }
  }
  return out;
}

std::string join(const std::vector<std::string>& v, const std::string& sep, size_t max_items = 0) {
  std::string out;
  for (size_t i = 0; i < v.size(); ++i) {
    if (max_items > 0 && i == max_items) {
      out += sep + "... (" + std::to_string(v.size() - max_items) + " more)";
      break;
    }
    out += (i ? sep : "") + v[i];
  }
  return out;
}

// ---- JSON access with errors naming the file and field ----

const json& field(const json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) throw RegressInputError(where + ": missing field '" + key + "'");
  return j.at(key);
}

double number_field(const json& j, const char* key, const std::string& where) {
  const json& v = field(j, key, where);
  if (!v.is_number()) throw RegressInputError(where + "." + key + ": expected a number, got " + v.dump());
  return v.get<double>();
}

std::string string_field(const json& j, const char* key, const std::string& where) {
  const json& v = field(j, key, where);
  if (!v.is_string()) throw RegressInputError(where + "." + key + ": expected a string, got " + v.dump());
  return v.get<std::string>();
}

json read_json_file(const fs::path& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw RegressInputError(what + " " + path.string() + ": cannot open");
  try {
    return json::parse(in);
  } catch (const json::parse_error& e) {
    throw RegressInputError(what + " " + path.string() + ": not valid JSON: " + e.what());
  }
}

}  // namespace

// ---- sharding ----

ShardSpec parse_shard(const std::string& text, const std::string& what) {
  const auto slash = text.find('/');
  const auto i = slash == std::string::npos ? std::nullopt : parse_index(text.substr(0, slash));
  const auto n = slash == std::string::npos ? std::nullopt : parse_index(text.substr(slash + 1));
  if (!i || !n) throw RegressInputError(what + ": expected I/N (0-based shard I of N, e.g. 0/4), got '" + text + "'");
  if (*n < 1) throw RegressInputError(what + ": the shard count N must be at least 1, got '" + text + "'");
  if (*i >= *n) throw RegressInputError(what + ": the shard index I must be below N (0-based), got '" + text + "'");
  return ShardSpec{static_cast<int>(*i), static_cast<int>(*n), what};
}

std::optional<ShardSpec> shard_from_env(const EnvLookup& getenv) {
  if (env_set(getenv, "SLURM_ARRAY_TASK_ID")) {
    const long id = env_integer(getenv, "SLURM_ARRAY_TASK_ID");
    long index = id, count = 0;
    const long step = env_set(getenv, "SLURM_ARRAY_TASK_STEP") ? env_integer(getenv, "SLURM_ARRAY_TASK_STEP") : 1;
    if (step < 1) throw RegressInputError("SLURM_ARRAY_TASK_STEP: expected at least 1, got " + std::to_string(step));
    const bool have_min = env_set(getenv, "SLURM_ARRAY_TASK_MIN");
    const long min = have_min ? env_integer(getenv, "SLURM_ARRAY_TASK_MIN") : 0;
    if (id < min) throw RegressInputError("SLURM_ARRAY_TASK_ID " + std::to_string(id) + " is below SLURM_ARRAY_TASK_MIN " + std::to_string(min));
    if ((id - min) % step != 0)
      throw RegressInputError("SLURM_ARRAY_TASK_ID " + std::to_string(id) + " is not on the array's step " + std::to_string(step) +
                              " from SLURM_ARRAY_TASK_MIN " + std::to_string(min));
    index = (id - min) / step;
    if (env_set(getenv, "SLURM_ARRAY_TASK_COUNT")) {
      count = env_integer(getenv, "SLURM_ARRAY_TASK_COUNT");
    } else if (have_min && env_set(getenv, "SLURM_ARRAY_TASK_MAX")) {
      const long max = env_integer(getenv, "SLURM_ARRAY_TASK_MAX");
      if (max < min) throw RegressInputError("SLURM_ARRAY_TASK_MAX " + std::to_string(max) + " is below SLURM_ARRAY_TASK_MIN");
      count = (max - min) / step + 1;
    } else {
      throw RegressInputError(
          "SLURM_ARRAY_TASK_ID is set but neither SLURM_ARRAY_TASK_COUNT nor SLURM_ARRAY_TASK_MIN/MAX: cannot tell the shard count "
          "(give --shard I/N)");
    }
    if (count < 1 || index >= count)
      throw RegressInputError("SLURM_ARRAY_TASK_ID " + std::to_string(id) + ": shard index " + std::to_string(index) +
                              " is not below the array's task count " + std::to_string(count) +
                              " (a sparse --array list? give --shard I/N)");
    return ShardSpec{static_cast<int>(index), static_cast<int>(count), "SLURM_ARRAY_TASK_ID"};
  }
  if (env_set(getenv, "JOB_COMPLETION_INDEX")) {
    const long index = env_integer(getenv, "JOB_COMPLETION_INDEX");
    if (!env_set(getenv, "TELEGRASP_SHARD_COUNT"))
      throw RegressInputError(
          "JOB_COMPLETION_INDEX is set but TELEGRASP_SHARD_COUNT is not: Kubernetes does not inject the completion count; set "
          "TELEGRASP_SHARD_COUNT to the Job's spec.completions (or give --shard I/N)");
    const long count = env_integer(getenv, "TELEGRASP_SHARD_COUNT");
    if (count < 1) throw RegressInputError("TELEGRASP_SHARD_COUNT: expected at least 1, got 0");
    if (index >= count)
      throw RegressInputError("JOB_COMPLETION_INDEX " + std::to_string(index) + " is not below TELEGRASP_SHARD_COUNT " +
                              std::to_string(count));
    return ShardSpec{static_cast<int>(index), static_cast<int>(count), "JOB_COMPLETION_INDEX"};
  }
  return std::nullopt;
}

// ---- tolerances ----

json Tolerance::to_json() const {
  if (kind == "exact") return "exact";
  if (kind == "abs") return json{{"abs", abs}};
  return json{{"rel", rel}, {"abs", abs}};
}

Tolerance Tolerance::from_json(const json& j, const std::string& where) {
  Tolerance t;
  if (j.is_string()) {
    if (j.get<std::string>() != "exact") throw RegressInputError(where + ": expected \"exact\" or {\"abs\": x} or {\"rel\": r, \"abs\": x}, got " + j.dump());
    return t;
  }
  if (!j.is_object()) throw RegressInputError(where + ": expected \"exact\" or {\"abs\": x} or {\"rel\": r, \"abs\": x}, got " + j.dump());
  for (const auto& [k, v] : j.items())
    if (k != "abs" && k != "rel") throw RegressInputError(where + ": unknown field '" + k + "' (expected abs, rel)");
  t.abs = j.contains("abs") ? number_field(j, "abs", where) : 0.0;
  t.rel = j.contains("rel") ? number_field(j, "rel", where) : 0.0;
  if (!(t.abs >= 0.0) || !(t.rel >= 0.0) || !std::isfinite(t.abs) || !std::isfinite(t.rel))
    throw RegressInputError(where + ": tolerances must be finite and non-negative, got " + j.dump());
  t.kind = j.contains("rel") ? "rel" : "abs";
  return t;
}

std::string Tolerance::describe() const {
  if (kind == "exact") return "exact";
  if (kind == "abs") return "±" + fmt(abs);
  return "±" + fmt(rel * 100.0) + "% (at least ±" + fmt(abs) + ")";
}

Tolerance default_tolerance(const std::string& metric) {
  auto abs_tol = [](double a) { return Tolerance{"abs", a, 0.0}; };
  auto rel_tol = [](double r, double a) { return Tolerance{"rel", a, r}; };
  if (metric == "min_clearance_m" || metric.rfind("link_clearance_m.", 0) == 0) return abs_tol(0.0003);  // ± 0.3 mm
  if (metric == "duration_s") return rel_tol(0.10, 0.005);             // ± 10 %, at least ± 5 ms
  if (metric == "path_length") return rel_tol(0.10, 0.005);            // ± 10 %, at least ± 0.005
  if (metric == "waypoints") return abs_tol(1.0);
  if (metric == "max_step_ratio") return abs_tol(0.02);
  if (metric.rfind("grasps_", 0) == 0 || metric == "modes_correct") return abs_tol(1.0);
  if (metric.rfind("transitions_", 0) == 0) return abs_tol(1.0);
  return Tolerance{};  // status, dense_collisions, collisions, margin_violations: exact
}

std::string tolerance_key(const std::string& metric) {
  const auto dot = metric.find('.');
  return dot == std::string::npos ? metric : metric.substr(0, dot) + ".*";
}

// ---- verdicts ----

std::vector<std::string> check_invariants(const CaseResult& r) {
  std::vector<std::string> out;
  const json& m = r.metrics;
  auto num = [&](const char* k) { return m.contains(k) && m[k].is_number() ? m[k].get<double>() : 0.0; };
  if (r.part == "pairs" && m.value("status", "") == "solved") {
    if (num("dense_collisions") > 0)
      out.push_back("invariant: dense_collisions: " + fmt(num("dense_collisions")) + " samples of the solved path in collision (must be 0)");
    if (m.contains("min_clearance_m") && m.contains("margin_m") && num("min_clearance_m") < num("margin_m") - kMarginSlack_m)
      out.push_back("invariant: min_clearance_m: " + fmt(num("min_clearance_m")) + " m on the dense re-check, below the margin " +
                    fmt(num("margin_m")) + " m the planner guarantees");
  }
  if (r.part == "sessions") {
    if (num("collisions") > 0) out.push_back("invariant: collisions: " + fmt(num("collisions")) + " emitted commands in collision (must be 0)");
    if (num("margin_violations") > 0)
      out.push_back("invariant: margin_violations: " + fmt(num("margin_violations")) + " emitted commands within the margin (must be 0)");
    if (num("max_step_ratio") > 1.0 + kSpeedSlack)
      out.push_back("invariant: max_step_ratio: " + fmt(num("max_step_ratio")) + " (a per-tick step beyond the speed limit; must be ≤ 1)");
  }
  return out;
}

const json* golden_case(const json& golden, const std::string& id) {
  if (!golden.contains("cases")) return nullptr;
  const json& cases = golden["cases"];
  const auto it = cases.find(id);
  return it == cases.end() ? nullptr : &*it;
}

void compare(CaseResult& r, const json* g) {
  r.failures.clear();
  if (!r.error.empty()) return;
  if (g && (!g->is_object() || !g->contains("metrics") || !(*g)["metrics"].is_object())) {
    r.failures.push_back("golden entry for " + r.id + " has no metrics object");
  } else if (g) {
    const json& expected = (*g)["metrics"];
    const json& tolerances = g->contains("tolerances") ? (*g)["tolerances"] : json::object();
    auto one = [&](const std::string& name) -> std::optional<std::string> {
      const json& e = expected[name];
      if (!r.metrics.contains(name))
        return name + ": expected " + value_text(e) + ", got nothing (the case no longer reports it)";
      const json& got = r.metrics[name];
      const std::string key = tolerances.contains(name) ? name : tolerance_key(name);
      const Tolerance tol = tolerances.contains(key) ? Tolerance::from_json(tolerances[key], "golden " + r.id + ".tolerances." + key)
                                                     : default_tolerance(name);
      bool ok = false;
      if (e.is_number() && got.is_number()) {
        const double x = e.get<double>(), y = got.get<double>();
        const double allowed = tol.kind == "exact" ? 0.0 : tol.kind == "abs" ? tol.abs : std::max(tol.abs, tol.rel * std::abs(x));
        ok = std::isfinite(y) && std::abs(y - x) <= allowed * (1.0 + 1e-12) + 1e-15;
        if (!ok)
          return name + ": expected " + value_text(e) + ", got " + value_text(got) + " (off by " + fmt(y - x) + "), tolerance " + tol.describe();
      } else {
        ok = e == got;
      }
      if (ok) return std::nullopt;
      return name + ": expected " + value_text(e) + ", got " + value_text(got) + ", tolerance " + tol.describe();
    };
    // A changed status makes the other metrics meaningless: report it alone.
    if (expected.contains("status")) {
      if (auto f = one("status")) {
        r.failures.push_back(*f + (r.detail.empty() ? "" : " (" + r.detail + ")"));
        for (auto& inv : check_invariants(r)) r.failures.push_back(inv);
        return;
      }
    }
    for (const auto& [name, value] : expected.items()) {
      (void)value;
      if (name == "status") continue;
      if (auto f = one(name)) r.failures.push_back(*f);
    }
  } else {
    r.failures.push_back("no golden entry for " + r.id + " (a new case? regenerate with telegrasp regress --update-golden)");
  }
  for (auto& inv : check_invariants(r)) r.failures.push_back(inv);
}

int RegressReport::failed() const {
  return static_cast<int>(std::count_if(cases.begin(), cases.end(), [](const CaseResult& c) { return c.error.empty() && !c.failures.empty(); }));
}
int RegressReport::errors() const {
  return static_cast<int>(std::count_if(cases.begin(), cases.end(), [](const CaseResult& c) { return !c.error.empty(); }));
}

// ---- the runner ----

struct RegressRunner::Hand {
  std::string name;
  std::shared_ptr<const HandModel> model;
  std::unique_ptr<AllowedCollisions> acm;
  std::unique_ptr<TransitionPlanner> planner;
  std::unique_ptr<ModeRoadmap> roadmap;
  // The re-checks' checker: its own instance (the planner owns one), though answers depend only on the
  // configuration, never on what was asked before; its link_clearances give the per-link metrics.
  std::unique_ptr<CollisionChecker> verify;
  double load_s = 0.0, setup_s = 0.0;
  bool ready = false;
};

RegressRunner::RegressRunner(const RegressOptions& options) : options_(options) {
  if (options_.dense_samples < 100) throw RegressInputError("dense_samples: expected at least 100, got " + std::to_string(options_.dense_samples));
  if (options_.session_seeds < 0 || options_.session_seeds > 1000)
    throw RegressInputError("--seeds: expected 0..1000, got " + std::to_string(options_.session_seeds));
  if (options_.session_gestures < 1 || options_.session_gestures > 100)
    throw RegressInputError("session_gestures: expected 1..100, got " + std::to_string(options_.session_gestures));
  if (!(options_.margin_m >= 0.0 && options_.margin_m <= 0.1)) throw RegressInputError("margin: expected 0..0.1 m");
}

RegressRunner::~RegressRunner() = default;

json RegressRunner::options_json() const {
  return json{{"session_gestures", options_.session_gestures}, {"margin_m", options_.margin_m}, {"dense_samples", options_.dense_samples}};
}

void RegressRunner::load_hands() {
  if (loaded_) return;
  const fs::path dir = options_.robots_dir ? *options_.robots_dir : bundled_robots_dir();
  std::set<std::string> seen;
  for (const std::string& r : options_.robots) {
    const auto t0 = Clock::now();
    auto h = std::make_unique<Hand>();
    const fs::path bundled = dir / r / "actuation.yaml";
    if (r.find('/') == std::string::npos && fs::exists(bundled)) h->model = std::make_shared<const HandModel>(load_hand(bundled));
    else h->model = std::make_shared<const HandModel>(load_robot(r, std::nullopt));
    h->name = h->model->name;
    h->load_s = seconds_since(t0);
    if (!seen.insert(h->name).second) continue;  // the same hand given twice
    if (h->model->modes.empty()) throw RegressInputError("--robot " + r + ": the hand declares no modes (nothing to regress)");
    hands_.push_back(std::move(h));
  }
  for (size_t hi = 0; hi < hands_.size(); ++hi) {
    const Hand& h = *hands_[hi];
    const HandModel& m = (*h.model);
    auto add = [&](RegressCase c) {
      c.index = static_cast<int>(corpus_.size());
      c.hand = h.name;
      c.hand_index = static_cast<int>(hi);
      corpus_.push_back(std::move(c));
    };
    if (options_.pairs)
      for (size_t a = 0; a < m.modes.size(); ++a)
        for (const bool closed : {false, true})
          for (size_t b = 0; b < m.modes.size(); ++b) {
            if (a == b && !closed) continue;
            RegressCase c;
            c.part = "pairs";
            c.from_mode = static_cast<int>(a);
            c.to_mode = static_cast<int>(b);
            c.from_closed = closed;
            c.id = "pairs/" + h.name + "/" + m.modes[a].name + (closed ? ".closed" : ".ready") + "->" + m.modes[b].name + ".ready";
            add(c);
          }
    for (int k = 1; k <= options_.session_seeds; ++k) {
      RegressCase c;
      c.part = "sessions";
      c.seed = static_cast<std::uint64_t>(k);
      c.id = "sessions/" + h.name + "/seed" + std::to_string(k);
      add(c);
    }
  }
  loaded_ = true;
}

const std::vector<RegressCase>& RegressRunner::corpus() {
  load_hands();
  return corpus_;
}

std::vector<RegressCase> RegressRunner::shard(const ShardSpec& s) {
  std::vector<RegressCase> out;
  for (const RegressCase& c : corpus())
    if (c.index % s.count == s.index) out.push_back(c);
  return out;
}

RegressRunner::Hand& RegressRunner::hand(int index) {
  load_hands();
  Hand& h = *hands_.at(static_cast<size_t>(index));
  if (!h.ready) {
    const auto t0 = Clock::now();
    h.acm = std::make_unique<AllowedCollisions>(compute_allowed_collisions((*h.model)));
    PlanOptions po;
    po.margin_m = options_.margin_m;
    h.planner = std::make_unique<TransitionPlanner>((*h.model), *h.acm, po);
    h.roadmap = std::make_unique<ModeRoadmap>(*h.planner);
    h.verify = std::make_unique<CollisionChecker>((*h.model), *h.acm);
    h.setup_s = h.load_s + seconds_since(t0);
    h.ready = true;
  }
  return h;
}

std::map<std::string, double> RegressRunner::setup_times() const {
  std::map<std::string, double> out;
  for (const auto& h : hands_)
    if (h->ready) out[h->name] = h->setup_s;
  return out;
}

CaseResult RegressRunner::run_pair(Hand& h, const RegressCase& c) {
  CaseResult r;
  const HandModel& m = (*h.model);
  const Eigen::VectorXd from = c.from_closed ? h.roadmap->closed(c.from_mode) : h.roadmap->ready(c.from_mode);
  const Eigen::VectorXd to = h.roadmap->ready(c.to_mode);
  const PlanResult p = h.roadmap->transition(from, to);
  const bool solved = p.status == PlanResult::Status::kSolved;
  r.metrics["status"] = solved ? "solved" : "refused";
  r.detail = p.reason;
  if (!solved) return r;
  const Trajectory& t = p.trajectory;
  double length = 0.0, min_clear = std::numeric_limits<double>::infinity();
  int collisions = 0;
  const int n = options_.dense_samples;
  CollisionChecker& cc = *h.verify;
  // Per link: the smallest distance over the pairs involving it, over the samples (+inf: no tested pair).
  std::vector<double> link_clear(m.links.size(), std::numeric_limits<double>::infinity());
  std::vector<LinkClearance> per_link;
  auto sample = [&](const Eigen::VectorXd& a) {
    cc.set_configuration(a);
    const CollisionQuery q = cc.query(0.0);
    min_clear = std::min(min_clear, q.min_distance_m);
    collisions += q.collision || q.min_distance_m <= 0.0;
    cc.link_clearances(per_link);
    for (size_t l = 0; l < per_link.size(); ++l) link_clear[l] = std::min(link_clear[l], per_link[l].min_distance_m);
  };
  Eigen::VectorXd a(m.num_actuators());
  for (size_t k = 0; k + 1 < t.waypoints.size(); ++k) {
    const Eigen::VectorXd& w0 = t.waypoints[k];
    const Eigen::VectorXd& w1 = t.waypoints[k + 1];
    length += normalised_distance(m, w0, w1);
    for (int j = 0; j <= n; ++j) {
      if (k > 0 && j == 0) continue;  // the previous segment's last sample
      a = w0 + (w1 - w0) * (static_cast<double>(j) / n);
      sample(a);
    }
  }
  if (t.waypoints.size() == 1) sample(t.waypoints[0]);  // start = goal
  for (size_t l = 0; l < link_clear.size(); ++l)
    if (std::isfinite(link_clear[l])) r.metrics["link_clearance_m." + m.links[l].name] = link_clear[l];
  r.metrics["duration_s"] = t.duration();
  r.metrics["path_length"] = length;
  r.metrics["min_clearance_m"] = std::isfinite(min_clear) ? min_clear : 0.0;
  r.metrics["waypoints"] = static_cast<int>(t.waypoints.size());
  r.metrics["dense_collisions"] = collisions;
  r.metrics["margin_m"] = options_.margin_m;
  return r;
}

CaseResult RegressRunner::run_session(Hand& h, const RegressCase& c) {
  CaseResult r;
  const HandModel& m = (*h.model);
  if (!human_) {
    const fs::path dir = options_.robots_dir ? *options_.robots_dir : bundled_robots_dir();
    const fs::path p = dir / "human_hand" / "actuation.yaml";
    human_ = std::make_unique<HandModel>(fs::exists(p) ? load_hand(p) : load_robot("human_hand", std::nullopt));
  }
  const HandModel& human = *human_;
  const OperatorProfile profile = OperatorProfile::draw(c.seed);
  Rng rng(c.seed);
  const std::vector<ControlMode> script = SimulatedOperator::balanced_script(options_.session_gestures, rng);
  SimulatedOperator op(human, profile, script);
  const std::vector<OperatorSample> samples = op.generate();
  if (samples.empty()) throw std::runtime_error("the simulated operator produced no samples");

  // The teleoperation pipeline `telegrasp run` ticks (here without a hand to watch or feedback). It
  // builds its own planner and roadmap; repeatability does not rest on that: collision answers depend
  // only on the configuration, never on the cases checked before in this process.
  PipelineOptions po;
  po.supervisor.margin_m = options_.margin_m;
  po.watch_hand = false;
  TeleopPipeline pipeline(h.model, *h.acm, po);
  const int basic = pipeline.mapper().hand_mode(ControlMode::kBasic);
  const double t0 = samples.front().t;
  if (!pipeline.reset(pipeline.roadmap()->ready(basic), t0))
    throw std::runtime_error("the supervisor refused to start at mode " + m.modes[static_cast<size_t>(basic)].name + "'s ready configuration");
  std::vector<IntentEvent> detected;
  CollisionChecker& cc = *h.verify;
  Eigen::VectorXd prev = pipeline.command();
  double min_clear = std::numeric_limits<double>::infinity(), max_ratio = 0.0;
  int planned = 0, refused = 0, collisions = 0, margin_violations = 0;
  long ticks = 0;
  size_t next = 0;
  double t_prev = t0;
  const double t_end = samples.back().t + kSessionTail_s;
  for (long k = 1;; ++k) {
    const double t = t0 + static_cast<double>(k) * kTick_s;
    if (t > t_end) break;
    const size_t first = next;
    while (next < samples.size() && samples[next].t <= t) ++next;
    PipelineInput in;
    in.t = t;
    in.samples = std::span<const OperatorSample>(samples.data() + first, next - first);
    const PipelineStep& out = pipeline.step(in);
    for (int e = 0; e < out.num_intent_events; ++e)
      if (out.intent_events[static_cast<size_t>(e)].kind == IntentEvent::Kind::kGraspStart) detected.push_back(out.intent_events[static_cast<size_t>(e)]);
    ++ticks;
    planned += out.planned && !out.plan_failed;
    refused += out.plan_failed;
    const Eigen::VectorXd& cmd = pipeline.command();
    const double dt = t - t_prev;
    for (int i = 0; i < m.num_actuators(); ++i) {
      const double limit = m.actuators[static_cast<size_t>(i)].max_speed * dt;
      if (limit > 0.0) max_ratio = std::max(max_ratio, std::abs(cmd[i] - prev[i]) / limit);
    }
    cc.set_configuration(cmd);
    const CollisionQuery q = cc.query(0.0);
    min_clear = std::min(min_clear, q.min_distance_m);
    collisions += q.collision || q.min_distance_m <= 0.0;
    margin_violations += q.min_distance_m < options_.margin_m - kMarginSlack_m;
    prev = cmd;
    t_prev = t;
  }
  // Detected grasps against the script: the rule `telegrasp run` and intent-eval use (score_grasps).
  const std::vector<GestureLabel>& labels = op.labels();
  const GraspScore score = score_grasps(detected, labels);
  const int matched = score.matched, correct = score.correct;
  r.metrics["grasps_detected"] = static_cast<int>(detected.size());
  r.metrics["grasps_matched"] = matched;
  r.metrics["modes_correct"] = correct;
  r.metrics["grasps_spurious"] = static_cast<int>(detected.size()) - matched;
  r.metrics["grasps_missed"] = static_cast<int>(labels.size()) - matched;
  r.metrics["transitions_planned"] = planned;
  r.metrics["transitions_refused"] = refused;
  r.metrics["min_clearance_m"] = std::isfinite(min_clear) ? min_clear : 0.0;
  r.metrics["max_step_ratio"] = max_ratio;
  r.metrics["collisions"] = collisions;
  r.metrics["margin_violations"] = margin_violations;
  r.detail = std::to_string(labels.size()) + " gestures, " + std::to_string(samples.size()) + " samples, " + std::to_string(ticks) + " ticks";
  return r;
}

CaseResult RegressRunner::run_case(const RegressCase& c) {
  CaseResult r;
  try {
    Hand& h = hand(c.hand_index);  // set-up outside the case's time
    const auto t0 = Clock::now();
    r = c.part == "pairs" ? run_pair(h, c) : run_session(h, c);
    r.time_s = seconds_since(t0);
  } catch (const std::exception& e) {
    r.error = e.what();
  }
  r.id = c.id;
  r.hand = c.hand;
  r.part = c.part;
  r.index = c.index;
  return r;
}

RegressReport RegressRunner::run(const ShardSpec& s, const json* golden) {
  const auto t0 = Clock::now();
  RegressReport rep;
  rep.shard = s;
  rep.corpus_size = static_cast<int>(corpus().size());
  rep.options = options_json();
  for (const RegressCase& c : shard(s)) {
    CaseResult r = run_case(c);
    if (golden) compare(r, golden_case(*golden, r.id));
    else r.failures = check_invariants(r);
    rep.cases.push_back(std::move(r));
  }
  rep.setup_time_s = setup_times();
  rep.wall_time_s = seconds_since(t0);
  return rep;
}

// ---- golden file ----

fs::path default_golden_path() {
  if (const char* env = std::getenv("TELEGRASP_REGRESS_GOLDEN"); env && *env) return fs::path(env);
  fs::path robots = bundled_robots_dir();
  if (!robots.has_filename()) robots = robots.parent_path();  // "…/robots/"
  return robots.parent_path() / "regress" / "golden.json";
}

json load_golden(const fs::path& path) {
  const std::string where = "golden file " + path.string();
  json g = read_json_file(path, "golden file");
  if (!g.is_object()) throw RegressInputError(where + ": expected a JSON object");
  if (string_field(g, "format", where) != kGoldenFormat)
    throw RegressInputError(where + ".format: expected '" + std::string(kGoldenFormat) + "', got '" + g["format"].get<std::string>() + "'");
  const json& cases = field(g, "cases", where);
  if (!cases.is_object()) throw RegressInputError(where + ".cases: expected an object keyed by case id");
  for (const auto& [id, entry] : cases.items()) {
    const std::string w = where + ": cases['" + id + "']";
    const json& metrics = field(entry, "metrics", w);
    if (!metrics.is_object() || metrics.empty()) throw RegressInputError(w + ".metrics: expected a non-empty object");
    for (const auto& [name, v] : metrics.items())
      if (!v.is_number() && !v.is_string()) throw RegressInputError(w + ".metrics." + name + ": expected a number or a string, got " + v.dump());
    if (entry.contains("tolerances")) {
      const json& tol = entry["tolerances"];
      if (!tol.is_object()) throw RegressInputError(w + ".tolerances: expected an object");
      for (const auto& [name, t] : tol.items()) {
        const bool pattern = name.size() > 2 && name.compare(name.size() - 2, 2, ".*") == 0;
        bool known = metrics.contains(name);
        for (const auto& [m, v] : metrics.items()) {
          (void)v;
          known = known || (pattern && tolerance_key(m) == name);
        }
        if (!known) throw RegressInputError(w + ".tolerances." + name + ": no such metric in the entry");
        (void)Tolerance::from_json(t, w + ".tolerances." + name);
      }
    }
  }
  return g;
}

void check_golden_options(const json& golden, const json& options, const std::string& where) {
  if (!golden.contains("options")) return;
  const json& g = golden["options"];
  for (const auto& [k, v] : options.items())
    if (g.contains(k) && g[k] != v)
      throw RegressInputError(where + ".options." + k + ": the golden results were made with " + g[k].dump() + ", this run uses " + v.dump() +
                              " (regenerate with --update-golden)");
}

json make_golden(const RegressReport& report) {
  json cases = json::object();
  for (const CaseResult& c : report.cases) {
    if (!c.error.empty()) continue;
    json metrics = json::object(), tol = json::object();
    for (const auto& [name, v] : c.metrics.items()) {
      if (name == "margin_m") continue;  // an input, kept for the invariant
      metrics[name] = v.is_number_float() ? json(round_sig(v.get<double>(), 9)) : v;
      tol[tolerance_key(name)] = default_tolerance(name).to_json();
    }
    cases[c.id] = {{"metrics", metrics}, {"tolerances", tol}};
  }
  return json{{"format", kGoldenFormat},
              {"generated_by", "telegrasp regress --update-golden"},
              {"options", report.options},
              {"corpus_size", report.corpus_size},
              {"cases", cases}};
}

std::string golden_text(const json& golden) {
  nlohmann::ordered_json out;
  for (const char* k : {"format", "generated_by", "options", "corpus_size"})
    if (golden.contains(k)) out[k] = nlohmann::ordered_json::parse(golden[k].dump());
  for (const auto& [k, v] : golden.items())
    if (!out.contains(k)) out[k] = nlohmann::ordered_json::parse(v.dump());
  return out.dump(2) + "\n";
}

// ---- results documents ----

json report_json(const RegressReport& rep) {
  json cases = json::array();
  for (const CaseResult& c : rep.cases)
    cases.push_back({{"id", c.id}, {"hand", c.hand}, {"part", c.part}, {"index", c.index}, {"metrics", c.metrics}, {"detail", c.detail},
                     {"error", c.error}, {"failures", c.failures}, {"passed", c.passed()}, {"time_s", c.time_s}});
  return json{{"format", kResultsFormat},
              {"shard", {{"index", rep.shard.index}, {"count", rep.shard.count}, {"source", rep.shard.source}}},
              {"corpus_size", rep.corpus_size},
              {"options", rep.options},
              {"setup_time_s", rep.setup_time_s},
              {"wall_time_s", rep.wall_time_s},
              {"passed", rep.failed() == 0 && rep.errors() == 0},
              {"cases", cases}};
}

RegressReport report_from_json(const json& j, const std::string& where) {
  if (!j.is_object()) throw RegressInputError(where + ": expected a JSON object");
  if (string_field(j, "format", where) != kResultsFormat)
    throw RegressInputError(where + ".format: expected '" + std::string(kResultsFormat) + "' (a telegrasp regress --output file)");
  RegressReport rep;
  const json& sh = field(j, "shard", where);
  const double si = number_field(sh, "index", where + ".shard"), sc = number_field(sh, "count", where + ".shard");
  const double size = number_field(j, "corpus_size", where);
  if (!(sc >= 1.0 && sc < 1e9 && si >= 0.0 && si < sc) || !(size >= 0.0 && size < 1e9))
    throw RegressInputError(where + ".shard: expected 0 <= index < count and a corpus_size, got " + sh.dump());
  rep.shard.index = static_cast<int>(si);
  rep.shard.count = static_cast<int>(sc);
  rep.shard.source = sh.value("source", "none");
  rep.corpus_size = static_cast<int>(size);
  rep.options = j.value("options", json::object());
  rep.wall_time_s = j.contains("wall_time_s") ? number_field(j, "wall_time_s", where) : 0.0;
  if (j.contains("setup_time_s") && j["setup_time_s"].is_object())
    for (const auto& [k, v] : j["setup_time_s"].items())
      if (v.is_number()) rep.setup_time_s[k] = v.get<double>();
  const json& cases = field(j, "cases", where);
  if (!cases.is_array()) throw RegressInputError(where + ".cases: expected an array");
  for (size_t i = 0; i < cases.size(); ++i) {
    const std::string w = where + ".cases[" + std::to_string(i) + "]";
    const json& c = cases[i];
    CaseResult r;
    r.id = string_field(c, "id", w);
    r.hand = string_field(c, "hand", w);
    r.part = string_field(c, "part", w);
    const double index = number_field(c, "index", w);
    if (!(index >= 0.0 && index < 1e9) || index != std::floor(index))
      throw RegressInputError(w + ".index: expected a non-negative integer, got " + c["index"].dump());
    r.index = static_cast<int>(index);
    r.metrics = field(c, "metrics", w);
    if (!r.metrics.is_object()) throw RegressInputError(w + ".metrics: expected an object");
    r.detail = c.value("detail", "");
    r.error = c.value("error", "");
    r.time_s = c.contains("time_s") ? number_field(c, "time_s", w) : 0.0;
    if (c.contains("failures") && c["failures"].is_array())
      for (const auto& f : c["failures"])
        if (f.is_string()) r.failures.push_back(f.get<std::string>());
    rep.cases.push_back(std::move(r));
  }
  return rep;
}

RegressReport merge_reports(const std::vector<std::pair<std::string, RegressReport>>& shards, const json* golden) {
  if (shards.empty()) throw RegressInputError("--merge: no shard result files given");
  RegressReport out;
  out.shard = ShardSpec{0, 1, "merge"};
  out.corpus_size = shards.front().second.corpus_size;
  out.options = shards.front().second.options;
  std::map<std::string, std::string> where;  // id → file
  std::vector<std::string> duplicates;
  for (const auto& [file, rep] : shards) {
    if (rep.corpus_size != out.corpus_size)
      throw RegressInputError("--merge: " + file + " was cut from a corpus of " + std::to_string(rep.corpus_size) + " cases, " +
                              shards.front().first + " from one of " + std::to_string(out.corpus_size) + " (different --robot or --seeds?)");
    if (rep.options != out.options)
      throw RegressInputError("--merge: " + file + " ran with options " + rep.options.dump() + ", " + shards.front().first + " with " +
                              out.options.dump());
    for (const CaseResult& c : rep.cases) {
      const auto [it, fresh] = where.emplace(c.id, file);
      if (!fresh) {
        duplicates.push_back(c.id + " (" + it->second + " and " + file + ")");
        continue;
      }
      out.cases.push_back(c);
    }
    for (const auto& [hand, t] : rep.setup_time_s) out.setup_time_s[hand] += t;
    out.wall_time_s = std::max(out.wall_time_s, rep.wall_time_s);
  }
  if (!duplicates.empty())
    throw RegressInputError("--merge: " + std::to_string(duplicates.size()) + " cases appear in more than one shard: " + join(duplicates, ", ", 20));
  std::sort(out.cases.begin(), out.cases.end(), [](const CaseResult& a, const CaseResult& b) { return a.index < b.index; });
  std::vector<std::string> missing;
  if (golden) {
    check_golden_options(*golden, out.options, "golden file");
    if (!golden->contains("cases") || !(*golden)["cases"].is_object()) throw RegressInputError("golden file: missing the 'cases' object");
    for (const auto& [id, entry] : (*golden)["cases"].items()) {
      (void)entry;
      if (!where.count(id)) missing.push_back(id);
    }
  }
  std::set<int> indices;
  for (const CaseResult& c : out.cases) indices.insert(c.index);
  std::vector<std::string> missing_indices;
  for (int i = 0; i < out.corpus_size; ++i)
    if (!indices.count(i)) missing_indices.push_back(std::to_string(i));
  if (!missing.empty())
    throw RegressInputError("--merge: " + std::to_string(missing.size()) + " cases of the golden file are in no shard (a shard missing?): " +
                            join(missing, ", ", 20));
  if (!missing_indices.empty())
    throw RegressInputError("--merge: the shards cover " + std::to_string(indices.size()) + " of the corpus's " + std::to_string(out.corpus_size) +
                            " cases; missing corpus indices " + join(missing_indices, ", ", 20) + " (a shard missing?)");
  for (CaseResult& c : out.cases) {
    if (golden) compare(c, golden_case(*golden, c.id));
    else if (c.error.empty()) c.failures = check_invariants(c);
  }
  return out;
}

// ---- reports ----

namespace {

struct SuiteStats {
  int tests = 0, failures = 0, errors = 0;
  double time_s = 0.0;
};

std::vector<std::pair<std::string, SuiteStats>> suites(const RegressReport& rep) {
  std::vector<std::pair<std::string, SuiteStats>> out;
  for (const CaseResult& c : rep.cases) {
    auto it = std::find_if(out.begin(), out.end(), [&](const auto& s) { return s.first == c.suite(); });
    if (it == out.end()) {
      out.push_back({c.suite(), {}});
      it = out.end() - 1;
    }
    ++it->second.tests;
    it->second.failures += c.error.empty() && !c.failures.empty();
    it->second.errors += !c.error.empty();
    it->second.time_s += c.time_s;
  }
  return out;
}

std::string shard_text(const ShardSpec& s) {
  if (s.source == "merge") return "merged shards";
  return s.whole() ? "whole corpus" : "shard " + describe_shard(s);
}

}  // namespace

std::string junit_xml(const RegressReport& rep) {
  std::ostringstream x;
  x << std::fixed << std::setprecision(6);
  const auto ss = suites(rep);
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x << "<testsuites name=\"telegrasp regress\" tests=\"" << rep.cases.size() << "\" failures=\"" << rep.failed() << "\" errors=\""
    << rep.errors() << "\" time=\"" << rep.wall_time_s << "\">\n";
  for (const auto& [name, st] : ss) {
    const std::string hand = name.substr(name.find('.') + 1);
    const auto setup = rep.setup_time_s.find(hand);
    x << "  <testsuite name=\"" << xml_escape(name) << "\" tests=\"" << st.tests << "\" failures=\"" << st.failures << "\" errors=\""
      << st.errors << "\" skipped=\"0\" time=\"" << st.time_s << "\">\n";
    x << "    <properties>\n      <property name=\"shard\" value=\"" << xml_escape(shard_text(rep.shard)) << "\"/>\n";
    if (setup != rep.setup_time_s.end())
      x << "      <property name=\"hand_setup_time_s\" value=\"" << setup->second << "\"/>\n";
    x << "    </properties>\n";
    for (const CaseResult& c : rep.cases) {
      if (c.suite() != name) continue;
      x << "    <testcase classname=\"regress." << xml_escape(name) << "\" name=\"" << xml_escape(c.id) << "\" time=\"" << c.time_s << "\"";
      if (c.passed()) {
        x << "/>\n";
        continue;
      }
      x << ">\n";
      if (!c.error.empty()) {
        x << "      <error message=\"" << xml_escape(c.error) << "\" type=\"error\">" << xml_escape(c.error) << "</error>\n";
      } else {
        x << "      <failure message=\"" << xml_escape(c.failures.front()) << "\" type=\"regression\">" << xml_escape(join(c.failures, "\n"))
          << "</failure>\n";
      }
      x << "    </testcase>\n";
    }
    x << "  </testsuite>\n";
  }
  x << "</testsuites>\n";
  return x.str();
}

std::string summary_text(const RegressReport& rep) {
  std::ostringstream t;
  const int failed = rep.failed(), errors = rep.errors();
  const int passed = static_cast<int>(rep.cases.size()) - failed - errors;
  t << std::fixed << std::setprecision(2);
  t << "telegrasp regress: " << rep.cases.size() << " of " << rep.corpus_size << " cases (" << shard_text(rep.shard) << "): " << passed
    << " passed, " << failed << " failed, " << errors << " errors in " << rep.wall_time_s << " s\n";
  for (const auto& [name, st] : suites(rep))
    t << "  " << std::left << std::setw(28) << name << std::right << std::setw(4) << st.tests << " cases, " << std::setw(3)
      << st.tests - st.failures - st.errors << " passed  (" << st.time_s << " s)\n";
  for (const CaseResult& c : rep.cases) {
    if (c.passed()) continue;
    if (!c.error.empty()) t << "ERROR " << c.id << ": " << c.error << "\n";
    for (const auto& f : c.failures) t << "FAIL  " << c.id << ": " << f << "\n";
  }
  return t.str();
}

json summary_json(const RegressReport& rep) {
  json s = json::object();
  for (const auto& [name, st] : suites(rep))
    s[name] = {{"tests", st.tests}, {"failures", st.failures}, {"errors", st.errors}, {"time_s", st.time_s}};
  json failures = json::array();
  for (const CaseResult& c : rep.cases)
    if (!c.passed()) failures.push_back({{"id", c.id}, {"error", c.error}, {"failures", c.failures}});
  return json{{"cases", rep.cases.size()},
              {"corpus_size", rep.corpus_size},
              {"shard", {{"index", rep.shard.index}, {"count", rep.shard.count}, {"source", rep.shard.source}}},
              {"passed", static_cast<int>(rep.cases.size()) - rep.failed() - rep.errors()},
              {"failed", rep.failed()},
              {"errors", rep.errors()},
              {"wall_time_s", rep.wall_time_s},
              {"setup_time_s", rep.setup_time_s},
              {"suites", s},
              {"not_passed", failures}};
}

}  // namespace telegrasp
