// ValidationReport's two forms: the JSON `telegrasp validate --json` prints and the text for people.
#include <cmath>
#include <sstream>

#include "problems.hpp"
#include "telegrasp/analysis/validate.hpp"

namespace telegrasp {
using analysis_detail::figure;
using nlohmann::json;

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
  j["lost_ticks"] = lost_ticks;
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
    line("lost tick records (gaps)", lost_ticks);
    line("transition collisions", transition_collisions);
    line("transition margin violations", transition_margin_violations);
    line("transition limit violations", transition_limit_violations);
    line("holds lost", holds_lost);
    s << "first problems:\n";
    for (const auto& p : first_problems) s << "  t=" << figure(p.t, 9) << " s  " << p.kind << ": " << p.detail << "\n";
  } else {
    s << "OK: no collisions, margin, limit or speed violations found\n";
  }
  s << "hand " << hand << ", margin " << figure(margin_m * 1e3, 3) << " mm, " << figure(duration_s, 6) << " s, " << records << " records ("
    << ticks << " ticks, " << samples << " samples)" << (truncated ? ", TRUNCATED (torn last record dropped)" : "") << "\n";
  s << "commands " << commands << ", configurations checked " << configurations_checked << ", transitions " << transitions << " (refused "
    << plans_refused << "), holds " << holds << " (replayed " << holds_checked << ", lost " << holds_lost << ")\n";
  if (std::isfinite(min_clearance_m)) s << "smallest clearance at a command: " << figure(min_clearance_m * 1e3, 4) << " mm\n";
  if (!events.empty()) {
    s << "events:";
    for (const auto& [k, n] : events) s << " " << k << "×" << n;
    s << "\n";
  }
  s << "validated in " << figure(validation_s, 3) << " s\n";
  return s.str();
}

}  // namespace telegrasp
