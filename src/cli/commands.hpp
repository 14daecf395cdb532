// The telegrasp command line: each command returns its exit code (0 ran, 1 runtime/device fault,
// 2 bad input, after one "error: ..." line on stderr). With json, stdout carries only the JSON document.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace telegrasp::cli {

struct RobotArgs {
  std::string robot;                  ///< bundled name, .urdf or actuation .yaml
  std::optional<std::string> actuation;
  std::optional<double> hand_length;  ///< m, human hand only
  std::vector<std::string> package_paths;
};

int cmd_robots(bool json);
int cmd_fk(const RobotArgs& robot, const std::optional<std::string>& actuators,
           const std::optional<std::string>& joints, bool json);
int cmd_ik(const RobotArgs& robot, const std::vector<std::string>& fingertips, const std::optional<std::string>& mode,
           const std::optional<std::string>& seed, double tolerance_m, bool json);
int cmd_tour(bool json);

}  // namespace telegrasp::cli
