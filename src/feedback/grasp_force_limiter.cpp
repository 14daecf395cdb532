#include "telegrasp/feedback/grasp_force_limiter.hpp"

#include <algorithm>
#include <cmath>

namespace telegrasp {

GraspForceLimiter::GraspForceLimiter(HandModelPtr m_ptr, double max_force_n, double margin, double backoff_fraction)
    : model_(std::move(m_ptr)), max_force_(max_force_n), margin_(margin), backoff_fraction_(backoff_fraction) {
  const HandModel& m = *model_;
  if (!(backoff_fraction >= 0 && backoff_fraction <= 0.1)) throw ModelError("grasp force limiter: backoff_fraction must be in [0, 0.1]");
  if (!(max_force_n > 0) || !std::isfinite(max_force_n)) throw ModelError("grasp force limiter: max_force_n must be > 0");
  if (!(margin >= 0 && margin < 1)) throw ModelError("grasp force limiter: margin must be in [0, 1)");
  const int na = m.num_actuators();
  closing_sign_.assign(static_cast<size_t>(na), 1.0);
  const int basic = m.find_mode("basic");
  if (basic >= 0)
    for (int i = 0; i < na; ++i) {
      const double c = m.modes[static_cast<size_t>(basic)].closing[i];
      if (c < 0) closing_sign_[static_cast<size_t>(i)] = -1.0;
    }
  tip_actuators_.resize(m.fingertips.size());
  for (size_t f = 0; f < m.fingertips.size(); ++f)
    for (int ji : m.fingertips[f].chain_joints) {
      const int a = m.couplings[static_cast<size_t>(m.joints[static_cast<size_t>(ji)].q_index)].actuator;
      if (a >= 0 && std::find(tip_actuators_[f].begin(), tip_actuators_[f].end(), a) == tip_actuators_[f].end())
        tip_actuators_[f].push_back(a);
    }
}

void GraspForceLimiter::set_max_force(double max_force_n) {
  if (max_force_n > 0 && std::isfinite(max_force_n)) max_force_ = max_force_n;
}

bool GraspForceLimiter::limit(const Eigen::Ref<const Eigen::VectorXd>& a_cmd, const Eigen::Ref<const Eigen::VectorXd>& a_measured,
                              const std::vector<FingertipContact>& contacts, Eigen::Ref<Eigen::VectorXd> a_out) const {
  const int na = model_->num_actuators();
  if (a_cmd.size() != na || a_measured.size() != na || a_out.size() != na) return false;
  for (int i = 0; i < na; ++i) a_out[i] = std::isfinite(a_cmd[i]) ? a_cmd[i] : a_measured[i];
  bool clamped = false;
  const double threshold = max_force_ * (1.0 - margin_);
  for (size_t f = 0; f < contacts.size() && f < tip_actuators_.size(); ++f) {
    const double F = contacts[f].normal_force_n;
    if (!(F >= threshold)) continue;
    const bool over = F > max_force_;
    for (int a : tip_actuators_[f]) {
      const double s = closing_sign_[static_cast<size_t>(a)];
      if (!std::isfinite(a_measured[a])) continue;
      // At the limit: no further closing. Over it: open a little from where the finger is (holding the
      // position would keep the squeeze it already has).
      const Actuator& act = model_->actuators[static_cast<size_t>(a)];
      const double hold = over ? a_measured[a] - s * backoff_fraction_ * (act.max - act.min) : a_measured[a];
      if (s * (a_out[a] - hold) > 0) {
        a_out[a] = std::clamp(hold, act.min, act.max);
        clamped = true;
      }
    }
  }
  return clamped;
}

}  // namespace telegrasp
