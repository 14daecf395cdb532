#include "collision_recheck.hpp"

#include "problems.hpp"

namespace telegrasp::analysis_detail {

CollisionRecheck::CollisionRecheck(const HandModel& model, double margin_m, std::size_t& configurations_checked)
    : allowed_(compute_allowed_collisions(model)), check_(model, allowed_, margin_m), count_(configurations_checked) {}

IndependentResult CollisionRecheck::at(const Eigen::VectorXd& a) {
  ++count_;
  return check_.check(a);
}

IndependentResult CollisionRecheck::between(const Eigen::VectorXd& a0, const Eigen::VectorXd& a1, int n, double& s_worst) {
  IndependentResult worst;
  s_worst = 0.0;
  Eigen::VectorXd a(a0.size());
  for (int k = 1; k < n; ++k) {
    const double s = static_cast<double>(k) / n;
    a = a0 + s * (a1 - a0);
    const IndependentResult c = at(a);
    const bool better = (c.collision && !worst.collision) || (c.collision == worst.collision && c.min_distance_m < worst.min_distance_m);
    if (better) {
      worst = c;
      s_worst = s;
    }
    if (c.collision) break;
  }
  return worst;
}

std::string CollisionRecheck::pair_text(const IndependentResult& c) const {
  std::string text = check_.pair_name(c.link_a, c.link_b);
  if (c.collision) {
    text += " interpenetrate";
  } else {
    text += ' ';
    text += figure(c.min_distance_m * 1e3, 3);
    text += " mm apart";
  }
  return text;
}

}  // namespace telegrasp::analysis_detail
