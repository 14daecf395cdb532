// feedback: tactile CSV → forces for the operator's device (issue 6).
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_support.hpp"
#include "commands.hpp"
#include "telegrasp/feedback/glove_feedback.hpp"
#include "telegrasp/feedback/master_feedback.hpp"
#include "telegrasp/feedback/tactile_estimator.hpp"
#include "telegrasp/util/excerpt.hpp"

namespace telegrasp::cli {

int cmd_feedback(const RobotArgs& r, const std::string& op, const std::string& input, bool as_json) {
  using nlohmann::json;
  return run_guarded([&] {
    if (op != "haptic_3f" && op != "human_hand")
      throw InputError("--operator: expected haptic_3f or human_hand, got " + telegrasp::quoted(op));
    const bool glove = op == "human_hand";
    const HandModel robot = load_hand(r);
    RobotArgs mr;
    mr.robot = glove ? "human_hand" : "haptic_3f";
    const HandModel op_model = load_hand(mr);
    const HandModel& master = op_model;
    const HandModel& human = op_model;
    // The tactile CSV is read as the operator CSV is: a UTF-8 byte order mark and CRLF line ends are
    // accepted, cells are trimmed; every refusal names file, line and column.
    const std::string file = excerpt(input, 256);
    std::error_code ec;
    if (std::filesystem::is_directory(input, ec))
      throw InputError("--input: " + telegrasp::quoted(input) + " is a directory; expected a tactile CSV file");
    std::ifstream in(input, std::ios::binary);
    if (!in) throw InputError("--input: cannot read " + telegrasp::quoted(input) + ": " + std::strerror(errno));
    auto trim = [](std::string v) {
      const auto b = v.find_first_not_of(" \t\r");
      if (b == std::string::npos) return std::string();
      return v.substr(b, v.find_last_not_of(" \t\r") - b + 1);
    };
    std::string line;
    if (!std::getline(in, line)) throw InputError(file + ":1: empty file; expected a header line (t, the actuators, <fingertip>_c0..c3)");
    if (line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // UTF-8 byte order mark
    std::vector<std::string> header = split(line, ',');
    for (auto& h : header) h = trim(h);
    std::map<std::string, size_t> col;
    for (size_t i = 0; i < header.size(); ++i) {
      if (col.count(header[i]))
        throw InputError(file + ":1: column " + std::to_string(i + 1) + ": duplicate column " + telegrasp::quoted(header[i]));
      col[header[i]] = i;
    }
    auto need = [&](const std::string& name) {
      const auto it = col.find(name);
      if (it == col.end())
        throw InputError(file + ":1: missing column " + telegrasp::quoted(name) +
                         " (the header needs t, the actuators and <fingertip>_c0..c3)");
      return it->second;
    };
    // A cell's place: "<file>:<line>: <column name> (column <n>)".
    auto field = [&](int lineno, size_t c) {
      return file + ":" + std::to_string(lineno) + ": " + excerpt(header[c]) + " (column " + std::to_string(c + 1) + ")";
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
      if (trim(line).empty()) continue;
      const std::vector<std::string> cells = split(line, ',');
      if (cells.size() != header.size())
        throw InputError(file + ":" + std::to_string(lineno) + ": " + (cells.size() < header.size() ? "short" : "long") + " row: " +
                         std::to_string(cells.size()) + " values, expected " + std::to_string(header.size()) + " (one per header column)");
      const double t = parse_number(cells[ct], field(lineno, ct));
      if (seq > 0 && !(t > t_prev))
        throw InputError(field(lineno, ct) + ": " + telegrasp::quoted(trim(cells[ct])) + " after " + std::to_string(t_prev) +
                         "; expected t to increase");
      for (size_t i = 0; i < ca.size(); ++i) {
        const Actuator& act = robot.actuators[i];
        const double v = parse_number(cells[ca[i]], field(lineno, ca[i]));
        if (!(v >= act.min && v <= act.max)) {
          std::ostringstream msg;
          msg << field(lineno, ca[i]) << ": " << telegrasp::quoted(trim(cells[ca[i]])) << " is outside " << act.name << "'s limits ["
              << act.min << ", " << act.max << "] " << act.unit;
          throw InputError(msg.str());
        }
        a[static_cast<Eigen::Index>(i)] = v;
      }
      for (size_t f = 0; f < raw.size(); ++f)
        for (size_t k = 0; k < 4; ++k) {
          const size_t c = cc[4 * f + k];
          const double v = parse_number(cells[c], field(lineno, c));
          if (v != std::floor(v) || v < 0 || v > 1023)
            throw InputError(field(lineno, c) + ": " + telegrasp::quoted(trim(cells[c])) +
                             " is not a raw count; expected an integer 0..1023");
          raw[f][k] = static_cast<int>(v);
        }
      for (size_t i = 0; i < ch.size(); ++i) q_h[static_cast<Eigen::Index>(i)] = parse_number(cells[ch[i]], field(lineno, ch[i]));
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
    if (seq == 0) throw InputError(file + ": no samples after the header line; expected at least one row (the first row is the zero)");
    return 0;
  });
}

}  // namespace telegrasp::cli
