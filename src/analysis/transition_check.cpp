#include "transition_check.hpp"

#include "validation_input.hpp"

namespace telegrasp::analysis_detail {

void check_transitions(const std::vector<const Located<PlanRecord>*>& solved_plans, const SessionRecords& log, int na,
                       const ActuatorLimits& limits, CollisionRecheck& recheck, ProblemLog& P, ValidationReport& R) {
  const std::string waypoints = field_path(record_kind::kPlan, record_field::kWaypoints);
  for (const Located<PlanRecord>* located : solved_plans) {
    const std::size_t i = located->index;
    const PlanRecord& plan = located->record;
    const double t = plan.t;
    std::vector<Eigen::VectorXd> pts;
    for (std::size_t k = 0; k < plan.waypoints.size(); ++k)
      pts.push_back(hand_actuators(plan.waypoints[k], na, log.where(i), waypoints + "[" + std::to_string(k) + "]"));
    ++R.transitions;
    const std::string what = plan.from_mode + " → " + plan.to_mode;
    std::string lim;
    for (std::size_t k = 0; k < pts.size() && lim.empty(); ++k) {
      lim = limits.limit_problem(pts[k]);
      if (!lim.empty()) lim = "waypoint " + std::to_string(k) + ": " + lim;
    }
    if (!lim.empty()) {
      ++R.transition_limit_violations;
      P.add(t, "transition_limit", what + ": " + lim + " (" + log.where(i) + ")");
      continue;
    }
    IndependentResult worst;
    std::size_t worst_seg = 0;
    for (std::size_t k = 0; k < pts.size() && !worst.collision; ++k) {
      const IndependentResult c = recheck.at(pts[k]);
      if ((c.collision && !worst.collision) || c.min_distance_m < worst.min_distance_m) worst = c, worst_seg = k;
      if (k + 1 < pts.size()) {
        const int n = limits.steps_between(pts[k], pts[k + 1]);
        double s = 0.0;
        const IndependentResult mid = n > 1 ? recheck.between(pts[k], pts[k + 1], n, s) : IndependentResult{};
        if ((mid.collision && !worst.collision) || (!worst.collision && mid.min_distance_m < worst.min_distance_m))
          worst = mid, worst_seg = k;
      }
    }
    const std::string at = " at segment " + std::to_string(worst_seg) + " (" + log.where(i) + ")";
    if (worst.collision) {
      ++R.transition_collisions;
      P.add(t, "transition_collision", what + ": " + recheck.pair_text(worst) + at);
    } else if (worst.margin_violation) {
      ++R.transition_margin_violations;
      P.add(t, "transition_margin", what + ": " + recheck.pair_text(worst) + at);
    }
  }
}

}  // namespace telegrasp::analysis_detail
