// telegrasp — dexterous teleoperation: hand models, kinematics, and (later issues) the live service.
#include <CLI/CLI.hpp>
#include <iostream>

#include "cli/commands.hpp"

namespace {
void add_robot_options(CLI::App* cmd, telegrasp::cli::RobotArgs& r) {
  cmd->add_option("--robot", r.robot,
                  "Hand: a bundled name (robotiq_3f, schunk_svh, human_hand, haptic_3f), a .urdf (its actuation "
                  "file is <stem>.actuation.yaml or actuation.yaml beside it, or --actuation), or an actuation .yaml")
      ->required();
  cmd->add_option("--actuation", r.actuation, "Actuation file for a --robot given as .urdf (schema: robots/README.md)");
  cmd->add_option("--hand-length", r.hand_length,
                  "Operator hand length in m (wrist crease to middle fingertip, 0.10-0.30); human_hand only, "
                  "scales every segment (default: the nominal 0.19 m)");
  cmd->add_option("--package-path", r.package_paths,
                  "Directory searched for package://NAME/... mesh URIs (repeatable; ROS_PACKAGE_PATH is searched too)");
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "telegrasp: dexterous teleoperation of robot hands.\n"
      "Lengths in m, angles in rad, forces in N; actuator values in the unit each hand's actuation file declares\n"
      "(Robotiq 3F: position counts 0-255; Schunk SVH: channel rad). Poses are in the hand's base link frame.\n"
      "With no command, runs the kinematics tour of the bundled hands.\n"
      "Exit status: 0 the command ran, 1 a runtime/device fault stopped it, 2 bad input (one 'error:' line on stderr).",
      "telegrasp"};
  app.require_subcommand(0, 1);
  bool json = false;
  app.add_flag("--json", json, "Print only a JSON document on stdout");

  auto* robots = app.add_subcommand("robots", "List the bundled hands: actuators, joints, fingertips, modes");
  robots->add_flag("--json", json, "Print only a JSON document on stdout");

  telegrasp::cli::RobotArgs fk_robot;
  std::optional<std::string> fk_actuators, fk_joints;
  auto* fk = app.add_subcommand("fk", "Forward kinematics: every link frame and fingertip in the base link frame");
  add_robot_options(fk, fk_robot);
  auto* fk_a = fk->add_option("--actuators", fk_actuators,
                              "Actuator values, comma-separated, in the hand's actuator order and units (default: home)");
  auto* fk_j = fk->add_option("--joints", fk_joints,
                              "Joint values name=v,... (rad or m) inside the joint limits, ignoring the coupling; "
                              "unnamed joints are 0, or their nearest limit when 0 is outside");
  fk_a->excludes(fk_j);
  fk->add_flag("--json", json, "Print only a JSON document on stdout");

  telegrasp::cli::RobotArgs ik_robot;
  std::vector<std::string> ik_tips;
  std::optional<std::string> ik_mode, ik_seed;
  double ik_tol = 1e-4;
  auto* ik = app.add_subcommand("ik", "Inverse kinematics: fingertip targets to actuator values");
  add_robot_options(ik, ik_robot);
  ik->add_option("--fingertip", ik_tips, "Target name=x,y,z in m in the base link frame (repeatable)")->required();
  ik->add_option("--mode", ik_mode,
                 "Control mode: starts from its ready configuration and holds the actuators it does not close "
                 "(Robotiq: the scissor, so each finger is a 1-D solve). Without it every actuator is free");
  ik->add_option("--seed", ik_seed, "Start actuator values, comma-separated (default: the mode's ready or home)");
  ik->add_option("--tolerance", ik_tol, "Largest accepted fingertip error in m (default 1e-4)")
      ->check(CLI::Range(1e-9, 1.0));
  ik->add_flag("--json", json, "Print only a JSON document on stdout");

  auto* tour = app.add_subcommand("tour", "Kinematics tour of the bundled hands (the default command)");
  tour->add_flag("--json", json, "Print only a JSON document on stdout");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "error: " << e.what() << " (see telegrasp --help)\n";
    return 2;
  }
  try {
    if (robots->parsed()) return telegrasp::cli::cmd_robots(json);
    if (fk->parsed()) return telegrasp::cli::cmd_fk(fk_robot, fk_actuators, fk_joints, json);
    if (ik->parsed()) return telegrasp::cli::cmd_ik(ik_robot, ik_tips, ik_mode, ik_seed, ik_tol, json);
    return telegrasp::cli::cmd_tour(json);
  } catch (const std::exception& e) {
    std::cerr << "error: internal: " << e.what() << "\n";
    return 1;
  }
}
