// The Robotiq register map against the instruction manual's example frames (the bytes are from the
// manual's worked examples, ../shared/reference/notes/robotiq_modbus.md §4), round trips over every
// field, the simplified-control rule and the fault names.
#include <gtest/gtest.h>

#include <random>

#include "telegrasp/driver/robotiq_registers.hpp"

namespace telegrasp::robotiq {
namespace {

TEST(RobotiqRegisters, ActivationAndCloseCommandsMatchTheManualsFrames) {
  // "09 10 03 E8 00 03 06 | 01 00 00 00 00 00 | CRC": FC16 at 0x03E8, registers 0x0100 0x0000 0x0000.
  Command activate;
  activate.activate = true;
  const Registers a = encode(activate);
  EXPECT_EQ(a[0], 0x0100);
  EXPECT_EQ(a[1], 0x0000);
  EXPECT_EQ(a[2], 0x0000);
  // "… 06 | 09 00 00 FF FF FF | …": activate + go, basic mode, position, speed and force 255.
  Command close;
  close.activate = close.go = true;
  close.position[kA] = close.speed[kA] = close.force[kA] = 0xFF;
  const Registers c = encode(close);
  EXPECT_EQ(c[0], 0x0900);
  EXPECT_EQ(c[1], 0x00FF);
  EXPECT_EQ(c[2], 0xFFFF);
  for (int k = 3; k < kRegisters; ++k) EXPECT_EQ(c[static_cast<size_t>(k)], 0) << k;
}

TEST(RobotiqRegisters, StatusDecodesTheManualsReplies) {
  // RTU status example: 0x07D0 = B9EA, 0x07D2 = BC00.
  Registers r{};
  r[0] = 0xB9EA;
  r[2] = 0xBC00;
  const Status s = decode_status(r);
  EXPECT_TRUE(s.activated);
  EXPECT_EQ(s.mode, Mode::kBasic);
  EXPECT_TRUE(s.going);
  EXPECT_EQ(s.init, InitStatus::kReady);
  EXPECT_EQ(s.motion, MotionStatus::kAllStopped);
  EXPECT_EQ(s.finger[kA], FingerStatus::kContactClosing);
  EXPECT_EQ(s.finger[kB], FingerStatus::kContactClosing);
  EXPECT_EQ(s.finger[kC], FingerStatus::kContactClosing);
  EXPECT_EQ(s.position[kA], 188);
  // TCP example reply "02 04 02 31 00": gACT = 1, gIMC = 3.
  Registers t{};
  t[0] = 0x3100;
  const Status u = decode_status(t);
  EXPECT_TRUE(u.activated);
  EXPECT_EQ(u.init, InitStatus::kReady);
  EXPECT_FALSE(u.going);
}

TEST(RobotiqRegisters, EveryFieldRoundTrips) {
  std::mt19937 rng(7);
  auto byte = [&] { return static_cast<std::uint8_t>(rng() & 0xFF); };
  for (int n = 0; n < 1000; ++n) {
    Command c;
    c.activate = rng() & 1, c.go = rng() & 1, c.auto_release = rng() & 1;
    c.mode = static_cast<Mode>(rng() % 4);
    c.individual_fingers = c.individual_scissor = true;
    for (int f = 0; f < 4; ++f) c.position[f] = byte(), c.speed[f] = byte(), c.force[f] = byte();
    const Command d = decode_command(encode(c));
    EXPECT_EQ(d.activate, c.activate);
    EXPECT_EQ(d.go, c.go);
    EXPECT_EQ(d.auto_release, c.auto_release);
    EXPECT_EQ(d.mode, c.mode);
    EXPECT_TRUE(d.individual_fingers && d.individual_scissor);
    EXPECT_EQ(d.position, c.position);
    EXPECT_EQ(d.speed, c.speed);
    EXPECT_EQ(d.force, c.force);

    Status s;
    s.activated = rng() & 1, s.going = rng() & 1;
    s.mode = static_cast<Mode>(rng() % 4);
    s.init = static_cast<InitStatus>(rng() % 4);
    s.motion = static_cast<MotionStatus>(rng() % 4);
    for (int f = 0; f < 4; ++f) s.finger[f] = static_cast<FingerStatus>(rng() % 4);
    s.fault = static_cast<std::uint8_t>(rng() % 16);
    for (int f = 0; f < 4; ++f) s.request_echo[f] = byte(), s.position[f] = byte(), s.current[f] = byte();
    const Status t = decode_status(encode(s));
    EXPECT_EQ(t.activated, s.activated);
    EXPECT_EQ(t.going, s.going);
    EXPECT_EQ(t.mode, s.mode);
    EXPECT_EQ(t.init, s.init);
    EXPECT_EQ(t.motion, s.motion);
    EXPECT_EQ(t.finger, s.finger);
    EXPECT_EQ(t.fault, s.fault);
    EXPECT_EQ(t.request_echo, s.request_echo);
    EXPECT_EQ(t.position, s.position);
    EXPECT_EQ(t.current, s.current);
  }
}

TEST(RobotiqRegisters, SimplifiedControlZeroesTheIndividualBytes) {
  Command c;
  c.activate = c.go = true;
  c.position = {10, 20, 30, 40};
  c.speed = {1, 2, 3, 4};
  c.force = {5, 6, 7, 8};
  Command d = decode_command(encode(c));
  EXPECT_EQ(d.position[kA], 10);
  EXPECT_EQ(d.position[kB], 0);
  EXPECT_EQ(d.position[kC], 0);
  EXPECT_EQ(d.position[kScissorAxis], 0);
  c.individual_fingers = true;  // B and C now travel, the scissor still not
  d = decode_command(encode(c));
  EXPECT_EQ(d.position[kB], 20);
  EXPECT_EQ(d.force[kC], 7);
  EXPECT_EQ(d.speed[kScissorAxis], 0);
  c.individual_scissor = true;
  d = decode_command(encode(c));
  EXPECT_EQ(d.position[kScissorAxis], 40);
  EXPECT_EQ(encode(c)[1] >> 8, 0);         // byte 2 (reserved) stays 0 …
  EXPECT_EQ(encode(c)[0] & 0x00FF, 0x0C);  // … and byte 1 carries rICF | rICS
}

TEST(RobotiqRegisters, FaultsHaveNamesAndModesParse) {
  EXPECT_EQ(fault_name(0), "none");
  EXPECT_NE(fault_name(0x0A).find("scissor interference"), std::string::npos);
  EXPECT_NE(fault_name(0x0E).find("over 20 s"), std::string::npos);
  EXPECT_NE(fault_name(0x06).find("mode change"), std::string::npos);
  EXPECT_EQ(fault_name(0x03), "unknown fault 0x3");
  EXPECT_TRUE(fault_blocks_motion(0x0E));
  EXPECT_FALSE(fault_blocks_motion(0x05));
  EXPECT_EQ(parse_mode("scissor"), Mode::kScissor);
  EXPECT_FALSE(parse_mode("Basic").has_value());
  EXPECT_EQ(force_request_from_newtons(15.0), 0);
  EXPECT_EQ(force_request_from_newtons(60.0), 255);
  EXPECT_EQ(force_request_from_newtons(30.0), 86);  // (30 − 15) · 5.7 = 85.5
  EXPECT_EQ(force_request_from_newtons(std::nan("")), 0);
}

}  // namespace
}  // namespace telegrasp::robotiq
