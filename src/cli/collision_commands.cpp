// check, plan and transitions: the collision and planning layer from the command line.
#include <chrono>
#include <functional>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_support.hpp"
#include "commands.hpp"
#include "telegrasp/collision/collision_checker.hpp"
#include "telegrasp/kinematics/kinematics.hpp"
#include "telegrasp/model/loader.hpp"
#include "telegrasp/planning/mode_roadmap.hpp"
#include "telegrasp/planning/transition_planner.hpp"
#include "telegrasp/util/excerpt.hpp"

namespace telegrasp::cli {
namespace {

using nlohmann::json;

int mode_index(const HandModel& m, const std::string& name, const std::string& flag) {
  const int i = m.find_mode(name);
  if (i < 0) {
    std::string names;
    for (const auto& md : m.modes) names += (names.empty() ? "" : ", ") + md.name;
    throw InputError(flag + ": no mode " + telegrasp::quoted(name) + " (this hand has " + names + ")");
  }
  return i;
}

json path_json(const Trajectory& t) {
  json p = json::array();
  for (const auto& w : t.waypoints) {
    json row = json::array();
    for (int i = 0; i < w.size(); ++i) row.push_back(w[i]);
    p.push_back(row);
  }
  return p;
}

}  // namespace

int cmd_check(const RobotArgs& r, const std::optional<std::string>& actuators, const std::optional<std::string>& joints, double margin,
              bool list_allowed, bool as_json) {
  return run_guarded([&] {
    if (!(margin >= 0.0 && margin <= 0.1)) throw InputError("--margin: expected 0..0.1 m");
    const HandModel m = load_hand(r);
    const AllowedCollisions acm = compute_allowed_collisions(m);
    CollisionChecker cc(m, acm);
    Eigen::VectorXd a = m.home_actuators();
    if (actuators && joints) throw InputError("--actuators and --joints: give one of them");
    if (actuators) a = parse_actuators(m, *actuators, "--actuators", true);
    if (list_allowed) {
      json entries = json::array();
      for (const auto& e : acm.entries)
        entries.push_back({{"a", m.links[static_cast<size_t>(e.link_a)].name},
                           {"b", m.links[static_cast<size_t>(e.link_b)].name},
                           {"reason", AllowedCollisions::to_string(e.reason)}});
      if (as_json) {
        std::cout << json{{"robot", m.name}, {"allowed_collisions", entries}, {"tested_pairs", cc.num_tested_pairs()}}.dump(2) << "\n";
      } else {
        for (const auto& e : entries)
          std::cout << e["a"].get<std::string>() << " - " << e["b"].get<std::string>() << " (" << e["reason"].get<std::string>() << ")\n";
      }
      return 0;
    }
    if (joints) {
      const Eigen::VectorXd q = parse_joints(m, *joints, "--joints");
      cc.set_joints(q);
    } else {
      cc.set_configuration(a);
    }
    const CollisionQuery q = cc.query(margin);
    std::vector<std::pair<int, int>> all;
    cc.colliding_pairs(all, margin);
    json pairs = json::array();
    for (const auto& [x, y] : all) pairs.push_back({cc.body_name(x), cc.body_name(y)});
    const json j = {
        {"collision", q.collision},
        {"min_distance_m", q.min_distance_m},
        {"closest_pair", q.closest_a >= 0 ? json::array({cc.body_name(q.closest_a), cc.body_name(q.closest_b)}) : json::array()},
        {"colliding_pairs", pairs},
        {"margin_m", margin},
        {"tested_pairs", cc.num_tested_pairs()}};
    if (as_json) std::cout << j.dump() << "\n";
    else
      std::cout << (q.collision ? "COLLISION" : "clear") << ": min distance " << q.min_distance_m * 1000 << " mm between "
                << j["closest_pair"].dump() << (pairs.empty() ? "" : ", colliding " + pairs.dump()) << "\n";
    return 0;
  });
}

int cmd_plan(const RobotArgs& r, const std::optional<std::string>& from_mode, const std::optional<std::string>& from_act,
             const std::optional<std::string>& to_mode, const std::optional<std::string>& to_act, double margin, bool as_json) {
  return run_guarded([&] {
    if (!(margin >= 0.0 && margin <= 0.1)) throw InputError("--margin: expected 0..0.1 m");
    const HandModel m = load_hand(r);
    const AllowedCollisions acm = compute_allowed_collisions(m);
    PlanOptions po;
    po.margin_m = margin;
    TransitionPlanner planner(m, acm, po);
    auto config = [&](const std::optional<std::string>& mode, const std::optional<std::string>& act, const char* flag) {
      if (mode) return Eigen::VectorXd(m.modes[static_cast<size_t>(mode_index(m, *mode, flag))].ready);
      return parse_actuators(m, *act, std::string(flag) + "-actuators");  // outside the limits: bad input, not "infeasible"
    };
    const Eigen::VectorXd from = config(from_mode, from_act, "--from"), to = config(to_mode, to_act, "--to");
    const PlanResult p = planner.plan(from, to);
    const bool solved = p.status == PlanResult::Status::kSolved;
    const json j = {{"status", to_string(p.status)},
                    {"reason", p.reason},
                    {"path", path_json(p.trajectory)},
                    {"times_s", p.trajectory.times_s},
                    {"min_clearance_m", solved ? json(p.trajectory.min_clearance_m) : json(nullptr)},
                    {"planning_time_s", p.planning_time_s}};
    if (as_json) std::cout << j.dump() << "\n";
    else if (solved)
      std::cout << "solved: " << p.trajectory.waypoints.size() << " waypoints, " << p.trajectory.duration() << " s, clearance "
                << p.trajectory.min_clearance_m * 1000 << " mm, planned in " << p.planning_time_s * 1000 << " ms\n";
    else std::cout << "infeasible: " << p.reason << "\n";
    return 0;
  });
}

int cmd_transitions(const RobotArgs& r, double margin, bool as_json) {
  return run_guarded([&] {
    if (!(margin >= 0.0 && margin <= 0.1)) throw InputError("--margin: expected 0..0.1 m");
    const HandModel m = load_hand(r);
    const AllowedCollisions acm = compute_allowed_collisions(m);
    PlanOptions po;
    po.margin_m = margin;
    TransitionPlanner planner(m, acm, po);
    ModeRoadmap roadmap(planner);
    json rows = json::array();
    std::ostringstream text;
    text << "roadmap: " << roadmap.nodes().size() << " nodes, " << roadmap.num_edges() << " edges, built in " << std::fixed
         << std::setprecision(1) << roadmap.build_time_s() * 1000 << " ms\n";
    text << "from            to              status      duration  clearance  planning\n";
    for (size_t a = 0; a < m.modes.size(); ++a)
      for (const char* from_state : {"ready", "closed"})
        for (size_t b = 0; b < m.modes.size(); ++b) {
          if (a == b && std::string(from_state) == "ready") continue;
          const Eigen::VectorXd from =
              std::string(from_state) == "ready" ? roadmap.ready(static_cast<int>(a)) : roadmap.closed(static_cast<int>(a));
          const Eigen::VectorXd to = roadmap.ready(static_cast<int>(b));
          const PlanResult p = roadmap.transition(from, to);
          const bool solved = p.status == PlanResult::Status::kSolved;
          rows.push_back({{"from", m.modes[a].name + "." + from_state},
                          {"to", m.modes[b].name + ".ready"},
                          {"status", to_string(p.status)},
                          {"reason", p.reason},
                          {"duration_s", p.trajectory.duration()},
                          {"min_clearance_m", solved ? json(p.trajectory.min_clearance_m) : json(nullptr)},
                          {"planning_time_s", p.planning_time_s},
                          {"waypoints", p.trajectory.waypoints.size()}});
          text << std::left << std::setw(16) << (m.modes[a].name + "." + from_state) << std::setw(16) << (m.modes[b].name + ".ready")
               << std::setw(12) << to_string(p.status) << std::right << std::setprecision(2) << std::setw(7) << p.trajectory.duration()
               << " s  " << std::setw(6) << std::setprecision(1) << (solved ? p.trajectory.min_clearance_m * 1000 : 0.0) << " mm  "
               << std::setw(6) << std::setprecision(3) << p.planning_time_s * 1000 << " ms" << (p.reason.empty() ? "" : "  " + p.reason)
               << "\n";
        }
    const json j = {{"robot", m.name},
                    {"margin_m", margin},
                    {"roadmap_nodes", roadmap.nodes().size()},
                    {"roadmap_edges", roadmap.num_edges()},
                    {"roadmap_build_time_s", roadmap.build_time_s()},
                    {"transitions", rows}};
    if (as_json) std::cout << j.dump(2) << "\n";
    else std::cout << text.str();
    return 0;
  });
}

}  // namespace telegrasp::cli
