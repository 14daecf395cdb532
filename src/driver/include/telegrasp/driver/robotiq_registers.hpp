// The Robotiq 3-Finger Adaptive Gripper's register map (facts: ../shared/reference/notes/robotiq_modbus.md,
// from the Robotiq instruction manual and the open drivers): the 16 command bytes the robot writes and
// the 16 status bytes it reads, packed two per 16-bit Modbus register, even byte in the high half
// (REG[k] = byte[2k] << 8 | byte[2k+1]).
//
// Command (robot output): byte 0 = rACT (b0), rMOD (b1–2: basic, pinch, wide, scissor), rGTO (b3), rATR (b4);
// byte 1 = rICF (b2, individual finger control), rICS (b3, individual scissor control); byte 2 reserved;
// then position, speed, force requests for A (bytes 3–5), B (6–8), C (9–11) and the scissor (12–14), all
// 0…255. Without rICF the B and C bytes must be 0; without rICS the scissor bytes must be 0 (the
// encoder enforces both).
// Status (robot input): byte 0 = gACT (b0), gMOD (b1–2), gGTO (b3), gIMC (b4–5), gSTA (b6–7); byte 1 =
// gDTA, gDTB, gDTC, gDTS (two bits each from b0); byte 2 = gFLT (low nibble); then per finger A, B, C, S
// the request echo, the position and the current (bytes 3–14).
//
// Transport addresses: Modbus TCP (port 502, unit 2) writes the command with FC16 at register 0 and
// reads the status with FC04 at register 0; Modbus RTU (115200 8N1, slave 9) writes at 0x03E8 and reads
// at 0x07D0 (FC16 + FC03, or FC23 in one transaction). The device refreshes its registers at 100 Hz over
// TCP and 200 Hz over RTU.
//
// Finger naming: A is the lone finger opposite the scissor pair (the URDF's finger_middle, actuator
// finger_a); B and C are on the scissor axis (finger_2 → finger_b, finger_1 → finger_c).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace telegrasp::robotiq {

inline constexpr int kRegisters = 8;  ///< command and status are 8 registers (16 bytes) each
using Registers = std::array<std::uint16_t, kRegisters>;

inline constexpr int kTcpPort = 502;
inline constexpr int kTcpUnit = 2;
inline constexpr int kTcpCommandAddress = 0x0000;
inline constexpr int kTcpStatusAddress = 0x0000;
inline constexpr int kRtuSlave = 9;
inline constexpr int kRtuBaud = 115200;
inline constexpr int kRtuCommandAddress = 0x03E8;
inline constexpr int kRtuStatusAddress = 0x07D0;
inline constexpr double kTcpMaxRateHz = 100.0;
inline constexpr double kRtuMaxRateHz = 200.0;

/// Grasping modes (rMOD / gMOD).
enum class Mode : std::uint8_t { kBasic = 0, kPinch = 1, kWide = 2, kScissor = 3 };
const char* to_string(Mode m);
/// "basic", "pinch", "wide", "scissor"; nullopt otherwise.
std::optional<Mode> parse_mode(std::string_view name);

/// Per-finger indices into the position / speed / force arrays.
enum Finger : int { kA = 0, kB = 1, kC = 2, kScissorAxis = 3 };

struct Command {
  bool activate = false;                   ///< rACT
  Mode mode = Mode::kBasic;                ///< rMOD (ignored by the gripper with rICS)
  bool go = false;                         ///< rGTO: go to the requested position
  bool auto_release = false;               ///< rATR: emergency automatic release
  bool individual_fingers = false;         ///< rICF
  bool individual_scissor = false;         ///< rICS
  std::array<std::uint8_t, 4> position{};  ///< rPRA, rPRB, rPRC, rPRS (0 open … 255 closed)
  std::array<std::uint8_t, 4> speed{};     ///< rSPA … rSPS
  std::array<std::uint8_t, 4> force{};     ///< rFRA … rFRS
};

/// gIMC values.
enum class InitStatus : std::uint8_t { kReset = 0, kActivating = 1, kModeChange = 2, kReady = 3 };
/// gSTA values.
enum class MotionStatus : std::uint8_t { kMoving = 0, kSomeStopped = 1, kAllStopped = 2, kAllReached = 3 };
/// gDTx values.
enum class FingerStatus : std::uint8_t { kMoving = 0, kContactOpening = 1, kContactClosing = 2, kReached = 3 };

struct Status {
  bool activated = false;                       ///< gACT
  Mode mode = Mode::kBasic;                     ///< gMOD
  bool going = false;                           ///< gGTO
  InitStatus init = InitStatus::kReset;         ///< gIMC
  MotionStatus motion = MotionStatus::kMoving;  ///< gSTA
  std::array<FingerStatus, 4> finger{};         ///< gDTA, gDTB, gDTC, gDTS
  std::uint8_t fault = 0;                       ///< gFLT (low nibble)
  std::array<std::uint8_t, 4> request_echo{};   ///< gPRA … gPRS
  std::array<std::uint8_t, 4> position{};       ///< gPOA … gPOS
  std::array<std::uint8_t, 4> current{};        ///< gCUA … gCUS (device units; ≈ 0.1 A each, not calibrated)
};

Registers encode(const Command& c);
Command decode_command(const Registers& r);
Registers encode(const Status& s);
Status decode_status(const Registers& r);

/// The named reason of a gFLT code ("none", "action delayed: activation must finish", …,
/// "mode change fault: scissor interference over 20 s", …); "unknown fault 0xN" otherwise.
std::string fault_name(std::uint8_t gflt);
/// Whether a gFLT code is a major fault that needs a reset and re-activation (0x0D, 0x0E, 0x0F) — or
/// one that stops motion until cleared (0x0A, 0x0B); minor "action delayed" codes (0x05–0x07, 0x09)
/// are not.
bool fault_blocks_motion(std::uint8_t gflt);

/// Grip force request from a force limit in N: the open drivers' approximate linear scaling
/// (15 N ↔ 0 … 60 N ↔ 255, i.e. 5.7 counts per N above 15 N), clamped to 0…255. An approximation, not
/// a calibration: document the measured grip force for each object where it matters.
std::uint8_t force_request_from_newtons(double force_n);

}  // namespace telegrasp::robotiq
