#include "telegrasp/sim/grasping_test.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <sstream>
#include <thread>

#include "telegrasp/sim/object_file.hpp"

namespace telegrasp {

namespace {

struct Spec {
  const char* name;
  const char* file;  // under objects_dir, or nullptr
  const char* ycb;   // description of the model
  double mass_kg;    // literature mass (MANIFEST), or the primitive's
  const char* power;
  const char* precision;
};

// Cutkosky's objects (seed 000 §VI) and the grasps Table 1 gives their shapes.
const Spec kSpecs[] = {
    {"disk", nullptr, nullptr, 0.08, "power_disk", "precision_disk"},
    {"ball", "eleramp_pybullet-object-models/pybullet_object_models/ycb_objects/YcbTennisBall/model.urdf", "YCB 056 tennis ball", 0.058,
     "power_sphere", "precision_sphere"},
    {"large-diameter cylinder", "eleramp_pybullet-object-models/pybullet_object_models/ycb_objects/YcbChipsCan/model.urdf",
     "YCB 001 chips can", 0.205, "large_diameter", "prismatic_2_finger"},
    {"tray", nullptr, nullptr, 0.2, "medium_wrap", "parallel_extension"},
    {"small-diameter cylinder", "ChenEating716_pybullet-URDF-models/urdf_models/models/large_marker/model.urdf", "YCB 040 large marker",
     0.0158, "small_diameter", "prismatic_2_finger"},
    {"pen/pencil", "ChenEating716_pybullet-URDF-models/urdf_models/models/small_marker/model.urdf", "YCB 041 small marker", 0.0082,
     "small_diameter", "palmar_pinch"},
    {"screwdriver", "ChenEating716_pybullet-URDF-models/urdf_models/models/phillips_screwdriver/model.urdf", "YCB 043 phillips screwdriver",
     0.097, "medium_wrap", "prismatic_2_finger"},
    {"cutting tool", "eleramp_pybullet-object-models/pybullet_object_models/ycb_objects/YcbScissors/model.urdf", "YCB 037 scissors", 0.082,
     "medium_wrap", "palmar_pinch"},
    {"test tube", "ColinKohler_BulletArm/bulletarm/pybullet/urdf/object/test_tube/test_tube1.urdf", "BulletArm test tube", 0.03,
     "small_diameter", "tip_pinch"},
    {"large tank", "eleramp_pybullet-object-models/pybullet_object_models/ycb_objects/YcbMustardBottle/model.urdf",
     "YCB 006 mustard bottle", 0.603, "large_diameter", "prismatic_2_finger"},
    {"small tank", "eleramp_pybullet-object-models/pybullet_object_models/ycb_objects/YcbTomatoSoupCan/model.urdf",
     "YCB 005 tomato soup can", 0.349, "medium_wrap", "prismatic_2_finger"},
};

// Primitive stand-ins (sizes of the YCB objects they replace; disk and tray always).
SimObject primitive(const std::string& name, double mass, std::string& source) {
  if (name == "disk") return source = "primitive: disk r 45 mm, 15 mm thick (a jar lid)", make_cylinder("disk", 0.045, 0.015, mass);
  if (name == "tray") return source = "primitive: tray 200 x 150 x 20 mm", make_box("tray", Eigen::Vector3d(0.2, 0.15, 0.02), mass);
  if (name == "ball") return source = "primitive: sphere r 32 mm", make_sphere("ball", 0.032, mass);
  if (name == "large-diameter cylinder") return source = "primitive: cylinder r 37 mm, 242 mm", make_cylinder(name, 0.037, 0.242, mass);
  if (name == "small-diameter cylinder") return source = "primitive: cylinder r 10 mm, 121 mm", make_cylinder(name, 0.010, 0.121, mass);
  if (name == "pen/pencil") return source = "primitive: cylinder r 6.5 mm, 137 mm", make_cylinder(name, 0.0065, 0.137, mass);
  if (name == "screwdriver") return source = "primitive: cylinder r 17 mm, 217 mm", make_cylinder(name, 0.017, 0.217, mass);
  if (name == "cutting tool") return source = "primitive: box 205 x 88 x 20 mm", make_box(name, Eigen::Vector3d(0.205, 0.088, 0.02), mass);
  if (name == "test tube") return source = "primitive: cylinder r 5 mm, 69 mm", make_cylinder(name, 0.005, 0.069, mass);
  if (name == "large tank") return source = "primitive: box 99 x 59 x 190 mm", make_box(name, Eigen::Vector3d(0.099, 0.059, 0.19), mass);
  source = "primitive: cylinder r 33 mm, 102 mm";
  return make_cylinder(name, 0.033, 0.102, mass);
}

std::string fmt(double v, int digits) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

}  // namespace

std::vector<TestObject> cutkosky_test_objects(const std::filesystem::path& objects_dir) {
  std::vector<TestObject> out;
  for (const Spec& s : kSpecs) {
    TestObject t;
    t.name = s.name;
    t.power_grasp = s.power;
    t.precision_grasp = s.precision;
    const bool have = s.file && !objects_dir.empty() && std::filesystem::exists(objects_dir / s.file);
    if (have) {
      t.object = load_object_file(objects_dir / s.file, s.mass_kg);
      t.source = std::string(s.ycb) + " (" + s.file + ")";
    } else {
      t.object = primitive(s.name, s.mass_kg, t.source);
    }
    t.object.name = s.name;
    out.push_back(std::move(t));
  }
  return out;
}

GraspingReport run_grasping_test(const std::vector<const HandModel*>& hands, const std::vector<TestObject>& objects, int threads) {
  const auto t0 = std::chrono::steady_clock::now();
  GraspingReport rep;
  rep.objects = objects;
  for (const HandModel* h : hands) {
    rep.hands.push_back(h->name);
    rep.tip_force_n.push_back(h->fingertips.empty() ? 0.0 : h->fingertips.front().max_force);
  }
  struct Job {
    size_t object, hand;
    bool power;
  };
  std::vector<Job> jobs;
  for (size_t o = 0; o < objects.size(); ++o)
    for (size_t h = 0; h < hands.size(); ++h)
      for (bool power : {true, false}) jobs.push_back({o, h, power});
  rep.results.resize(jobs.size());
  std::atomic<size_t> next{0};
  std::mutex error_mutex;
  std::string first_error;
  auto worker = [&] {
    for (size_t k; (k = next++) < jobs.size();) try {
        const Job& j = jobs[k];
        const TestObject& t = objects[j.object];
        const HandModel& m = *hands[j.hand];
        GraspingResult& r = rep.results[k];
        r.object = t.name, r.hand = m.name, r.power = j.power;
        r.grasp = j.power ? t.power_grasp : t.precision_grasp;
        GraspPlanOptions po;
        po.grasps = {r.grasp};
        po.validate = 3;
        const GraspPlan plan = plan_grasp(m, t.object, po);
        r.planned = plan.found;
        r.epsilon = plan.best.epsilon;
        if (plan.found) r.hold = evaluate_hold(m, plan.best.hold);
        else r.hold.reason = plan.reason;
      } catch (const std::exception& e) {
        // A bad hand or object: recorded, and the run fails once every worker is done.
        std::lock_guard<std::mutex> lock(error_mutex);
        if (first_error.empty()) first_error = e.what();
        rep.results[k].hold.reason = e.what();
      }
  };
  std::vector<std::thread> pool;
  for (int i = 0; i < std::max(1, threads); ++i) pool.emplace_back(worker);
  for (auto& th : pool) th.join();
  if (!first_error.empty()) throw ModelError("grasping test: " + first_error);
  rep.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

std::string GraspingReport::markdown() const {
  std::ostringstream md;
  auto find = [&](const std::string& object, const std::string& hand, bool power) -> const GraspingResult* {
    for (const GraspingResult& r : results)
      if (r.object == object && r.hand == hand && r.power == power) return &r;
    return nullptr;
  };
  auto cell = [&](const GraspingResult* r) -> std::string {
    if (!r) return "–";
    if (!r->planned) return "✗ `" + r->grasp + "` (no placement held)";
    if (!r->hold.held) return "✗ `" + r->grasp + "` (" + r->hold.reason + ")";
    return "✓ `" + r->grasp + "` " + (r->hold.payload_at_cap ? "≥ " : "") + fmt(r->hold.max_payload_kg, 2) + " kg";
  };
  md << "# Grasping test (seed 000 §VI, Cutkosky's objects) in the Bullet world\n\n";
  const HoldOptions defaults;
  md << "Success: held in all six gravity directions and the shake (slip < " << fmt(defaults.slip_limit_m * 1e3, 0) << " mm, rotation < "
     << fmt(defaults.rotation_limit_rad * 180.0 / M_PI, 0) << "° per " << fmt(defaults.phase_s, 1)
     << " s phase); payload: the growing load along the palm normal at 1 mm displacement (≥: the " << fmt(defaults.load_max_n, 0)
     << " N cap did not move it). Grasp placed by the planner restricted to the grasp (100 candidates, Ferrari–Canny epsilon, best 3 "
        "validated). Friction "
     << fmt(SimOptions{}.friction, 1) << ", fingertip forces from the actuation files";
  for (size_t h = 0; h < hands.size(); ++h)
    md << (h ? ", " : " (") << hands[h] << " " << fmt(tip_force_n.size() > h ? tip_force_n[h] : 0.0, 0) << " N";
  md << (hands.empty() ? "" : ")") << ".\n\n";
  md << "| object | model | mass kg |";
  for (const std::string& h : hands) md << " " << h << " power | " << h << " precision |";
  md << "\n|---|---|---|";
  for (size_t i = 0; i < hands.size(); ++i) md << "---|---|";
  md << "\n";
  for (const TestObject& t : objects) {
    md << "| " << t.name << " | " << t.source << " | " << fmt(t.object.mass_kg, 3) << " |";
    for (const std::string& h : hands) md << " " << cell(find(t.name, h, true)) << " | " << cell(find(t.name, h, false)) << " |";
    md << "\n";
  }
  md << "\n## Summary\n\n| hand | power grasps held | precision grasps held | median payload of held power grasps kg "
        "|\n|---|---|---|---|\n";
  struct Sum {
    int power = 0, precision = 0;
    double median = 0.0;
  };
  std::vector<Sum> sums;
  for (const std::string& h : hands) {
    Sum s;
    std::vector<double> pay;
    for (const GraspingResult& r : results) {
      if (r.hand != h || !r.planned || !r.hold.held) continue;
      if (r.power) ++s.power, pay.push_back(r.hold.max_payload_kg);
      else ++s.precision;
    }
    if (!pay.empty()) {
      std::sort(pay.begin(), pay.end());
      s.median = pay.size() % 2 ? pay[pay.size() / 2] : 0.5 * (pay[pay.size() / 2 - 1] + pay[pay.size() / 2]);
    }
    sums.push_back(s);
    md << "| " << h << " | " << s.power << " / " << objects.size() << " | " << s.precision << " / " << objects.size() << " | "
       << fmt(s.median, 2) << " |\n";
  }
  md << "\nWall time: " << fmt(wall_s, 1) << " s.\n";
  const auto ri = std::find(hands.begin(), hands.end(), "robotiq_3f");
  const auto si = std::find(hands.begin(), hands.end(), "schunk_svh");
  if (ri != hands.end() && si != hands.end()) {
    const Sum& R = sums[static_cast<size_t>(ri - hands.begin())];
    const Sum& S = sums[static_cast<size_t>(si - hands.begin())];
    md << "\n## The seed's conclusions against the simulation\n\n";
    const bool similar = std::abs(R.power - S.power) <= 2;
    md << "- \"Both grippers had similar performance results in the power grasps test\": " << (similar ? "agrees" : "DISAGREES")
       << " — Robotiq " << R.power << ", SVH " << S.power << " power grasps held (similar: within 2).\n";
    // Payload on the objects both hands hold in power.
    std::vector<double> ratio;
    for (const TestObject& t : objects) {
      const GraspingResult* a = find(t.name, "robotiq_3f", true);
      const GraspingResult* b = find(t.name, "schunk_svh", true);
      if (a && b && a->planned && b->planned && a->hold.held && b->hold.held && b->hold.max_payload_kg > 0)
        ratio.push_back(a->hold.max_payload_kg / b->hold.max_payload_kg);
    }
    if (ratio.empty()) {
      md << "- \"The Robotiq Gripper had higher payload capabilities\": cannot be checked — no object is held in a power grasp by both "
            "hands.\n";
    } else {
      std::sort(ratio.begin(), ratio.end());
      const double med = ratio[ratio.size() / 2];
      md << "- \"The Robotiq Gripper had higher payload capabilities\": " << (med > 1.0 ? "agrees" : "DISAGREES") << " — on the "
         << ratio.size() << " objects both hold in power, the Robotiq's payload is " << fmt(med, 1) << "× the SVH's (median ratio).\n";
    }
    md << "- \"In the precision grasps, the SVH hand handled more grasps\": " << (S.precision > R.precision ? "agrees" : "DISAGREES")
       << " — SVH " << S.precision << ", Robotiq " << R.precision << " precision grasps held.\n";
  }
  return md.str();
}

}  // namespace telegrasp
