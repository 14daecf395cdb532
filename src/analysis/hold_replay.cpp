#include "hold_replay.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "telegrasp/sim/hold.hpp"
#include "telegrasp/sim/sim_world.hpp"

namespace telegrasp::analysis_detail {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The replay of one hold over [t_begin, t_end]: empty when the object stayed, else why it was lost.
std::string replay(const HandModel& model, const HoldInterval& h, const HeaderObject& ob, const std::vector<Command>& ticks, double t_begin,
                   double t_end, const ValidationOptions& o) {
  const int na = model.num_actuators();
  try {
    SimWorld sim(model);
    sim.set_gravity(Eigen::Vector3d::Zero());
    const Eigen::VectorXd a_open = model.home_actuators();
    sim.reset_hand(a_open);
    const int obj = sim.add_object(ob.object, ob.X_BO);
    sim.set_object_guide(obj, false, false, false, false);
    const double dt = sim.options().time_step_s;
    double ramp_s = 0.0;
    for (int k = 0; k < na; ++k) {
      const double v = model.actuators[static_cast<std::size_t>(k)].max_speed;
      if (v > 0) ramp_s = std::max(ramp_s, std::abs(h.a[k] - a_open[k]) / v);
    }
    const int n_ramp = std::max(1, static_cast<int>(std::ceil(ramp_s / dt)));
    for (int k = 1; k <= n_ramp; ++k) {
      sim.command(a_open + (h.a - a_open) * (static_cast<double>(k) / n_ramp));
      sim.step();
    }
    const int n_settle = std::max(1, static_cast<int>(std::lround(o.hold_settle_s / dt)));
    sim.step(n_settle);
    sim.set_object_guide(obj, true, true, true, true);
    sim.set_gravity(9.81 * grasp_approach(model, h.a));
    sim.step(n_settle);
    const Pose X0 = sim.object_pose(obj);
    const Eigen::Vector3d c0 = sim.object_com(obj);
    // The ticks of the transition while holding, at the physics step.
    double sim_t = t_begin;
    for (const Command& tk : ticks) {
      if (tk.t < t_begin || tk.t > t_end || !tk.a.allFinite()) continue;
      sim.command(tk.a);
      while (sim_t + dt <= tk.t) {
        sim.step();
        sim_t += dt;
      }
    }
    sim.step(n_settle);
    const Pose X1 = sim.object_pose(obj);
    const double slip = (sim.object_com(obj) - c0).norm();
    const double cosang = std::clamp(((X0.R.transpose() * X1.R).trace() - 1.0) / 2.0, -1.0, 1.0);
    const double rot = std::acos(cosang);
    if (!(slip <= o.hold_slip_limit_m) || !(rot <= o.hold_rotation_limit_rad))
      return "slip " + figure(slip * 1e3, 3) + " mm, rotation " + figure(rot * 180.0 / M_PI, 3) + " deg";
    return {};
  } catch (const ModelError& e) {
    return std::string("replay failed: ") + e.what();
  }
}

}  // namespace

void replay_holds(const ValidationInput& in, const SessionRecords& log, const ValidationOptions& o, ProblemLog& P, ValidationReport& R) {
  for (const HoldInterval& h : in.holds) {
    double t_end = -kInf, t_begin = kInf;
    for (const Interval& iv : in.transitions)
      if (iv.overlaps(h.t0, h.t1)) {
        t_begin = std::min(t_begin, std::max(iv.t0, h.t0));
        t_end = std::max(t_end, std::min(iv.t1, h.t1));
      }
    if (!(t_end >= t_begin)) continue;
    const auto ob = in.objects.find(h.object);
    auto fail = [&](const char* field, const std::string& why) {
      throw SessionLogError(log.where(h.record) + ": " + field_path(record_kind::kHold, field) + ": " + why);
    };
    if (ob == in.objects.end()) fail(record_field::kObject, "'" + h.object + "' is not among the header's objects");
    if (!h.a.allFinite()) fail(record_field::kActuators, "not finite");
    ++R.holds_checked;
    const std::string verdict = replay(in.model, h, ob->second, in.commands, t_begin, t_end, o);
    if (!verdict.empty()) {
      ++R.holds_lost;
      P.add(t_begin, "hold_lost", h.object + " (" + h.grasp + ") during the transition: " + verdict + " (" + log.where(h.record) + ")");
    }
  }
}

}  // namespace telegrasp::analysis_detail
