// feedback: tactile CSV → forces for the operator's device (issue 6).
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "commands.hpp"
#include "telegrasp/feedback/glove_feedback.hpp"
#include "telegrasp/feedback/master_feedback.hpp"
#include "telegrasp/feedback/tactile_estimator.hpp"
#include "telegrasp/operator/operator_device.hpp"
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
    // The tactile CSV through the library's one reader (TactileCsvSource): its columns, counts, the
    // actuators' limits, the glove's joint angles and the order of t are checked there, every refusal a
    // CsvError naming file, line and column (exit 2). The whole file is read before any output.
    std::vector<std::string> glove_joints;
    if (glove)
      for (int qi = 0; qi < human.num_q(); ++qi)
        glove_joints.push_back(human.joints[static_cast<size_t>(human.q_joint[static_cast<size_t>(qi)])].name);
    const TactileCsvSource csv(input, robot, glove_joints);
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
    double t_prev = 0.0;
    std::uint64_t seq = 0;
    for (const TactileCsvFrame& frame : csv.frames()) {
      const double t = frame.t_s;
      const std::vector<std::array<int, 4>>& raw = frame.raw;
      for (size_t i = 0; i < frame.actuators.size(); ++i) a[static_cast<Eigen::Index>(i)] = frame.actuators[i];
      for (size_t i = 0; i < frame.glove.size(); ++i) q_h[static_cast<Eigen::Index>(i)] = frame.glove[i];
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
