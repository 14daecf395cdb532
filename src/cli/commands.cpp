#include "commands.hpp"

#include "cli_support.hpp"
#include "telegrasp/util/excerpt.hpp"

#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "telegrasp/kinematics/ik.hpp"
#include "telegrasp/kinematics/kinematics.hpp"
#include "telegrasp/model/loader.hpp"

namespace telegrasp::cli {
namespace {

using nlohmann::json;

json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json frames_json(const HandModel& m, const KinematicsData& d) {
  json frames = json::object();
  for (size_t l = 0; l < m.links.size(); ++l) {
    const Eigen::Quaterniond q = d.X_BL[l].quaternion();
    frames[m.links[l].name] = {{"p", vec(d.X_BL[l].p)}, {"q", json::array({q.w(), q.x(), q.y(), q.z()})}};
  }
  return frames;
}

json joints_json(const HandModel& m, const Eigen::VectorXd& q) {
  json j = json::object();
  for (int i = 0; i < m.num_q(); ++i) j[m.joints[m.q_joint[i]].name] = q[i];
  return j;
}

json tips_json(const HandModel& m, const KinematicsData& d) {
  json t = json::object();
  for (int f = 0; f < m.num_fingertips(); ++f) t[m.fingertips[f].name] = vec(d.p_BF[f]);
  return t;
}

json names(const auto& items) {
  json a = json::array();
  for (const auto& i : items) a.push_back(i.name);
  return a;
}

json robot_summary(const HandModel& m) {
  json joints = json::array();
  for (int i = 0; i < m.num_q(); ++i) joints.push_back(m.joints[m.q_joint[i]].name);
  json units = json::array();
  for (const auto& a : m.actuators) units.push_back(a.unit);
  return {{"name", m.name},
          {"description", m.description},
          {"base_link", m.base_link()},
          {"actuators", names(m.actuators)},
          {"actuator_units", units},
          {"joints", joints},
          {"fingertips", names(m.fingertips)},
          {"modes", names(m.modes)},
          {"links", m.links.size()}};
}

}  // namespace

int cmd_robots(bool as_json) {
  return run_guarded([&] {
    json out = {{"robots", json::array()}, {"dir", bundled_robots_dir().string()}};
    for (const auto& name : bundled_robot_names()) out["robots"].push_back(robot_summary(load_robot(name, std::nullopt)));
    if (as_json) {
      std::cout << out.dump(2) << "\n";
    } else {
      for (const auto& r : out["robots"]) {
        std::cout << r["name"].get<std::string>() << ": " << r["description"].get<std::string>() << "\n"
                  << "  actuators:  " << r["actuators"].dump() << "\n"
                  << "  fingertips: " << r["fingertips"].dump() << "\n"
                  << "  modes:      " << r["modes"].dump() << "\n"
                  << "  joints:     " << r["joints"].size() << " movable, " << r["links"] << " links\n";
      }
    }
    return 0;
  });
}

int cmd_fk(const RobotArgs& r, const std::optional<std::string>& actuators, const std::optional<std::string>& joints, bool as_json) {
  return run_guarded([&] {
    const HandModel m = load_hand(r);
    KinematicsData d(m);
    json out;
    if (joints) {
      d.q = parse_joints(m, *joints, "--joints");
    } else {
      const Eigen::VectorXd a = actuators ? parse_actuators(m, *actuators, "--actuators") : m.home_actuators();
      actuators_to_joints(m, a, d);
      json aj = json::object();
      for (int i = 0; i < m.num_actuators(); ++i) aj[m.actuators[i].name] = a[i];
      out["actuators"] = aj;
    }
    forward_kinematics(m, d);
    out["robot"] = m.name;
    out["base_link"] = m.base_link();
    out["joints"] = joints_json(m, d.q);
    out["frames"] = frames_json(m, d);
    out["fingertips"] = tips_json(m, d);
    if (as_json) {
      std::cout << out.dump(2) << "\n";
    } else {
      std::cout << std::fixed << std::setprecision(6) << m.name << " (frame " << m.base_link() << ", m)\n";
      for (int f = 0; f < m.num_fingertips(); ++f)
        std::cout << "  fingertip " << std::setw(14) << std::left << m.fingertips[f].name << std::right << " " << d.p_BF[f].transpose()
                  << "\n";
    }
    return 0;
  });
}

int cmd_ik(const RobotArgs& r, const std::vector<std::string>& fingertips, const std::optional<std::string>& mode,
           const std::optional<std::string>& seed, double tolerance_m, bool as_json) {
  return run_guarded([&] {
    const HandModel m = load_hand(r);
    std::vector<IkTarget> targets;
    for (const auto& item : fingertips) {
      const auto eq = item.find('=');
      if (eq == std::string::npos) throw InputError("--fingertip " + telegrasp::quoted(item) + ": expected name=x,y,z");
      const std::string name = item.substr(0, eq);
      const int f = m.find_fingertip(name);
      if (f < 0) {
        std::string all;
        for (const auto& t : m.fingertips) all += (all.empty() ? "" : ", ") + t.name;
        throw InputError("--fingertip: no fingertip " + telegrasp::quoted(name) + " on " + m.name + "; expected one of: " + all);
      }
      for (const auto& t : targets)
        if (t.fingertip == f) throw InputError("--fingertip: " + telegrasp::quoted(name) + " given twice");
      const auto xyz = split(item.substr(eq + 1), ',');
      if (xyz.size() != 3) throw InputError("--fingertip " + name + ": expected three coordinates x,y,z in m");
      IkTarget t;
      t.fingertip = f;
      for (int k = 0; k < 3; ++k) t.p_BF[k] = parse_number(xyz[k], "--fingertip " + name);
      targets.push_back(t);
    }
    Eigen::VectorXd a = m.home_actuators();
    std::vector<char> free_c(m.num_actuators(), 1);
    if (mode) {
      const int mi = m.find_mode(*mode);
      if (mi < 0) {
        std::string all;
        for (const auto& md : m.modes) all += (all.empty() ? "" : ", ") + md.name;
        throw InputError("--mode: no mode " + telegrasp::quoted(*mode) + " on " + m.name + "; expected one of: " + all);
      }
      a = m.modes[mi].ready;
      for (int i = 0; i < m.num_actuators(); ++i) free_c[i] = m.modes[mi].closing[i] != 0.0;
    }
    if (seed) a = parse_actuators(m, *seed, "--seed");
    std::unique_ptr<bool[]> free(new bool[free_c.size()]);
    for (size_t i = 0; i < free_c.size(); ++i) free[i] = free_c[i] != 0;
    IkOptions opt;
    opt.tolerance_m = tolerance_m;
    const IkResult res = solve_ik(m, targets, a, std::span<const bool>(free.get(), free_c.size()), opt);
    if (res.status == IkStatus::kInvalidInput) throw InputError("ik: invalid input");
    KinematicsData d(m);
    actuators_to_joints(m, a, d);
    forward_kinematics(m, d);
    json out = {{"robot", m.name},
                {"status", to_string(res.status)},
                {"actuators", json::array()},
                {"actuator_names", names(m.actuators)},
                {"joints", joints_json(m, d.q)},
                {"residual_m", res.residual_m},
                {"iterations", res.iterations},
                {"fingertips", tips_json(m, d)}};
    for (int i = 0; i < m.num_actuators(); ++i) out["actuators"].push_back(a[i]);
    if (as_json) {
      std::cout << out.dump(2) << "\n";
    } else {
      std::cout << m.name << ": " << to_string(res.status) << ", residual " << res.residual_m * 1e3 << " mm\n";
      for (int i = 0; i < m.num_actuators(); ++i)
        std::cout << "  " << std::setw(24) << std::left << m.actuators[i].name << std::right << " " << a[i] << " " << m.actuators[i].unit
                  << "\n";
    }
    return 0;
  });
}

int cmd_tour(bool as_json) {
  return run_guarded([&] {
    json out = {{"robots", json::array()}};
    for (const auto& name : bundled_robot_names()) {
      const HandModel m = load_robot(name, std::nullopt);
      KinematicsData d(m);
      json r = robot_summary(m);
      json modes = json::array();
      for (const Mode& md : m.modes) {
        update_kinematics(m, md.ready, d);
        modes.push_back({{"mode", md.name}, {"description", md.description}, {"fingertips", tips_json(m, d)}});
      }
      r["mode_poses"] = modes;
      // Close along each mode's closing direction and come back with IK: a round trip on every hand.
      double worst = 0.0;
      int solved = 0, tried = 0;
      std::vector<IkTarget> targets(m.fingertips.size());
      HandIk ik(m);
      double ik_us = 0.0;
      for (const Mode& md : m.modes) {
        Eigen::VectorXd a = md.ready;
        for (int i = 0; i < m.num_actuators(); ++i)
          a[i] = std::clamp(a[i] + 0.5 * md.closing[i] * (m.actuators[i].max - m.actuators[i].min), m.actuators[i].min, m.actuators[i].max);
        update_kinematics(m, a, d);
        for (int f = 0; f < m.num_fingertips(); ++f) targets[f] = {f, d.p_BF[f]};
        Eigen::VectorXd x = md.ready;
        const auto t0 = std::chrono::steady_clock::now();
        const IkResult res = ik.solve(targets, x);
        ik_us += std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
        ++tried;
        solved += res.status == IkStatus::kSolved;
        worst = std::max(worst, res.residual_m);
      }
      r["ik_round_trip"] = {
          {"solved", solved}, {"tried", tried}, {"worst_residual_m", worst}, {"mean_time_us", tried ? ik_us / tried : 0.0}};
      out["robots"].push_back(r);
      if (!as_json) {
        std::cout << "== " << m.name << " — " << m.description << "\n"
                  << "   " << m.links.size() << " links, " << m.num_q() << " movable joints, " << m.num_actuators() << " actuators ("
                  << m.actuators.front().unit << "), " << m.num_fingertips() << " fingertips, " << m.collision.size()
                  << " collision shapes\n";
        for (const auto& md : modes) {
          std::cout << "   mode " << std::setw(8) << std::left << md["mode"].get<std::string>() << std::right << " ready: ";
          for (auto it = md["fingertips"].begin(); it != md["fingertips"].end(); ++it) {
            const auto& p = it.value();
            std::cout << it.key() << "=(" << std::fixed << std::setprecision(3) << p[0].get<double>() << "," << p[1].get<double>() << ","
                      << p[2].get<double>() << ") ";
          }
          std::cout << "\n";
        }
        std::cout << "   IK round trip from each mode's half-closed pose: " << solved << "/" << tried << " solved, worst residual "
                  << std::scientific << std::setprecision(2) << worst << " m\n"
                  << std::defaultfloat;
      }
    }
    if (as_json) {
      out["operator"] = json::parse(teleop_tour(true));
      std::cout << out.dump(2) << "\n";
    } else {
      std::cout << teleop_tour(false);
    }
    return 0;
  });
}

}  // namespace telegrasp::cli
