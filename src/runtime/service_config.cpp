#include "telegrasp/runtime/service_config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <set>

#include "telegrasp/model/loader.hpp"
#include "telegrasp/operator/udp_link.hpp"
#include "telegrasp/runtime/driver_factory.hpp"
#include "telegrasp/util/excerpt.hpp"
#include "telegrasp/yaml/keys.hpp"

namespace telegrasp {
namespace {

void check(bool ok, const ServiceConfig& c, const std::string& field, const std::string& expected) {
  if (!ok) throw ConfigError(c.place(field) + ": expected " + expected);
}

// A field named in another field's message: "hand (cfg.yaml:3)", "--robot" or "hand (the default)".
std::string mention(const ServiceConfig& c, const std::string& field) {
  const auto it = c.origin.find(field);
  if (it == c.origin.end()) return field + " (the default)";
  if (it->second.rfind("--", 0) == 0) return it->second;
  return field + " (" + it->second + ")";
}

// A bundled hand's name rather than a file: no directory part and no description file's extension.
bool is_bundled_name(const std::string& hand) {
  const std::filesystem::path p(hand);
  const std::string ext = p.extension().string();
  return hand.find('/') == std::string::npos && ext != ".yaml" && ext != ".yml" && ext != ".urdf" && ext != ".xml";
}

// ---- typed YAML scalars: every field is read here, its type checked, numbers finite ----

class Reader {
 public:
  Reader(std::string file, ServiceConfig& c) : file_(std::move(file)), c_(c) {}

  std::string line_of(const YAML::Node& n) const { return file_ + ":" + std::to_string(n.Mark().line + 1); }

  // The mapping's fields by key; a key that is not a plain scalar, appears twice or is not in `known`
  // is an error naming its line (telegrasp::yaml's one wording). prefix: "operator." for nested fields.
  std::map<std::string, std::pair<YAML::Node, YAML::Node>> fields(const YAML::Node& map, const std::string& prefix,
                                                                  const std::set<std::string>& known) const {
    yaml::check_keys<ConfigError>(map, file_, prefix.empty() ? prefix : prefix.substr(0, prefix.size() - 1),
                                  std::vector<std::string>(known.begin(), known.end()));
    std::map<std::string, std::pair<YAML::Node, YAML::Node>> out;
    for (const auto& kv : map) {
      const std::string key = kv.first.Scalar();
      out[key] = {kv.first, kv.second};
      c_.origin[prefix + key] = line_of(kv.first);
    }
    return out;
  }

  [[noreturn]] void wrong(const YAML::Node& key, const YAML::Node& v, const std::string& field, const std::string& expected) const {
    std::string got = v.IsScalar() ? telegrasp::quoted(v.Scalar()) : "a " + kind(v);
    throw ConfigError(line_of(key) + ": " + field + ": expected " + expected + ", got " + got);
  }

  void read(const YAML::Node& key, const YAML::Node& v, const std::string& field, std::string& out) const {
    if (!v.IsScalar()) wrong(key, v, field, "a string");
    out = v.Scalar();
  }
  void read(const YAML::Node& key, const YAML::Node& v, const std::string& field, bool& out) const {
    static const std::set<std::string> yes = {"true", "True", "TRUE"}, no = {"false", "False", "FALSE"};
    if (v.IsScalar() && yes.count(v.Scalar())) out = true;
    else if (v.IsScalar() && no.count(v.Scalar())) out = false;
    else wrong(key, v, field, "true or false");
  }
  void read(const YAML::Node& key, const YAML::Node& v, const std::string& field, double& out) const {
    // Decimal numbers (subnormal ones included); .nan, .inf, hex and trailing text are refused.
    if (!v.IsScalar()) wrong(key, v, field, "a finite number");
    const std::string& s = v.Scalar();
    const bool plain = !s.empty() && s.find_first_not_of("0123456789+-.eE") == std::string::npos;
    char* end = nullptr;
    errno = 0;
    const double d = plain ? std::strtod(s.c_str(), &end) : 0.0;
    if (!plain || end != s.c_str() + s.size() || !std::isfinite(d)) wrong(key, v, field, "a finite number");
    out = d;
  }
  void read(const YAML::Node& key, const YAML::Node& v, const std::string& field, int& out) const {
    long long n = 0;
    if (!integer(v, n) || n < std::numeric_limits<int>::min() || n > std::numeric_limits<int>::max()) wrong(key, v, field, "an integer");
    out = static_cast<int>(n);
  }
  void read(const YAML::Node& key, const YAML::Node& v, const std::string& field, std::uint64_t& out) const {
    if (!v.IsScalar()) wrong(key, v, field, "a non-negative integer");
    std::string s = v.Scalar();
    if (!s.empty() && s[0] == '+') s.erase(0, 1);
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    if (s.empty() || ec != std::errc() || end != s.data() + s.size()) wrong(key, v, field, "a non-negative integer (0 .. 2^64 - 1)");
  }

  static std::string kind(const YAML::Node& n) {
    switch (n.Type()) {
      case YAML::NodeType::Map: return "mapping";
      case YAML::NodeType::Sequence: return "sequence";
      case YAML::NodeType::Null: return "null (no value)";
      default: return "scalar";
    }
  }

 private:
  static bool integer(const YAML::Node& v, long long& n) {
    if (!v.IsScalar()) return false;
    std::string s = v.Scalar();
    if (!s.empty() && s[0] == '+') s.erase(0, 1);
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), n);
    return !s.empty() && ec == std::errc() && end == s.data() + s.size();
  }

  std::string file_;
  ServiceConfig& c_;
};

}  // namespace

std::string ServiceConfig::place(const std::string& field) const {
  const auto it = origin.find(field);
  if (it == origin.end()) return where + ": " + field;
  if (it->second.rfind("--", 0) == 0) return it->second;
  return it->second + ": " + field;
}

void ServiceConfig::validate() const {
  // The hand: a bundled name or a description file that exists.
  check(!hand.empty(), *this, "hand", "a bundled hand name or an actuation .yaml path");
  if (is_bundled_name(hand)) {
    const std::vector<std::string> names = bundled_robot_names();
    if (std::find(names.begin(), names.end(), hand) == names.end()) {
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      throw ConfigError(place("hand") + ": " + telegrasp::quoted(hand) + " is not a bundled hand (expected one of " + list +
                        ", or the path of an actuation .yaml or a .urdf)");
    }
  } else if (std::error_code ec; !std::filesystem::is_regular_file(hand, ec)) {
    throw ConfigError(place("hand") + ": " + telegrasp::quoted(hand) +
                      ": no such file (expected a bundled hand name or an actuation .yaml path)");
  }
  // The gripper: the driver factory's parser, and the hand it is.
  GripperUri g;
  try {
    g = parse_gripper_uri(gripper);
  } catch (const GripperUriError& e) {
    throw ConfigError(place("gripper") + ": " + e.what());
  }
  if (gripper != "sim") {
    const std::string what = g.kind == GripperUri::Kind::kSim ? "simulates " + g.hand : "is a " + g.hand;
    if (is_bundled_name(hand) && hand != g.hand)
      throw ConfigError(place("gripper") + ": " + telegrasp::quoted(gripper) + " " + what + ", but " + mention(*this, "hand") + " is " +
                        telegrasp::quoted(hand) + " (expected the same hand in both, or gripper: sim to simulate the configured hand)");
    if (!is_bundled_name(hand) && g.kind == GripperUri::Kind::kSim)
      throw ConfigError(place("gripper") + ": " + telegrasp::quoted(gripper) + " simulates the bundled " + g.hand + ", but " +
                        mention(*this, "hand") + " is the description " + telegrasp::quoted(hand) +
                        " (expected gripper: sim to simulate it)");
  }
  // The operator's device.
  check(operator_device == "simulated" || operator_device == "csv" || operator_device == "udp", *this, "operator.device",
        "simulated, csv or udp, got " + telegrasp::quoted(operator_device));
  if (operator_device == "csv") {
    check(!operator_csv.empty(), *this, "operator.csv", "a recording path when operator.device is csv");
    std::error_code ec;
    if (std::filesystem::is_directory(operator_csv, ec))
      throw ConfigError(place("operator.csv") + ": " + telegrasp::quoted(operator_csv) + " is a directory (expected a recording CSV file)");
    if (!std::filesystem::exists(operator_csv, ec))
      throw ConfigError(place("operator.csv") + ": " + telegrasp::quoted(operator_csv) + ": no such file (expected a recording CSV file)");
  }
  check(gestures >= 1 && gestures <= 1000, *this, "operator.gestures", "1 .. 1000");
  check(udp_port >= 1 && udp_port <= 65535, *this, "operator.udp.port", "1 .. 65535");
  check(udp_peer_port >= 0 && udp_peer_port <= 65535, *this, "operator.udp.peer_port", "0 .. 65535");
  if (operator_device == "udp") {
    if (const std::string e = link_address_problem(udp_bind, udp_allow_remote); !e.empty())
      throw ConfigError(place("operator.udp.bind") + ": " + e);
    if (!udp_peer.empty()) {
      if (const std::string e = link_address_problem(udp_peer, udp_allow_remote); !e.empty())
        throw ConfigError(place("operator.udp.peer") + ": " + e);
      check(udp_peer_port >= 1, *this, "operator.udp.peer_port", "1 .. 65535 with operator.udp.peer " + telegrasp::quoted(udp_peer));
    } else {
      check(udp_peer_port == 0, *this, "operator.udp.peer_port", "0 without operator.udp.peer (replies go to the station's address)");
    }
    check(!udp_key_file.empty(), *this, "operator.udp.key_file", "the pre-shared key file when operator.device is udp");
  }
  // The loop.
  check(std::isfinite(rate_hz) && rate_hz >= 100.0 && rate_hz <= 4000.0, *this, "rate_hz", "100 .. 4000 Hz");
  check(std::isfinite(duration_s) && duration_s >= 0.0 && duration_s <= 86400.0, *this, "duration_s",
        "0 .. 86400 s (0: until the stream ends)");
  check(std::isfinite(margin_m) && margin_m >= 0.0 && margin_m <= 0.02, *this, "margin_m", "0 .. 0.02 m");
  check(std::isfinite(stale_input_s) && stale_input_s >= 0.005 && stale_input_s <= 5.0, *this, "stale_input_s", "0.005 .. 5 s");
  check(std::isfinite(halt_after_s) && halt_after_s >= 0.0 && halt_after_s <= 60.0, *this, "halt_after_s", "0 .. 60 s");
  check(mapper == "contact_sphere" || mapper == "joint" || mapper == "pose", *this, "mapper",
        "contact_sphere, joint or pose, got " + telegrasp::quoted(mapper));
  check(ik_iterations >= 1 && ik_iterations <= 50, *this, "ik_iterations", "1 .. 50");
  check(std::isfinite(sim_real_time_factor) && sim_real_time_factor >= 0.1 && sim_real_time_factor <= 10.0, *this, "sim.real_time_factor",
        "0.1 .. 10");
}

ServiceConfig load_service_config(const std::filesystem::path& path) {
  ServiceConfig c;
  const std::string file = path.string();
  c.where = file;
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw ConfigError(file + ": is a directory (expected a YAML configuration file)");
  std::vector<YAML::Node> docs;
  try {
    docs = YAML::LoadAllFromFile(file);
  } catch (const YAML::BadFile&) {
    throw ConfigError(file + ": cannot read the file");
  } catch (const YAML::Exception& e) {
    // yaml-cpp's message may carry the offending byte itself: printable, as every quoted value.
    throw ConfigError(file + ":" + std::to_string(e.mark.line + 1) + ": " + excerpt(e.msg) + " (expected a YAML mapping of fields)");
  }
  if (docs.size() > 1)
    throw ConfigError(file + ":" + std::to_string(docs[1].Mark().line + 1) + ": a second YAML document (expected one mapping of fields)");
  if (docs.empty() || docs[0].IsNull()) return c;
  const YAML::Node& root = docs[0];
  Reader r(file, c);
  if (!root.IsMap())
    throw ConfigError(r.line_of(root) + ": (top level): expected a mapping of configuration fields, got a " + Reader::kind(root));
  auto f = r.fields(root, "",
                    {"hand", "gripper", "operator", "rate_hz", "duration_s", "margin_m", "stale_input_s", "halt_after_s", "mapper",
                     "ik_iterations", "feedback", "hold_validation", "task_objects", "sim", "realtime_priority"});
  auto take = [&](auto& fields, const std::string& prefix, const std::string& key, auto& out) {
    const auto it = fields.find(key);
    if (it != fields.end()) r.read(it->second.first, it->second.second, prefix + key, out);
  };
  take(f, "", "hand", c.hand);
  take(f, "", "gripper", c.gripper);
  take(f, "", "rate_hz", c.rate_hz);
  take(f, "", "duration_s", c.duration_s);
  take(f, "", "margin_m", c.margin_m);
  take(f, "", "stale_input_s", c.stale_input_s);
  take(f, "", "halt_after_s", c.halt_after_s);
  take(f, "", "mapper", c.mapper);
  take(f, "", "ik_iterations", c.ik_iterations);
  take(f, "", "feedback", c.feedback);
  take(f, "", "hold_validation", c.hold_validation);
  take(f, "", "task_objects", c.task_objects);
  take(f, "", "realtime_priority", c.realtime_priority);
  auto section = [&](auto& fields, const std::string& name, const std::string& field) -> const YAML::Node* {
    const auto it = fields.find(name);
    if (it == fields.end()) return nullptr;
    if (!it->second.second.IsMap()) r.wrong(it->second.first, it->second.second, field, "a mapping");
    return &it->second.second;
  };
  if (const YAML::Node* sim = section(f, "sim", "sim")) {
    auto s = r.fields(*sim, "sim.", {"real_time_factor"});
    take(s, "sim.", "real_time_factor", c.sim_real_time_factor);
  }
  if (const YAML::Node* op = section(f, "operator", "operator")) {
    auto o = r.fields(*op, "operator.", {"device", "csv", "seed", "gestures", "udp"});
    take(o, "operator.", "device", c.operator_device);
    take(o, "operator.", "csv", c.operator_csv);
    take(o, "operator.", "seed", c.operator_seed);
    take(o, "operator.", "gestures", c.gestures);
    if (const YAML::Node* udp = section(o, "udp", "operator.udp")) {
      auto u = r.fields(*udp, "operator.udp.", {"bind", "port", "peer", "peer_port", "key_file", "allow_remote"});
      take(u, "operator.udp.", "bind", c.udp_bind);
      take(u, "operator.udp.", "port", c.udp_port);
      take(u, "operator.udp.", "peer", c.udp_peer);
      take(u, "operator.udp.", "peer_port", c.udp_peer_port);
      take(u, "operator.udp.", "key_file", c.udp_key_file);
      take(u, "operator.udp.", "allow_remote", c.udp_allow_remote);
    }
  }
  c.validate();
  return c;
}

}  // namespace telegrasp
