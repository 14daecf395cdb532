// Contact forces back to a 3-finger haptic master (issue 6, second part).
//
// Per robot fingertip f with a contact (TactileEstimator): the force the fingertip exerts on the object,
// F_e = λn · n_B, along the pad normal at the contact point p_B (both from the measured configuration).
// The hand's generalised forces are F_q = J_c^T F_e summed over the contacts, with J_c the positional
// Jacobian of the contact point on the fingertip link (seed 000 eq. 12; the gravity term G(q) is left
// out: the motors hold the fingers' weight). The master is a Cartesian device whose thimble joints are
// the fingertip coordinates (its Jacobian is the identity), so seed eq. 16, F_h = J_h^{-T} F_q, is the
// fingertip force itself: each operator finger (thumb, index, middle) feels the reaction of the robot
// fingertip mapped to it (actuation file `operator_fingers`),
//   F_M = −scale · R_MB · F_e,
// R_MB the rotation from the robot's base frame to the master's (default identity: the operator's hand
// posed like the robot's), scale = the master's max_force_n / the robot's max_force_n by default
// (Robotiq 60 N → master 3 N: 0.05), saturated to the master fingertip's max_force_n (its magnitude),
// and rate-limited (max_rate_n_per_s per component) so that a sudden contact is not a kick.
// Allocation-free after construction.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "telegrasp/feedback/tactile_estimator.hpp"
#include "telegrasp/kinematics/kinematics.hpp"

namespace telegrasp {

/// The contact forces of the estimator's contacts at the configuration in data (FK done): per robot
/// fingertip F_e = λn · n_B and the contact point p_B (zero force without a finite positive contact),
/// and the generalised forces F_q = Σ J_c^T F_e (HandModel q order). Sizes must already match (nf,
/// nf, nq); allocation-free; a contact list of the wrong size counts as no contact.
void contact_generalized_forces(const HandModel& model, const KinematicsData& data, const std::vector<FingertipContact>& contacts,
                                std::vector<Eigen::Vector3d>& F_e_B, std::vector<Eigen::Vector3d>& p_B, Eigen::VectorXd& F_q);

struct MasterFeedbackOptions {
  double scale = -1.0;  ///< < 0: master max_force_n / robot max_force_n per finger
  Eigen::Matrix3d R_MB = Eigen::Matrix3d::Identity();
  double max_rate_n_per_s = 100.0;
  /// Gravity in the robot's base frame (m/s²) and the robot's link masses for the gravity term G(q)
  /// (seed eqs. 12–13); empty inertia: the URDF's <inertial> values. G is reported, not rendered: the
  /// operator feels the contact, not the fingers' weight.
  Eigen::Vector3d gravity_B = Eigen::Vector3d(0.0, 0.0, -9.81);
  std::vector<LinkInertia> inertia;
};

class MasterFeedback {
 public:
  /// Throws ModelError when the master has no thumb/index/middle fingertips or the robot maps none of
  /// them, or for a non-rotation R_MB or a non-positive rate.
  MasterFeedback(HandModelPtr robot, HandModelPtr master, const MasterFeedbackOptions& options = {});
  /// Shares copies of robot and master.
  MasterFeedback(const HandModel& robot, const HandModel& master, const MasterFeedbackOptions& options = {})
      : MasterFeedback(share(robot), share(master), options) {}

  /// One feedback tick: robot actuators a (measured), the estimator's contacts, time step dt (s).
  /// Non-finite a keeps the previous configuration; never throws.
  void update(const Eigen::Ref<const Eigen::VectorXd>& a, const std::vector<FingertipContact>& contacts, double dt);

  /// Per master fingertip (master order): the force rendered, N, in the master's base frame.
  const std::vector<Eigen::Vector3d>& forces_M() const { return forces_M_; }
  /// Per robot fingertip: F_e in the robot's base frame (N) and the contact point p_B (m).
  const std::vector<Eigen::Vector3d>& contact_forces_B() const { return F_e_; }
  const std::vector<Eigen::Vector3d>& contact_points_B() const { return p_B_; }
  /// The robot's generalised forces J_c^T F_e (HandModel q order; N·m or N).
  const Eigen::VectorXd& generalized_forces() const { return F_q_; }
  /// The gravity term G(q) at the measured configuration (seed eq. 13; HandModel q order).
  const Eigen::VectorXd& gravity_forces() const { return G_; }
  /// What the robot's joints carry at rest, seed eq. 12: τ = G(q) − J_cᵀ λ with λ = −F_e the contact
  /// forces on the fingers, i.e. G + J_cᵀ F_e (for comparing with measured joint torques or currents).
  const Eigen::VectorXd& joint_torques() const { return tau_; }
  /// The master fingertip each robot fingertip drives (−1: none).
  int master_finger_of(int robot_fingertip) const { return master_of_[static_cast<size_t>(robot_fingertip)]; }

 private:
  HandModelPtr robot_;
  HandModelPtr master_;
  MasterFeedbackOptions options_;
  KinematicsData data_;
  Eigen::VectorXd a_;
  std::vector<int> master_of_;  // per robot fingertip
  std::vector<double> scale_;   // per robot fingertip
  std::vector<Eigen::Vector3d> forces_M_, F_e_, p_B_;
  Eigen::VectorXd F_q_, G_, tau_;
};

}  // namespace telegrasp
