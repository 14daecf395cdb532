#include "telegrasp/feedback/glove_feedback.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

namespace telegrasp {

int vibration_level(double force_n, const std::vector<double>& thresholds_n) noexcept {
  int level = 0;
  for (double th : thresholds_n) level += force_n >= th;
  return level;
}

GloveFeedback::GloveFeedback(HandModelPtr robot_ptr, HandModelPtr human_ptr, const GloveFeedbackOptions& o)
    : robot_(std::move(robot_ptr)), human_(std::move(human_ptr)), options_(o), data_(*human_) {
  const HandModel& robot = *robot_;
  const HandModel& human = *human_;
  if (!(o.damping_m > 0) || !(o.max_rate_n_per_s > 0) || !(o.scale >= 0) || !std::isfinite(o.scale))
    throw ModelError("glove feedback options: damping_m and max_rate_n_per_s must be > 0, scale >= 0");
  for (size_t i = 0; i < o.levels_n.size(); ++i)
    if (!(o.levels_n[i] > 0) || (i > 0 && !(o.levels_n[i] > o.levels_n[i - 1])))
      throw ModelError("glove feedback options: levels_n must be positive and ascending");
  const char* names[5] = {"thumb", "index", "middle", "ring", "little"};
  robot_tip_.assign(5, -1);
  human_tip_.assign(5, -1);
  pairs_.resize(5);
  int mapped = 0;
  for (int k = 0; k < 5; ++k) {
    const int rf = robot.operator_fingertips[static_cast<size_t>(k)];
    int hf = human.operator_fingertips[static_cast<size_t>(k)];
    if (hf < 0) hf = human.find_fingertip(names[k]);
    if (rf < 0 || hf < 0) continue;
    robot_tip_[static_cast<size_t>(k)] = rf;
    human_tip_[static_cast<size_t>(k)] = hf;
    const auto& rc = robot.fingertips[static_cast<size_t>(rf)].chain_joints;
    const auto& hc = human.fingertips[static_cast<size_t>(hf)].chain_joints;
    for (size_t i = 0; i < std::min(rc.size(), hc.size()); ++i)
      pairs_[static_cast<size_t>(k)].emplace_back(robot.joints[static_cast<size_t>(rc[rc.size() - 1 - i])].q_index,
                                                  human.joints[static_cast<size_t>(hc[hc.size() - 1 - i])].q_index);
    ++mapped;
  }
  if (mapped == 0) throw ModelError(robot.name + " and " + human.name + ": no operator finger is mapped on both");
  tau_h_ = Eigen::VectorXd::Zero(human.num_q());
  forces_.assign(5, Eigen::Vector3d::Zero());
  levels_.assign(5, 0);
  data_.q = Eigen::VectorXd::Zero(human.num_q());
  forward_kinematics(human, data_);
  fingertip_jacobians(human, data_);
}

void GloveFeedback::update(const Eigen::Ref<const Eigen::VectorXd>& F_q, const Eigen::Ref<const Eigen::VectorXd>& q_h, double dt) {
  const HandModel& h = *human_;
  if (q_h.size() == h.num_q() && q_h.allFinite()) {
    for (int i = 0; i < q_h.size(); ++i) {
      const Joint& j = h.joints[static_cast<size_t>(h.q_joint[static_cast<size_t>(i)])];
      data_.q[i] = std::clamp(q_h[i], j.lower, j.upper);
    }
    forward_kinematics(h, data_);
    fingertip_jacobians(h, data_);
  }
  if (!(dt >= 0) || !std::isfinite(dt)) dt = 0.0;
  const bool f_ok = F_q.size() == robot_->num_q() && F_q.allFinite();
  tau_h_.setZero();
  const double lam2 = options_.damping_m * options_.damping_m;
  for (size_t k = 0; k < 5; ++k) {
    const int hf = human_tip_[k];
    if (hf < 0) continue;
    if (f_ok)
      for (const auto& [rq, hq] : pairs_[k]) tau_h_[hq] = options_.scale * F_q[rq];
    // F = (J J^T + λ² I)^{-1} J τ over this finger's rows of the human fingertip Jacobian.
    const auto J = data_.J_q.block(3 * hf, 0, 3, h.num_q());
    // Coefficient-wise products: the inner dimension is dynamic, and GEMM/GEMV would take heap temporaries.
    const Eigen::Matrix3d A = J.lazyProduct(J.transpose()) + lam2 * Eigen::Matrix3d::Identity();
    const Eigen::Vector3d b = J.lazyProduct(tau_h_);
    Eigen::Vector3d target = A.ldlt().solve(b);
    if (!target.allFinite()) target.setZero();
    // Rate limit on the magnitude (the direction follows the target).
    Eigen::Vector3d& out = forces_[k];
    const double step = options_.max_rate_n_per_s * dt;
    const Eigen::Vector3d delta = target - out;
    out += delta.norm() > step ? (step / delta.norm()) * delta : delta;
    const double mag = out.norm();
    levels_[k] = vibration_level(mag, options_.levels_n);
  }
}

}  // namespace telegrasp
