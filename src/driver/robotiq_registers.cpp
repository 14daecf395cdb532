#include "telegrasp/driver/robotiq_registers.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace telegrasp::robotiq {
namespace {

using Bytes = std::array<std::uint8_t, 2 * kRegisters>;

Registers pack(const Bytes& b) {
  Registers r{};
  for (int k = 0; k < kRegisters; ++k)
    r[static_cast<size_t>(k)] = static_cast<std::uint16_t>(b[static_cast<size_t>(2 * k)] << 8 | b[static_cast<size_t>(2 * k + 1)]);
  return r;
}

Bytes unpack(const Registers& r) {
  Bytes b{};
  for (int k = 0; k < kRegisters; ++k) {
    b[static_cast<size_t>(2 * k)] = static_cast<std::uint8_t>(r[static_cast<size_t>(k)] >> 8);
    b[static_cast<size_t>(2 * k + 1)] = static_cast<std::uint8_t>(r[static_cast<size_t>(k)] & 0xFF);
  }
  return b;
}

std::uint8_t bit(bool v, int at) { return static_cast<std::uint8_t>((v ? 1 : 0) << at); }

}  // namespace

const char* to_string(Mode m) {
  switch (m) {
    case Mode::kBasic: return "basic";
    case Mode::kPinch: return "pinch";
    case Mode::kWide: return "wide";
    case Mode::kScissor: return "scissor";
  }
  return "basic";
}

std::optional<Mode> parse_mode(std::string_view name) {
  for (Mode m : {Mode::kBasic, Mode::kPinch, Mode::kWide, Mode::kScissor})
    if (name == to_string(m)) return m;
  return std::nullopt;
}

Registers encode(const Command& c) {
  Bytes b{};
  b[0] = static_cast<std::uint8_t>(bit(c.activate, 0) | (static_cast<std::uint8_t>(c.mode) & 0x3) << 1 | bit(c.go, 3) |
                                   bit(c.auto_release, 4));
  b[1] = static_cast<std::uint8_t>(bit(c.individual_fingers, 2) | bit(c.individual_scissor, 3));
  b[2] = 0;
  for (int f = 0; f < 4; ++f) {
    const bool used = f == kA || (f == kScissorAxis ? c.individual_scissor : c.individual_fingers);
    if (!used) continue;  // simplified control: those bytes must be 0
    b[static_cast<size_t>(3 + 3 * f)] = c.position[static_cast<size_t>(f)];
    b[static_cast<size_t>(4 + 3 * f)] = c.speed[static_cast<size_t>(f)];
    b[static_cast<size_t>(5 + 3 * f)] = c.force[static_cast<size_t>(f)];
  }
  return pack(b);
}

Command decode_command(const Registers& r) {
  const Bytes b = unpack(r);
  Command c;
  c.activate = b[0] & 0x1;
  c.mode = static_cast<Mode>((b[0] >> 1) & 0x3);
  c.go = (b[0] >> 3) & 0x1;
  c.auto_release = (b[0] >> 4) & 0x1;
  c.individual_fingers = (b[1] >> 2) & 0x1;
  c.individual_scissor = (b[1] >> 3) & 0x1;
  for (int f = 0; f < 4; ++f) {
    c.position[static_cast<size_t>(f)] = b[static_cast<size_t>(3 + 3 * f)];
    c.speed[static_cast<size_t>(f)] = b[static_cast<size_t>(4 + 3 * f)];
    c.force[static_cast<size_t>(f)] = b[static_cast<size_t>(5 + 3 * f)];
  }
  return c;
}

Registers encode(const Status& s) {
  Bytes b{};
  b[0] = static_cast<std::uint8_t>(bit(s.activated, 0) | (static_cast<std::uint8_t>(s.mode) & 0x3) << 1 | bit(s.going, 3) |
                                   (static_cast<std::uint8_t>(s.init) & 0x3) << 4 | (static_cast<std::uint8_t>(s.motion) & 0x3) << 6);
  std::uint8_t dt = 0;
  for (int f = 0; f < 4; ++f)
    dt = static_cast<std::uint8_t>(dt | (static_cast<std::uint8_t>(s.finger[static_cast<size_t>(f)]) & 0x3) << (2 * f));
  b[1] = dt;
  b[2] = static_cast<std::uint8_t>(s.fault & 0x0F);
  for (int f = 0; f < 4; ++f) {
    b[static_cast<size_t>(3 + 3 * f)] = s.request_echo[static_cast<size_t>(f)];
    b[static_cast<size_t>(4 + 3 * f)] = s.position[static_cast<size_t>(f)];
    b[static_cast<size_t>(5 + 3 * f)] = s.current[static_cast<size_t>(f)];
  }
  return pack(b);
}

Status decode_status(const Registers& r) {
  const Bytes b = unpack(r);
  Status s;
  s.activated = b[0] & 0x1;
  s.mode = static_cast<Mode>((b[0] >> 1) & 0x3);
  s.going = (b[0] >> 3) & 0x1;
  s.init = static_cast<InitStatus>((b[0] >> 4) & 0x3);
  s.motion = static_cast<MotionStatus>((b[0] >> 6) & 0x3);
  for (int f = 0; f < 4; ++f) s.finger[static_cast<size_t>(f)] = static_cast<FingerStatus>((b[1] >> (2 * f)) & 0x3);
  s.fault = b[2] & 0x0F;
  for (int f = 0; f < 4; ++f) {
    s.request_echo[static_cast<size_t>(f)] = b[static_cast<size_t>(3 + 3 * f)];
    s.position[static_cast<size_t>(f)] = b[static_cast<size_t>(4 + 3 * f)];
    s.current[static_cast<size_t>(f)] = b[static_cast<size_t>(5 + 3 * f)];
  }
  return s;
}

std::string fault_name(std::uint8_t gflt) {
  switch (gflt & 0x0F) {
    case 0x00: return "none";
    case 0x05: return "action delayed: activation (reactivation) must finish first";
    case 0x06: return "action delayed: mode change must finish first";
    case 0x07: return "the activation bit must be set first";
    case 0x09: return "communication chip not ready (may be booting)";
    case 0x0A: return "mode change fault: scissor interference (under 20 s)";
    case 0x0B: return "automatic release in progress";
    case 0x0D: return "activation fault: verify that no interference or other error occurred";
    case 0x0E: return "mode change fault: scissor interference over 20 s (reset and re-activate)";
    case 0x0F: return "automatic release completed: reset and activation needed";
    default: break;
  }
  char buf[48];
  std::snprintf(buf, sizeof buf, "unknown fault 0x%X", static_cast<unsigned>(gflt & 0x0F));
  return buf;
}

bool fault_blocks_motion(std::uint8_t gflt) {
  switch (gflt & 0x0F) {
    case 0x0A:
    case 0x0B:
    case 0x0D:
    case 0x0E:
    case 0x0F: return true;
    default: return false;
  }
}

std::uint8_t force_request_from_newtons(double force_n) {
  if (!std::isfinite(force_n)) return 0;
  return static_cast<std::uint8_t>(std::clamp(std::lround((force_n - 15.0) * 5.7), 0L, 255L));
}

}  // namespace telegrasp::robotiq
