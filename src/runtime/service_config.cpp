#include "telegrasp/runtime/service_config.hpp"

#include "telegrasp/runtime/driver_factory.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>

namespace telegrasp {
namespace {

std::string at(const ServiceConfig& c, const std::string& field) { return c.where + ": " + field; }

void check(bool ok, const ServiceConfig& c, const std::string& field, const std::string& expected) {
  if (!ok) throw ConfigError(at(c, field) + ": expected " + expected);
}

}  // namespace

void ServiceConfig::validate() const {
  check(!hand.empty(), *this, "hand", "a bundled hand name or an actuation .yaml path");
  try {
    (void)parse_gripper_uri(gripper);
  } catch (const GripperUriError& e) {
    throw ConfigError(at(*this, "gripper") + ": " + e.what());
  }
  check(operator_device == "simulated" || operator_device == "csv" || operator_device == "udp", *this, "operator.device",
        "simulated, csv or udp, got '" + operator_device + "'");
  check(operator_device != "csv" || !operator_csv.empty(), *this, "operator.csv", "a recording path when operator.device is csv");
  check(gestures >= 1 && gestures <= 1000, *this, "operator.gestures", "1 .. 1000");
  check(udp_port >= 1 && udp_port <= 65535, *this, "operator.udp.port", "1 .. 65535");
  check(udp_peer_port >= 0 && udp_peer_port <= 65535, *this, "operator.udp.peer_port", "0 .. 65535");
  check(operator_device != "udp" || !udp_key_file.empty(), *this, "operator.udp.key_file",
        "the pre-shared key file when operator.device is udp");
  check(std::isfinite(rate_hz) && rate_hz >= 100.0 && rate_hz <= 4000.0, *this, "rate_hz", "100 .. 4000 Hz");
  check(std::isfinite(duration_s) && duration_s >= 0.0 && duration_s <= 86400.0, *this, "duration_s",
        "0 .. 86400 s (0: until the stream ends)");
  check(std::isfinite(margin_m) && margin_m >= 0.0 && margin_m <= 0.02, *this, "margin_m", "0 .. 0.02 m");
  check(std::isfinite(stale_input_s) && stale_input_s >= 0.005 && stale_input_s <= 5.0, *this, "stale_input_s", "0.005 .. 5 s");
  check(std::isfinite(halt_after_s) && halt_after_s >= 0.0 && halt_after_s <= 60.0, *this, "halt_after_s", "0 .. 60 s");
  check(mapper == "contact_sphere" || mapper == "joint" || mapper == "pose", *this, "mapper", "contact_sphere, joint or pose");
  check(ik_iterations >= 1 && ik_iterations <= 50, *this, "ik_iterations", "1 .. 50");
  check(sim_real_time_factor >= 0.1 && sim_real_time_factor <= 10.0, *this, "sim.real_time_factor", "0.1 .. 10");
}

ServiceConfig load_service_config(const std::filesystem::path& path) {
  ServiceConfig c;
  c.where = path.string();
  YAML::Node root;
  try {
    root = YAML::LoadFile(path.string());
  } catch (const YAML::BadFile&) {
    throw ConfigError(path.string() + ": cannot read the file");
  } catch (const YAML::Exception& e) {
    throw ConfigError(path.string() + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (root.IsNull()) return c;
  if (!root.IsMap()) throw ConfigError(path.string() + ": expected a mapping of configuration fields");
  auto line_of = [&](const YAML::Node& n) { return path.string() + ":" + std::to_string(n.Mark().line + 1); };
  auto get = [&](const YAML::Node& n, const std::string& field, auto& out) {
    try {
      out = n.as<std::remove_reference_t<decltype(out)>>();
    } catch (const YAML::Exception&) {
      throw ConfigError(line_of(n) + ": " + field + ": wrong type");
    }
  };
  const std::set<std::string> top = {"hand",     "gripper",         "operator",     "rate_hz", "duration_s",
                                     "margin_m", "stale_input_s",   "halt_after_s", "mapper",  "ik_iterations",
                                     "feedback", "hold_validation", "task_objects", "sim",     "realtime_priority"};
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (!top.count(key)) throw ConfigError(line_of(kv.first) + ": unknown field '" + key + "'");
  }
  if (root["hand"]) get(root["hand"], "hand", c.hand);
  if (root["gripper"]) get(root["gripper"], "gripper", c.gripper);
  if (root["rate_hz"]) get(root["rate_hz"], "rate_hz", c.rate_hz);
  if (root["duration_s"]) get(root["duration_s"], "duration_s", c.duration_s);
  if (root["margin_m"]) get(root["margin_m"], "margin_m", c.margin_m);
  if (root["stale_input_s"]) get(root["stale_input_s"], "stale_input_s", c.stale_input_s);
  if (root["halt_after_s"]) get(root["halt_after_s"], "halt_after_s", c.halt_after_s);
  if (root["mapper"]) get(root["mapper"], "mapper", c.mapper);
  if (root["ik_iterations"]) get(root["ik_iterations"], "ik_iterations", c.ik_iterations);
  if (root["feedback"]) get(root["feedback"], "feedback", c.feedback);
  if (root["hold_validation"]) get(root["hold_validation"], "hold_validation", c.hold_validation);
  if (root["task_objects"]) get(root["task_objects"], "task_objects", c.task_objects);
  if (root["realtime_priority"]) get(root["realtime_priority"], "realtime_priority", c.realtime_priority);
  if (const YAML::Node sim = root["sim"]) {
    if (!sim.IsMap()) throw ConfigError(line_of(sim) + ": sim: expected a mapping");
    for (const auto& kv : sim)
      if (kv.first.as<std::string>() != "real_time_factor")
        throw ConfigError(line_of(kv.first) + ": unknown field 'sim." + kv.first.as<std::string>() + "'");
    if (sim["real_time_factor"]) get(sim["real_time_factor"], "sim.real_time_factor", c.sim_real_time_factor);
  }
  if (const YAML::Node op = root["operator"]) {
    if (!op.IsMap()) throw ConfigError(line_of(op) + ": operator: expected a mapping");
    const std::set<std::string> keys = {"device", "csv", "seed", "gestures", "udp"};
    for (const auto& kv : op)
      if (!keys.count(kv.first.as<std::string>()))
        throw ConfigError(line_of(kv.first) + ": unknown field 'operator." + kv.first.as<std::string>() + "'");
    if (op["device"]) get(op["device"], "operator.device", c.operator_device);
    if (op["csv"]) get(op["csv"], "operator.csv", c.operator_csv);
    if (op["seed"]) get(op["seed"], "operator.seed", c.operator_seed);
    if (op["gestures"]) get(op["gestures"], "operator.gestures", c.gestures);
    if (const YAML::Node u = op["udp"]) {
      if (!u.IsMap()) throw ConfigError(line_of(u) + ": operator.udp: expected a mapping");
      const std::set<std::string> ukeys = {"bind", "port", "peer", "peer_port", "key_file", "allow_remote"};
      for (const auto& kv : u)
        if (!ukeys.count(kv.first.as<std::string>()))
          throw ConfigError(line_of(kv.first) + ": unknown field 'operator.udp." + kv.first.as<std::string>() + "'");
      if (u["bind"]) get(u["bind"], "operator.udp.bind", c.udp_bind);
      if (u["port"]) get(u["port"], "operator.udp.port", c.udp_port);
      if (u["peer"]) get(u["peer"], "operator.udp.peer", c.udp_peer);
      if (u["peer_port"]) get(u["peer_port"], "operator.udp.peer_port", c.udp_peer_port);
      if (u["key_file"]) get(u["key_file"], "operator.udp.key_file", c.udp_key_file);
      if (u["allow_remote"]) get(u["allow_remote"], "operator.udp.allow_remote", c.udp_allow_remote);
    }
  }
  c.validate();
  return c;
}

}  // namespace telegrasp
