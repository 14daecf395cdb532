#include "telegrasp/model/loader.hpp"

#include <urdf_parser/urdf_parser.h>
#include <yaml-cpp/yaml.h>

#include <console_bridge/console.h>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>

#include "loader_detail.hpp"
#include "telegrasp/model/grasp_taxonomy.hpp"
#include "telegrasp/model/human_hand_joints.hpp"
#include "telegrasp/model/third_party_log.hpp"
#include "telegrasp/model/urdf_file.hpp"
#include "telegrasp/util/excerpt.hpp"
#include "telegrasp/yaml/keys.hpp"

namespace telegrasp {
namespace fs = std::filesystem;

namespace {

// ---------------------------------------------------------------------------------------------
// Error helpers

using model_detail::fail;
using model_detail::q;
using model_detail::shown;

std::string where(const fs::path& file, const YAML::Node& node) {
  std::ostringstream s;
  s << shown(file);
  if (node.Mark().line >= 0) s << ":" << node.Mark().line + 1;
  return s.str();
}

// urdfdom reports problems through console_bridge (which would print "Error: ..." lines on stderr):
// collect them instead, so the one error message names them.
class CollectingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override { add(text, level); }
  void add(const std::string& text, console_bridge::LogLevel level) {
    if (level < console_bridge::CONSOLE_BRIDGE_LOG_ERROR) return;  // debug, info and warnings: not a reason to refuse
    if (!errors.empty()) errors += "; ";
    errors += text;
  }
  std::string errors;
};

std::mutex console_bridge_mutex;

// The whole of a file the loader reads: a regular, readable file. `what` names its role ("URDF",
// "actuation file"), `origin` where its path came from ("act.yaml:3: urdf", "--robot"), when known.
std::string path_head(const fs::path& path, const std::string& what, const std::string& origin) {
  return origin.empty() ? q(path.string()) + ": " + what : origin + ": " + what + " " + q(path.string());
}

void require_regular_file(const fs::path& path, const std::string& what, const std::string& origin) {
  const std::string head = path_head(path, what, origin);
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (st.type() == fs::file_type::not_found) fail(head + ": no such file (cannot open it); expected an existing file");
  if (ec) fail(head + ": cannot be read (" + ec.message() + "); expected a readable file");
  if (st.type() == fs::file_type::directory) fail(head + ": is a directory; expected a regular file");
  if (st.type() != fs::file_type::regular) fail(head + ": is not a regular file; expected a regular file");
}

std::string read_file(const fs::path& path, const std::string& what, const std::string& origin = "") {
  require_regular_file(path, what, origin);
  const std::string head = path_head(path, what, origin);
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(head + ": cannot open it (" + std::strerror(errno) + "); expected a readable file");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) fail(head + ": read error (" + std::strerror(errno) + ")");
  return s.str();
}

bool finite(double v) { return std::isfinite(v); }

// The largest magnitude an actuation-file number may have: far beyond any real hand (lengths in m,
// angles in rad, actuator counts), small enough that differences and products stay finite.
constexpr double kMaxMagnitude = 1e9;
// The most entries an actuation-file list may hold (a hand has tens): bounds the loader's work.
constexpr size_t kMaxEntries = 10000;

using yaml::kind_of;  // "a list", "a mapping", "a scalar", "nothing"

// ---------------------------------------------------------------------------------------------
// YAML field access with messages naming file, line and field

struct Yaml {
  fs::path file;

  YAML::Node require(const YAML::Node& parent, const std::string& key, const std::string& field) const {
    if (!parent.IsMap()) fail(where(file, parent) + ": " + field + ": expected a mapping, got " + kind_of(parent));
    YAML::Node n = parent[key];
    if (!n) fail(where(file, parent) + ": " + field + "." + key + ": missing (required)");
    return n;
  }

  double number(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) fail(where(file, n) + ": " + field + ": expected a number, got " + kind_of(n));
    double v = 0.0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(where(file, n) + ": " + field + ": expected a number, got " + q(n.Scalar()));
    }
    if (!finite(v)) fail(where(file, n) + ": " + field + ": expected a finite number, got " + q(n.Scalar()));
    if (std::abs(v) > kMaxMagnitude)
      fail(where(file, n) + ": " + field + ": expected a number of magnitude at most 1e9, got " + q(n.Scalar()));
    return v;
  }

  std::string string(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) fail(where(file, n) + ": " + field + ": expected a non-empty string, got " + kind_of(n));
    if (n.Scalar().empty()) fail(where(file, n) + ": " + field + ": expected a non-empty string, got an empty one");
    return n.Scalar();
  }

  Eigen::Vector3d vec3(const YAML::Node& n, const std::string& field) const {
    if (!n.IsSequence() || n.size() != 3)
      fail(where(file, n) + ": " + field + ": expected a list of 3 numbers [x, y, z], got " +
           (n.IsSequence() ? "a list of " + std::to_string(n.size()) : std::string(kind_of(n))));
    return {number(n[0], field + "[0]"), number(n[1], field + "[1]"), number(n[2], field + "[2]")};
  }

  double number_or(const YAML::Node& parent, const std::string& key, double fallback, const std::string& field) const {
    YAML::Node n = parent[key];
    return n ? number(n, field + "." + key) : fallback;
  }

  /// n is a list of at most kMaxEntries entries (`what` describes one entry for the message).
  void list(const YAML::Node& n, const std::string& field, const char* what, bool non_empty = false) const {
    if (!n.IsSequence()) fail(where(file, n) + ": " + field + ": expected a list of " + what + ", got " + kind_of(n));
    if (non_empty && n.size() == 0) fail(where(file, n) + ": " + field + ": empty; expected a non-empty list of " + what);
    if (n.size() > kMaxEntries)
      fail(where(file, n) + ": " + field + ": " + std::to_string(n.size()) + " entries; expected at most " + std::to_string(kMaxEntries));
  }

  /// n is a mapping whose keys are names (scalars), each given once: yaml-cpp keeps a duplicated
  /// key and answers a lookup with the first, so a second value would be ignored without a word.
  /// field: the mapping's dotted name, "" for the document.
  void map(const YAML::Node& n, const std::string& field, const char* expected = "a mapping") const {
    if (!n.IsMap())
      fail(where(file, n) + ": " + (field.empty() ? std::string("(top level)") : field) + ": expected " + expected + ", got " + kind_of(n));
    yaml::check_keys<ModelError>(n, shown(file), field);
  }

  /// map(), and each key one of `allowed`.
  void only_keys(const YAML::Node& n, std::initializer_list<const char*> allowed, const std::string& field) const {
    map(n, field);
    yaml::check_keys<ModelError>(n, shown(file), field, std::vector<std::string>(allowed.begin(), allowed.end()));
  }
};

// ---------------------------------------------------------------------------------------------
// Actuation file

// A mapping actuator: value under parent[key] (field f) into out; within the limits when check_range.
void read_actuator_map(const Yaml& y, const HandModel& model, const YAML::Node& parent, const char* key, const std::string& f,
                       Eigen::VectorXd& out, bool check_range) {
  const YAML::Node mp = y.require(parent, key, f);
  y.map(mp, f + "." + key, "a mapping actuator: value");
  for (const auto& kv : mp) {
    const std::string an = kv.first.Scalar();
    const int ai = model.find_actuator(an);
    if (ai < 0) fail(where(y.file, kv.first) + ": " + f + "." + key + ": no actuator named " + q(an));
    out[ai] = y.number(kv.second, f + "." + key + "." + an);
    const Actuator& a = model.actuators[static_cast<size_t>(ai)];
    if (check_range && (out[ai] < a.min || out[ai] > a.max))
      fail(where(y.file, kv.second) + ": " + f + "." + key + "." + an + ": " + q(kv.second.Scalar()) +
           " is outside the limits; expected within [" + std::to_string(a.min) + ", " + std::to_string(a.max) + "] " + a.unit);
  }
}

void load_actuation(const Yaml& y, const YAML::Node& root, double scale, HandModel& model) {
  // Actuators.
  const YAML::Node acts = y.require(root, "actuators", "(top level)");
  y.list(acts, "actuators", "actuators", true);
  for (size_t i = 0; i < acts.size(); ++i) {
    const std::string f = "actuators[" + std::to_string(i) + "]";
    const YAML::Node n = acts[i];
    if (!n.IsMap()) fail(where(y.file, n) + ": " + f + ": expected a mapping with name, unit, min, max, max_speed");
    y.only_keys(n, {"name", "unit", "min", "max", "max_speed", "home", "underactuated", "description"}, f);
    Actuator a;
    a.name = y.string(y.require(n, "name", f), f + ".name");
    a.unit = y.string(y.require(n, "unit", f), f + ".unit");
    a.min = y.number(y.require(n, "min", f), f + ".min");
    a.max = y.number(y.require(n, "max", f), f + ".max");
    a.max_speed = y.number(y.require(n, "max_speed", f), f + ".max_speed");
    a.home = y.number_or(n, "home", a.min, f);
    if (const YAML::Node u = n["underactuated"]) {
      if (!u.IsScalar() || (u.Scalar() != "true" && u.Scalar() != "false"))
        fail(where(y.file, u) + ": " + f + ".underactuated: expected true or false");
      a.underactuated = u.Scalar() == "true";
    }
    if (!(a.min < a.max)) fail(where(y.file, n) + ": " + f + ": expected min < max");
    if (!(a.max_speed > 0)) fail(where(y.file, n) + ": " + f + ".max_speed: expected > 0 (" + a.unit + "/s)");
    if (a.home < a.min || a.home > a.max) fail(where(y.file, n) + ": " + f + ".home: expected within [min, max]");
    if (model.find_actuator(a.name) >= 0) fail(where(y.file, n) + ": " + f + ".name: duplicate actuator " + q(a.name));
    model.actuators.push_back(a);
  }

  // Couplings and held joints.
  model.couplings.assign(model.q_joint.size(), Coupling{});
  std::vector<bool> assigned(model.q_joint.size(), false);
  auto joint_q = [&](const YAML::Node& n, const std::string& f) {
    const std::string jn = y.string(y.require(n, "joint", f), f + ".joint");
    const int ji = model.find_joint(jn);
    if (ji < 0) fail(where(y.file, n) + ": " + f + ".joint: no joint " + q(jn) + " in " + shown(model.urdf_path));
    const int qi = model.joints[ji].q_index;
    if (qi < 0) fail(where(y.file, n) + ": " + f + ".joint: " + q(jn) + " is fixed; expected a movable joint");
    if (assigned[qi]) fail(where(y.file, n) + ": " + f + ".joint: " + q(jn) + " is already coupled or held");
    assigned[qi] = true;
    return qi;
  };
  if (const YAML::Node cps = root["couplings"]) {
    y.list(cps, "couplings", "{joint, actuator, knots or multiplier}");
    for (size_t i = 0; i < cps.size(); ++i) {
      const std::string f = "couplings[" + std::to_string(i) + "]";
      const YAML::Node n = cps[i];
      if (!n.IsMap()) fail(where(y.file, n) + ": " + f + ": expected a mapping with joint, actuator and knots or multiplier");
      y.only_keys(n, {"joint", "actuator", "knots", "multiplier", "offset"}, f);
      const int qi = joint_q(n, f);
      Coupling& c = model.couplings[qi];
      const std::string an = y.string(y.require(n, "actuator", f), f + ".actuator");
      c.actuator = model.find_actuator(an);
      if (c.actuator < 0) fail(where(y.file, n) + ": " + f + ".actuator: no actuator named " + q(an));
      const Actuator& act = model.actuators[c.actuator];
      const Joint& jt = model.joints[model.q_joint[qi]];
      const double lin = jt.type == JointType::kPrismatic ? scale : 1.0;
      if (n["knots"] && n["multiplier"]) fail(where(y.file, n) + ": " + f + ": give either knots or multiplier, not both");
      if (n["knots"] && n["offset"])
        fail(where(y.file, n["offset"]) + ": " + f + ".offset: applies to a multiplier; expected no offset with knots");
      if (const YAML::Node k = n["knots"]) {
        if (!k.IsSequence() || k.size() < 2)
          fail(where(y.file, k) + ": " + f + ".knots: expected a list of at least two [actuator, joint] pairs");
        for (size_t m = 0; m < k.size(); ++m) {
          const std::string kf = f + ".knots[" + std::to_string(m) + "]";
          if (!k[m].IsSequence() || k[m].size() != 2) fail(where(y.file, k[m]) + ": " + kf + ": expected [actuator value, joint value]");
          c.a_knots.push_back(y.number(k[m][0], kf + "[0]"));
          c.q_knots.push_back(lin * y.number(k[m][1], kf + "[1]"));
          if (m > 0 && !(c.a_knots[m] > c.a_knots[m - 1]))
            fail(where(y.file, k[m]) + ": " + kf + ": expected actuator values strictly increasing");
        }
      } else if (const YAML::Node mult = n["multiplier"]) {
        const double mk = y.number(mult, f + ".multiplier");
        const double off = lin * y.number_or(n, "offset", 0.0, f);
        c.a_knots = {act.min, act.max};
        c.q_knots = {off + lin * mk * act.min, off + lin * mk * act.max};
      } else {
        fail(where(y.file, n) + ": " + f + ": expected 'knots' or 'multiplier'");
      }
    }
  }
  if (const YAML::Node held = root["held"]) {
    y.list(held, "held", "{joint, value}");
    for (size_t i = 0; i < held.size(); ++i) {
      const std::string f = "held[" + std::to_string(i) + "]";
      y.only_keys(held[i], {"joint", "value"}, f);
      const int qi = joint_q(held[i], f);
      const Joint& jt = model.joints[model.q_joint[qi]];
      double v = y.number(y.require(held[i], "value", f), f + ".value");
      if (jt.type == JointType::kPrismatic) v *= scale;
      if (v < jt.lower || v > jt.upper) fail(where(y.file, held[i]) + ": " + f + ".value: expected within the joint limits");
      model.couplings[qi].held_value = v;
    }
  }
  for (size_t qi = 0; qi < assigned.size(); ++qi) {
    if (!assigned[qi])
      fail((root["couplings"] ? where(y.file, root["couplings"]) : shown(y.file) + ":1") + ": couplings: movable joint " +
           q(model.joints[model.q_joint[qi]].name) + " is neither coupled to an actuator nor listed under held; expected one of the two");
  }

  // Palm.
  if (const YAML::Node pn = root["palm"]) {
    y.only_keys(pn, {"point", "normal"}, "palm");
    model.palm.p_B = scale * y.vec3(y.require(pn, "point", "palm"), "palm.point");
    model.palm.n_B = y.vec3(y.require(pn, "normal", "palm"), "palm.normal");
    if (!(model.palm.n_B.norm() > 1e-9)) fail(where(y.file, pn) + ": palm.normal: expected a non-zero vector");
    model.palm.n_B.normalize();
    model.palm.declared = true;
  }

  // Fingertips.
  if (const YAML::Node tips = root["fingertips"]) {
    y.list(tips, "fingertips", "fingertips");
    for (size_t i = 0; i < tips.size(); ++i) {
      const std::string f = "fingertips[" + std::to_string(i) + "]";
      const YAML::Node n = tips[i];
      y.only_keys(n, {"name", "link", "position", "normal", "max_force_n", "workspace", "description"}, f);
      Fingertip t;
      t.name = y.string(y.require(n, "name", f), f + ".name");
      if (model.find_fingertip(t.name) >= 0) fail(where(y.file, n) + ": " + f + ".name: duplicate fingertip " + q(t.name));
      const std::string ln = y.string(y.require(n, "link", f), f + ".link");
      t.link = model.find_link(ln);
      if (t.link < 0) fail(where(y.file, n) + ": " + f + ".link: no link " + q(ln) + " in " + shown(model.urdf_path));
      t.p_LF = scale * y.vec3(y.require(n, "position", f), f + ".position");
      if (n["normal"]) {
        t.n_L = y.vec3(n["normal"], f + ".normal");
        if (!(t.n_L.norm() > 1e-9)) fail(where(y.file, n["normal"]) + ": " + f + ".normal: expected a non-zero vector");
        t.n_L.normalize();
      }
      t.max_force = y.number_or(n, "max_force_n", 0.0, f);
      if (t.max_force < 0) fail(where(y.file, n) + ": " + f + ".max_force_n: expected >= 0");
      if (const YAML::Node ws = n["workspace"]) {
        y.only_keys(ws, {"min", "max"}, f + ".workspace");
        Eigen::Vector3d lo = scale * y.vec3(y.require(ws, "min", f + ".workspace"), f + ".workspace.min");
        Eigen::Vector3d hi = scale * y.vec3(y.require(ws, "max", f + ".workspace"), f + ".workspace.max");
        if (!(lo.array() < hi.array()).all()) fail(where(y.file, ws) + ": " + f + ".workspace: expected min < max on every axis");
        t.workspace_B = std::make_pair(lo, hi);
      }
      for (int l = t.link; l > 0; l = model.links[l].parent_link) {
        const int ji = model.links[l].parent_joint;
        if (model.joints[ji].movable()) t.chain_joints.push_back(ji);
      }
      std::reverse(t.chain_joints.begin(), t.chain_joints.end());
      model.fingertips.push_back(std::move(t));
    }
  }

  // Modes.
  if (const YAML::Node modes = root["modes"]) {
    y.list(modes, "modes", "modes");
    for (size_t i = 0; i < modes.size(); ++i) {
      const std::string f = "modes[" + std::to_string(i) + "]";
      const YAML::Node n = modes[i];
      y.only_keys(n, {"name", "description", "ready", "closing"}, f);
      Mode m;
      m.name = y.string(y.require(n, "name", f), f + ".name");
      if (model.find_mode(m.name) >= 0) fail(where(y.file, n) + ": " + f + ".name: duplicate mode " + q(m.name));
      if (n["description"]) m.description = y.string(n["description"], f + ".description");
      m.ready = model.home_actuators();
      m.closing = Eigen::VectorXd::Zero(model.num_actuators());
      read_actuator_map(y, model, n, "ready", f, m.ready, true);
      read_actuator_map(y, model, n, "closing", f, m.closing, false);
      if (!(m.closing.norm() > 0)) fail(where(y.file, n) + ": " + f + ".closing: expected a non-zero direction");
      m.closing.normalize();
      model.modes.push_back(std::move(m));
    }
  }

  // Operator fingers → fingertips.
  static constexpr const char* kOperatorFingers[5] = {"thumb", "index", "middle", "ring", "pinky"};
  if (const YAML::Node of = root["operator_fingers"]) {
    y.map(of, "operator_fingers", "a mapping finger: fingertip");
    for (const auto& kv : of) {
      const std::string finger = kv.first.Scalar();
      int k = -1;
      for (int i = 0; i < 5; ++i)
        if (finger == kOperatorFingers[i]) k = i;
      if (k < 0)
        fail(where(y.file, kv.first) + ": operator_fingers: unknown finger " + q(finger) + " (expected thumb, index, middle, ring, pinky)");
      const std::string tip = y.string(kv.second, "operator_fingers." + finger);
      const int f = model.find_fingertip(tip);
      if (f < 0) fail(where(y.file, kv.second) + ": operator_fingers." + finger + ": no fingertip named " + q(tip));
      model.operator_fingertips[static_cast<size_t>(k)] = f;
    }
  } else {
    for (int k = 0; k < 5; ++k) {
      int f = model.find_fingertip(kOperatorFingers[k]);
      if (f < 0 && k == 4) f = model.find_fingertip("little");
      model.operator_fingertips[static_cast<size_t>(k)] = f;
    }
  }

  // Joint-to-joint map.
  if (const YAML::Node jm = root["joint_mapping"]) {
    y.list(jm, "joint_mapping", "{actuator, from, offset}");
    for (size_t i = 0; i < jm.size(); ++i) {
      const std::string f = "joint_mapping[" + std::to_string(i) + "]";
      const YAML::Node n = jm[i];
      y.only_keys(n, {"actuator", "from", "offset"}, f);
      JointMapEntry e;
      const std::string an = y.string(y.require(n, "actuator", f), f + ".actuator");
      e.actuator = model.find_actuator(an);
      if (e.actuator < 0) fail(where(y.file, n["actuator"]) + ": " + f + ".actuator: no actuator named " + q(an));
      for (const JointMapEntry& other : model.joint_mapping)
        if (other.actuator == e.actuator)
          fail(where(y.file, n["actuator"]) + ": " + f + ".actuator: " + q(an) +
               " already has a joint_mapping entry; expected one entry per actuator");
      const YAML::Node from = y.require(n, "from", f);
      y.map(from, f + ".from", "a mapping glove_joint: gain");
      if (from.size() == 0) fail(where(y.file, from) + ": " + f + ".from: empty; expected a mapping glove_joint: gain");
      for (const auto& kv : from) {
        const std::string joint = kv.first.Scalar();
        if (std::find(kHumanHandJointNames.begin(), kHumanHandJointNames.end(), joint) == kHumanHandJointNames.end())
          fail(where(y.file, kv.first) + ": " + f + ".from: unknown glove joint " + q(joint) +
               "; expected a human_hand joint (thumb_cmc_abduction, thumb_cmc_flexion, thumb_mcp, thumb_ip, index_abduction ... "
               "little_dip)");
        e.from.emplace_back(joint, y.number(kv.second, f + ".from." + joint));
      }
      e.offset = y.number_or(n, "offset", 0.0, f);
      model.joint_mapping.push_back(std::move(e));
    }
  }

  // Grasp poses.
  if (const YAML::Node gp = root["grasp_poses"]) {
    y.list(gp, "grasp_poses", "{grasp, mode, open, closed}");
    for (size_t i = 0; i < gp.size(); ++i) {
      const std::string f = "grasp_poses[" + std::to_string(i) + "]";
      const YAML::Node n = gp[i];
      y.only_keys(n, {"grasp", "mode", "open", "closed"}, f);
      GraspPose pose;
      pose.grasp = y.string(y.require(n, "grasp", f), f + ".grasp");
      if (!find_grasp(pose.grasp)) {
        std::string names;
        for (const auto& g : grasp_table()) names += (names.empty() ? "" : ", ") + std::string(g.name);
        fail(where(y.file, n["grasp"]) + ": " + f + ".grasp: unknown grasp " + q(pose.grasp) + "; expected one of " + names);
      }
      for (const GraspPose& other : model.grasp_poses)
        if (other.grasp == pose.grasp)
          fail(where(y.file, n["grasp"]) + ": " + f + ".grasp: " + q(pose.grasp) + " is already given (" + other.where +
               "); expected one pose per grasp");
      pose.where = where(y.file, n) + ": " + f;
      pose.open = model.home_actuators();
      if (const YAML::Node mn = n["mode"]) {
        const std::string mode = y.string(mn, f + ".mode");
        const int mi = model.find_mode(mode);
        if (mi < 0) fail(where(y.file, mn) + ": " + f + ".mode: no mode named " + q(mode));
        pose.open = model.modes[static_cast<size_t>(mi)].ready;
      }
      read_actuator_map(y, model, n, "open", f, pose.open, true);
      pose.closed = pose.open;
      read_actuator_map(y, model, n, "closed", f, pose.closed, true);
      model.grasp_poses.push_back(std::move(pose));
    }
  }
}

}  // namespace

// -----------------------------------------------------------------------------------------------

std::string run_capturing_console_bridge(const std::function<void()>& body) {
  const std::lock_guard<std::mutex> lock(console_bridge_mutex);
  CollectingHandler handler;
  console_bridge::useOutputHandler(&handler);
  struct Restore {
    ~Restore() { console_bridge::restorePreviousOutputHandler(); }
  } restore;
  body();
  return handler.errors;
}

HandModel load_hand(const fs::path& actuation_file, const LoadOptions& options) {
  HandModel model;
  model.actuation_path = actuation_file;
  const std::string text = read_file(actuation_file, "actuation file", options.actuation_source);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    fail(shown(actuation_file) + (e.mark.line >= 0 ? ":" + std::to_string(e.mark.line + 1) : std::string()) +
         ": malformed YAML: " + excerpt(e.msg));
  }
  const Yaml y{actuation_file};
  if (!root.IsMap())
    fail(shown(actuation_file) + ":1: (top level): expected a mapping (format, name, urdf, actuators, ...), got " + kind_of(root));
  y.only_keys(root,
              {"format", "name", "description", "urdf", "nominal_hand_length_m", "actuators", "couplings", "held", "fingertips", "modes",
               "operator_fingers", "joint_mapping", "grasp_poses", "palm"},
              "");
  const std::string format = y.string(y.require(root, "format", "(top level)"), "format");
  if (format != "telegrasp-actuation/1")
    fail(where(actuation_file, root["format"]) + ": format: expected 'telegrasp-actuation/1', got " + q(format));
  model.name = y.string(y.require(root, "name", "(top level)"), "name");
  if (root["description"]) model.description = y.string(root["description"], "description");

  double scale = 1.0;
  if (root["nominal_hand_length_m"]) {
    model.nominal_hand_length = y.number(root["nominal_hand_length_m"], "nominal_hand_length_m");
    if (!(*model.nominal_hand_length >= 0.05 && *model.nominal_hand_length <= 0.5))
      fail(where(actuation_file, root["nominal_hand_length_m"]) + ": nominal_hand_length_m: " + q(root["nominal_hand_length_m"].Scalar()) +
           " is not a hand length; expected between 0.05 and 0.5 m");
  }
  if (options.hand_length) {
    if (!model.nominal_hand_length)
      fail(shown(actuation_file) +
           ": hand length given, but this hand declares no nominal_hand_length_m; expected a hand that scales (the human hand)");
    if (!(std::isfinite(*options.hand_length) && *options.hand_length >= 0.10 && *options.hand_length <= 0.30))
      fail("hand length " + std::to_string(*options.hand_length) +
           " m: expected between 0.10 and 0.30 m (wrist crease to middle fingertip)");
    scale = *options.hand_length / *model.nominal_hand_length;
  }
  model.length_scale = scale;

  std::string urdf_origin;
  if (options.urdf_path) {
    model.urdf_path = *options.urdf_path;
    urdf_origin = options.source;
  } else {
    const std::string rel = y.string(y.require(root, "urdf", "(top level)"), "urdf");
    model.urdf_path = actuation_file.parent_path() / rel;
    urdf_origin = where(actuation_file, root["urdf"]) + ": urdf";
  }
  model_detail::load_urdf_tree(read_file(model.urdf_path, "URDF", urdf_origin), model.urdf_path, options, scale, model);
  load_actuation(y, root, scale, model);
  return model;
}

fs::path bundled_robots_dir() {
  if (const char* env = std::getenv("TELEGRASP_ROBOTS_DIR"); env && *env) return fs::path(env);
  // Installed: <prefix>/bin/<program> → <prefix>/share/telegrasp/robots (any prefix, no environment).
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "telegrasp" / "robots";
    if (fs::is_directory(installed, ec)) return installed;
  }
  return fs::path(TELEGRASP_DEFAULT_ROBOTS_DIR);  // the source tree's robots/ (running from the build tree)
}

std::vector<std::string> bundled_robot_names() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(bundled_robots_dir(), ec)) {
    if (entry.is_directory() && fs::exists(entry.path() / "actuation.yaml")) names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

HandModel load_robot(const std::string& robot, const std::optional<fs::path>& actuation_file, LoadOptions options) {
  const fs::path p(robot);
  const std::string ext = p.extension().string();
  if (ext == ".urdf" || ext == ".xml") {
    require_regular_file(p, "URDF", options.source);
    fs::path act;
    if (actuation_file) {
      act = *actuation_file;
    } else {
      const fs::path a1 = p.parent_path() / (p.stem().string() + ".actuation.yaml");
      const fs::path a2 = p.parent_path() / "actuation.yaml";
      std::error_code ec;
      if (fs::exists(a1, ec)) act = a1;
      else if (fs::exists(a2, ec)) act = a2;
      else
        fail(path_head(p, "URDF", options.source) + ": no actuation file beside it; expected " + q(a1.string()) + " or " + q(a2.string()) +
             " (or pass --actuation FILE; the schema is in robots/README.md)");
    }
    options.urdf_path = p;
    return load_hand(act, options);
  }
  if (ext == ".yaml" || ext == ".yml") {
    if (options.actuation_source.empty()) options.actuation_source = options.source;
    return load_hand(p, options);
  }
  std::error_code ec;
  const fs::path bundled = bundled_robots_dir() / robot / "actuation.yaml";
  if (!robot.empty() && robot.find('/') == std::string::npos && robot != "." && robot != ".." && fs::exists(bundled, ec)) {
    if (actuation_file) return load_hand(*actuation_file, options);
    return load_hand(bundled, options);
  }
  std::string names;
  for (const auto& n : bundled_robot_names()) names += (names.empty() ? "" : ", ") + n;
  const std::string head = (options.source.empty() ? std::string() : options.source + ": ") + "robot " + q(robot);
  if (fs::is_directory(p, ec))
    fail(head + ": is a directory; expected one of the bundled hands (" + names + "), a path to a .urdf, or a path to an actuation .yaml");
  fail(head + ": unknown; expected one of the bundled hands (" + names + "), a path to a .urdf, or a path to an actuation .yaml");
}

}  // namespace telegrasp
