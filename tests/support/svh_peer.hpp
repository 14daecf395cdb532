// An SVH hand emulator on a pseudo-terminal, for the driver tests and the benchmark.
//
// It owns the pty's master side and exposes a stable path (a symlink in a temporary directory to the
// slave, /dev/pts/N) for the driver to open, as udev's /dev/serial/by-id links do; after hang_up() and
// resume() the link points at a new pty. Its own thread decodes the host's frames with a minimal
// parser of its own (an independent check of src/driver/svh_protocol.cpp's encoder), answers as the
// hand does (feedback for SET_CONTROL_COMMAND_ALL / GET_CONTROL_FEEDBACK_ALL / per channel, echoes for
// the settings and the controller state, the firmware info), and moves every enabled channel towards
// its target at speed_ticks_per_s between two hard stops. Pushing against a stop draws 0.95 × the
// channel's current clamp (the wmx the host set) — above any homing threshold, below the limit;
// moving draws free_current_ma; standing still 0.
//
// Units: ticks and mA (the wire's). Thread-safe observers; fault injection for the tests.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "telegrasp/driver/svh_protocol.hpp"

namespace telegrasp::test {

struct SvhPeerOptions {
  std::array<std::int32_t, kSvhChannels> stop_min_ticks{};
  std::array<std::int32_t, kSvhChannels> stop_max_ticks{};
  std::array<std::int32_t, kSvhChannels> start_ticks{};
  double speed_ticks_per_s = 1.0e6;  ///< far faster than the real hand, to keep the tests short
  int free_current_ma = 40;
  std::uint16_t firmware_major = 2, firmware_minor = 1;
};

/// Stops consistent with the default home settings (the homing stop, and the other one just beyond
/// the far soft limit), channels starting 4000 ticks from their homing stop.
SvhPeerOptions svh_peer_default_options();

struct SvhPeerStateRecord {
  double t_s;  ///< peer time
  SvhControllerState state;
};

class SvhPeer {
 public:
  explicit SvhPeer(const SvhPeerOptions& options = svh_peer_default_options());
  ~SvhPeer();
  SvhPeer(const SvhPeer&) = delete;
  SvhPeer& operator=(const SvhPeer&) = delete;

  /// The stable path the driver opens.
  const std::string& path() const { return link_path_; }
  const SvhPeerOptions& options() const { return options_; }

  // ---- observers ----
  std::int32_t position(int ch) const;
  std::int32_t target(int ch) const;
  /// Channels whose motors run (reset bit, 12 V and both controllers on).
  std::uint16_t enabled_mask() const;
  std::uint64_t frames(SvhCommand cmd) const;  ///< well-formed host frames with this command
  std::uint64_t frames_while_silent(SvhCommand cmd) const;
  std::uint64_t bad_frames() const;                ///< host frames with a bad checksum/length
  std::uint64_t host_frames_not_72_bytes() const;  ///< the host must pad every frame to 64 data bytes
  std::vector<SvhPeerStateRecord> controller_states() const;
  SvhPositionSettings position_settings(int ch) const;
  SvhCurrentSettings current_settings(int ch) const;
  /// Lowest and highest target received for a channel in SET_CONTROL_COMMAND_ALL since clear_seen().
  std::pair<std::int32_t, std::int32_t> target_range_seen(int ch) const;
  void clear_seen();

  // ---- fault injection ----
  void drop_replies(int n);                                     ///< the next n replies are not sent
  void corrupt_replies(int n);                                  ///< the next n replies go out with a wrong ck1
  void inject_garbage(const std::vector<std::uint8_t>& bytes);  ///< written before the next reply
  void set_silent(bool silent);                                 ///< frames are read but neither acted upon nor answered
  void set_current_override(int ch, std::optional<int> current_ma);
  void hang_up();  ///< closes the pty (the driver sees a hang-up) and removes the link
  void resume();   ///< a new pty behind the same link

 private:
  void run();
  void open_pty();
  void close_pty();
  void handle(std::uint8_t index, std::uint8_t address, const std::uint8_t* data, std::size_t n, double now_s);
  void reply(std::uint8_t index, std::uint8_t address, const std::uint8_t* data, std::size_t n);
  void move(double dt_s);
  void byte(std::uint8_t b, double now_s);
  SvhFeedbackAll feedback_locked() const;

  SvhPeerOptions options_;
  std::string dir_, link_path_;
  int master_ = -1, slave_ = -1;  // peer thread only (after construction)
  std::thread thread_;
  std::atomic<bool> running_{true};
  std::atomic<int> request_{0};  // 1 hang up, 2 resume; the thread clears it when done

  // own parser state (peer thread)
  int pstate_ = 0;
  std::uint8_t p_index_ = 0, p_address_ = 0;
  std::size_t p_len_ = 0, p_got_ = 0;
  std::array<std::uint8_t, 2048> p_data_{};
  std::uint8_t p_ck1_ = 0;

  mutable std::mutex mutex_;
  std::array<double, kSvhChannels> pos_{};
  std::array<std::int32_t, kSvhChannels> target_{};
  std::array<int, kSvhChannels> current_{};
  std::array<std::optional<int>, kSvhChannels> current_override_{};
  std::array<SvhPositionSettings, kSvhChannels> pos_settings_{};
  std::array<SvhCurrentSettings, kSvhChannels> cur_settings_{};
  std::array<std::pair<std::int32_t, std::int32_t>, kSvhChannels> seen_{};
  SvhControllerState ctrl_{};
  std::vector<SvhPeerStateRecord> ctrl_history_;
  std::array<std::uint64_t, 16> frames_{}, silent_frames_{};
  std::uint64_t bad_frames_ = 0, not_72_ = 0;
  int drop_ = 0, corrupt_ = 0;
  bool silent_ = false;
  std::vector<std::uint8_t> garbage_;
};

}  // namespace telegrasp::test
