// A Robotiq 3F emulator for the driver tests: a real Modbus server (libmodbus's server API) on loopback
// TCP, or Modbus RTU over a pair of pseudo-terminals bridged by a thread (the driver opens one slave,
// the server the other). It serves the register map (robotiq_modbus.md) and emulates the gripper: the
// activation sequence (gIMC 1 → 3), firmware mode changes (gIMC 2, scissor interference faults),
// fingers moving towards their requests at a speed set by rSP* and stopping on an obstacle (gDT = 2),
// the "action delayed" fault for motion requested during a mode change, and injected faults: a gFLT
// code, silence (requests received, no reply), a dropped connection, and corrupt RTU replies.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "telegrasp/driver/robotiq_registers.hpp"

namespace telegrasp::test {

class RobotiqPeer {
 public:
  enum class Transport { kTcp, kRtu };
  explicit RobotiqPeer(Transport transport = Transport::kTcp, double activation_s = 0.2, double mode_change_s = 0.2);
  ~RobotiqPeer();
  RobotiqPeer(const RobotiqPeer&) = delete;
  RobotiqPeer& operator=(const RobotiqPeer&) = delete;

  int port() const { return port_; }                     ///< TCP: the listening port on 127.0.0.1
  const std::string& device() const { return device_; }  ///< RTU: the pseudo-terminal the driver opens
  std::string uri() const;

  // Emulation controls (thread-safe).
  void set_obstacle(int finger, int position_counts);  ///< the finger stops there when closing (256: none)
  void inject_fault(std::uint8_t gflt);                ///< reported until the next reset (rACT = 0)
  void set_scissor_blocked(bool blocked);              ///< a mode change then faults 0x0A
  void set_silent(bool silent);                        ///< receive requests, send no replies
  void drop_connection();                              ///< TCP: close the client's socket now
  void corrupt_replies(int n);                         ///< RTU: flip a byte in the next n replies
  void set_refuse_connections(bool refuse);            ///< TCP: close new connections at once

  // Observations.
  robotiq::Status status() const;
  robotiq::Command last_command() const;
  std::uint64_t writes() const { return writes_.load(); }
  std::uint64_t requests() const { return requests_.load(); }
  std::uint64_t connections() const { return connections_.load(); }
  /// Seconds between successive command writes (the last 1000).
  std::vector<double> write_intervals_s() const;
  /// The most closed position request ever received per finger (A, B, C, S) while rGTO was set.
  std::array<int, 4> max_requested() const;
  bool ever_moved_during_mode_change() const { return moved_in_change_.load(); }

 private:
  void serve_tcp();
  void serve_rtu();
  void bridge();
  void step_emulation(double dt);
  void before_reply();
  void after_request(const std::uint8_t* query, int length);

  Transport transport_;
  double activation_s_, mode_change_s_;
  int port_ = 0;
  std::string device_;
  std::thread server_, bridge_thread_;
  std::atomic<bool> running_{true};
  std::atomic<std::uint64_t> writes_{0}, requests_{0}, connections_{0};
  std::atomic<bool> silent_{false}, drop_{false}, refuse_{false}, moved_in_change_{false};
  std::atomic<int> corrupt_{0};
  void* ctx_ = nullptr;      // modbus_t*
  void* mapping_ = nullptr;  // modbus_mapping_t*
  int listen_fd_ = -1;
  int pty_driver_master_ = -1, pty_driver_slave_ = -1, pty_server_master_ = -1, pty_server_slave_ = -1;
  std::string server_device_;

  mutable std::mutex mutex_;
  robotiq::Status status_;
  robotiq::Command command_;
  std::array<double, 4> position_{};  // counts, continuous
  std::array<int, 4> obstacle_{256, 256, 256, 256};
  std::array<int, 4> max_requested_{};
  std::uint8_t injected_fault_ = 0;
  bool scissor_blocked_ = false;
  double init_timer_ = 0.0;
  std::vector<double> intervals_;
  double last_write_t_ = -1.0;
  double last_step_t_ = -1.0;
};

}  // namespace telegrasp::test
