// The regression suite's verdicts: tolerances, invariants, comparison against the golden results, the golden file.
// (see telegrasp/regress/regress.hpp and docs/regress.md).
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

#include "regress_support.hpp"
#include "telegrasp/model/loader.hpp"

namespace telegrasp {

using namespace regress_detail;

// ---- tolerances ----

json Tolerance::to_json() const {
  if (kind == "exact") return "exact";
  if (kind == "abs") return json{{"abs", abs}};
  return json{{"rel", rel}, {"abs", abs}};
}

Tolerance Tolerance::from_json(const json& j, const std::string& where) {
  Tolerance t;
  if (j.is_string()) {
    if (j.get<std::string>() != "exact")
      throw RegressInputError(where + ": expected \"exact\" or {\"abs\": x} or {\"rel\": r, \"abs\": x}, got " + j.dump());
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
  if (metric == "duration_s") return rel_tol(0.10, 0.005);                                               // ± 10 %, at least ± 5 ms
  if (metric == "path_length") return rel_tol(0.10, 0.005);                                              // ± 10 %, at least ± 0.005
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
      out.push_back("invariant: dense_collisions: " + fmt(num("dense_collisions")) +
                    " samples of the solved path in collision (must be 0)");
    if (m.contains("min_clearance_m") && m.contains("margin_m") && num("min_clearance_m") < num("margin_m") - kMarginSlack_m)
      out.push_back("invariant: min_clearance_m: " + fmt(num("min_clearance_m")) + " m on the dense re-check, below the margin " +
                    fmt(num("margin_m")) + " m the planner guarantees");
  }
  if (r.part == "sessions") {
    if (num("collisions") > 0)
      out.push_back("invariant: collisions: " + fmt(num("collisions")) + " emitted commands in collision (must be 0)");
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
      if (!r.metrics.contains(name)) return name + ": expected " + value_text(e) + ", got nothing (the case no longer reports it)";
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
          return name + ": expected " + value_text(e) + ", got " + value_text(got) + " (off by " + fmt(y - x) + "), tolerance " +
                 tol.describe();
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
  return static_cast<int>(
      std::count_if(cases.begin(), cases.end(), [](const CaseResult& c) { return c.error.empty() && !c.failures.empty(); }));
}
int RegressReport::errors() const {
  return static_cast<int>(std::count_if(cases.begin(), cases.end(), [](const CaseResult& c) { return !c.error.empty(); }));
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
      if (!v.is_number() && !v.is_string())
        throw RegressInputError(w + ".metrics." + name + ": expected a number or a string, got " + v.dump());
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
      throw RegressInputError(where + ".options." + k + ": the golden results were made with " + g[k].dump() + ", this run uses " +
                              v.dump() + " (regenerate with --update-golden)");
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

}  // namespace telegrasp
