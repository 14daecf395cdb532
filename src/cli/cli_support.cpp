#include "cli_support.hpp"

#include <filesystem>
#include <nlohmann/json.hpp>

#include <cctype>
#include <charconv>
#include <cmath>
#include <iostream>
#include <sstream>
#include <type_traits>

#include "telegrasp/driver/hand_driver.hpp"
#include "telegrasp/model/loader.hpp"
#include "telegrasp/operator/calibration.hpp"
#include "telegrasp/operator/operator_csv.hpp"
#include "telegrasp/util/excerpt.hpp"
#include "telegrasp/util/output_file.hpp"

namespace telegrasp::cli {

HandModel load_hand(const RobotArgs& r, bool load_meshes) {
  LoadOptions opt;
  opt.hand_length = r.hand_length;
  opt.load_meshes = load_meshes;
  opt.source = "--robot";
  opt.actuation_source = "--actuation";
  for (const auto& p : r.package_paths) opt.package_paths.emplace_back(p);
  std::optional<std::filesystem::path> act;
  if (r.actuation) act = *r.actuation;
  return load_robot(r.robot, act, opt);
}

namespace {

std::string_view trimmed(std::string_view t) {
  while (!t.empty() && (t.front() == ' ' || t.front() == '\t')) t.remove_prefix(1);
  while (!t.empty() && (t.back() == ' ' || t.back() == '\t')) t.remove_suffix(1);
  return t;
}

// The decimal order of magnitude of a number std::from_chars found out of range: negative for an
// underflow (0.000...1, 1e-400), positive for an overflow (1e400, 1000...0).
long long decimal_order(std::string_view t) {
  long long order = 0;
  size_t i = 0;
  if (i < t.size() && t[i] == '-') ++i;
  bool seen_digit = false, after_point = false;
  long long lead = 0;  // digits before the point once the first non-zero one is seen, minus leading fraction zeros
  for (; i < t.size() && t[i] != 'e' && t[i] != 'E'; ++i) {
    if (t[i] == '.') {
      after_point = true;
    } else if (!seen_digit && t[i] == '0') {
      if (after_point) --lead;
    } else {
      seen_digit = true;
      if (!after_point) ++lead;
    }
  }
  if (i < t.size()) {
    long long e = 0;
    const size_t at = i + 1 < t.size() && t[i + 1] == '+' ? i + 2 : i + 1;
    const auto r = std::from_chars(t.data() + at, t.data() + t.size(), e);
    if (r.ec == std::errc::result_out_of_range) e = t[i + 1] == '-' ? -1000000 : 1000000;
    order = e;
  }
  return order + lead;
}

bool is_decimal_start(std::string_view t) {
  const size_t i = !t.empty() && t[0] == '-' ? 1 : 0;
  return i < t.size() && (std::isdigit(static_cast<unsigned char>(t[i])) || t[i] == '.');
}

}  // namespace

std::string number_problem(std::string_view text, double& value) {
  std::string_view t = trimmed(text);
  if (t.empty()) return "empty value";
  if (t.size() > 1 && t[0] == '+' && t[1] != '-') t.remove_prefix(1);
  double v = 0.0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v, std::chars_format::general);
  const bool whole = r.ptr == t.data() + t.size();
  if (whole && r.ec == std::errc() && !std::isfinite(v)) return telegrasp::quoted(text) + " is not a finite number";  // nan, inf
  if (!is_decimal_start(t)) return telegrasp::quoted(text) + " is not a number";
  if (!whole) {
    if (r.ptr < t.data() + t.size() && (*r.ptr == 'x' || *r.ptr == 'X'))
      return telegrasp::quoted(text) + " is not a decimal number (hexadecimal is not accepted)";
    return telegrasp::quoted(text) + " is not a number";
  }
  if (r.ec == std::errc::result_out_of_range) {
    if (decimal_order(t) > 0) return telegrasp::quoted(text) + " is too large for a number (largest magnitude 1.8e308)";
    v = t[0] == '-' ? -0.0 : 0.0;  // below the smallest subnormal: rounds to zero
  } else if (r.ec != std::errc()) {
    return telegrasp::quoted(text) + " is not a number";
  }
  if (!std::isfinite(v)) return telegrasp::quoted(text) + " is not a finite number";
  value = v;
  return {};
}

namespace {
template <typename T>
std::string integer_problem_t(std::string_view text, T& value) {
  std::string_view t = trimmed(text);
  if (t.empty()) return "empty value";
  if (t.size() > 1 && t[0] == '+' && t[1] != '-') t.remove_prefix(1);
  T v{};
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v, 10);
  if (r.ec == std::errc::result_out_of_range) {
    if (std::is_unsigned_v<T> && t[0] == '-') return telegrasp::quoted(text) + " is negative";
    return telegrasp::quoted(text) + " is out of range for an integer";
  }
  if (r.ec != std::errc() || r.ptr != t.data() + t.size()) {
    if (std::is_unsigned_v<T> && t[0] == '-') return telegrasp::quoted(text) + " is negative";
    return telegrasp::quoted(text) + " is not an integer";
  }
  value = v;
  return {};
}
}  // namespace

std::string integer_problem(std::string_view text, long long& value) { return integer_problem_t(text, value); }
std::string unsigned_problem(std::string_view text, unsigned long long& value) { return integer_problem_t(text, value); }

double parse_number(const std::string& text, const std::string& what) {
  double v = 0.0;
  const std::string problem = number_problem(text, v);
  if (!problem.empty()) throw InputError(what + ": " + problem + (problem == "empty value" ? "; expected a number" : ""));
  return v;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, sep);) out.push_back(item);
  if (!s.empty() && s.back() == sep) out.emplace_back();
  return out;
}

Eigen::VectorXd parse_actuators(const HandModel& m, const std::string& text, const std::string& flag, bool check_limits) {
  const auto parts = split(text, ',');
  if (static_cast<int>(parts.size()) != m.num_actuators()) {
    std::string names;
    for (const auto& a : m.actuators) names += (names.empty() ? "" : ",") + a.name;
    throw InputError(flag + ": expected " + std::to_string(m.num_actuators()) + " comma-separated values (" + names + "), got " +
                     std::to_string(parts.size()));
  }
  Eigen::VectorXd a(m.num_actuators());
  for (int i = 0; i < m.num_actuators(); ++i) {
    const Actuator& act = m.actuators[static_cast<size_t>(i)];
    a[i] = parse_number(parts[static_cast<size_t>(i)], flag + " " + act.name);
    if (check_limits && (a[i] < act.min || a[i] > act.max)) {
      std::ostringstream s;
      s << flag << " " << act.name << ": " << a[i] << " is outside [" << act.min << ", " << act.max << "] " << act.unit;
      throw InputError(s.str());
    }
  }
  return a;
}

Eigen::VectorXd parse_joints(const HandModel& m, const std::string& text, const std::string& flag) {
  Eigen::VectorXd q = m.default_joints();
  for (const auto& item : split(text, ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos) throw InputError(flag + ": " + telegrasp::quoted(item) + ": expected name=value");
    const std::string name = item.substr(0, eq);
    const int ji = m.find_joint(name);
    if (ji < 0) throw InputError(flag + ": no joint " + telegrasp::quoted(name) + " in " + m.urdf_path.string());
    const Joint& j = m.joints[static_cast<size_t>(ji)];
    if (!j.movable()) throw InputError(flag + ": " + telegrasp::quoted(name) + " is a fixed joint");
    const double v = parse_number(item.substr(eq + 1), flag + " " + name);
    if (v < j.lower || v > j.upper) {
      std::ostringstream s;
      s << flag << " " << name << ": " << v << " is outside its limits [" << j.lower << ", " << j.upper << "]";
      throw InputError(s.str());
    }
    q[j.q_index] = v;
  }
  return q;
}

std::string error_line(std::string_view msg, size_t max_bytes) {
  std::string out;
  out.reserve(std::min(msg.size(), max_bytes) + 8);
  size_t i = 0;
  while (i < msg.size()) {
    const auto c = static_cast<unsigned char>(msg[i]);
    // A valid UTF-8 sequence is kept whole (messages write "…"), anything else not printable is \xHH.
    size_t n = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    bool valid = n > 0 && i + n <= msg.size();
    for (size_t k = 1; valid && k < n; ++k) valid = (static_cast<unsigned char>(msg[i + k]) >> 6) == 0x2;
    std::string piece;
    if (valid && (n > 1 || (c >= 0x20 && c < 0x7F))) {
      piece.assign(msg.substr(i, n));
    } else {
      static const char* hex = "0123456789ABCDEF";
      piece = {'\\', 'x', hex[c >> 4], hex[c & 0xF]};
      n = 1;
    }
    if (out.size() + piece.size() > max_bytes) {
      out += "...";
      break;
    }
    out += piece;
    i += n;
  }
  return out;
}

void refuse_output_onto_hand(const std::filesystem::path& output, std::string_view flag, const HandModel& hand) {
  refuse_output_onto_input(output, flag, hand.actuation_path, "hand's actuation");
  refuse_output_onto_input(output, flag, hand.urdf_path, "hand's URDF");
  for (const CollisionShape& c : hand.collision)
    if (!c.mesh_path.empty()) refuse_output_onto_input(output, flag, c.mesh_path, "hand's mesh");
}

int run_guarded(const std::function<int()>& body) {
  try {
    return body();
  } catch (const InputError& e) {
    std::cerr << "error: " << error_line(e.what()) << "\n";
  } catch (const ModelError& e) {
    std::cerr << "error: " << error_line(e.what()) << "\n";
  } catch (const CsvError& e) {
    std::cerr << "error: " << error_line(e.what()) << "\n";
  } catch (const CalibrationError& e) {
    std::cerr << "error: " << error_line(e.what()) << "\n";
  } catch (const std::invalid_argument& e) {
    std::cerr << "error: " << error_line(e.what()) << "\n";
  } catch (const std::filesystem::filesystem_error& e) {
    std::cerr << "error: " << error_line(e.what()) << "\n";  // a path the file system refuses (too long, unreadable)
  } catch (const nlohmann::json::exception& e) {
    std::cerr << "error: " << error_line(e.what()) << "\n";  // e.g. a name that is not valid UTF-8 in a JSON document
  } catch (const DriverError& e) {
    std::cerr << "error: " << error_line(e.what()) << "\n";  // a device fault, not bad input
    return 1;
  } catch (const OutputFileError& e) {
    std::cerr << "error: " << error_line(e.what()) << "\n";  // a write that failed (full disk, /dev/full): a runtime fault
    return 1;
  }
  return 2;
}

}  // namespace telegrasp::cli
