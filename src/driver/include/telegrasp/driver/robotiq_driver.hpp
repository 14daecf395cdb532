// The Robotiq 3-Finger Adaptive Gripper over Modbus TCP or Modbus RTU (libmodbus), behind HandDriver.
//
// The I/O thread exchanges one command and one status per cycle at the device's own refresh rate —
// 100 Hz over TCP (FC16 write + FC04 read), 200 Hz over RTU (one FC23 read/write transaction: at
// 115200 baud an FC16 and an FC03 would not fit in 5 ms) — where the common ROS driver manages about
// 10 Hz. The control tick only calls command() / read_state() (a mutex-guarded copy; no I/O, no
// allocation once sizes match, never throws).
//
// Control: individual finger and scissor control (rICF = rICS = 1) so that each finger follows the
// supervisor's planned trajectory: actuators (finger_a, finger_b, finger_c, scissor) in position counts
// 0…255 (the actuation file's unit) map to rPRA, rPRB, rPRC, rPRS; speed and force requests are options
// (set_force_limit() maps a per-object grip-force limit onto rFR*, an approximate scaling). In
// individual scissor control the gripper ignores rMOD: a firmware mode change (change_mode()) is only
// for the device's own per-mode state and software limits, and it is refused unless the hand is open.
//
// Sequences: activate() writes rACT = 1 with rGTO = 0 and waits for gIMC = 3 (a blocking fault is first
// cleared with rACT = 0); commands then go out with rGTO = 1. Before activation, and while a fault that
// stops motion is latched (gFLT 0x0A, 0x0B, 0x0D–0x0F), no motion is commanded (rGTO = 0).
//
// Link loss (a failed or timed-out transaction, three in a row for timeouts): commanding stops, the
// link is closed and re-opened with exponential backoff (50 ms doubling to 2 s); once back, the command
// is reset to the measured positions (the hand holds where it is; the next command() moves it) and the
// loss is reported in faults(). Faults are decoded into named reasons (robotiq::fault_name).
//
// State: actuators = the position echo (gPOA, gPOB, gPOC, gPOS) in counts; q and tactile are empty
// (TakkTile cells come on their own stream).
#pragma once

#include <atomic>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>

#include <string>
#include <thread>
#include "telegrasp/util/pi_mutex.hpp"

#include "telegrasp/driver/hand_driver.hpp"
#include "telegrasp/driver/robotiq_registers.hpp"
#include "telegrasp/model/hand_model.hpp"

namespace telegrasp {

struct RobotiqDriverOptions {
  enum class Transport { kTcp, kRtu };
  Transport transport = Transport::kTcp;
  std::string host = "192.168.1.11";  ///< TCP: the gripper's address or host name (the factory address by default)
  int port = robotiq::kTcpPort;
  int unit = robotiq::kTcpUnit;         ///< TCP unit id (the manual: 2)
  std::string device = "/dev/ttyUSB0";  ///< RTU serial device
  int baud = robotiq::kRtuBaud;         ///< RTU: 115200 8N1
  int slave = robotiq::kRtuSlave;       ///< RTU slave id (9)
  double rate_hz = 0.0;                 ///< 0: the device's limit (100 Hz TCP, 200 Hz RTU); at most that
  double response_timeout_s = 0.05;
  std::uint8_t speed = 255;        ///< rSP* for every finger
  std::uint8_t force = 255;        ///< rFR* for every finger (set_force_limit changes it)
  int open_threshold_counts = 10;  ///< fingers A, B, C at or below this count as open (mode changes)
  double reconnect_initial_s = 0.05, reconnect_max_s = 2.0;
};

/// `robotiq_3f_tcp://HOST[:PORT]` (HOST a name or a dotted IPv4 address, PORT 1 … 65535) or
/// `robotiq_3f_rtu:///dev/…`; throws DriverError naming the URI and the part that is wrong.
RobotiqDriverOptions parse_robotiq_uri(const std::string& uri);
/// The IPv4 address of a TCP host (a dotted address as it is; a name such as `localhost` resolved, its
/// first IPv4 address): libmodbus's TCP context takes an address only. Throws DriverError naming the host.
/// start() resolves the host once, before it connects.
std::string resolve_robotiq_host(const std::string& host);

class RobotiqDriver final : public HandDriver {
 public:
  /// model: the robotiq_3f hand (actuators finger_a, finger_b, finger_c, scissor in counts). Throws
  /// DriverError for another actuator layout or out-of-range options.
  RobotiqDriver(HandModelPtr model, const RobotiqDriverOptions& options);
  /// Shares a copy of model.
  RobotiqDriver(const HandModel& model, const RobotiqDriverOptions& options) : RobotiqDriver(share(model), options) {}
  ~RobotiqDriver() override;

  std::string name() const override;
  double rate_hz() const override { return rate_hz_; }
  /// Connects, reads the status once and starts the I/O thread. Throws DriverError (naming the
  /// address and the reason) when the gripper does not answer.
  void start() override;
  /// HandDriver bring-up: activate() with its default timeout.
  void bring_up() override { activate(); }
  void command(const Eigen::Ref<const Eigen::VectorXd>& a) noexcept override;
  bool read_state(HandDriverState& out) noexcept override;
  std::vector<std::string> faults() const override;
  void stop() noexcept override;

  /// The activation sequence (blocking; call after start()). Throws DriverError on a device fault, a
  /// lost link or timeout.
  void activate(double timeout_s = 20.0);
  /// A firmware mode change (blocking): refused unless fingers A, B and C are open; waits for
  /// gIMC = 3 and gMOD = mode. Throws DriverError with the reason.
  void change_mode(robotiq::Mode mode, double timeout_s = 20.0);
  /// A per-object grip-force limit (N) as the force request of every finger (approximate scaling).
  void set_force_limit(double force_n) noexcept;

  robotiq::Status status() const;   ///< the latest status decoded
  double measured_rate_hz() const;  ///< exchanged cycles per second over the last second
  std::uint64_t cycles() const { return cycles_.load(); }
  bool link_up() const { return link_up_.load(); }

 private:
  struct Link;
  void run();
  bool exchange(const robotiq::Registers& cmd, robotiq::Registers& status);
  void note_fault(const std::string& reason);
  void wait_for(const char* what, double timeout_s, const std::function<bool(const robotiq::Status&)>& done, bool fault_aborts = true);

  HandModelPtr model_;
  RobotiqDriverOptions options_;
  double rate_hz_ = 0.0;
  std::unique_ptr<Link> link_;
  std::thread thread_;
  std::atomic<bool> running_{false}, link_up_{false};
  std::atomic<std::uint64_t> cycles_{0};

  mutable PiMutex mutex_;  // guards everything below
  std::condition_variable_any wake_, status_cv_;
  Eigen::VectorXd command_;   // counts, clamped
  robotiq::Command desired_;  // activation, go, mode, control flags, speed, force
  bool want_mode_change_ = false;
  robotiq::Status status_;
  std::uint64_t status_seq_ = 0;
  HandDriverState published_;
  std::map<std::string, int> faults_;  // reason → occurrences (the I/O thread's)
  long refused_size_ = 0;              // wrong-size commands (the tick's: a counter, no allocation)
  std::uint8_t last_gflt_ = 0;
  double rate_measured_ = 0.0;
  std::string link_error_;
};

}  // namespace telegrasp
