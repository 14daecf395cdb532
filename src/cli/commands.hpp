// The telegrasp command line: each command returns its exit code (0 ran, 1 runtime/device fault,
// 2 bad input, after one "error: ..." line on stderr). With json, stdout carries only the JSON document.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace telegrasp::cli {

/// The whole command line: parses argv, runs the command, returns its exit status (what main returns).
/// Callable in-process (the tests do).
int run_cli(int argc, char** argv);

struct RobotArgs {
  std::string robot;  ///< bundled name, .urdf or actuation .yaml
  std::optional<std::string> actuation;
  std::optional<double> hand_length;  ///< m, human hand only
  std::vector<std::string> package_paths;
};

int cmd_robots(bool json);
int cmd_fk(const RobotArgs& robot, const std::optional<std::string>& actuators, const std::optional<std::string>& joints, bool json);
int cmd_ik(const RobotArgs& robot, const std::vector<std::string>& fingertips, const std::optional<std::string>& mode,
           const std::optional<std::string>& seed, double tolerance_m, bool json);
int cmd_tour(bool json);
/// The intent and mapping part of the tour: a simulated operator's gestures, detected and mapped onto
/// the Robotiq and the SVH. Returns the text to print, or a JSON document when json.
std::string teleop_tour(bool json);

struct StreamArgs {
  std::string input;                       ///< operator CSV
  std::optional<std::string> calibration;  ///< operator calibration YAML
  std::optional<double> hand_length;       ///< m, for glove-only input (human-hand FK)
};
int cmd_detect(const StreamArgs& in, bool json);
int cmd_calibrate(const StreamArgs& in, const std::string& output, const std::string& operator_name, bool json);
int cmd_map(const StreamArgs& in, const RobotArgs& robot, const std::string& mapper, const std::optional<std::string>& grasp,
            const std::string& output, bool with_flags, bool json);
struct SimulateArgs {
  unsigned long long seed = 1;
  int gestures = 12;
  std::string ranges = "evaluation";  ///< evaluation | training | stress
  std::string output;
  std::optional<std::string> labels;
  bool glove = true;
};
int cmd_simulate_operator(const SimulateArgs& a, bool json);
int cmd_check(const RobotArgs& robot, const std::optional<std::string>& actuators, const std::optional<std::string>& joints,
              double margin_m, bool list_allowed, bool json);
int cmd_plan(const RobotArgs& robot, const std::optional<std::string>& from_mode, const std::optional<std::string>& from_actuators,
             const std::optional<std::string>& to_mode, const std::optional<std::string>& to_actuators, double margin_m, bool json);
int cmd_transitions(const RobotArgs& robot, double margin_m, bool json);
int cmd_intent_eval(int operators, unsigned long long first_seed, const std::string& ranges, bool json);

/// The object of hold / grasp-plan: a primitive (sphere, cylinder, box, disk) or an .urdf/.obj/.stl file.
struct ObjectArgs {
  std::string object;
  std::optional<double> mass;       ///< kg (default 0.2)
  std::optional<double> radius;     ///< m: sphere 0.035, cylinder 0.033, disk 0.05
  std::optional<double> length;     ///< m: cylinder 0.12, disk 0.015
  std::optional<std::string> size;  ///< box x,y,z in m (default 0.05 each)
};
int cmd_hold(const RobotArgs& robot, const ObjectArgs& object, const std::string& grasp, bool json);
int cmd_grasp_plan(const RobotArgs& robot, const ObjectArgs& object, int candidates, int validate, bool json);
/// Tactile CSV (t, the robot's actuators, <fingertip>_c0..c3 raw counts) → forces for the operator's
/// device, one line per sample.
int cmd_feedback(const RobotArgs& robot, const std::string& op, const std::string& input, bool json);
int cmd_taxonomy_test(const std::string& robots, const std::string& output, const std::optional<std::string>& objects_dir, int threads,
                      bool json);

/// `telegrasp driver`: bring-up and diagnostics of one gripper (docs/drivers.md).
struct DriverArgs {
  std::string gripper;                   ///< robotiq_3f_tcp://HOST[:PORT] | robotiq_3f_rtu:///dev/X | schunk_svh:///dev/X | sim
  bool activate = false;                 ///< Robotiq activation sequence
  bool home = false;                     ///< SVH homing
  std::optional<std::string> mode;       ///< Robotiq firmware mode (the hand must be open)
  std::optional<std::string> actuators;  ///< a position in the hand's actuator units, hardware order
  double timeout_s = 20.0;
};
int cmd_driver(const DriverArgs& args, bool json);

/// `telegrasp run`: the teleoperation service (docs/service.md).
struct RunArgs {
  std::optional<std::string> config;   ///< YAML configuration
  std::optional<std::string> session;  ///< session log path (default: time-stamped in the current directory)
  std::optional<double> duration_s;    ///< overrides the configuration's duration
  std::optional<std::string> gripper;  ///< overrides the configuration's gripper URI
  std::optional<std::string> hand;     ///< overrides the configuration's hand
  bool quiet = false;
};
int cmd_run(const RunArgs& args, bool json);
int cmd_validate(const std::string& session, const std::optional<std::string>& report_path, bool json);

}  // namespace telegrasp::cli
