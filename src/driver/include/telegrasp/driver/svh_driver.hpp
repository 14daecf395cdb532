// The Schunk SVH 5-finger hand over its RS-485 serial link (issue 7), behind the HandDriver interface.
//
// Units: the interface speaks the actuation file's units — the 9 channels in hardware order, in rad,
// 0 (open) … range (closed). Encoder ticks and mA exist only inside the driver and in the raw
// read_feedback() view; the conversion uses the calibration found at homing (svh_protocol.hpp).
//
// Bring-up (start()): open the port (921600 8N1), disable all channels, send each channel's position
// settings (the homing speed, dwmx × 0.2, until homed) and current settings (current clamp ±the
// channel's current limit), read the firmware info, then enable: the three fault-reset / power
// SET_CONTROLLER_STATE packets 2 ms apart and, per channel, the enable packet, 500 µs, and the same with
// the controllers on. Every set-up packet waits for the hand's echo (3 tries); start() throws DriverError
// naming the path, the packet and the channel when one never comes.
//
// The I/O thread then exchanges one frame pair per cycle at rate_hz: SET_CONTROL_COMMAND_ALL (9 target
// ticks) and its all-channel feedback reply (9 positions, 9 currents), matched by address and the
// echoed index. Before homing it only polls (GET_CONTROL_FEEDBACK_ALL): command() refuses position
// commands (counted, listed in faults()) and state.ready is false; unhomed channels read NaN.
//
// Homing (home(), blocking): channel by channel in the library's order, drive towards the channel's
// stop (target ±1e6 ticks, at the homing speed) until |current| > reset_current_factor × current limit
// on 10 consecutive replies; the stop's position P gives pos_min/pos_max = P + the table's offsets and
// home = P + direction × idle (clamped into [pos_min, pos_max]); the channel then goes to home while
// the next one homes. Afterwards the normal position settings are sent and commands are accepted. A
// channel whose encoder stands still for homing_timeout_s without the stop being felt fails home()
// with a DriverError naming it (the hand then holds where it is, still unhomed). Homing is lost by
// stop(): every start() needs a new home().
//
// Commands (command(), after homing): non-finite values keep the previous target, values are clamped
// to the actuation file's limits and then, in ticks, to the homed [pos_min, pos_max]; a wrong-size
// vector is refused and latched as a fault. The newest command wins (the previous one is dropped).
//
// Faults (faults(), named and counted; state.fault is true once any was latched): missing replies
// (reply timeouts), frames with bad checksums / absurd lengths and garbage bytes, stale replies, link
// loss (an OS error or hang-up, or link_loss_timeouts missing replies in a row) — the driver then stops
// commanding, closes the port and reopens it with exponential backoff (reconnect_backoff_s doubling up
// to reconnect_backoff_max_s), repeating the bring-up (homing is kept: the hand keeps its encoder
// while powered; a power-cycled hand must be re-homed by the user) — currents over the channel's
// limit, refused commands and a failed homing.
//
// state.q: the coupled joint positions from the actuation file's couplings (piecewise-linear knots,
// clamped to each joint's limits), NaN for joints of unhomed channels. No tactile sensors.
//
// Threading: command(), read_state(), read_feedback(), measured_rate_hz(), stats() are non-blocking
// (a mutex-guarded copy or atomics), noexcept, and allocation-free once the caller's sizes match. The
// I/O thread allocates nothing in steady state (fixed frame buffers; fault texts are built by
// faults()). start(), home(), stop() are set-up calls from one control thread.
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>

#include <string>
#include <thread>
#include "telegrasp/util/pi_mutex.hpp"

#include "telegrasp/driver/hand_driver.hpp"
#include "telegrasp/driver/serial_port.hpp"
#include "telegrasp/driver/svh_protocol.hpp"
#include "telegrasp/model/hand_model.hpp"

namespace telegrasp {

/// The current-controller clamp defaults (wmx of svh_default_current_settings()), mA.
std::array<double, kSvhChannels> svh_default_current_limits_ma() noexcept;

struct SvhDriverOptions {
  std::string device;              ///< e.g. /dev/ttyUSB0 or a /dev/serial/by-id/... link
  double rate_hz = 100.0;          ///< command/feedback cycles per second, 100 … 500
  double reply_timeout_s = 0.008;  ///< per reply (a frame pair takes ~1.4 ms on the wire)
  double homing_timeout_s = 10.0;  ///< per channel: how long the encoder may stand still before the stop, (0, 120]
  std::array<double, kSvhChannels> current_limit_ma = svh_default_current_limits_ma();  ///< (0, 1000] each
  double reconnect_backoff_s = 0.1;  ///< first reopen attempt after a link loss; doubles per failure
  double reconnect_backoff_max_s = 2.0;
  int link_loss_timeouts = 10;  ///< missing replies in a row that count as a lost link
};

/// Counters since start() (the raw material of faults()).
struct SvhDriverStats {
  std::uint64_t cycles = 0;  ///< exchanges answered
  std::uint64_t frames_sent = 0;
  std::uint64_t reply_timeouts = 0;
  std::uint64_t checksum_errors = 0;
  std::uint64_t length_errors = 0;
  std::uint64_t garbage_bytes = 0;
  std::uint64_t stale_replies = 0;  ///< well-formed frames that answered nothing pending
  std::uint64_t link_losses = 0;
  std::uint64_t reconnects = 0;
  std::uint64_t refused_wrong_size = 0;
  std::uint64_t refused_unhomed = 0;
  std::uint64_t over_current = 0;  ///< samples, all channels
  bool link_up = false;
  bool homed = false;
};

class SvhDriver final : public HandDriver {
 public:
  /// model: the schunk_svh hand (9 actuators named as the hardware channels, in rad). Throws ModelError
  /// naming the actuation file and the actuator, or the option and its range.
  SvhDriver(HandModelPtr model, SvhDriverOptions options);
  /// Shares a copy of model.
  SvhDriver(const HandModel& model, SvhDriverOptions options) : SvhDriver(share(model), options) {}
  ~SvhDriver() override;
  SvhDriver(const SvhDriver&) = delete;
  SvhDriver& operator=(const SvhDriver&) = delete;

  std::string name() const override { return "svh:" + options_.device; }
  double rate_hz() const override { return options_.rate_hz; }
  void start() override;
  /// HandDriver bring-up: home().
  void bring_up() override { home(); }
  void command(const Eigen::Ref<const Eigen::VectorXd>& a) noexcept override;
  bool read_state(HandDriverState& out) noexcept override;
  std::vector<std::string> faults() const override;
  void stop() noexcept override;

  /// Homes every channel (blocking). Throws DriverError before start(),
  /// when a channel finds no hard stop in time (naming it), when the link is lost, or on stop().
  void home();
  bool homed() const noexcept { return homed_.load(); }
  /// Answered cycles per second over the last ~0.5 s window (0 before the first window).
  double measured_rate_hz() const noexcept { return measured_rate_hz_.load(); }
  SvhDriverStats stats() const noexcept;
  /// The latest feedback as the hand sent it (ticks, mA); false before the first reply.
  bool read_feedback(SvhFeedbackAll& out) const noexcept;
  /// Per channel: valid once that channel is homed (all zero before).
  std::array<SvhChannelCalibration, kSvhChannels> calibration() const noexcept;
  /// From GET_FIRMWARE_INFO at start().
  SvhFirmwareInfo firmware() const noexcept;

 private:
  enum class Xfer { kOk, kTimeout, kLinkError };
  enum class Mode { kPoll, kHoming, kHold, kCommand };

  Xfer exchange(SvhCommand cmd, int channel, const std::uint8_t* data, std::size_t n, double timeout_s) noexcept;
  Xfer exchange_retry(SvhCommand cmd, int channel, const std::uint8_t* data, std::size_t n) noexcept;
  const char* bring_up(int& failed_channel) noexcept;  // nullptr on success, else the failed step
  void run() noexcept;
  void cycle(std::chrono::steady_clock::time_point now) noexcept;
  void on_feedback(std::chrono::steady_clock::time_point now) noexcept;
  void homing_step(std::chrono::steady_clock::time_point now) noexcept;
  void finish_homing(bool ok, int channel) noexcept;
  void link_lost(bool from_timeouts) noexcept;
  bool reconnect() noexcept;
  void publish(std::chrono::steady_clock::time_point now) noexcept;
  void joints_from_actuators(const Eigen::VectorXd& a, Eigen::VectorXd& q) const noexcept;
  bool wait_or_stop(std::chrono::steady_clock::time_point until) noexcept;  // false when stopping
  SvhPositionSettings position_settings(int channel, bool homing_speed) const noexcept;
  SvhCurrentSettings current_settings(int channel) const noexcept;

  HandModelPtr model_;
  SvhDriverOptions options_;
  std::array<SvhHomeSettings, kSvhChannels> home_settings_;

  // ---- I/O thread (and start() before it runs) ----
  SerialPort port_;
  SvhParser parser_;
  std::array<std::uint8_t, kSvhHostFrameBytes> tx_{};
  std::array<std::uint8_t, 64> payload_{};
  std::array<std::uint8_t, 512> rx_{};
  std::array<std::uint8_t, kSvhMaxDataBytes> reply_{};
  std::size_t reply_len_ = 0;
  std::uint8_t expect_address_ = 0, expect_index_ = 0;
  bool got_reply_ = false;
  std::uint64_t sent_count_ = 0;
  Mode mode_ = Mode::kPoll;
  SvhFeedbackAll feedback_{};
  bool have_feedback_ = false;
  std::array<std::int32_t, kSvhChannels> target_ticks_{};
  std::array<double, kSvhChannels> command_local_{};
  int homing_index_ = 0;  // into svh_homing_order()
  int homing_hits_ = 0;
  std::int32_t homing_last_ticks_ = 0;
  std::chrono::steady_clock::time_point homing_step_start_{}, start_time_{}, rate_window_start_{};
  std::uint64_t rate_window_cycles_ = 0;
  int consecutive_timeouts_ = 0;
  std::uint8_t last_command_ = 0;
  HandDriverState back_;

  // ---- shared (mutex_) ----
  mutable PiMutex mutex_;
  std::condition_variable_any wake_;  // stop() interrupts the pacing sleep and the backoff
  std::condition_variable_any homing_cv_;
  Eigen::VectorXd command_rad_;
  bool has_command_ = false;
  HandDriverState published_;
  SvhFeedbackAll published_feedback_{};
  bool have_published_feedback_ = false;
  std::array<SvhChannelCalibration, kSvhChannels> calibration_{};
  std::uint16_t homed_mask_ = 0;
  SvhFirmwareInfo firmware_{};
  bool homing_requested_ = false;
  int homing_result_ = 0;  // 0 pending, 1 ok, -1 failed
  std::string homing_error_;
  std::string link_error_;  // the last link-loss reason (written off the steady-state path)
  long refused_size_ = 0;

  // ---- counters (atomics: read by faults()/stats() from other threads) ----
  std::thread thread_;
  std::atomic<bool> running_{false}, stop_requested_{false}, homed_{false}, link_up_{false};
  std::atomic<double> measured_rate_hz_{0.0};
  std::atomic<std::uint64_t> cycles_{0}, frames_sent_{0}, reply_timeouts_{0}, checksum_errors_{0}, length_errors_{0}, garbage_bytes_{0},
      stale_replies_{0}, link_losses_{0}, reconnects_{0}, refused_wrong_size_{0}, refused_unhomed_{0};
  std::atomic<std::uint8_t> timeout_command_{0};
  std::array<std::atomic<std::uint64_t>, kSvhChannels> over_current_{};
  std::array<std::atomic<int>, kSvhChannels> over_current_ma_{};
};

}  // namespace telegrasp
