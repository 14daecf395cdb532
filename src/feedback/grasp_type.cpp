#include "feedback/grasp_type.hpp"

#include <cmath>

namespace telegrasp {

const char* to_string(ContactGrasp g) {
  switch (g) {
    case ContactGrasp::kNone: return "none";
    case ContactGrasp::kPower: return "power";
    case ContactGrasp::kPrecision: return "precision";
  }
  return "none";
}

GraspTypeClassifier::GraspTypeClassifier(const HandModel& m, double split_m) : model_(&m), split_(split_m) {
  if (!std::isfinite(split_m) || std::abs(split_m) > 0.02) throw ModelError("grasp type classifier: split_m expected within ±0.02 m");
  for (const Fingertip& tip : m.fingertips) {
    // The fingertip link's joint is at its frame origin: the axis runs from there to the pad centre,
    // with the pad-normal part removed.
    const Eigen::Vector3d n = tip.n_L.normalized();
    Eigen::Vector3d a = tip.p_LF - tip.p_LF.dot(n) * n;
    if (a.norm() < 1e-6) a = n.unitOrthogonal();
    axis_.push_back(a.normalized());
  }
}

double GraspTypeClassifier::along(int f, const FingertipContact& c) const {
  const Fingertip& tip = model_->fingertips[static_cast<size_t>(f)];
  return (c.p_L - tip.p_LF).dot(axis_[static_cast<size_t>(f)]);
}

ContactGrasp GraspTypeClassifier::classify(const std::vector<FingertipContact>& contacts) const {
  bool any = false, power = false;
  for (size_t f = 0; f < contacts.size() && f < axis_.size(); ++f) {
    if (!contacts[f].contact || !(contacts[f].normal_force_n > 0)) continue;
    any = true;
    if (along(static_cast<int>(f), contacts[f]) < -split_) power = true;
  }
  return !any ? ContactGrasp::kNone : power ? ContactGrasp::kPower : ContactGrasp::kPrecision;
}

}  // namespace telegrasp
