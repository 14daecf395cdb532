#include "cli_support.hpp"

#include <filesystem>
#include <nlohmann/json.hpp>

#include <cmath>
#include <iostream>
#include <sstream>

#include "telegrasp/model/loader.hpp"
#include "telegrasp/operator/calibration.hpp"
#include "telegrasp/operator/operator_csv.hpp"

namespace telegrasp::cli {

HandModel load_hand(const RobotArgs& r, bool load_meshes) {
  LoadOptions opt;
  opt.hand_length = r.hand_length;
  opt.load_meshes = load_meshes;
  for (const auto& p : r.package_paths) opt.package_paths.emplace_back(p);
  std::optional<std::filesystem::path> act;
  if (r.actuation) act = *r.actuation;
  return load_robot(r.robot, act, opt);
}

double parse_number(const std::string& text, const std::string& what) {
  size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    throw InputError(what + ": '" + text + "' is not a number");
  }
  if (used != text.size()) throw InputError(what + ": '" + text + "' is not a number");
  if (!std::isfinite(v)) throw InputError(what + ": '" + text + "' is not finite");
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
    if (eq == std::string::npos) throw InputError(flag + ": '" + item + "': expected name=value");
    const std::string name = item.substr(0, eq);
    const int ji = m.find_joint(name);
    if (ji < 0) throw InputError(flag + ": no joint '" + name + "' in " + m.urdf_path.string());
    const Joint& j = m.joints[static_cast<size_t>(ji)];
    if (!j.movable()) throw InputError(flag + ": '" + name + "' is a fixed joint");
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

int run_guarded(const std::function<int()>& body) {
  try {
    return body();
  } catch (const InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
  } catch (const ModelError& e) {
    std::cerr << "error: " << e.what() << "\n";
  } catch (const CsvError& e) {
    std::cerr << "error: " << e.what() << "\n";
  } catch (const CalibrationError& e) {
    std::cerr << "error: " << e.what() << "\n";
  } catch (const std::invalid_argument& e) {
    std::cerr << "error: " << e.what() << "\n";
  } catch (const std::filesystem::filesystem_error& e) {
    std::cerr << "error: " << e.what() << "\n";  // a path the file system refuses (too long, unreadable)
  } catch (const nlohmann::json::exception& e) {
    std::cerr << "error: " << e.what() << "\n";  // e.g. a name that is not valid UTF-8 in a JSON document
  }
  return 2;
}

}  // namespace telegrasp::cli
