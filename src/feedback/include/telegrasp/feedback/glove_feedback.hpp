// Contact forces back to a data glove (issue 6): seed eq. 16, F_h = J_h^{-T} F_q, with a damped
// pseudo-inverse, and discrete vibration levels per finger (seed 000 Fig. 3).
//
// Joint correspondence (seed eq. 16 equates generalised forces across the two hands' joint spaces):
// for each operator finger mapped to a robot fingertip (actuation file `operator_fingers`), the robot
// fingertip's chain and the human finger's chain are aligned from the tip: the robot's last joint ↔ the
// human's last (Robotiq joint_3 ↔ index dip, joint_2 ↔ pip, joint_1 ↔ mcp, the scissor joint palm_finger_N_joint ↔ the
// abduction joint); joints beyond the shorter chain get nothing. The operator's joint torques are
// τ_h = scale · F_q(robot joints), and the force at the operator's fingertip is the damped
// least-squares solution of J_h^T F_h = τ_h (J_h: the human fingertip's positional Jacobian at the
// measured glove angles):
//   F_h = (J_h J_h^T + λ² I)^{-1} J_h τ_h,   λ = damping_m (1 cm),
// which is J_h^{-T} τ_h where J_h is well conditioned and stays bounded near singular postures (a
// straight or fully curled finger), where the undamped inverse blows up. The vibration level of a
// finger is the number of thresholds |F_h| reaches (levels_n, N, ascending: 0 = off). The output is
// rate-limited (max_rate_n_per_s on |F_h|). Allocation-free after construction.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "telegrasp/feedback/tactile_estimator.hpp"
#include "telegrasp/kinematics/kinematics.hpp"

namespace telegrasp {

struct GloveFeedbackOptions {
  double scale = 0.05;                                  ///< operator torque per robot torque (a 60 N robot finger ↔ 3 N at the operator)
  double damping_m = 0.01;                              ///< λ of the damped pseudo-inverse (m)
  std::vector<double> levels_n = {0.1, 0.5, 1.0, 2.0};  ///< vibration thresholds (N, ascending)
  double max_rate_n_per_s = 100.0;
};

/// The vibration level of a force magnitude: how many of the ascending thresholds (N) it reaches (0 = off).
/// Shared by the glove feedback and the service's operator feedback. Allocation-free.
int vibration_level(double force_n, const std::vector<double>& thresholds_n) noexcept;

class GloveFeedback {
 public:
  /// robot: the hand with tactile fingertips; human: the operator hand model (human_hand). Throws
  /// ModelError for unsorted or non-positive levels, non-positive damping/rate, or no mapped finger.
  GloveFeedback(HandModelPtr robot, HandModelPtr human, const GloveFeedbackOptions& options = {});
  /// Shares copies of robot and human.
  GloveFeedback(const HandModel& robot, const HandModel& human, const GloveFeedbackOptions& options = {})
      : GloveFeedback(share(robot), share(human), options) {}

  /// Robot generalised forces F_q (robot q order, e.g. MasterFeedback::generalized_forces()) and the
  /// glove's joint angles q_h (human_hand q order, rad); dt in s. Never throws.
  void update(const Eigen::Ref<const Eigen::VectorXd>& F_q, const Eigen::Ref<const Eigen::VectorXd>& q_h, double dt);

  /// Per operator finger 0..4 (thumb, index, middle, ring, little): force at the fingertip in the
  /// operator's hand frame (N) and vibration level; fingers without a robot fingertip stay 0.
  const std::vector<Eigen::Vector3d>& forces_H() const { return forces_; }
  const std::vector<int>& levels() const { return levels_; }
  /// The operator joint torques τ_h (human q order).
  const Eigen::VectorXd& operator_torques() const { return tau_h_; }
  int human_fingertip_of(int finger) const { return human_tip_[static_cast<size_t>(finger)]; }

 private:
  HandModelPtr robot_;
  HandModelPtr human_;
  GloveFeedbackOptions options_;
  KinematicsData data_;
  std::vector<int> robot_tip_, human_tip_;               // per operator finger
  std::vector<std::vector<std::pair<int, int>>> pairs_;  // per finger: (robot q, human q)
  Eigen::VectorXd tau_h_;
  std::vector<Eigen::Vector3d> forces_;
  std::vector<int> levels_;
};

}  // namespace telegrasp
