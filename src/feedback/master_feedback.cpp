#include "telegrasp/feedback/master_feedback.hpp"

#include <algorithm>
#include <cmath>

namespace telegrasp {

void contact_generalized_forces(const HandModel& m, const KinematicsData& data, const std::vector<FingertipContact>& contacts,
                                std::vector<Eigen::Vector3d>& F_e_B, std::vector<Eigen::Vector3d>& p_B, Eigen::VectorXd& F_q) {
  F_q.setZero();
  const size_t nf = m.fingertips.size();
  for (size_t f = 0; f < nf; ++f) {
    const Fingertip& tip = m.fingertips[f];
    const Pose& X_BL = data.X_BL[static_cast<size_t>(tip.link)];
    const bool have = contacts.size() == nf && contacts[f].normal_force_n > 0 && std::isfinite(contacts[f].normal_force_n);
    p_B[f] = X_BL * (have ? contacts[f].p_L : tip.p_LF);
    F_e_B[f] = have ? (contacts[f].normal_force_n * (X_BL.R * tip.n_L.normalized())).eval() : Eigen::Vector3d::Zero();
    if (!have) continue;
    // F_q += J_c^T F_e, column by column of the chain (J_c's columns: axis × (p − o) or the axis).
    for (int ji : tip.chain_joints) {
      const Joint& j = m.joints[static_cast<size_t>(ji)];
      const Pose& X_BC = data.X_BL[static_cast<size_t>(j.child_link)];
      const Eigen::Vector3d axis_B = X_BC.R * j.axis_J;
      const Eigen::Vector3d col = j.type == JointType::kPrismatic ? axis_B : axis_B.cross(p_B[f] - X_BC.p);
      F_q[j.q_index] += col.dot(F_e_B[f]);
    }
  }
}

MasterFeedback::MasterFeedback(HandModelPtr robot_ptr, HandModelPtr master_ptr, const MasterFeedbackOptions& o)
    : robot_(std::move(robot_ptr)), master_(std::move(master_ptr)), options_(o), data_(*robot_) {
  const HandModel& robot = *robot_;
  const HandModel& master = *master_;
  if (!(o.max_rate_n_per_s > 0)) throw ModelError("master feedback options: max_rate_n_per_s must be > 0");
  if (!o.R_MB.allFinite() || !(o.R_MB.transpose() * o.R_MB).isIdentity(1e-9) || !(o.R_MB.determinant() > 0))
    throw ModelError("master feedback options: R_MB must be a rotation");
  const size_t nf = robot.fingertips.size();
  master_of_.assign(nf, -1);
  scale_.assign(nf, 0.0);
  // Operator fingers 0..2 = thumb, index, middle: the robot fingertip mapped to each, and the master's
  // fingertip of the same name.
  const char* names[3] = {"thumb", "index", "middle"};
  int mapped = 0;
  for (int k = 0; k < 3; ++k) {
    const int rf = robot.operator_fingertips[static_cast<size_t>(k)];
    const int mf = master.find_fingertip(names[k]);
    if (rf < 0 || mf < 0) continue;
    master_of_[static_cast<size_t>(rf)] = mf;
    const double robot_max = robot.fingertips[static_cast<size_t>(rf)].max_force;
    const double master_max = master.fingertips[static_cast<size_t>(mf)].max_force;
    scale_[static_cast<size_t>(rf)] = o.scale >= 0 ? o.scale : (robot_max > 0 && master_max > 0 ? master_max / robot_max : 0.0);
    ++mapped;
  }
  if (mapped == 0) throw ModelError(master.name + " and " + robot.name + ": no operator finger (thumb, index, middle) is mapped on both");
  a_ = robot.home_actuators();
  update_kinematics(robot, a_, data_);
  forces_M_.assign(master.fingertips.size(), Eigen::Vector3d::Zero());
  F_e_.assign(nf, Eigen::Vector3d::Zero());
  p_B_.assign(nf, Eigen::Vector3d::Zero());
  F_q_ = Eigen::VectorXd::Zero(robot.num_q());
  G_ = Eigen::VectorXd::Zero(robot.num_q());
  tau_ = Eigen::VectorXd::Zero(robot.num_q());
  if (!o.gravity_B.allFinite()) throw ModelError("master feedback options: gravity_B must be finite");
  if (options_.inertia.empty()) options_.inertia = urdf_inertia(robot);
  if (options_.inertia.size() != robot.links.size())
    throw ModelError("master feedback options: inertia: expected one entry per link of '" + robot.name + "' (" +
                     std::to_string(robot.links.size()) + "), got " + std::to_string(options_.inertia.size()));
}

void MasterFeedback::update(const Eigen::Ref<const Eigen::VectorXd>& a, const std::vector<FingertipContact>& contacts, double dt) {
  const HandModel& m = *robot_;
  if (a.size() == a_.size() && a.allFinite()) {
    for (int i = 0; i < a.size(); ++i)
      a_[i] = std::clamp(a[i], m.actuators[static_cast<size_t>(i)].min, m.actuators[static_cast<size_t>(i)].max);
    actuators_to_joints(m, a_, data_);
    forward_kinematics(m, data_);
  }
  if (!(dt >= 0) || !std::isfinite(dt)) dt = 0.0;
  contact_generalized_forces(m, data_, contacts, F_e_, p_B_, F_q_);
  gravity_generalized_forces(m, data_, options_.inertia, options_.gravity_B, G_);
  tau_ = G_ + F_q_;
  const size_t nf = m.fingertips.size();
  const double step = options_.max_rate_n_per_s * dt;
  for (size_t f = 0; f < nf; ++f) {
    const int mf = master_of_[f];
    if (mf < 0) continue;
    Eigen::Vector3d target = -scale_[f] * (options_.R_MB * F_e_[f]);
    const double limit = master_->fingertips[static_cast<size_t>(mf)].max_force;
    if (limit > 0 && target.norm() > limit) target *= limit / target.norm();
    Eigen::Vector3d& out = forces_M_[static_cast<size_t>(mf)];
    for (int i = 0; i < 3; ++i) out[i] += std::clamp(target[i] - out[i], -step, step);
  }
}

}  // namespace telegrasp
