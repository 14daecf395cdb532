#include "validation_input.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "telegrasp/model/loader.hpp"
#include "telegrasp/util/excerpt.hpp"

namespace telegrasp {
namespace fs = std::filesystem;
namespace rf = record_field;

namespace {

[[noreturn]] void fail(const std::string& where, const std::string& field, const std::string& why) {
  throw SessionLogError(where + ": " + field + ": " + why);
}

std::string header_field(const std::string& field) { return field_path(record_kind::kHeader, field); }

// The header's objects as simulation objects (cylinder, sphere or box with positive dimensions).
std::map<std::string, analysis_detail::HeaderObject> header_objects(const HeaderRecord& header, const std::string& where) {
  std::map<std::string, analysis_detail::HeaderObject> objects;
  for (std::size_t k = 0; k < header.objects.size(); ++k) {
    const SessionObject& ob = header.objects[k];
    const std::string f = std::string(rf::kObjects) + "[" + std::to_string(k) + "]";
    auto positive = [&](const std::optional<double>& v, const char* field) {
      if (!v || !(*v > 0)) fail(where, header_field(f + "." + field), "expected a positive number");
      return *v;
    };
    const std::string shape = ob.shape.value_or(std::string());
    analysis_detail::HeaderObject h;
    if (shape == record_value::kShapeCylinder) {
      h.object = make_cylinder(ob.name, positive(ob.radius, rf::kRadius), positive(ob.length, rf::kLength), ob.mass);
    } else if (shape == record_value::kShapeSphere) {
      h.object = make_sphere(ob.name, positive(ob.radius, rf::kRadius), ob.mass);
    } else if (shape == record_value::kShapeBox) {
      if (!ob.size) fail(where, header_field(f + "." + rf::kSize), "expected 3 positive numbers");
      h.object = make_box(ob.name, Eigen::Vector3d((*ob.size)[0], (*ob.size)[1], (*ob.size)[2]), ob.mass);
    } else {
      fail(where, header_field(f + "." + rf::kShape),
           std::string("expected ") + record_value::kShapeCylinder + ", " + record_value::kShapeSphere + " or " + record_value::kShapeBox +
               ", got '" + shape + "'");
    }
    for (int i = 0; i < 3; ++i) h.X_BO.p[i] = ob.X_BO.p[static_cast<std::size_t>(i)];
    for (int i = 0; i < 9; ++i) h.X_BO.R(i / 3, i % 3) = ob.X_BO.R[static_cast<std::size_t>(i)];
    if (!((h.X_BO.R.transpose() * h.X_BO.R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-6) || h.X_BO.R.determinant() < 0)
      fail(where, header_field(f + "." + rf::kPoseBO + "." + rf::kRotation), "not a rotation matrix");
    objects[ob.name] = std::move(h);
  }
  return objects;
}

}  // namespace

HandModel load_session_hand(const HeaderRecord& header, const std::string& where, const std::string& robots_dir) {
  try {
    std::error_code ec;  // a name the file system refuses (too long, …) is an unknown file, not an exception
    if (header.actuation) {
      const fs::path p = *header.actuation;
      if (!fs::exists(p, ec)) fail(where, header_field(rf::kActuation), telegrasp::quoted(p.string()) + ": no such actuation file");
      // A run on a hand given as a .urdf records that path: loaded as --robot loads it (the actuation
      // file beside it), not parsed as YAML.
      return load_robot(p.string(), std::nullopt);
    }
    const std::string name = header.hand.value_or(std::string());
    if (name.empty())
      fail(where, header_field(rf::kHand), std::string("expected a bundled hand name (or \"") + rf::kActuation + "\": path)");
    const fs::path dir = robots_dir.empty() ? bundled_robots_dir() : fs::path(robots_dir);
    const fs::path file = dir / name / "actuation.yaml";
    if (name.find('/') != std::string::npos || name == "." || name == ".." || !fs::exists(file, ec)) {
      std::string names;
      if (robots_dir.empty())
        for (const auto& n : bundled_robot_names()) names += (names.empty() ? "" : ", ") + n;
      fail(where, header_field(rf::kHand),
           "unknown hand " + telegrasp::quoted(name) + (names.empty() ? std::string() : " (bundled: " + names + ")"));
    }
    return load_hand(file);
  } catch (const ModelError& e) {
    throw SessionLogError(where + ": " + record_kind::kHeader + ": cannot load the hand: " + e.what());
  }
}

HandModel load_session_hand(const nlohmann::json& header, const std::string& where, const std::string& robots_dir) {
  return load_session_hand(read_record<HeaderRecord>(header, where), where, robots_dir);
}

namespace analysis_detail {

Eigen::VectorXd hand_actuators(const std::vector<double>& values, int na, const std::string& where, const std::string& field) {
  if (static_cast<int>(values.size()) != na)
    fail(where, field, "expected " + std::to_string(na) + " actuator values (the hand's), got " + std::to_string(values.size()));
  return Eigen::Map<const Eigen::VectorXd>(values.data(), na);
}

ValidationInput prepare_validation(const SessionRecords& log, const ValidationOptions& o, ValidationReport& R) {
  const HeaderRecord& header = log.header;
  const std::string where0 = log.where(0);
  R.margin_m = header.margin_m;
  if (!(R.margin_m >= 0.0 && R.margin_m < 0.1)) fail(where0, header_field(rf::kMarginM), "expected a margin in [0, 0.1) m");
  R.hand_spec = header.actuation ? nlohmann::json(*header.actuation).dump() : header.hand.value_or(std::string());
  ValidationInput in{load_session_hand(header, where0, o.robots_dir), {}, {}, {}, {}, {}};
  const HandModel& model = in.model;
  R.hand = model.name;
  const int na = model.num_actuators();
  for (const auto& act : model.actuators) {
    R.actuator_names.push_back(act.name);
    R.actuator_min.push_back(act.min);
    R.actuator_max.push_back(act.max);
  }
  in.objects = header_objects(header, where0);

  const std::string tick_a = field_path(record_kind::kTick, rf::kActuators);
  for (const auto& [index, tick] : log.ticks)
    in.commands.push_back(
        {index, tick.t, hand_actuators(tick.a, na, log.where(index), tick_a), tick.state == record_value::kStateTransition, tick.index});
  R.samples = log.samples.size();
  for (const auto& located : log.plans) {
    const PlanRecord& plan = located.record;
    if (plan.solved()) {
      in.solved_plans.push_back(&located);
      const double duration = plan.times_s.empty() ? 0.0 : std::max(0.0, plan.times_s.back());
      in.transitions.push_back({plan.t, plan.t + duration});
    } else {
      ++R.plans_refused;
    }
  }
  const std::string hold_a = field_path(record_kind::kHold, rf::kActuators);
  for (const auto& [index, hold] : log.holds) {
    if (hold.active) {
      HoldInterval h;
      h.record = index;
      h.object = hold.object;
      h.grasp = hold.grasp;
      h.t0 = hold.t;
      h.a = hand_actuators(hold.a, na, log.where(index), hold_a);
      in.holds.push_back(std::move(h));
    } else {
      for (auto it = in.holds.rbegin(); it != in.holds.rend(); ++it)
        if (it->object == hold.object && it->t1 == std::numeric_limits<double>::infinity()) {
          it->t1 = hold.t;
          break;
        }
    }
  }
  for (const auto& check : log.hold_checks) R.hold_checks_failed += !check.record.held;
  for (const auto& event : log.events) ++R.events[event.record.what];
  R.ticks = in.commands.size();
  R.holds = in.holds.size();
  // Transition intervals from the ticks' state as well (runs of "transition").
  const std::vector<Command>& ticks = in.commands;
  for (std::size_t j = 0; j < ticks.size();) {
    if (!ticks[j].transition) {
      ++j;
      continue;
    }
    const double t0 = ticks[j].t;
    while (j < ticks.size() && ticks[j].transition) ++j;
    in.transitions.push_back({t0, ticks[j - 1].t});
  }
  return in;
}

}  // namespace analysis_detail
}  // namespace telegrasp
