// Seed 000 (Cohen et al.) eqs. 4–7: the linear motor map A·θ_M = q_F of the Robotiq 3-Finger gripper,
// with A computed from the motor echo at maximal closure, θ_M = [204 142 138 59] (fingers A, B, C,
// scissor, position counts).
//
// The paper leaves A (11×4) underdetermined: one echo gives 11 equations for 44 unknowns. Choice made
// here, and why:
//  - A is block-structured: a phalanx joint depends only on its own finger's motor, a scissor joint
//    only on the scissor motor (the hand is built that way; the minimum-norm A = q θᵀ/|θ|² would make
//    every joint move with every motor).
//  - Within that structure each entry is fixed by the echo: A(i, m(i)) = q_F,i(closed) / θ_M,m(i), where
//    q_F(closed) is the joint vector of the free-motion model (robots/robotiq_3f/actuation.yaml) at θ_M.
// So the map is exact at the origin and at the maximal-closure echo and linear in between.
//
// The driver and every other path use the piecewise free-motion model instead: the linear map moves all
// three phalanges at once, loses the scissor's offset (0 counts is not 0 rad) and ignores joint limits, so
// mid-stroke it misplaces the fingertip by up to about 9 mm (see tests/kinematics/robotiq_linear_map_test.cpp,
// which measures it). It is kept for comparison with the paper and for tools that want the seed's model.
//
// Joint order of q_F (eq. 5): finger 1 = A (finger_middle: joint_1..3), finger 2 = B (palm_finger_2_joint,
// finger_2_joint_1..3), finger 3 = C (palm_finger_1_joint, finger_1_joint_1..3).
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>

#include "telegrasp/model/hand_model.hpp"

namespace telegrasp {

class RobotiqLinearMap {
 public:
  static constexpr std::array<double, 4> kClosureEcho{204.0, 142.0, 138.0, 59.0};
  /// Joint names in eq. 5's order.
  static const std::array<std::string, 11>& joint_names();

  /// Builds A from the model's free-motion coupling at the closure echo. Throws ModelError when the
  /// model lacks the Robotiq joints or actuators (finger_a, finger_b, finger_c, scissor).
  explicit RobotiqLinearMap(const HandModel& robotiq);

  const Eigen::Matrix<double, 11, 4>& A() const { return A_; }
  /// q_F = A θ_M (rad).
  Eigen::Matrix<double, 11, 1> joints(const Eigen::Vector4d& theta_M) const { return A_ * theta_M; }
  /// Least-squares θ_M for joint angles q_F (block-wise, since A is block-structured).
  Eigen::Vector4d motors(const Eigen::Matrix<double, 11, 1>& q_F) const;
  /// Index into the model's q of each entry of q_F.
  const std::array<int, 11>& q_index() const { return q_index_; }

 private:
  Eigen::Matrix<double, 11, 4> A_ = Eigen::Matrix<double, 11, 4>::Zero();
  std::array<int, 11> q_index_{};
  std::array<int, 11> motor_{};
};

}  // namespace telegrasp
