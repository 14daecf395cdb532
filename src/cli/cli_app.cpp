// The telegrasp command line: its options, help texts and the dispatch to the commands (run_cli).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <new>

#include "cli_support.hpp"
#include "commands.hpp"
#include "telegrasp/regress/regress.hpp"
#include "telegrasp/util/excerpt.hpp"

namespace {
// Every numeric option is checked on its text before CLI11 converts it: CLI11 alone takes "nan", "inf"
// and 1e400 as values, and its CLI::Range lets NaN through. The check is cli_support's number rules
// (finite decimal, subnormals included) and the option's range; it hands CLI11 an exact text of the
// value it checked (a hexadecimal float, a decimal integer), so the value used is the value checked.
std::string fmt_bound(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

/// A finite number in [lo, hi] (lo excluded when lo_open), in `unit`.
CLI::Validator real_in(double lo, double hi, const std::string& unit, bool lo_open = false) {
  const std::string range = (lo_open ? "(" : "[") + fmt_bound(lo) + ", " + fmt_bound(hi) + "]" + (unit.empty() ? "" : " " + unit);
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        double v = 0.0;
        const std::string problem = telegrasp::cli::number_problem(text, v);
        if (!problem.empty()) return problem + "; expected a number in " + range;
        if (!(lo_open ? v > lo : v >= lo) || !(v <= hi)) return telegrasp::quoted(text) + " is outside " + range;
        char buf[48];
        std::snprintf(buf, sizeof buf, "%a", v);
        text = buf;
        return {};
      },
      "NUMBER in " + range, "real_in");
}

/// An integer in [lo, hi].
CLI::Validator integer_in(long long lo, long long hi) {
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        long long v = 0;
        const std::string problem = telegrasp::cli::integer_problem(text, v);
        if (!problem.empty()) return problem + "; expected an integer in " + range;
        if (v < lo || v > hi) return telegrasp::quoted(text) + " is outside " + range;
        text = std::to_string(v);
        return {};
      },
      "INTEGER in " + range, "integer_in");
}

/// Any unsigned 64-bit integer (a seed).
CLI::Validator any_unsigned() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        unsigned long long v = 0;
        const std::string problem = telegrasp::cli::unsigned_problem(text, v);
        if (!problem.empty()) return problem + "; expected an integer in [0, 18446744073709551615]";
        text = std::to_string(v);
        return {};
      },
      "INTEGER >= 0", "any_unsigned");
}

// CLI11's message for a parse error, as one printable line that quotes no argument whole: every
// argument that is long or not printable is replaced by its excerpt, and the line is bounded.
std::string parse_error_message(std::string msg, int argc, char** argv) {
  auto replace_all = [&msg](const std::string& from, const std::string& to) {
    if (from.empty() || from == to) return;
    for (size_t at = msg.find(from); at != std::string::npos; at = msg.find(from, at + to.size())) msg.replace(at, from.size(), to);
  };
  std::vector<std::string> args;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const size_t eq = a.find('=');
    if (eq != std::string::npos) args.push_back(a.substr(eq + 1));
    args.push_back(a);
  }
  // Longest first, so an argument is replaced before any of its parts.
  std::sort(args.begin(), args.end(), [](const std::string& x, const std::string& y) { return x.size() > y.size(); });
  for (const auto& a : args) replace_all(a, telegrasp::excerpt(a));
  return telegrasp::excerpt(msg, 400);
}

void add_robot_options(CLI::App* cmd, telegrasp::cli::RobotArgs& r) {
  cmd->add_option("--robot", r.robot,
                  "Hand: a bundled name (robotiq_3f, schunk_svh, human_hand, haptic_3f), a .urdf (its actuation "
                  "file is <stem>.actuation.yaml or actuation.yaml beside it, or --actuation), or an actuation .yaml")
      ->required();
  cmd->add_option("--actuation", r.actuation, "Actuation file for a --robot given as .urdf (schema: robots/README.md)");
  cmd->add_option("--hand-length", r.hand_length,
                  "Operator hand length in m (wrist crease to middle fingertip, 0.10-0.30); human_hand only, "
                  "scales every segment (default: the nominal 0.19 m)")
      ->transform(real_in(0.10, 0.30, "m"));
  cmd->add_option("--package-path", r.package_paths,
                  "Directory searched for package://NAME/... mesh URIs (repeatable; ROS_PACKAGE_PATH is searched too)");
}
}  // namespace

namespace telegrasp::cli {

int run_cli(int argc, char** argv) {
  CLI::App app{
      "telegrasp: dexterous teleoperation of robot hands.\n"
      "Lengths in m, angles in rad, forces in N; actuator values in the unit each hand's actuation file declares\n"
      "(Robotiq 3F: position counts 0-255; Schunk SVH: channel rad). Poses are in the hand's base link frame.\n"
      "With no command, runs the tour: the bundled hands, and a simulated operator detected and mapped onto them.\n"
      "Exit status: 0 the command ran, 1 a runtime/device fault stopped it (or a write failed), 2 bad input (one 'error:'\n"
      "line on stderr, nothing written), 3 validate/regress ran and found problems (README: Error contract).",
      "telegrasp"};
  app.require_subcommand(0, 1);
  bool json = false;
  app.add_flag("--json", json, "Print only a JSON document on stdout");

  auto* robots = app.add_subcommand("robots", "List the bundled hands: actuators, joints, fingertips, modes");
  robots->add_flag("--json", json, "Print only a JSON document on stdout");

  telegrasp::cli::RobotArgs hold_robot;
  telegrasp::cli::ObjectArgs hold_object;
  std::string hold_grasp;
  auto* hold =
      app.add_subcommand("hold",
                         "Hold validation in Bullet: close a grasp on an object until the contacts settle, then gravity in six\n"
                         "directions of the hand frame (2 s each), a shake (5 m/s^2 at 3 Hz along x, y, z) and a load growing along\n"
                         "the palm normal until the object slips. Held: slip < 5 mm and rotation < 5 deg in every phase.\n"
                         "Exits 0 whenever the evaluation ran, held or not (docs/sim.md)");
  add_robot_options(hold, hold_robot);
  hold->add_option("--object", hold_object.object,
                   "sphere | cylinder | box | disk (size options below), or an object .urdf (e.g. the YCB URDFs), .obj or .stl "
                   "file (each OBJ o-group / mesh part one convex piece; frame and mass as in the file)")
      ->required();
  hold->add_option("--grasp", hold_grasp, "Grasp, snake_case (power_sphere, medium_wrap, palmar_pinch, ...; seed 001 Table 1)")->required();
  hold->add_option("--mass", hold_object.mass, "Object mass in kg (default: the URDF's; primitives 0.2, OBJ/STL 0.1)")
      ->transform(real_in(0.001, 1000.0, "kg"));
  hold->add_option("--radius", hold_object.radius, "Sphere/cylinder/disk radius in m (defaults 0.035/0.033/0.05)")
      ->transform(real_in(0.0, 0.5, "m", true));
  hold->add_option("--length", hold_object.length, "Cylinder/disk length in m (defaults 0.12/0.015)")
      ->transform(real_in(0.0, 1.0, "m", true));
  hold->add_option("--size", hold_object.size, "Box edges x,y,z in m (default 0.05,0.05,0.05)");
  hold->add_flag("--json", json, "Print only a JSON document on stdout");

  telegrasp::cli::RobotArgs gp_robot;
  telegrasp::cli::ObjectArgs gp_object;
  int gp_candidates = 100, gp_validate = 5;
  auto* gp = app.add_subcommand("grasp-plan",
                                "Grasp planning: taxonomy grasps for the object's shape class, sampled placements scored by a kinematic\n"
                                "closing and the Ferrari-Canny epsilon (qhull), the best per grasp validated by the Bullet hold test.\n"
                                "Prints the best grasp: mode, hand pose in the object frame (X_OH), actuator targets, scores");
  add_robot_options(gp, gp_robot);
  gp->add_option("--object", gp_object.object, "sphere | cylinder | box | disk, or an object .urdf/.obj/.stl file")->required();
  gp->add_option("--mass", gp_object.mass, "Object mass in kg (default: the URDF's; primitives 0.2, OBJ/STL 0.1)")
      ->transform(real_in(0.001, 1000.0, "kg"));
  gp->add_option("--radius", gp_object.radius, "Sphere/cylinder/disk radius in m")->transform(real_in(0.0, 0.5, "m", true));
  gp->add_option("--length", gp_object.length, "Cylinder/disk length in m")->transform(real_in(0.0, 1.0, "m", true));
  gp->add_option("--size", gp_object.size, "Box edges x,y,z in m");
  gp->add_option("--candidates", gp_candidates, "Placements to score (default 100)")->transform(integer_in(1, 10000));
  gp->add_option("--validate", gp_validate, "Candidates validated in Bullet (default 5)")->transform(integer_in(0, 100));
  gp->add_flag("--json", json, "Print only a JSON document on stdout");

  std::string tt_robots = "robotiq_3f,schunk_svh", tt_output = "taxonomy-test.md";
  std::optional<std::string> tt_objects;
  int tt_threads = 2;
  auto* tt = app.add_subcommand("taxonomy-test",
                                "The seed's grasping test in Bullet: Cutkosky's test objects (YCB models where ../shared has them,\n"
                                "primitives otherwise) x hands x a power and a precision grasp -> success and payload per grasp and hand,\n"
                                "written as Markdown with the check of the seed's conclusions (docs/sim.md)");
  tt->add_option("--robots", tt_robots, "Comma-separated bundled hands (default robotiq_3f,schunk_svh)");
  tt->add_option("--output", tt_output, "Markdown report file (default taxonomy-test.md)");
  tt->add_option("--objects", tt_objects,
                 "Object models directory (default ../shared/reference/objects when it exists); "
                 "'none': primitive stand-ins only");
  tt->add_option("--threads", tt_threads, "Worker threads (default 2)")->transform(integer_in(1, 64));
  tt->add_flag("--json", json, "Print the results as JSON instead of the Markdown");

  telegrasp::cli::RobotArgs fb_robot;
  std::string fb_operator = "haptic_3f", fb_input;
  auto* fbk =
      app.add_subcommand("feedback",
                         "Force feedback from a tactile CSV: header t, the robot's actuators (names as `robots --json` lists them),\n"
                         "<fingertip>_c0 .. <fingertip>_c3 raw TakkTile counts (0-1023); the first row is the zero. One line per\n"
                         "sample: {\"t\", \"forces\": {finger: [fx, fy, fz]}} in N in the master's frame (docs/feedback.md)");
  add_robot_options(fbk, fb_robot);
  fbk->add_option("--operator", fb_operator,
                  "haptic_3f (3-finger master: forces; default) or human_hand (data glove: vibration levels "
                  "per finger; the CSV then also carries the glove's joint angles by human-hand joint name)");
  fbk->add_option("--input", fb_input, "Tactile CSV file")->required();
  fbk->add_flag("--json", json, "One JSON object per sample on stdout");

  telegrasp::cli::RunArgs run_args;
  auto* run =
      app.add_subcommand("run",
                         "The teleoperation service: operator device -> intent -> mapping -> collision-checked supervisor -> gripper at\n"
                         "1 kHz, tactile -> force feedback -> operator. With no options it runs the embedded default for about a minute:\n"
                         "a simulated operator performs a scripted task (grasp, hold, switch modes, release over several of the seed's\n"
                         "objects) with the Bullet-simulated Robotiq 3F. Prints progress, then a summary; writes the session log.\n"
                         "SIGINT/SIGTERM stop cleanly (the hand keeps its last command); SIGUSR1 is the e-stop (docs/service.md)");
  run->add_option("--config", run_args.config, "YAML configuration (every field documented in docs/service.md)");
  run->add_option("--session", run_args.session, "Session log path (default: telegrasp-session-<date>-<time>.log here)");
  run->add_option("--duration", run_args.duration_s, "Seconds to run (default 60; 0: until the operator stream ends)")
      ->transform(real_in(0.0, 86400.0, "s"));
  run->add_option("--gripper", run_args.gripper,
                  "Gripper URI (overrides the configuration): sim, robotiq_3f_tcp://HOST[:PORT], "
                  "robotiq_3f_rtu:///dev/X, schunk_svh:///dev/X");
  run->add_option("--robot", run_args.hand, "Hand (overrides the configuration): robotiq_3f, schunk_svh or an actuation .yaml");
  run->add_flag("--quiet", run_args.quiet, "No progress lines");
  run->add_flag("--json", json, "Print only the summary as JSON on stdout");

  std::string val_session;
  std::optional<std::string> val_report;
  auto* validate = app.add_subcommand(
      "validate",
      "Offline validation of a session log: re-checks every command and transition on an independent collision path\n"
      "(limits, continuity, collisions), replays in Bullet the holds active during transitions; a torn last record is\n"
      "reported (truncated) and validation goes up to it. Exit 0 clean, 3 problems found (the report is written either way),\n"
      "2 for a corrupt log or bad input (docs/session_log.md)");
  validate->add_option("session", val_session, "Session log file")->required();
  validate->add_option("--report", val_report, "Also write a self-contained HTML report with plots");
  validate->add_flag("--json", json, "Print only a JSON document on stdout");

  telegrasp::RegressArgs reg;
  auto* regress = app.add_subcommand(
      "regress",
      "Collision regression suite: every ordered mode pair x each hand (from ready and closed) and seeded simulated-\n"
      "operator sessions, against the golden results committed in regress/golden.json with tolerances; JUnit XML for CI.\n"
      "Exit 0 all pass, 3 a case failed, 1 a case could not run, 2 bad input. Shards: --shard I/N, or Slurm array / Kubernetes "
      "indexed-job\n"
      "variables; --merge combines shard results (docs/regress.md)");
  regress->add_option("--golden", reg.golden, "Golden results file (default: regress/golden.json in the source tree)");
  regress->add_flag("--update-golden", reg.update_golden, "Rewrite the golden file (whole corpus, or with --merge)");
  regress->add_option("--output", reg.output, "Results JSON (the input of --merge)");
  regress->add_option("--junit", reg.junit, "JUnit XML");
  regress->add_option("--shard", reg.shard,
                      "I/N (0-based); default: SLURM_ARRAY_TASK_ID/COUNT or JOB_COMPLETION_INDEX + TELEGRASP_SHARD_COUNT");
  regress->add_option("--merge", reg.merge, "Combine shard result files")->expected(1, -1);
  regress->add_option("--robot", reg.robots, "Extra hand (repeatable)");
  regress->add_option("--seeds", reg.seeds, "Simulated-operator sessions per hand (default 3)")->transform(integer_in(0, 1000));
  regress->add_flag("--json", json, "Print only a JSON document on stdout");

  telegrasp::cli::DriverArgs drv;
  auto* driver =
      app.add_subcommand("driver",
                         "Bring-up and diagnostics of one gripper: connect, optionally activate (Robotiq) or home (SVH), change the\n"
                         "firmware mode, command a position and wait until the device reports it reached (Robotiq gDTx = 3 or stopped\n"
                         "on contact; SVH within 0.02 rad or stopped); prints status, faults and the measured cycle rate. Exits 0 when\n"
                         "the position was reached (the hand keeps holding it: no release, no deactivation), 1 on a device fault,\n"
                         "a lost link or a timeout, 2 on bad input (docs/drivers.md)");
  driver
      ->add_option("--gripper", drv.gripper,
                   "robotiq_3f_tcp://HOST[:PORT] (Modbus TCP, port 502, unit 2), robotiq_3f_rtu:///dev/ttyUSB0 (Modbus RTU "
                   "115200 8N1, slave 9), schunk_svh:///dev/ttyUSB0 (921600 8N1) or sim (the Bullet-simulated Robotiq; "
                   "sim://schunk_svh for the SVH)")
      ->required();
  driver->add_flag("--activate", drv.activate, "Robotiq: run the activation sequence (rACT = 1, wait for gIMC = 3)");
  driver->add_flag("--home", drv.home, "SVH: home every channel to its hard stops (moves every finger: clear the hand first)");
  driver->add_option("--mode", drv.mode, "Robotiq firmware mode: basic, pinch, wide or scissor (only with the hand open)");
  driver->add_option("--actuators", drv.actuators,
                     "Position to command, comma-separated in the hand's actuator units and hardware order: Robotiq counts "
                     "A,B,C,scissor (0-255); SVH 9 channels in rad");
  driver->add_option("--timeout", drv.timeout_s, "Seconds to wait for activation, homing, a mode change or the position (default 20)")
      ->transform(real_in(0.0, 600.0, "s", true));
  driver->add_flag("--json", json, "Print only a JSON document on stdout");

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
  ik->add_option("--tolerance", ik_tol, "Largest accepted fingertip error in m (default 1e-4)")->transform(real_in(1e-9, 1.0, "m"));
  ik->add_flag("--json", json, "Print only a JSON document on stdout");

  // ---- intent and mapping core ----
  auto add_stream = [](CLI::App* cmd, telegrasp::cli::StreamArgs& a, bool with_calibration) {
    cmd->add_option("--input", a.input,
                    "Operator CSV: t (s) and thumb_/index_/middle_{x,y,z} (m, device frame), optional ring_/pinky_ "
                    "fingertips and glove joints (rad, human_hand joint names); glove-only files go through the "
                    "human-hand FK")
        ->required();
    if (with_calibration)
      cmd->add_option("--calibration", a.calibration,
                      "Operator calibration (YAML from 'telegrasp calibrate'); without one the detector starts from "
                      "typical hand dimensions and adapts to the operator online");
    cmd->add_option("--glove-hand-length", a.hand_length, "Operator hand length in m for glove-only input (default 0.19)")
        ->transform(real_in(0.10, 0.30, "m"));
  };
  telegrasp::cli::StreamArgs det_in;
  auto* detect = app.add_subcommand("detect",
                                    "Grasp intent (seed 001): segment grasps from the thumb-index-middle triangle area "
                                    "and choose each grasp's mode (basic, pinch, scissor, ring)");
  add_stream(detect, det_in, true);
  detect->add_flag("--json", json, "One JSON object per line per grasp: t_start, t_end (s; null if still held), mode");

  telegrasp::cli::StreamArgs cal_in;
  std::string cal_out, cal_name = "operator";
  auto* calibrate = app.add_subcommand("calibrate",
                                       "Per-operator calibration from a recording of the hand opening and closing "
                                       "(ranges of d0..d3, open-hand spread)");
  add_stream(calibrate, cal_in, false);
  calibrate->add_option("--output", cal_out, "Calibration YAML to write")->required();
  calibrate->add_option("--operator", cal_name, "Operator name stored in the file");
  calibrate->add_flag("--json", json, "Print only a JSON document on stdout");

  telegrasp::cli::StreamArgs map_in;
  telegrasp::cli::RobotArgs map_robot;
  std::string map_mapper = "contact_sphere", map_out;
  std::optional<std::string> map_grasp;
  auto* map = app.add_subcommand("map",
                                 "Map an operator recording onto a hand: per sample time, mode and the actuator commands "
                                 "in the hand's units (Robotiq counts, SVH rad)");
  add_stream(map, map_in, true);
  add_robot_options(map, map_robot);
  map->add_option("--mapper", map_mapper,
                  "contact_sphere (seed 000: minimal sphere of the fingertips, thumb and finger scale factors, IK), "
                  "joint (glove joints through the hand's joint_mapping) or pose (a predefined pose per grasp)")
      ->check(CLI::IsMember({"contact_sphere", "joint", "pose"}));
  map->add_option("--grasp", map_grasp, "Pose mapper: the taxonomy grasp to use in every mode (default: one per mode)");
  map->add_option("--output", map_out, "Output CSV: per sample t (s), mode, then the actuator commands in the hand's actuator order")
      ->required();
  bool map_flags = false;
  map->add_flag("--flags", map_flags,
                "Append columns held (1: bad input, previous command kept) and unreachable (1: IK gave the nearest "
                "reachable pose)");
  map->add_flag("--json", json, "Print only a JSON summary on stdout");

  telegrasp::cli::SimulateArgs sim;
  auto* simulate = app.add_subcommand("simulate-operator",
                                      "Write a simulated operator's recording (human-hand model performing labelled "
                                      "gestures; hand size, speed, tremor, noise, rate, jitter and drops from --seed)");
  simulate->add_option("--seed", sim.seed, "Operator seed (every parameter is drawn from it)")->transform(any_unsigned());
  simulate->add_option("--gestures", sim.gestures, "Number of gestures, each mode equally often (default 12)")
      ->transform(integer_in(1, 10000));
  simulate->add_option("--ranges", sim.ranges, "Parameter ranges: evaluation (default), training or stress")
      ->check(CLI::IsMember({"evaluation", "training", "stress"}));
  simulate->add_option("--output", sim.output, "Operator CSV to write (fingertips and glove joints)")->required();
  simulate->add_option("--labels", sim.labels, "Write the gesture labels as JSON lines");
  simulate->add_flag("--json", json, "Print only a JSON summary on stdout");

  int eval_ops = 40;
  unsigned long long eval_seed = 1000;
  std::string eval_ranges = "evaluation";
  auto* intent_eval = app.add_subcommand("intent-eval",
                                         "Score grasp detection on simulated operators: confusion matrix (beside seed "
                                         "001 Table 2), missed/spurious grasps, decision latency");
  intent_eval->add_option("--operators", eval_ops, "How many operators (default 40)")->transform(integer_in(1, 10000));
  intent_eval->add_option("--first-seed", eval_seed, "Seed of the first operator (default 1000; the classifier was tuned on 0-39)")
      ->transform(any_unsigned());
  intent_eval->add_option("--ranges", eval_ranges, "evaluation (default), training or stress")
      ->check(CLI::IsMember({"evaluation", "training", "stress"}));
  intent_eval->add_flag("--json", json, "Print only a JSON document on stdout");

  // ---- collision and planning ----
  telegrasp::cli::RobotArgs chk_robot;
  std::optional<std::string> chk_act, chk_joints;
  double chk_margin = 0.0;
  auto* check =
      app.add_subcommand("check", "Collision check of one configuration: collision, minimum distance, closest and colliding link pairs");
  add_robot_options(check, chk_robot);
  check->add_option("--actuators", chk_act, "Actuator values, comma-separated, in the hand's order and units (default: home)");
  check->add_option("--joints", chk_joints,
                    "Joint values name=v,... (rad or m) inside the joint limits, ignoring the coupling; "
                    "unnamed joints are 0, or their nearest limit when 0 is outside");
  check->add_option("--margin", chk_margin, "Safety margin in m: pairs closer than this count as colliding (default 0)")
      ->transform(real_in(0.0, 0.1, "m"));
  bool chk_list = false;
  check->add_flag("--list-allowed", chk_list,
                  "List the allowed-collision matrix (link pairs never checked, with the reason: "
                  "adjacent, default = within 1 mm at home, always = in contact in >= 95 % of samples)");
  check->add_flag("--json", json, "Print only a JSON document on stdout");

  telegrasp::cli::RobotArgs plan_robot;
  std::optional<std::string> plan_from, plan_from_a, plan_to, plan_to_a;
  double plan_margin = 0.001;
  auto* plan = app.add_subcommand("plan",
                                  "Collision-free, timed actuator path between two configurations (OMPL RRTConnect, "
                                  "simplified, re-checked with the conservative step check)");
  add_robot_options(plan, plan_robot);
  auto* pf = plan->add_option("--from", plan_from, "Start: a mode's ready configuration");
  auto* pfa = plan->add_option("--from-actuators", plan_from_a, "Start: actuator values, comma-separated");
  auto* pt = plan->add_option("--to", plan_to, "Goal: a mode's ready configuration");
  auto* pta = plan->add_option("--to-actuators", plan_to_a, "Goal: actuator values, comma-separated");
  pf->excludes(pfa);
  pt->excludes(pta);
  plan->add_option("--margin", plan_margin, "Clearance kept along the path in m (default 0.001)")->transform(real_in(0.0, 0.1, "m"));
  plan->add_flag("--json", json, "Print only a JSON document on stdout");

  telegrasp::cli::RobotArgs tr_robot;
  double tr_margin = 0.001;
  auto* transitions = app.add_subcommand("transitions",
                                         "Every ordered pair of the hand's modes, from ready and from closed: "
                                         "status, duration, clearance, planning time (mode roadmap)");
  add_robot_options(transitions, tr_robot);
  transitions->add_option("--margin", tr_margin, "Clearance in m (default 0.001)")->transform(real_in(0.0, 0.1, "m"));
  transitions->add_flag("--json", json, "Print only a JSON document on stdout");

  auto* tour = app.add_subcommand("tour", "Tour of the bundled hands and of the intent and mapping core (the default command)");
  tour->add_flag("--json", json, "Print only a JSON document on stdout");

  try {
    app.parse(argc, argv);
    // What CLI11 cannot say alone: each end of a plan given one way or the other.
    if (plan->parsed()) {
      if (!plan_from && !plan_from_a) throw CLI::RequiredError("plan: --from MODE or --from-actuators v,... (the start)");
      if (!plan_to && !plan_to_a) throw CLI::RequiredError("plan: --to MODE or --to-actuators v,... (the goal)");
    }
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "error: " << parse_error_message(e.what(), argc, argv) << " (see telegrasp --help)\n";
    return 2;
  }
  try {
    if (robots->parsed()) return telegrasp::cli::cmd_robots(json);
    if (driver->parsed()) return telegrasp::cli::cmd_driver(drv, json);
    if (run->parsed()) return telegrasp::cli::cmd_run(run_args, json);
    if (regress->parsed()) return telegrasp::cli::cmd_regress(reg, json);
    if (validate->parsed()) return telegrasp::cli::cmd_validate(val_session, val_report, json);
    if (fk->parsed()) return telegrasp::cli::cmd_fk(fk_robot, fk_actuators, fk_joints, json);
    if (ik->parsed()) return telegrasp::cli::cmd_ik(ik_robot, ik_tips, ik_mode, ik_seed, ik_tol, json);
    if (fbk->parsed()) return telegrasp::cli::cmd_feedback(fb_robot, fb_operator, fb_input, json);
    if (tt->parsed()) return telegrasp::cli::cmd_taxonomy_test(tt_robots, tt_output, tt_objects, tt_threads, json);
    if (gp->parsed()) return telegrasp::cli::cmd_grasp_plan(gp_robot, gp_object, gp_candidates, gp_validate, json);
    if (hold->parsed()) return telegrasp::cli::cmd_hold(hold_robot, hold_object, hold_grasp, json);
    if (check->parsed()) return telegrasp::cli::cmd_check(chk_robot, chk_act, chk_joints, chk_margin, chk_list, json);
    if (plan->parsed()) return telegrasp::cli::cmd_plan(plan_robot, plan_from, plan_from_a, plan_to, plan_to_a, plan_margin, json);
    if (transitions->parsed()) return telegrasp::cli::cmd_transitions(tr_robot, tr_margin, json);
    if (detect->parsed()) return telegrasp::cli::cmd_detect(det_in, json);
    if (calibrate->parsed()) return telegrasp::cli::cmd_calibrate(cal_in, cal_out, cal_name, json);
    if (map->parsed()) return telegrasp::cli::cmd_map(map_in, map_robot, map_mapper, map_grasp, map_out, map_flags, json);
    if (simulate->parsed()) return telegrasp::cli::cmd_simulate_operator(sim, json);
    if (intent_eval->parsed()) return telegrasp::cli::cmd_intent_eval(eval_ops, eval_seed, eval_ranges, json);
    return telegrasp::cli::cmd_tour(json);
  } catch (const CLI::ParseError& e) {  // an option a command checks itself in CLI11's terms: bad input too
    std::cerr << "error: " << parse_error_message(e.what(), argc, argv) << " (see telegrasp --help)\n";
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "error: out of memory\n";
    return 1;
  } catch (const std::exception& e) {  // a bug: every bad input is reported by its command (exit 2)
    std::cerr << "error: internal: " << telegrasp::cli::error_line(e.what()) << "\n";
    return 1;
  }
}

}  // namespace telegrasp::cli
