// (private to telegrasp::regress) What the regression suite's parts share: number formatting, JSON
// field access with errors naming the file and field, environment lookups, XML escaping, the formats'
// names and the sessions' tick constants.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <limits>
#include <set>
#include <sstream>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "telegrasp/model/hand_model.hpp"
#include "telegrasp/regress/regress.hpp"
#include "telegrasp/util/xml_escape.hpp"

namespace telegrasp::regress_detail {

using nlohmann::json;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr const char* kGoldenFormat = "telegrasp-regress-golden/1";
constexpr const char* kResultsFormat = "telegrasp-regress-results/1";
constexpr double kTick_s = 0.001;        // supervisor tick in the sessions (1 kHz)
constexpr double kSessionTail_s = 0.5;   // ticks after the last sample (the hand settles)
constexpr double kSpeedSlack = 1e-6;     // relative slack on the per-tick speed limit (rounding)
constexpr double kMarginSlack_m = 1e-9;  // distances are exact; this is rounding only

inline double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

inline std::string fmt(double v) {
  std::ostringstream s;
  s << std::setprecision(6) << v;
  return s.str();
}

inline std::string value_text(const json& v) {
  if (v.is_number()) return fmt(v.get<double>());
  if (v.is_string()) return "'" + v.get<std::string>() + "'";
  return v.dump();
}

inline double round_sig(double x, int digits) {
  if (x == 0.0 || !std::isfinite(x)) return x;
  std::ostringstream s;
  s << std::setprecision(digits) << x;
  return std::stod(s.str());
}

/// A non-negative decimal integer (digits only), or nullopt.
inline std::optional<long> parse_index(const std::string& s) {
  if (s.empty() || s.size() > 9) return std::nullopt;
  long v = 0;
  for (char ch : s) {
    if (ch < '0' || ch > '9') return std::nullopt;
    v = v * 10 + (ch - '0');
  }
  return v;
}

inline long env_integer(const EnvLookup& getenv, const char* name) {
  const char* v = getenv(name);
  const std::string s = v ? v : "";
  const auto n = parse_index(s);
  if (!n) throw RegressInputError(std::string(name) + ": expected a non-negative integer, got '" + s + "'");
  return *n;
}

inline bool env_set(const EnvLookup& getenv, const char* name) {
  const char* v = getenv(name);
  return v && *v;
}

inline std::string describe_shard(const ShardSpec& s) {
  return std::to_string(s.index) + "/" + std::to_string(s.count) + (s.source == "none" ? "" : " (from " + s.source + ")");
}

/// Normalised actuator-space distance between two configurations.
inline double normalised_distance(const HandModel& m, const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  double s = 0.0;
  for (int i = 0; i < m.num_actuators(); ++i) {
    const Actuator& act = m.actuators[static_cast<size_t>(i)];
    const double range = act.max - act.min;
    const double d = range > 0.0 ? (b[i] - a[i]) / range : 0.0;
    s += d * d;
  }
  return std::sqrt(s);
}

inline std::string join(const std::vector<std::string>& v, const std::string& sep, size_t max_items = 0) {
  std::string out;
  for (size_t i = 0; i < v.size(); ++i) {
    if (max_items > 0 && i == max_items) {
      out += sep + "... (" + std::to_string(v.size() - max_items) + " more)";
      break;
    }
    out += (i ? sep : "") + v[i];
  }
  return out;
}

// ---- JSON access with errors naming the file and field ----

inline const json& field(const json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) throw RegressInputError(where + ": missing field '" + key + "'");
  return j.at(key);
}

inline double number_field(const json& j, const char* key, const std::string& where) {
  const json& v = field(j, key, where);
  if (!v.is_number()) throw RegressInputError(where + "." + key + ": expected a number, got " + v.dump());
  return v.get<double>();
}

inline std::string string_field(const json& j, const char* key, const std::string& where) {
  const json& v = field(j, key, where);
  if (!v.is_string()) throw RegressInputError(where + "." + key + ": expected a string, got " + v.dump());
  return v.get<std::string>();
}

inline json read_json_file(const fs::path& path, const std::string& what) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw RegressInputError(what + " " + path.string() + ": is a directory, expected a JSON file");
  std::ifstream in(path);
  if (!in) throw RegressInputError(what + " " + path.string() + ": cannot open");
  try {
    return json::parse(in);
  } catch (const json::parse_error& e) {
    throw RegressInputError(what + " " + path.string() + ": not valid JSON: " + e.what());
  }
}

}  // namespace telegrasp::regress_detail
