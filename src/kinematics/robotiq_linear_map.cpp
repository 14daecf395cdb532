#include "telegrasp/kinematics/robotiq_linear_map.hpp"

#include "telegrasp/kinematics/kinematics.hpp"

namespace telegrasp {

const std::array<std::string, 11>& RobotiqLinearMap::joint_names() {
  static const std::array<std::string, 11> names{
      "finger_middle_joint_1", "finger_middle_joint_2", "finger_middle_joint_3",                       // finger 1 = A
      "palm_finger_2_joint",   "finger_2_joint_1",      "finger_2_joint_2",      "finger_2_joint_3",   // 2 = B
      "palm_finger_1_joint",   "finger_1_joint_1",      "finger_1_joint_2",      "finger_1_joint_3"};  // 3 = C
  return names;
}

RobotiqLinearMap::RobotiqLinearMap(const HandModel& m) {
  static constexpr std::array<int, 11> motor_of{0, 0, 0, 3, 1, 1, 1, 3, 2, 2, 2};
  const std::array<const char*, 4> actuators{"finger_a", "finger_b", "finger_c", "scissor"};
  Eigen::VectorXd echo(m.num_actuators());
  echo.setZero();
  for (int k = 0; k < 4; ++k) {
    const int ai = m.find_actuator(actuators[k]);
    if (ai < 0) throw ModelError(m.actuation_path.string() + ": RobotiqLinearMap: no actuator '" + actuators[k] + "'");
    echo[ai] = kClosureEcho[k];
  }
  KinematicsData d(m);
  actuators_to_joints(m, echo, d);
  for (int i = 0; i < 11; ++i) {
    const int qi = m.find_q(joint_names()[i]);
    if (qi < 0) throw ModelError(m.urdf_path.string() + ": RobotiqLinearMap: no movable joint '" + joint_names()[i] + "'");
    q_index_[i] = qi;
    motor_[i] = motor_of[i];
    A_(i, motor_of[i]) = d.q[qi] / kClosureEcho[motor_of[i]];
  }
}

Eigen::Vector4d RobotiqLinearMap::motors(const Eigen::Matrix<double, 11, 1>& q_F) const {
  Eigen::Vector4d num = Eigen::Vector4d::Zero(), den = Eigen::Vector4d::Zero();
  for (int i = 0; i < 11; ++i) {
    num[motor_[i]] += A_(i, motor_[i]) * q_F[i];
    den[motor_[i]] += A_(i, motor_[i]) * A_(i, motor_[i]);
  }
  return num.cwiseQuotient(den);
}

}  // namespace telegrasp
