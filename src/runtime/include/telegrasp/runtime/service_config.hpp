// The teleoperation service's configuration (`telegrasp run --config FILE.yaml`). Every field has a
// default (the embedded default: the Bullet-simulated Robotiq 3F and a simulated operator performing a
// scripted task for about a minute) and is validated at start-up; an error names the file, the field
// and what was expected. docs/service.md lists the fields.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>

namespace telegrasp {

struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct ServiceConfig {
  std::string hand = "robotiq_3f";  ///< bundled hand name, or an actuation .yaml path
  /// driver URI: sim | sim://<hand> | robotiq_3f_tcp://HOST[:PORT] | robotiq_3f_rtu:///dev/X | schunk_svh:///dev/X;
  /// `sim` simulates the configured hand, `sim://<hand>` too and must name it (robotiq_3f or schunk_svh).
  std::string gripper = "sim";
  // Operator device.
  std::string operator_device = "simulated";  ///< simulated | csv | udp
  std::string operator_csv;                   ///< csv: the recording (intent CSV format)
  std::uint64_t operator_seed = 1;            ///< simulated: the operator profile
  int gestures = 8;                           ///< simulated: gestures of the scripted task (cycled over the modes)
  std::string udp_bind = "127.0.0.1";
  int udp_port = 7400;
  std::string udp_peer;  ///< empty: reply to the station's source address
  int udp_peer_port = 0;
  std::string udp_key_file;  ///< 32-byte pre-shared key (raw or 64 hex digits), mode 600
  bool udp_allow_remote = false;
  // Loop.
  double rate_hz = 1000.0;                   ///< control tick rate, 100 … 4000 Hz
  double duration_s = 60.0;                  ///< the run stops after this (0: until the operator stream ends or a signal)
  double margin_m = 0.001;                   ///< clearance every command keeps
  double stale_input_s = 0.05;               ///< no operator sample for this long: the hand freezes …
  double halt_after_s = 0.5;                 ///< … and after this much longer the service halts (until input returns)
  std::string mapper = "contact_sphere";     ///< contact_sphere | joint | pose
  int ik_iterations = 15;                    ///< mapper IK iterations per sample (warm-started from the last command), 1 … 50
  bool feedback = true;                      ///< tactile → forces to the operator's device
  bool hold_validation = true;               ///< validate each grasp's hold in a separate Bullet world
  bool task_objects = true;                  ///< sim: place the scripted task's objects in the simulated hand
  double sim_real_time_factor = 1.0;         ///< sim gripper pacing (1 = real time)
  bool realtime_priority = true;             ///< try SCHED_FIFO for the tick thread (needs the capability)
  std::string where = "(embedded default)";  ///< where the configuration came from, for messages
  /// Where a field was set: "FILE:LINE" for a field of the configuration file, or the command-line
  /// option that overrode it ("--gripper"). Fields not listed have their default (from `where`).
  std::map<std::string, std::string> origin;

  /// Marks `field` as set by the command-line option `option` (its errors then name the option).
  void set_by_option(const std::string& field, const std::string& option) { origin[field] = option; }
  /// The place an error about `field` names: "FILE:LINE: field", "--option" or "<where>: field".
  std::string place(const std::string& field) const;

  /// Throws ConfigError naming the place (file:line: field, or the option) when a value has the wrong
  /// range, is not finite, or names something that does not exist or does not fit: an unknown hand, a
  /// malformed gripper URI (parsed by the driver factory's parser, as `telegrasp driver` does), a
  /// simulated gripper for another hand than the configured one, a bad UDP address, a missing recording.
  void validate() const;
};

/// Reads a YAML configuration (unknown keys are errors: a typo must not be silently ignored).
ServiceConfig load_service_config(const std::filesystem::path& path);

}  // namespace telegrasp
