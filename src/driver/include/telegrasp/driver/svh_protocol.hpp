// The Schunk SVH 5-finger hand's serial protocol (issue 7): frame encoding, an incremental receive
// parser, the payloads the driver exchanges, the default per-channel settings and the ticks ↔ rad
// conversion from the hard stops found at homing. Pure functions and plain data; no I/O, no threads.
//
// Frame (both directions), all multi-byte fields little-endian:
//   4C AA | index | address | length (uint16) | data × length | ck1 | ck2
//   address = command (low nibble) | channel << 4 (channel 0…8, 0 for all-channel commands)
//   ck1 = sum of the data bytes mod 256, ck2 = XOR of the data bytes (header, index, address and
//   length are not covered). The host pads its data to 64 bytes, so every host frame is 72 bytes;
//   the hand's replies carry whatever length their header says.
//
// Units: positions in encoder ticks (int32), currents in mA (int16), joint angles in rad. The device
// encodings stop here: SvhChannelCalibration converts ticks ↔ rad once, at the driver's edge.
//
// Channel order is the hardware's (and the schunk_svh actuation file's): 0 Thumb_Flexion,
// 1 Thumb_Opposition, 2 Index_Finger_Distal, 3 Index_Finger_Proximal, 4 Middle_Finger_Distal,
// 5 Middle_Finger_Proximal, 6 Ring_Finger, 7 Pinky, 8 Finger_Spread.
//
// Real time: every function here is noexcept and allocation-free (buffers are caller-owned or fixed
// arrays); the parser never throws on garbage, it counts and resynchronises.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace telegrasp {

inline constexpr int kSvhChannels = 9;
inline constexpr std::uint8_t kSvhHeader1 = 0x4C;
inline constexpr std::uint8_t kSvhHeader2 = 0xAA;
inline constexpr std::size_t kSvhFrameOverhead = 8;   ///< 2 header + index + address + 2 length + 2 checksums
inline constexpr std::size_t kSvhHostDataBytes = 64;  ///< the host pads every frame's data to this
inline constexpr std::size_t kSvhHostFrameBytes = kSvhHostDataBytes + kSvhFrameOverhead;  ///< 72
inline constexpr std::size_t kSvhMaxDataBytes = 1024;                                     ///< the parser rejects longer frames (resyncs)

/// Command codes (address low nibble).
enum class SvhCommand : std::uint8_t {
  kGetControlFeedback = 0x00,     ///< per channel; reply SvhChannelFeedback
  kSetControlCommand = 0x01,      ///< per channel; int32 target ticks; reply SvhChannelFeedback
  kGetControlFeedbackAll = 0x02,  ///< reply SvhFeedbackAll
  kSetControlCommandAll = 0x03,   ///< 9 × int32 target ticks; reply SvhFeedbackAll
  kGetPositionSettings = 0x04,    ///< per channel
  kSetPositionSettings = 0x05,    ///< per channel; SvhPositionSettings; echoed
  kGetCurrentSettings = 0x06,     ///< per channel
  kSetCurrentSettings = 0x07,     ///< per channel; SvhCurrentSettings; echoed
  kGetControllerState = 0x08,
  kSetControllerState = 0x09,  ///< SvhControllerState; echoed
  kGetEncoderValues = 0x0A,
  kSetEncoderValues = 0x0B,
  kGetFirmwareInfo = 0x0C,  ///< reply SvhFirmwareInfo
};

/// "SET_CONTROL_COMMAND_ALL" etc., for messages.
std::string_view svh_command_name(std::uint8_t command) noexcept;
/// The hardware name of a channel ("Thumb_Flexion" …), "?" outside 0…8.
std::string_view svh_channel_name(int channel) noexcept;

constexpr std::uint8_t svh_address(SvhCommand command, int channel) noexcept {
  return static_cast<std::uint8_t>((static_cast<unsigned>(command) & 0x0Fu) | ((static_cast<unsigned>(channel) & 0x0Fu) << 4));
}

struct SvhChecksums {
  std::uint8_t ck1 = 0;  ///< sum mod 256
  std::uint8_t ck2 = 0;  ///< XOR
};
SvhChecksums svh_checksums(const std::uint8_t* data, std::size_t n) noexcept;

/// Writes one frame into out: the data (n ≤ kSvhMaxDataBytes bytes, may be null when n = 0) padded
/// with zeros to pad_to bytes when shorter (the host pads to 64; pass 0 for no padding, as the hand
/// answers). out must hold kSvhFrameOverhead + max(n, pad_to) bytes. Returns the frame's size, 0 when
/// n or pad_to exceeds kSvhMaxDataBytes or the channel is outside 0…15.
std::size_t svh_encode_frame(std::uint8_t index, SvhCommand command, int channel, const std::uint8_t* data, std::size_t n,
                             std::uint8_t* out, std::size_t pad_to = kSvhHostDataBytes) noexcept;

/// A received frame; data points into the parser's buffer and is valid only during the callback.
struct SvhFrameView {
  std::uint8_t index = 0;
  std::uint8_t address = 0;
  std::uint16_t length = 0;
  const std::uint8_t* data = nullptr;
  std::uint8_t command() const noexcept { return address & 0x0F; }
  int channel() const noexcept { return address >> 4; }
};

/// Incremental receive parser: feed it bytes as they come, in any chunking; it calls on_frame for
/// every frame whose checksums match. A frame with a bad checksum or an absurd length (> max_length)
/// is counted and the parser resynchronises on the next 0x4C after that frame's first byte, so a
/// good frame that garbage partly hid is still found. Fixed buffer; no allocation; never throws.
class SvhParser {
 public:
  explicit SvhParser(std::size_t max_length = kSvhMaxDataBytes) noexcept;

  template <class OnFrame>
  void feed(const std::uint8_t* bytes, std::size_t n, OnFrame&& on_frame) noexcept {
    for (std::size_t i = 0; i < n; ++i) {
      if (end_ == buf_.size()) compact();
      buf_[end_++] = bytes[i];
      while (true) {
        SvhFrameView f;
        const Step s = step(f);
        if (s == Step::kNeedMore) break;
        if (s == Step::kFrame) on_frame(static_cast<const SvhFrameView&>(f)), consume_frame(f);
      }
    }
  }
  /// Drops any partial frame (after a reconnect).
  void reset() noexcept;

  std::uint64_t frames() const noexcept { return frames_; }
  std::uint64_t checksum_errors() const noexcept { return checksum_errors_; }
  std::uint64_t length_errors() const noexcept { return length_errors_; }
  std::uint64_t discarded_bytes() const noexcept { return discarded_bytes_; }  ///< outside any good frame

 private:
  enum class Step { kNeedMore, kFrame, kAgain };
  Step step(SvhFrameView& f) noexcept;
  void consume_frame(const SvhFrameView& f) noexcept;
  void drop(std::size_t n) noexcept;
  void compact() noexcept;

  std::size_t max_length_;
  std::array<std::uint8_t, 2 * (kSvhMaxDataBytes + kSvhFrameOverhead)> buf_{};
  std::size_t begin_ = 0, end_ = 0;  // the unconsumed bytes are buf_[begin_, end_)
  std::uint64_t frames_ = 0, checksum_errors_ = 0, length_errors_ = 0, discarded_bytes_ = 0;
};

// ---- payloads (little-endian; each put_* returns the bytes written, each parse_* false when short) ----

struct SvhChannelFeedback {
  std::int32_t position_ticks = 0;
  std::int16_t current_ma = 0;
};
inline constexpr std::size_t kSvhChannelFeedbackBytes = 6;

struct SvhFeedbackAll {
  std::array<std::int32_t, kSvhChannels> position_ticks{};
  std::array<std::int16_t, kSvhChannels> current_ma{};
};
inline constexpr std::size_t kSvhFeedbackAllBytes = 9 * 4 + 9 * 2;  ///< 54

/// SET_CONTROLLER_STATE / GET_CONTROLLER_STATE: six uint16.
struct SvhControllerState {
  std::uint16_t pwm_fault = 0;   ///< 0x001F resets the software fault flags
  std::uint16_t pwm_otw = 0;     ///< 0x001F resets the over-temperature warning
  std::uint16_t pwm_reset = 0;   ///< low-active reset mask over channels 0…8, bit 9 = 12 V DC/DC
  std::uint16_t pwm_active = 0;  ///< set like pwm_reset (ignored by the current firmware)
  std::uint16_t pos_ctrl = 0;    ///< 1: position controllers on
  std::uint16_t cur_ctrl = 0;    ///< 1: current controllers on
  bool operator==(const SvhControllerState&) const = default;
};
inline constexpr std::size_t kSvhControllerStateBytes = 12;

/// Position controller settings, 10 × float32: targets clamp to [wmn, wmx] ticks, speed ≤ dwmx ticks/s,
/// ky, dt (s), integral clamp [imn, imx], kp, ki, kd.
struct SvhPositionSettings {
  float wmn = 0, wmx = 0, dwmx = 0, ky = 0, dt = 0, imn = 0, imx = 0, kp = 0, ki = 0, kd = 0;
};
/// Current controller settings, 10 × float32: current clamp [wmn, wmx] mA, ky, dt (s), integral clamp
/// [imn, imx], kp, ki, output clamp [umn, umx] (PWM duty −255…255).
struct SvhCurrentSettings {
  float wmn = 0, wmx = 0, ky = 0, dt = 0, imn = 0, imx = 0, kp = 0, ki = 0, umn = 0, umx = 0;
};
inline constexpr std::size_t kSvhSettingsBytes = 40;

struct SvhFirmwareInfo {
  std::array<char, 4> id{};  ///< "svh" + NUL on the real hand
  std::uint16_t version_major = 0;
  std::uint16_t version_minor = 0;
  std::array<char, 48> text{};  ///< NUL-padded
};
inline constexpr std::size_t kSvhFirmwareInfoBytes = 4 + 2 + 2 + 48;

std::size_t svh_put_control_command(std::int32_t target_ticks, std::uint8_t* out) noexcept;
bool svh_parse_control_command(const std::uint8_t* data, std::size_t n, std::int32_t& target_ticks) noexcept;
std::size_t svh_put_control_command_all(const std::array<std::int32_t, kSvhChannels>& target_ticks, std::uint8_t* out) noexcept;
bool svh_parse_control_command_all(const std::uint8_t* data, std::size_t n, std::array<std::int32_t, kSvhChannels>& target_ticks) noexcept;
std::size_t svh_put_channel_feedback(const SvhChannelFeedback& f, std::uint8_t* out) noexcept;
bool svh_parse_channel_feedback(const std::uint8_t* data, std::size_t n, SvhChannelFeedback& f) noexcept;
std::size_t svh_put_feedback_all(const SvhFeedbackAll& f, std::uint8_t* out) noexcept;
bool svh_parse_feedback_all(const std::uint8_t* data, std::size_t n, SvhFeedbackAll& f) noexcept;
std::size_t svh_put_controller_state(const SvhControllerState& s, std::uint8_t* out) noexcept;
bool svh_parse_controller_state(const std::uint8_t* data, std::size_t n, SvhControllerState& s) noexcept;
std::size_t svh_put_position_settings(const SvhPositionSettings& s, std::uint8_t* out) noexcept;
bool svh_parse_position_settings(const std::uint8_t* data, std::size_t n, SvhPositionSettings& s) noexcept;
std::size_t svh_put_current_settings(const SvhCurrentSettings& s, std::uint8_t* out) noexcept;
bool svh_parse_current_settings(const std::uint8_t* data, std::size_t n, SvhCurrentSettings& s) noexcept;
std::size_t svh_put_firmware_info(const SvhFirmwareInfo& f, std::uint8_t* out) noexcept;
bool svh_parse_firmware_info(const std::uint8_t* data, std::size_t n, SvhFirmwareInfo& f) noexcept;

// ---- enable sequence (SET_CONTROLLER_STATE payloads) ----

/// The three fault-reset / power-up packets sent before the first channel is enabled: reset the fault
/// flags, then switch on the 12 V converter, then the position and current controllers.
std::array<SvhControllerState, 3> svh_fault_reset_sequence() noexcept;
/// Enabling one more channel: with mask the channels enabled so far including it, first
/// {1F, 1F, 0x200 | mask, 0x200 | mask, 0, 0}, then (after 500 µs) the same with pos_ctrl = cur_ctrl = 1.
SvhControllerState svh_enable_state(std::uint16_t mask, bool controllers_on) noexcept;
/// Disables every channel: {1F, 1F, 0, 0, 0, 0}.
SvhControllerState svh_disable_all_state() noexcept;

// ---- default settings and homing ----

/// Homing parameters of one channel: it is driven towards `direction` (+1: wmx, −1: wmn) until the hard
/// stop; offsets are from the stop's position P.
struct SvhHomeSettings {
  int direction = 1;
  std::int32_t min_offset_ticks = 0;
  std::int32_t max_offset_ticks = 0;
  std::int32_t idle_offset_ticks = 0;  ///< home = P + direction · idle, clamped to [pos_min, pos_max]
  double range_rad = 0.0;              ///< the angle the span max_offset − min_offset covers
  double reset_current_factor = 0.75;  ///< the stop is detected at |I| > factor · current limit
};

/// The defaults per channel (hardware order).
const std::array<SvhHomeSettings, kSvhChannels>& svh_default_home_settings() noexcept;
const std::array<SvhPositionSettings, kSvhChannels>& svh_default_position_settings() noexcept;
const std::array<SvhCurrentSettings, kSvhChannels>& svh_default_current_settings() noexcept;
/// The order channels are homed in: index proximal, middle proximal, thumb opposition, thumb flexion,
/// spread, middle distal, index distal, ring, pinky.
const std::array<int, kSvhChannels>& svh_homing_order() noexcept;
/// The position controller is slowed to dwmx × this while homing.
inline constexpr float kSvhResetSpeedFactor = 0.2f;
/// Consecutive over-threshold current samples that mark the hard stop.
inline constexpr int kSvhHardStopSamples = 10;

/// A homed channel: its soft limits in ticks and the linear map to rad,
///   rad = (ticks − ref_ticks) · rad_per_tick,  rad_per_tick = range_rad / (max_off − min_off) · (−direction),
///   ref_ticks = pos_max if direction > 0 else pos_min,
/// so that rad runs from 0 (open) to range_rad (closed) over [pos_min, pos_max].
struct SvhChannelCalibration {
  std::int32_t pos_min_ticks = 0;
  std::int32_t pos_max_ticks = 0;
  std::int32_t home_ticks = 0;
  std::int32_t ref_ticks = 0;
  double rad_per_tick = 0.0;

  double to_rad(std::int32_t ticks) const noexcept { return static_cast<double>(ticks - ref_ticks) * rad_per_tick; }
  /// Nearest tick (saturated to int32); no clamping to the limits.
  std::int32_t to_ticks(double rad) const noexcept;
  std::int32_t clamp(std::int32_t ticks) const noexcept {
    return ticks < pos_min_ticks ? pos_min_ticks : (ticks > pos_max_ticks ? pos_max_ticks : ticks);
  }
};

/// The scale alone (no stop needed): range_rad / (max_off − min_off) · (−direction).
double svh_rad_per_tick(const SvhHomeSettings& h) noexcept;
/// The calibration of a channel whose hard stop was found at hard_stop_ticks.
SvhChannelCalibration svh_calibrate(const SvhHomeSettings& h, std::int32_t hard_stop_ticks) noexcept;

}  // namespace telegrasp
