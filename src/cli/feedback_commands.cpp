// feedback: tactile CSV → forces for the operator's device (issue 6).
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "commands.hpp"
#include "telegrasp/feedback/glove_feedback.hpp"
#include "telegrasp/feedback/master_feedback.hpp"
#include "telegrasp/feedback/tactile_estimator.hpp"

namespace telegrasp::cli {

int cmd_feedback(const RobotArgs& r, const std::string& op, const std::string& input, bool as_json) {
  using nlohmann::json;
  return run_guarded([&] {
    if (op != "haptic_3f" && op != "human_hand") throw InputError("--operator: expected haptic_3f or human_hand, got '" + op + "'");
    const bool glove = op == "human_hand";
    const HandModel robot = load_hand(r);
    RobotArgs mr;
    mr.robot = glove ? "human_hand" : "haptic_3f";
    const HandModel op_model = load_hand(mr);
    const HandModel& master = op_model;
    const HandModel& human = op_model;
    std::ifstream in(input);
    if (!in) throw InputError("--input: cannot read '" + input + "'");
    std::string line;
    if (!std::getline(in, line)) throw InputError(input + ": empty file (expected a header line)");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::vector<std::string> header = split(line, ',');
    std::map<std::string, size_t> col;
    for (size_t i = 0; i < header.size(); ++i) {
      if (col.count(header[i])) throw InputError(input + ":1: duplicate column '" + header[i] + "'");
      col[header[i]] = i;
    }
    auto need = [&](const std::string& name) {
      const auto it = col.find(name);
      if (it == col.end()) throw InputError(input + ":1: missing column '" + name + "'");
      return it->second;
    };
    const size_t ct = need("t");
    std::vector<size_t> ca, cc;
    for (const Actuator& a : robot.actuators) ca.push_back(need(a.name));
    for (const Fingertip& f : robot.fingertips)
      for (int k = 0; k < 4; ++k) cc.push_back(need(f.name + "_c" + std::to_string(k)));
    std::vector<size_t> ch;  // glove: the operator's joint angles by human-hand joint name
    if (glove)
      for (int qi = 0; qi < human.num_q(); ++qi)
        ch.push_back(need(human.joints[static_cast<size_t>(human.q_joint[static_cast<size_t>(qi)])].name));
    Eigen::VectorXd q_h = Eigen::VectorXd::Zero(human.num_q());
    TactileEstimator est(robot);
    std::unique_ptr<MasterFeedback> fb;
    std::unique_ptr<GloveFeedback> gf;
    if (glove) gf = std::make_unique<GloveFeedback>(robot, human);
    else fb = std::make_unique<MasterFeedback>(robot, master);
    KinematicsData kin(robot);  // glove: the robot's configuration for J_c^T F_e
    std::vector<Eigen::Vector3d> F_e(robot.fingertips.size()), p_c(robot.fingertips.size());
    Eigen::VectorXd F_q = Eigen::VectorXd::Zero(robot.num_q());
    Eigen::VectorXd a(robot.num_actuators());
    std::vector<std::array<int, 4>> raw(robot.fingertips.size());
    double t_prev = 0.0;
    std::uint64_t seq = 0;
    for (int lineno = 2; std::getline(in, line); ++lineno) {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.empty()) continue;
      const std::vector<std::string> cells = split(line, ',');
      if (cells.size() != header.size())
        throw InputError(input + ":" + std::to_string(lineno) + ": " + std::to_string(cells.size()) + " values, expected " +
                         std::to_string(header.size()));
      const std::string where = input + ":" + std::to_string(lineno);
      const double t = parse_number(cells[ct], where + ": t");
      if (seq > 0 && !(t > t_prev)) throw InputError(where + ": t must increase (" + cells[ct] + " after " + std::to_string(t_prev) + ")");
      for (size_t i = 0; i < ca.size(); ++i) a[static_cast<Eigen::Index>(i)] = parse_number(cells[ca[i]], where + ": " + header[ca[i]]);
      for (size_t f = 0; f < raw.size(); ++f)
        for (size_t k = 0; k < 4; ++k) {
          const double v = parse_number(cells[cc[4 * f + k]], where + ": " + header[cc[4 * f + k]]);
          if (v != std::floor(v) || v < 0 || v > 1023)
            throw InputError(where + ": " + header[cc[4 * f + k]] + ": expected raw counts 0..1023");
          raw[f][k] = static_cast<int>(v);
        }
      for (size_t i = 0; i < ch.size(); ++i) q_h[static_cast<Eigen::Index>(i)] = parse_number(cells[ch[i]], where + ": " + header[ch[i]]);
      if (seq == 0) est.zero(raw);  // the first sample is the zero: taken immediately before the grasp
      est.update(t, ++seq, raw);
      const double dt = seq == 1 ? 0.0 : t - t_prev;
      t_prev = t;
      if (glove) {
        update_kinematics(robot, a, kin);
        contact_generalized_forces(robot, kin, est.contacts(), F_e, p_c, F_q);
        gf->update(F_q, q_h, dt);
        const char* fingers[5] = {"thumb", "index", "middle", "ring", "little"};
        json vib = json::object();
        for (int k = 0; k < 5; ++k)
          if (gf->human_fingertip_of(k) >= 0) vib[fingers[k]] = gf->levels()[static_cast<size_t>(k)];
        const json row = {{"t", t}, {"vibration", vib}};
        if (as_json) std::cout << row.dump() << "\n";
        else std::cout << t << "  " << vib.dump() << "\n";
        continue;
      }
      fb->update(a, est.contacts(), dt);
      json forces = json::object();
      for (size_t mf = 0; mf < master.fingertips.size(); ++mf) {
        const Eigen::Vector3d& F = fb->forces_M()[mf];
        forces[master.fingertips[mf].name] = {F.x(), F.y(), F.z()};
      }
      const json row = {{"t", t}, {"forces", forces}};
      if (as_json) {
        std::cout << row.dump() << "\n";
      } else {
        std::cout << t;
        for (size_t mf = 0; mf < master.fingertips.size(); ++mf)
          std::cout << "  " << master.fingertips[mf].name << " " << fb->forces_M()[mf].transpose();
        std::cout << "\n";
      }
    }
    return 0;
  });
}

}  // namespace telegrasp::cli
