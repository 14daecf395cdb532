// hold: the Bullet hold validation from the command line.
#include <Eigen/Geometry>
#include <algorithm>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "commands.hpp"
#include "telegrasp/model/grasp_taxonomy.hpp"
#include "telegrasp/model/loader.hpp"
#include "telegrasp/sim/grasp_planner.hpp"
#include "telegrasp/sim/grasping_test.hpp"
#include "telegrasp/sim/hold.hpp"
#include "telegrasp/sim/object_file.hpp"
#include "telegrasp/util/output_file.hpp"

namespace telegrasp::cli {
namespace {

using nlohmann::json;

double positive(const std::optional<double>& v, double fallback, const std::string& flag, double hi) {
  if (!v) return fallback;
  if (!(*v > 0.0 && *v <= hi)) throw InputError(flag + ": expected a value in (0, " + std::to_string(hi) + "], got " + std::to_string(*v));
  return *v;
}

}  // namespace

SimObject make_cli_object(const ObjectArgs& o) {
  const std::string& name = o.object;
  // Size options only where they mean something.
  const bool round = name == "sphere" || name == "cylinder" || name == "disk";
  if (o.radius && !round) throw InputError("--radius: applies to sphere, cylinder and disk, not '" + name + "'");
  if (o.length && !(name == "cylinder" || name == "disk")) throw InputError("--length: applies to cylinder and disk, not '" + name + "'");
  if (o.size && name != "box") throw InputError("--size: applies to box, not '" + name + "'");
  if (o.mass && !(*o.mass >= 0.001 && *o.mass <= 1000.0))
    throw InputError("--mass: expected 0.001 .. 1000 kg, got " + std::to_string(*o.mass));
  const double mass = positive(o.mass, 0.2, "--mass", 1000.0);
  if (name == "sphere") return make_sphere("sphere", positive(o.radius, 0.035, "--radius", 0.5), mass);
  if (name == "cylinder")
    return make_cylinder("cylinder", positive(o.radius, 0.033, "--radius", 0.5), positive(o.length, 0.12, "--length", 1.0), mass);
  if (name == "disk")
    return make_cylinder("disk", positive(o.radius, 0.05, "--radius", 0.5), positive(o.length, 0.015, "--length", 1.0), mass);
  if (name == "box") {
    Eigen::Vector3d size(0.05, 0.05, 0.05);
    if (o.size) {
      const auto parts = split(*o.size, ',');
      if (parts.size() != 3) throw InputError("--size: expected x,y,z in m, got '" + *o.size + "'");
      for (int i = 0; i < 3; ++i) {
        size[i] = parse_number(parts[static_cast<size_t>(i)], "--size");
        if (!(size[i] > 0.0 && size[i] <= 1.0)) throw InputError("--size: each edge in (0, 1] m");
      }
    }
    return make_box("box", size, mass);
  }
  const std::filesystem::path path(name);
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".urdf" || ext == ".obj" || ext == ".stl") {
    if (!std::filesystem::exists(path)) throw InputError("--object: no file '" + name + "'");
    // The file's mass unless --mass is given (OBJ/STL: 0.1 kg).
    SimObject obj = load_object_file(path, o.mass ? std::optional<double>(mass) : std::nullopt);
    if (!(obj.mass_kg > 0.0)) throw InputError("--object: '" + name + "' is static (mass 0); give --mass to hold it");
    if (!(obj.mass_kg >= 0.001 && obj.mass_kg <= 1000.0))
      throw InputError("--object: '" + name + "': mass " + std::to_string(obj.mass_kg) + " kg outside 0.001 .. 1000 kg; give --mass");
    return obj;
  }
  throw InputError("--object: expected sphere, cylinder, box, disk or an .urdf/.obj/.stl file, got '" + name + "'");
}

int cmd_hold(const RobotArgs& r, const ObjectArgs& obj, const std::string& grasp, bool as_json) {
  return run_guarded([&] {
    const HandModel m = load_hand(r);
    const SimObject object = make_cli_object(obj);
    const HoldCase c = make_hold_case(m, grasp, object);
    const HoldReport rep = evaluate_hold(m, c);
    json fingers = json::object();
    for (size_t f = 0; f < rep.finger_names.size(); ++f) fingers[rep.finger_names[f]] = rep.contacts_per_finger[f];
    json phases = json::array();
    for (const HoldPhase& p : rep.phases)
      phases.push_back({{"name", p.name}, {"slip_m", p.slip_m}, {"rotation_rad", p.rotation_rad}, {"held", p.held}});
    const json out = {{"robot", m.name},
                      {"object", object.name},
                      {"grasp", grasp},
                      {"mass_kg", object.mass_kg},
                      {"grasped", rep.grasped},
                      {"held", rep.held},
                      {"reason", rep.reason},
                      {"slip_m", rep.slip_m},
                      {"rotation_rad", rep.rotation_rad},
                      {"max_payload_kg", rep.max_payload_kg},
                      {"payload_at_cap", rep.payload_at_cap},
                      {"max_contact_force_n", rep.max_contact_force_n},
                      {"contacts_per_finger", fingers},
                      {"phases", phases},
                      {"object_position_m", {c.X_HO.p.x(), c.X_HO.p.y(), c.X_HO.p.z()}},
                      {"sim_time_s", rep.sim_time_s},
                      {"wall_time_s", rep.wall_time_s}};
    if (as_json) {
      std::cout << out.dump(2, ' ', false, json::error_handler_t::replace) << "\n";
    } else {
      std::cout << m.name << " " << grasp << " on " << object.name << " (" << object.mass_kg << " kg): " << (rep.held ? "held" : "not held")
                << (rep.reason.empty() ? "" : " — " + rep.reason) << "\n"
                << "  slip " << rep.slip_m * 1e3 << " mm, rotation " << rep.rotation_rad * 180.0 / M_PI << " deg, max payload "
                << rep.max_payload_kg << " kg" << (rep.payload_at_cap ? " (at the load cap)" : "") << ", max contact force "
                << rep.max_contact_force_n << " N\n";
      for (const HoldPhase& p : rep.phases)
        std::cout << "  " << p.name << ": slip " << p.slip_m * 1e3 << " mm, rotation " << p.rotation_rad * 180.0 / M_PI << " deg\n";
      std::cout << "  simulated " << rep.sim_time_s << " s in " << rep.wall_time_s << " s wall\n";
    }
    return 0;
  });
}

namespace {
json pose_json(const Pose& X) {
  const Eigen::Quaterniond q(X.R);
  return {{"position_m", {X.p.x(), X.p.y(), X.p.z()}}, {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
}
json vec_json(const Eigen::VectorXd& v) {
  json a = json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}
}  // namespace

int cmd_grasp_plan(const RobotArgs& r, const ObjectArgs& obj, int candidates, int validate, bool as_json) {
  return run_guarded([&] {
    if (candidates < 1 || candidates > 10000) throw InputError("--candidates: expected 1..10000");
    if (validate < 0 || validate > 100) throw InputError("--validate: expected 0..100");
    const HandModel m = load_hand(r);
    const SimObject object = make_cli_object(obj);
    GraspPlanOptions o;
    o.candidates = candidates;
    o.validate = validate;
    const GraspPlan p = plan_grasp(m, object, o);
    const GraspDefinition* def = find_grasp(p.best.grasp);
    json ranked = json::array();
    for (size_t k = 0; k < p.ranked.size() && k < 10; ++k)
      ranked.push_back({{"grasp", p.ranked[k].grasp}, {"epsilon", p.ranked[k].epsilon}, {"contacts", p.ranked[k].contacts}});
    json validated = json::array();
    for (size_t k = 0; k < p.validated.size(); ++k)
      validated.push_back({{"grasp", p.ranked[static_cast<size_t>(p.validated_index[k])].grasp},
                           {"epsilon", p.ranked[static_cast<size_t>(p.validated_index[k])].epsilon},
                           {"held", p.validated[k].held},
                           {"slip_m", p.validated[k].slip_m},
                           {"rotation_rad", p.validated[k].rotation_rad},
                           {"reason", p.validated[k].reason}});
    const json out = {{"robot", m.name},
                      {"object", object.name},
                      {"shape_class", to_string(p.shape.shape_class)},
                      {"extents_m", {p.shape.extents_m[0], p.shape.extents_m[1], p.shape.extents_m[2]}},
                      {"found", p.found},
                      {"reason", p.reason},
                      {"grasp", p.best.grasp},
                      {"mode", def ? to_string(def->mode) : ""},
                      {"X_OH", pose_json(p.best.X_OH)},
                      {"actuators_open", vec_json(p.best.hold.a_open)},
                      {"actuators_close", vec_json(p.best.hold.a_close)},
                      {"actuators_contact", vec_json(p.best.a_contact)},
                      {"epsilon", p.best.epsilon},
                      {"held", p.best_report.held},
                      {"slip_m", p.best_report.slip_m},
                      {"rotation_rad", p.best_report.rotation_rad},
                      {"max_contact_force_n", p.best_report.max_contact_force_n},
                      {"candidates", p.ranked.size()},
                      {"top", ranked},
                      {"validated", validated},
                      {"scoring_wall_s", p.scoring_wall_s},
                      {"validation_wall_s", p.validation_wall_s}};
    if (as_json) {
      std::cout << out.dump(2, ' ', false, json::error_handler_t::replace) << "\n";
    } else {
      std::cout << m.name << " on " << object.name << " (" << to_string(p.shape.shape_class)
                << "): " << (p.found ? "best " + p.best.grasp : "no validated grasp — " + p.reason) << ", epsilon " << p.best.epsilon
                << (p.found ? ", held in Bullet" : "") << "\n";
      for (const auto& v : validated)
        std::cout << "  validated " << v["grasp"].get<std::string>() << ": epsilon " << v["epsilon"].get<double>() << ", "
                  << (v["held"].get<bool>() ? "held" : "not held (" + v["reason"].get<std::string>() + ")") << "\n";
      std::cout << "  " << p.ranked.size() << " candidates scored in " << p.scoring_wall_s << " s, validated in " << p.validation_wall_s
                << " s\n";
    }
    return 0;
  });
}

int cmd_taxonomy_test(const std::string& robots, const std::string& output, const std::optional<std::string>& objects_dir, int threads,
                      bool as_json) {
  return run_guarded([&] {
    if (threads < 1 || threads > 64) throw InputError("--threads: expected 1..64");
    check_output_path(output, "--output");  // checked first: a bad path fails before the run, not after it
    std::vector<HandModel> models;
    for (const std::string& name : split(robots, ',')) {
      RobotArgs r;
      r.robot = name;
      models.push_back(load_hand(r));
    }
    if (models.empty()) throw InputError("--robots: expected a comma-separated list of hands");
    std::vector<const HandModel*> hands;
    for (const HandModel& m : models) hands.push_back(&m);
    std::filesystem::path dir;
    const bool primitives_only = objects_dir && *objects_dir == "none";
    if (primitives_only) {
      // dir stays empty: every object a primitive stand-in
    } else if (objects_dir) {
      dir = *objects_dir;
      if (!std::filesystem::is_directory(dir)) throw InputError("--objects: no directory '" + *objects_dir + "'");
    } else {
      for (const char* guess : {"../shared/reference/objects", "../../shared/reference/objects"})
        if (std::filesystem::is_directory(guess)) {
          dir = guess;
          break;
        }
    }
    const std::vector<TestObject> objects = cutkosky_test_objects(dir);
    if (objects_dir && !primitives_only &&
        std::all_of(objects.begin(), objects.end(), [](const TestObject& t) { return t.source.rfind("primitive", 0) == 0; }))
      throw InputError("--objects: no object models under '" + *objects_dir + "' (expected the layout of ../shared/reference/objects)");
    const GraspingReport rep = run_grasping_test(hands, objects, threads);
    const std::string md = rep.markdown();
    write_output_file(output, md);
    if (as_json) {
      json rows = json::array();
      for (const GraspingResult& r : rep.results)
        rows.push_back({{"object", r.object},
                        {"hand", r.hand},
                        {"grasp", r.grasp},
                        {"power", r.power},
                        {"planned", r.planned},
                        {"held", r.planned && r.hold.held},
                        {"max_payload_kg", r.hold.max_payload_kg},
                        {"payload_at_cap", r.hold.payload_at_cap},
                        {"max_contact_force_n", r.hold.max_contact_force_n},
                        {"epsilon", r.epsilon},
                        {"reason", r.hold.reason}});
      std::cout << json{{"output", output}, {"objects_dir", dir.string()}, {"results", rows}, {"wall_time_s", rep.wall_s}}.dump(
                       2, ' ', false, json::error_handler_t::replace)
                << "\n";
    } else {
      std::cout << md;
    }
    return 0;
  });
}

}  // namespace telegrasp::cli
