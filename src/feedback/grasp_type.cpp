#include "telegrasp/feedback/grasp_type.hpp"

#include <cmath>
#include <limits>

namespace telegrasp {

const char* to_string(ContactGrasp g) {
  switch (g) {
    case ContactGrasp::kNone: return "none";
    case ContactGrasp::kPower: return "power";
    case ContactGrasp::kPrecision: return "precision";
  }
  return "none";
}

GraspTypeClassifier::GraspTypeClassifier(HandModelPtr m_ptr, const GraspTypeOptions& o) : model_(std::move(m_ptr)), options_(o) {
  const HandModel& m = *model_;
  if (!m.palm.declared)
    throw ModelError("grasp type classifier: hand '" + m.name + "' declares no palm (actuation file: `palm: {point, normal}`)");
  if (!(o.press_cos > -1.0 && o.press_cos < 1.0)) throw ModelError("grasp type classifier: press_cos expected in (-1, 1)");
  if (!(o.min_force_n >= 0.0) || !std::isfinite(o.min_force_n)) throw ModelError("grasp type classifier: min_force_n expected >= 0 N");
}

double GraspTypeClassifier::palm_press(const KinematicsData& data, const std::vector<FingertipContact>& contacts) const {
  const HandModel& m = *model_;
  const Eigen::Vector3d n_P = m.palm.n_B.normalized();
  double sum_f = 0.0, sum_fn = 0.0;
  for (size_t f = 0; f < contacts.size() && f < m.fingertips.size(); ++f) {
    const FingertipContact& c = contacts[f];
    if (!c.contact || !std::isfinite(c.normal_force_n) || !(c.normal_force_n >= options_.min_force_n) || !(c.normal_force_n > 0)) continue;
    const Fingertip& tip = m.fingertips[f];
    const Eigen::Vector3d n_B = data.X_BL[static_cast<size_t>(tip.link)].R * tip.n_L.normalized();
    if (!n_B.allFinite()) continue;
    sum_f += c.normal_force_n;
    sum_fn += c.normal_force_n * n_B.dot(n_P);
  }
  return sum_f > 0 ? sum_fn / sum_f : std::numeric_limits<double>::quiet_NaN();
}

ContactGrasp GraspTypeClassifier::classify(const KinematicsData& data, const std::vector<FingertipContact>& contacts) const {
  const double press = palm_press(data, contacts);
  if (std::isnan(press)) return ContactGrasp::kNone;
  return press <= options_.press_cos ? ContactGrasp::kPower : ContactGrasp::kPrecision;
}

}  // namespace telegrasp
