#include "telegrasp/operator/calibration.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

#include "telegrasp/geometry/min_sphere.hpp"
#include "telegrasp/util/excerpt.hpp"
#include "telegrasp/util/output_file.hpp"
#include "telegrasp/yaml/keys.hpp"

namespace telegrasp {
namespace {

constexpr const char* kFormat = "telegrasp-calibration/1";
const char* kDistanceNames[kNumGraspDistances] = {"d0", "d1", "d2", "d3"};

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const size_t i = static_cast<size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

}  // namespace

void OperatorCalibration::validate(const std::string& where) const {
  auto check = [&](const MetricRange& r, const std::string& field) {
    if (!std::isfinite(r.lo) || !std::isfinite(r.hi) || r.lo < 0.0 || r.hi - r.lo < 0.002 || r.hi > 0.5) {
      std::ostringstream s;
      s << where << ": " << field << ": expected [closed, open] in m with 0 <= closed, open - closed >= 0.002 and "
        << "open <= 0.5, got [" << r.lo << ", " << r.hi << "]";
      throw CalibrationError(s.str());
    }
  };
  for (int k = 0; k < kNumGraspDistances; ++k) check(d[static_cast<size_t>(k)], kDistanceNames[k]);
  for (int f = 0; f < kNumOperatorFingers; ++f) {
    const double r = rho_open[static_cast<size_t>(f)];
    if (!std::isfinite(r) || r <= 0.0 || r > 0.5)
      throw CalibrationError(where + ": rho_open." + operator_finger_name(f) + ": expected a distance in (0, 0.5] m, got " +
                             std::to_string(r));
  }
}

OperatorCalibration typical_calibration() {
  OperatorCalibration c;
  c.operator_name = "typical";
  c.d = {{{0.020, 0.110}, {0.010, 0.080}, {0.020, 0.100}, {0.020, 0.120}}};
  c.rho_open = {0.055, 0.050, 0.050, 0.052, 0.058};
  c.measured = false;
  return c;
}

OperatorCalibration calibration_from_samples(std::span<const OperatorSample> samples, const std::string& name) {
  std::array<std::vector<double>, kNumGraspDistances> d;
  std::vector<double> area;  // real triangle area, to find the open-hand samples
  std::vector<std::array<double, kNumOperatorFingers>> rho;
  SampleGuard guard;
  for (const OperatorSample& s : samples) {
    if (guard.check(s) != SampleFault::kNone) continue;
    const GraspMetrics m = compute_grasp_metrics(s.p_D[kThumb], s.p_D[kIndex], s.p_D[kMiddle]);
    for (int k = 0; k < kNumGraspDistances; ++k) d[static_cast<size_t>(k)].push_back(m.d[static_cast<size_t>(k)]);
    area.push_back(m.area);
    std::array<Eigen::Vector3d, kNumOperatorFingers> pts;
    int n = 0;
    for (int f = 0; f < kNumOperatorFingers; ++f)
      if (s.has(f)) pts[static_cast<size_t>(n++)] = s.p_D[static_cast<size_t>(f)];
    const Sphere sph = min_enclosing_sphere(std::span<const Eigen::Vector3d>(pts.data(), static_cast<size_t>(n)));
    std::array<double, kNumOperatorFingers> r{};
    for (int f = 0; f < kNumOperatorFingers; ++f)
      r[static_cast<size_t>(f)] = s.has(f) ? (s.p_D[static_cast<size_t>(f)] - sph.center).norm() : -1.0;
    rho.push_back(r);
  }
  if (area.size() < 20)
    throw CalibrationError("calibration '" + name + "': only " + std::to_string(area.size()) + " usable samples, need at least 20");
  OperatorCalibration c;
  c.operator_name = name;
  c.measured = true;
  for (int k = 0; k < kNumGraspDistances; ++k) {
    auto& v = d[static_cast<size_t>(k)];
    c.d[static_cast<size_t>(k)] = {percentile(v, 0.01), percentile(v, 0.99)};
  }
  // rho_open: median over the samples whose area is in the top decile (the open hand).
  const double open_area = percentile(area, 0.9);
  const OperatorCalibration typ = typical_calibration();
  for (int f = 0; f < kNumOperatorFingers; ++f) {
    std::vector<double> v;
    for (size_t i = 0; i < area.size(); ++i)
      if (area[i] >= open_area && rho[i][static_cast<size_t>(f)] > 0.0) v.push_back(rho[i][static_cast<size_t>(f)]);
    c.rho_open[static_cast<size_t>(f)] = v.empty() ? typ.rho_open[static_cast<size_t>(f)] : percentile(v, 0.5);
  }
  for (int k = 0; k < kNumGraspDistances; ++k) {
    const MetricRange& r = c.d[static_cast<size_t>(k)];
    if (k != 1 && r.hi - r.lo < 0.005)
      throw CalibrationError("calibration '" + name + "': " + kDistanceNames[k] + " varies by only " +
                             std::to_string(1000 * (r.hi - r.lo)) + " mm: the recording must open and close the hand");
    if (k == 1 && r.hi - r.lo < 0.002) c.d[1] = {std::min(r.lo, typ.d[1].lo), std::max(r.hi, typ.d[1].hi)};
  }
  c.validate("calibration '" + name + "'");
  return c;
}

OperatorCalibration load_calibration(const std::filesystem::path& path) {
  const std::string where = path.string();
  YAML::Node root;
  if (std::filesystem::is_directory(path)) throw CalibrationError(where + ": is a directory, expected a calibration file");
  try {
    root = YAML::LoadFile(path.string());
  } catch (const YAML::BadFile&) {
    throw CalibrationError(where + ": cannot open calibration file");
  } catch (const YAML::Exception& e) {
    throw CalibrationError(where + ": not valid YAML: " + e.what());
  } catch (const std::exception& e) {
    throw CalibrationError(where + ": cannot read: " + e.what());
  }
  if (!root.IsMap()) throw CalibrationError(where + ": expected a mapping with format: " + std::string(kFormat));
  {
    std::vector<std::string> known{"format", "operator", "rho_open"};
    for (int k = 0; k < kNumGraspDistances; ++k) known.emplace_back(kDistanceNames[k]);
    yaml::check_keys<CalibrationError>(root, where, "", known);  // each key a name, once, known
  }
  if (!root["format"] || root["format"].as<std::string>("") != kFormat)
    throw CalibrationError(where + ": format: expected '" + std::string(kFormat) + "'");
  OperatorCalibration c;
  c.measured = true;
  c.operator_name = path.stem().string();
  if (const YAML::Node op = root["operator"]) {
    if (!op.IsScalar()) throw CalibrationError(where + ":" + std::to_string(op.Mark().line + 1) + ": operator: expected a name (text)");
    c.operator_name = op.Scalar();
  }
  auto line = [&](const YAML::Node& n) { return where + ":" + std::to_string(n.Mark().line + 1); };
  auto range = [&](const char* field) {
    const YAML::Node n = root[field];
    if (!n) throw CalibrationError(where + ": " + field + ": missing (expected [closed, open], two numbers in m)");
    if (!n.IsSequence() || n.size() != 2) throw CalibrationError(line(n) + ": " + field + ": expected [closed, open] (two numbers in m)");
    try {
      return MetricRange{n[0].as<double>(), n[1].as<double>()};
    } catch (const YAML::Exception&) {
      throw CalibrationError(line(n) + ": " + field + ": expected two numbers (m)");
    }
  };
  for (int k = 0; k < kNumGraspDistances; ++k) c.d[static_cast<size_t>(k)] = range(kDistanceNames[k]);
  const OperatorCalibration typ = typical_calibration();
  c.rho_open = typ.rho_open;
  if (const YAML::Node r = root["rho_open"]) {
    if (!r.IsMap()) throw CalibrationError(where + ": rho_open: expected a mapping finger: m");
    std::vector<std::string> fingers;
    for (int k = 0; k < kNumOperatorFingers; ++k) fingers.emplace_back(operator_finger_name(k));
    yaml::check_keys<CalibrationError>(r, where, "rho_open", fingers);
    for (auto it = r.begin(); it != r.end(); ++it) {
      const std::string key = it->first.as<std::string>("");
      int f = -1;
      for (int k = 0; k < kNumOperatorFingers; ++k)
        if (key == operator_finger_name(k)) f = k;
      if (f < 0) throw CalibrationError(where + ": rho_open: unknown finger '" + key + "' (thumb, index, middle, ring, pinky)");
      try {
        c.rho_open[static_cast<size_t>(f)] = it->second.as<double>();
      } catch (const YAML::Exception&) {
        throw CalibrationError(where + ":" + std::to_string(it->second.Mark().line + 1) + ": rho_open." + key + ": expected a number (m)");
      }
    }
  }
  c.validate(where);
  return c;
}

void save_calibration(const OperatorCalibration& c, const std::filesystem::path& path) {
  YAML::Emitter out;
  out.SetDoublePrecision(6);
  out << YAML::BeginMap << YAML::Key << "format" << YAML::Value << kFormat;
  out << YAML::Key << "operator" << YAML::Value << c.operator_name;
  for (int k = 0; k < kNumGraspDistances; ++k)
    out << YAML::Key << kDistanceNames[k] << YAML::Value << YAML::Flow << YAML::BeginSeq << c.d[static_cast<size_t>(k)].lo
        << c.d[static_cast<size_t>(k)].hi << YAML::EndSeq;
  out << YAML::Key << "rho_open" << YAML::Value << YAML::Flow << YAML::BeginMap;
  for (int f = 0; f < kNumOperatorFingers; ++f)
    out << YAML::Key << operator_finger_name(f) << YAML::Value << c.rho_open[static_cast<size_t>(f)];
  out << YAML::EndMap << YAML::EndMap;
  write_output_file(path, std::string("# telegrasp operator calibration: ranges are [closed, open], m (area m^2)\n") + out.c_str() + "\n");
}

}  // namespace telegrasp
