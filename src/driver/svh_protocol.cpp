#include "telegrasp/driver/svh_protocol.hpp"

#include <cmath>
#include <cstring>
#include <limits>

namespace telegrasp {
namespace {

// Little-endian helpers (the byte order is fixed by the protocol, not by the host).
void put_u16(std::uint8_t* p, std::uint16_t v) noexcept {
  p[0] = static_cast<std::uint8_t>(v & 0xFFu);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
void put_u32(std::uint8_t* p, std::uint32_t v) noexcept {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>((v >> (8 * i)) & 0xFFu);
}
std::uint16_t get_u16(const std::uint8_t* p) noexcept { return static_cast<std::uint16_t>(p[0] | (p[1] << 8)); }
std::uint32_t get_u32(const std::uint8_t* p) noexcept {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) | (static_cast<std::uint32_t>(p[2]) << 16) |
         (static_cast<std::uint32_t>(p[3]) << 24);
}
void put_i32(std::uint8_t* p, std::int32_t v) noexcept { put_u32(p, static_cast<std::uint32_t>(v)); }
std::int32_t get_i32(const std::uint8_t* p) noexcept { return static_cast<std::int32_t>(get_u32(p)); }
void put_i16(std::uint8_t* p, std::int16_t v) noexcept { put_u16(p, static_cast<std::uint16_t>(v)); }
std::int16_t get_i16(const std::uint8_t* p) noexcept { return static_cast<std::int16_t>(get_u16(p)); }
void put_f32(std::uint8_t* p, float v) noexcept {
  std::uint32_t bits = 0;
  static_assert(sizeof bits == sizeof v);
  std::memcpy(&bits, &v, sizeof bits);
  put_u32(p, bits);
}
float get_f32(const std::uint8_t* p) noexcept {
  const std::uint32_t bits = get_u32(p);
  float v = 0.0f;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

void put_floats(const std::array<float, 10>& v, std::uint8_t* out) noexcept {
  for (std::size_t i = 0; i < v.size(); ++i) put_f32(out + 4 * i, v[i]);
}
void get_floats(const std::uint8_t* data, std::array<float, 10>& v) noexcept {
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = get_f32(data + 4 * i);
}

}  // namespace

std::string_view svh_command_name(std::uint8_t command) noexcept {
  switch (command) {
    case 0x00: return "GET_CONTROL_FEEDBACK";
    case 0x01: return "SET_CONTROL_COMMAND";
    case 0x02: return "GET_CONTROL_FEEDBACK_ALL";
    case 0x03: return "SET_CONTROL_COMMAND_ALL";
    case 0x04: return "GET_POSITION_SETTINGS";
    case 0x05: return "SET_POSITION_SETTINGS";
    case 0x06: return "GET_CURRENT_SETTINGS";
    case 0x07: return "SET_CURRENT_SETTINGS";
    case 0x08: return "GET_CONTROLLER_STATE";
    case 0x09: return "SET_CONTROLLER_STATE";
    case 0x0A: return "GET_ENCODER_VALUES";
    case 0x0B: return "SET_ENCODER_VALUES";
    case 0x0C: return "GET_FIRMWARE_INFO";
    default: return "UNKNOWN_COMMAND";
  }
}

std::string_view svh_channel_name(int channel) noexcept {
  static constexpr std::array<std::string_view, kSvhChannels> names = {
      "Thumb_Flexion",        "Thumb_Opposition",       "Index_Finger_Distal", "Index_Finger_Proximal",
      "Middle_Finger_Distal", "Middle_Finger_Proximal", "Ring_Finger",         "Pinky",
      "Finger_Spread"};
  if (channel < 0 || channel >= kSvhChannels) return "?";
  return names[static_cast<std::size_t>(channel)];
}

SvhChecksums svh_checksums(const std::uint8_t* data, std::size_t n) noexcept {
  SvhChecksums c;
  unsigned sum = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sum += data[i];
    c.ck2 = static_cast<std::uint8_t>(c.ck2 ^ data[i]);
  }
  c.ck1 = static_cast<std::uint8_t>(sum & 0xFFu);
  return c;
}

std::size_t svh_encode_frame(std::uint8_t index, SvhCommand command, int channel, const std::uint8_t* data, std::size_t n,
                             std::uint8_t* out, std::size_t pad_to) noexcept {
  if (n > kSvhMaxDataBytes || pad_to > kSvhMaxDataBytes || channel < 0 || channel > 15) return 0;
  const std::size_t len = n < pad_to ? pad_to : n;
  out[0] = kSvhHeader1;
  out[1] = kSvhHeader2;
  out[2] = index;
  out[3] = svh_address(command, channel);
  put_u16(out + 4, static_cast<std::uint16_t>(len));
  if (n > 0) std::memmove(out + 6, data, n);  // data may already sit in out (callers build in place)
  std::memset(out + 6 + n, 0, len - n);
  const SvhChecksums c = svh_checksums(out + 6, len);
  out[6 + len] = c.ck1;
  out[7 + len] = c.ck2;
  return len + kSvhFrameOverhead;
}

// ---- parser ----

SvhParser::SvhParser(std::size_t max_length) noexcept : max_length_(max_length > kSvhMaxDataBytes ? kSvhMaxDataBytes : max_length) {}

void SvhParser::reset() noexcept { begin_ = end_ = 0; }

void SvhParser::drop(std::size_t n) noexcept {
  begin_ += n;
  discarded_bytes_ += n;
  if (begin_ == end_) begin_ = end_ = 0;
}

void SvhParser::compact() noexcept {
  const std::size_t n = end_ - begin_;
  if (begin_ > 0) std::memmove(buf_.data(), buf_.data() + begin_, n);
  begin_ = 0;
  end_ = n;
}

void SvhParser::consume_frame(const SvhFrameView& f) noexcept {
  begin_ += kSvhFrameOverhead + f.length;
  if (begin_ == end_) begin_ = end_ = 0;
}

SvhParser::Step SvhParser::step(SvhFrameView& f) noexcept {
  while (true) {
    const std::size_t size = end_ - begin_;
    if (size == 0) return Step::kNeedMore;
    const std::uint8_t* p = buf_.data() + begin_;
    if (p[0] != kSvhHeader1) {  // skip to the next candidate start
      std::size_t k = 1;
      while (k < size && p[k] != kSvhHeader1) ++k;
      drop(k);
      continue;
    }
    if (size < 2) return Step::kNeedMore;
    if (p[1] != kSvhHeader2) {  // a repeated 0x4C starts the next candidate
      drop(1);
      continue;
    }
    if (size < 6) return Step::kNeedMore;
    const std::size_t len = get_u16(p + 4);
    if (len > max_length_) {
      ++length_errors_;
      drop(1);
      continue;
    }
    if (size < kSvhFrameOverhead + len) return Step::kNeedMore;
    const SvhChecksums c = svh_checksums(p + 6, len);
    if (c.ck1 != p[6 + len] || c.ck2 != p[7 + len]) {
      ++checksum_errors_;
      drop(1);  // rescan the rest: a good frame may start inside this one
      continue;
    }
    f.index = p[2];
    f.address = p[3];
    f.length = static_cast<std::uint16_t>(len);
    f.data = p + 6;
    ++frames_;
    return Step::kFrame;
  }
}

// ---- payloads ----

std::size_t svh_put_control_command(std::int32_t target_ticks, std::uint8_t* out) noexcept {
  put_i32(out, target_ticks);
  return 4;
}
bool svh_parse_control_command(const std::uint8_t* data, std::size_t n, std::int32_t& target_ticks) noexcept {
  if (n < 4) return false;
  target_ticks = get_i32(data);
  return true;
}

std::size_t svh_put_control_command_all(const std::array<std::int32_t, kSvhChannels>& target_ticks, std::uint8_t* out) noexcept {
  for (std::size_t i = 0; i < target_ticks.size(); ++i) put_i32(out + 4 * i, target_ticks[i]);
  return 4 * kSvhChannels;
}
bool svh_parse_control_command_all(const std::uint8_t* data, std::size_t n, std::array<std::int32_t, kSvhChannels>& target_ticks) noexcept {
  if (n < 4 * kSvhChannels) return false;
  for (std::size_t i = 0; i < target_ticks.size(); ++i) target_ticks[i] = get_i32(data + 4 * i);
  return true;
}

std::size_t svh_put_channel_feedback(const SvhChannelFeedback& f, std::uint8_t* out) noexcept {
  put_i32(out, f.position_ticks);
  put_i16(out + 4, f.current_ma);
  return kSvhChannelFeedbackBytes;
}
bool svh_parse_channel_feedback(const std::uint8_t* data, std::size_t n, SvhChannelFeedback& f) noexcept {
  if (n < kSvhChannelFeedbackBytes) return false;
  f.position_ticks = get_i32(data);
  f.current_ma = get_i16(data + 4);
  return true;
}

std::size_t svh_put_feedback_all(const SvhFeedbackAll& f, std::uint8_t* out) noexcept {
  for (std::size_t i = 0; i < kSvhChannels; ++i) put_i32(out + 4 * i, f.position_ticks[i]);
  for (std::size_t i = 0; i < kSvhChannels; ++i) put_i16(out + 4 * kSvhChannels + 2 * i, f.current_ma[i]);
  return kSvhFeedbackAllBytes;
}
bool svh_parse_feedback_all(const std::uint8_t* data, std::size_t n, SvhFeedbackAll& f) noexcept {
  if (n < kSvhFeedbackAllBytes) return false;
  for (std::size_t i = 0; i < kSvhChannels; ++i) f.position_ticks[i] = get_i32(data + 4 * i);
  for (std::size_t i = 0; i < kSvhChannels; ++i) f.current_ma[i] = get_i16(data + 4 * kSvhChannels + 2 * i);
  return true;
}

std::size_t svh_put_controller_state(const SvhControllerState& s, std::uint8_t* out) noexcept {
  const std::array<std::uint16_t, 6> v = {s.pwm_fault, s.pwm_otw, s.pwm_reset, s.pwm_active, s.pos_ctrl, s.cur_ctrl};
  for (std::size_t i = 0; i < v.size(); ++i) put_u16(out + 2 * i, v[i]);
  return kSvhControllerStateBytes;
}
bool svh_parse_controller_state(const std::uint8_t* data, std::size_t n, SvhControllerState& s) noexcept {
  if (n < kSvhControllerStateBytes) return false;
  s.pwm_fault = get_u16(data);
  s.pwm_otw = get_u16(data + 2);
  s.pwm_reset = get_u16(data + 4);
  s.pwm_active = get_u16(data + 6);
  s.pos_ctrl = get_u16(data + 8);
  s.cur_ctrl = get_u16(data + 10);
  return true;
}

std::size_t svh_put_position_settings(const SvhPositionSettings& s, std::uint8_t* out) noexcept {
  put_floats({s.wmn, s.wmx, s.dwmx, s.ky, s.dt, s.imn, s.imx, s.kp, s.ki, s.kd}, out);
  return kSvhSettingsBytes;
}
bool svh_parse_position_settings(const std::uint8_t* data, std::size_t n, SvhPositionSettings& s) noexcept {
  if (n < kSvhSettingsBytes) return false;
  std::array<float, 10> v{};
  get_floats(data, v);
  s = {v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8], v[9]};
  return true;
}

std::size_t svh_put_current_settings(const SvhCurrentSettings& s, std::uint8_t* out) noexcept {
  put_floats({s.wmn, s.wmx, s.ky, s.dt, s.imn, s.imx, s.kp, s.ki, s.umn, s.umx}, out);
  return kSvhSettingsBytes;
}
bool svh_parse_current_settings(const std::uint8_t* data, std::size_t n, SvhCurrentSettings& s) noexcept {
  if (n < kSvhSettingsBytes) return false;
  std::array<float, 10> v{};
  get_floats(data, v);
  s = {v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8], v[9]};
  return true;
}

std::size_t svh_put_firmware_info(const SvhFirmwareInfo& f, std::uint8_t* out) noexcept {
  std::memcpy(out, f.id.data(), f.id.size());
  put_u16(out + 4, f.version_major);
  put_u16(out + 6, f.version_minor);
  std::memcpy(out + 8, f.text.data(), f.text.size());
  return kSvhFirmwareInfoBytes;
}
bool svh_parse_firmware_info(const std::uint8_t* data, std::size_t n, SvhFirmwareInfo& f) noexcept {
  if (n < kSvhFirmwareInfoBytes) return false;
  std::memcpy(f.id.data(), data, f.id.size());
  f.version_major = get_u16(data + 4);
  f.version_minor = get_u16(data + 6);
  std::memcpy(f.text.data(), data + 8, f.text.size());
  f.text.back() = '\0';  // always a terminated string for messages
  return true;
}

// ---- enable sequence ----

std::array<SvhControllerState, 3> svh_fault_reset_sequence() noexcept {
  SvhControllerState reset_faults;
  reset_faults.pwm_fault = reset_faults.pwm_otw = 0x001F;
  SvhControllerState power = reset_faults;
  power.pwm_reset = power.pwm_active = 0x0200;
  SvhControllerState controllers = power;
  controllers.pos_ctrl = controllers.cur_ctrl = 0x0001;
  return {reset_faults, power, controllers};
}

SvhControllerState svh_enable_state(std::uint16_t mask, bool controllers_on) noexcept {
  SvhControllerState s;
  s.pwm_fault = s.pwm_otw = 0x001F;
  s.pwm_reset = s.pwm_active = static_cast<std::uint16_t>(0x0200u | (mask & 0x01FFu));
  s.pos_ctrl = s.cur_ctrl = controllers_on ? 1 : 0;
  return s;
}

SvhControllerState svh_disable_all_state() noexcept {
  SvhControllerState s;
  s.pwm_fault = s.pwm_otw = 0x001F;
  return s;
}

// ---- defaults ----
// The numbers follow the protocol fact sheet (docs/svh_driver.md lists them); they are the library's
// defaults for the older firmware, not the per-firmware overrides.

const std::array<SvhHomeSettings, kSvhChannels>& svh_default_home_settings() noexcept {
  //                                 dir   min_off   max_off    idle   range  factor
  static const std::array<SvhHomeSettings, kSvhChannels> table = {{
      {+1, -175000, -5000, -15000, 0.97, 0.75},  // Thumb_Flexion
      {+1, -150000, -5000, -15000, 0.99, 0.75},  // Thumb_Opposition
      {+1, -47000, -2000, -8000, 1.33, 0.75},    // Index_Finger_Distal
      {-1, 2000, 42000, 8000, 0.8, 0.75},        // Index_Finger_Proximal
      {+1, -47000, -2000, -8000, 1.33, 0.75},    // Middle_Finger_Distal
      {-1, 2000, 42000, 8000, 0.8, 0.75},        // Middle_Finger_Proximal
      {+1, -47000, -2000, -8000, 0.98, 0.75},    // Ring_Finger
      {+1, -47000, -2000, -8000, 0.98, 0.75},    // Pinky
      {+1, -47000, -2000, -25000, 0.58, 0.4},    // Finger_Spread
  }};
  return table;
}

const std::array<SvhPositionSettings, kSvhChannels>& svh_default_position_settings() noexcept {
  // wmn, wmx [ticks], dwmx [ticks/s], ky, dt [s], imn, imx, kp, ki, kd
  static const std::array<SvhPositionSettings, kSvhChannels> table = {{
      {-1.0e6f, 1.0e6f, 65.0e3f, 1.0f, 1.0e-3f, -500.0f, 500.0f, 0.5f, 0.0f, 400.0f},   // Thumb_Flexion
      {-1.0e6f, 1.0e6f, 50.0e3f, 1.0f, 1.0e-3f, -500.0f, 500.0f, 0.5f, 0.1f, 100.0f},   // Thumb_Opposition
      {-1.0e6f, 1.0e6f, 45.0e3f, 1.0f, 1.0e-3f, -500.0f, 500.0f, 0.5f, 0.0f, 40.0f},    // Index_Finger_Distal
      {-1.0e6f, 1.0e6f, 40.0e3f, 1.0f, 1.0e-3f, -500.0f, 500.0f, 0.8f, 0.0f, 1000.0f},  // Index_Finger_Proximal
      {-1.0e6f, 1.0e6f, 45.0e3f, 1.0f, 1.0e-3f, -500.0f, 500.0f, 0.5f, 0.0f, 10.0f},    // Middle_Finger_Distal
      {-1.0e6f, 1.0e6f, 40.0e3f, 1.0f, 1.0e-3f, -500.0f, 500.0f, 0.8f, 0.0f, 1000.0f},  // Middle_Finger_Proximal
      {-1.0e6f, 1.0e6f, 45.0e3f, 1.0f, 1.0e-3f, -500.0f, 500.0f, 0.5f, 0.0f, 100.0f},   // Ring_Finger
      {-1.0e6f, 1.0e6f, 45.0e3f, 1.0f, 1.0e-3f, -500.0f, 500.0f, 0.5f, 0.0f, 100.0f},   // Pinky
      {-1.0e6f, 1.0e6f, 25.0e3f, 1.0f, 1.0e-3f, -500.0f, 500.0f, 0.5f, 0.0f, 100.0f},   // Finger_Spread
  }};
  return table;
}

const std::array<SvhCurrentSettings, kSvhChannels>& svh_default_current_settings() noexcept {
  // wmn, wmx [mA], ky, dt [s], imn, imx, kp, ki, umn, umx [duty]
  static const std::array<SvhCurrentSettings, kSvhChannels> table = {{
      {-500.0f, 500.0f, 0.405f, 4.0e-6f, -25.0f, 25.0f, 0.6f, 10.0f, -255.0f, 255.0f},  // Thumb_Flexion
      {-500.0f, 500.0f, 0.405f, 4.0e-6f, -25.0f, 25.0f, 1.0f, 10.0f, -255.0f, 255.0f},  // Thumb_Opposition
      {-300.0f, 300.0f, 0.405f, 4.0e-6f, -25.0f, 25.0f, 1.0f, 10.0f, -255.0f, 255.0f},  // Index_Finger_Distal
      {-350.0f, 350.0f, 0.405f, 4.0e-6f, -25.0f, 25.0f, 1.0f, 10.0f, -255.0f, 255.0f},  // Index_Finger_Proximal
      {-300.0f, 300.0f, 0.405f, 4.0e-6f, -25.0f, 25.0f, 1.0f, 10.0f, -255.0f, 255.0f},  // Middle_Finger_Distal
      {-350.0f, 350.0f, 0.405f, 4.0e-6f, -25.0f, 25.0f, 1.0f, 10.0f, -255.0f, 255.0f},  // Middle_Finger_Proximal
      {-300.0f, 300.0f, 0.405f, 4.0e-6f, -10.0f, 10.0f, 1.0f, 25.0f, -255.0f, 255.0f},  // Ring_Finger
      {-300.0f, 300.0f, 0.405f, 4.0e-6f, -10.0f, 10.0f, 1.0f, 25.0f, -255.0f, 255.0f},  // Pinky
      {-500.0f, 500.0f, 0.405f, 4.0e-6f, -4.0f, 4.0f, 0.7f, 60.0f, -255.0f, 255.0f},    // Finger_Spread
  }};
  return table;
}

const std::array<int, kSvhChannels>& svh_homing_order() noexcept {
  static const std::array<int, kSvhChannels> order = {3, 5, 1, 0, 8, 4, 2, 6, 7};
  return order;
}

// ---- ticks ↔ rad ----

std::int32_t SvhChannelCalibration::to_ticks(double rad) const noexcept {
  if (!(rad_per_tick != 0.0) || !std::isfinite(rad)) return ref_ticks;
  const double t = std::nearbyint(rad / rad_per_tick) + static_cast<double>(ref_ticks);
  constexpr double lo = std::numeric_limits<std::int32_t>::min(), hi = std::numeric_limits<std::int32_t>::max();
  return static_cast<std::int32_t>(t < lo ? lo : (t > hi ? hi : t));
}

double svh_rad_per_tick(const SvhHomeSettings& h) noexcept {
  const double span = static_cast<double>(h.max_offset_ticks) - static_cast<double>(h.min_offset_ticks);
  if (span == 0.0) return 0.0;
  return h.range_rad / span * (h.direction > 0 ? -1.0 : 1.0);
}

SvhChannelCalibration svh_calibrate(const SvhHomeSettings& h, std::int32_t hard_stop_ticks) noexcept {
  SvhChannelCalibration c;
  const std::int32_t lo = h.min_offset_ticks < h.max_offset_ticks ? h.min_offset_ticks : h.max_offset_ticks;
  const std::int32_t hi = h.min_offset_ticks < h.max_offset_ticks ? h.max_offset_ticks : h.min_offset_ticks;
  c.pos_min_ticks = hard_stop_ticks + lo;
  c.pos_max_ticks = hard_stop_ticks + hi;
  // home = P + direction · idle, kept inside the soft limits: with the default table the proximal
  // channels' home (direction −1, idle +8000) would lie beyond their own stop, so it lands on pos_min.
  c.home_ticks = c.clamp(hard_stop_ticks + (h.direction > 0 ? h.idle_offset_ticks : -h.idle_offset_ticks));
  c.ref_ticks = h.direction > 0 ? c.pos_max_ticks : c.pos_min_ticks;
  c.rad_per_tick = svh_rad_per_tick(h);
  return c;
}

}  // namespace telegrasp
