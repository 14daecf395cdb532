// The SVH driver (src/driver/svh_driver.hpp) against the pty hand emulator (tests/support/svh_peer.hpp):
// bring-up and enable sequence, homing to the emulator's hard stops, rad commands arriving as the right
// ticks, the cycle rate, command validation (asserted on what the emulator received), and the faults:
// corrupt checksums, garbage, dropped replies, a silent hand, a hang-up, over-current, homing timeout.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <thread>

#include "support/alloc_counter.hpp"
#include "support/svh_peer.hpp"
#include "support/test_paths.hpp"
#include "telegrasp/driver/svh_driver.hpp"
#include "telegrasp/model/loader.hpp"

namespace telegrasp {
namespace {

using test::SvhPeer;
using namespace std::chrono_literals;

const HandModel& svh_model() {
  static const HandModel m = [] {
    LoadOptions o;
    o.load_meshes = false;
    return load_hand(test::robots_dir() / "schunk_svh" / "actuation.yaml", o);
  }();
  return m;
}

bool wait_for(const std::function<bool()>& pred, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(2ms);
  }
  return pred();
}

bool has_fault(const SvhDriver& d, const std::string& text) {
  for (const std::string& f : d.faults())
    if (f.find(text) != std::string::npos) return true;
  return false;
}

std::string all_faults(const SvhDriver& d) {
  std::string s;
  for (const std::string& f : d.faults()) s += f + "\n";
  return s;
}

SvhDriverOptions fast_options(const SvhPeer& peer) {
  SvhDriverOptions o;
  o.device = peer.path();
  o.rate_hz = 200.0;
  o.reply_timeout_s = 0.005;
  o.homing_timeout_s = 2.0;
  o.reconnect_backoff_s = 0.02;
  o.reconnect_backoff_max_s = 0.1;
  return o;
}

// The calibration the test expects, computed from the emulator's stops and the fact-sheet table
// independently of svh_calibrate(): (pos_min, pos_max, ref, rad per tick).
struct Expected {
  std::int32_t pos_min, pos_max, home, ref;
  double rad_per_tick;
};
Expected expected_calibration(const SvhPeer& peer, int ch) {
  const auto c = static_cast<size_t>(ch);
  const SvhHomeSettings& h = svh_default_home_settings()[c];
  const std::int32_t stop = h.direction > 0 ? peer.options().stop_max_ticks[c] : peer.options().stop_min_ticks[c];
  Expected e;
  e.pos_min = stop + std::min(h.min_offset_ticks, h.max_offset_ticks);
  e.pos_max = stop + std::max(h.min_offset_ticks, h.max_offset_ticks);
  e.home = std::clamp(stop + h.direction * h.idle_offset_ticks, e.pos_min, e.pos_max);
  e.ref = h.direction > 0 ? e.pos_max : e.pos_min;
  e.rad_per_tick = h.range_rad / (h.max_offset_ticks - h.min_offset_ticks) * (h.direction > 0 ? -1.0 : 1.0);
  return e;
}

class SvhDriverTest : public ::testing::Test {
 protected:
  void start_and_home(SvhDriverOptions o) {
    driver_ = std::make_unique<SvhDriver>(svh_model(), o);
    driver_->start();
    driver_->home();
    ASSERT_TRUE(driver_->homed());
  }
  SvhPeer peer_;
  std::unique_ptr<SvhDriver> driver_;
};

// ---- set-up ----

TEST(SvhDriverSetup, OptionsAndModelAreValidated) {
  SvhDriverOptions o;
  o.device = "/dev/null";
  o.rate_hz = 50;
  try {
    SvhDriver d(svh_model(), o);
    FAIL() << "rate 50 Hz accepted";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("rate_hz"), std::string::npos) << e.what();
  }
  o.rate_hz = 100;
  o.current_limit_ma[4] = 0;
  try {
    SvhDriver d(svh_model(), o);
    FAIL() << "a zero current limit accepted";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("Middle_Finger_Distal"), std::string::npos) << e.what();
  }
  LoadOptions lo;
  lo.load_meshes = false;
  const HandModel robotiq = load_hand(test::robots_dir() / "robotiq_3f" / "actuation.yaml", lo);
  EXPECT_THROW(SvhDriver(robotiq, SvhDriverOptions{.device = "/dev/null"}), ModelError);
}

TEST(SvhDriverSetup, StartNamesTheMissingDeviceAndTheSilentHand) {
  SvhDriverOptions o;
  o.device = "/nonexistent/ttySVH";
  SvhDriver d(svh_model(), o);
  try {
    d.start();
    FAIL() << "started without a device";
  } catch (const DriverError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/ttySVH"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No such file"), std::string::npos) << e.what();
  }
  SvhPeer peer;
  peer.set_silent(true);
  SvhDriverOptions q;
  q.device = peer.path();
  q.reply_timeout_s = 0.005;
  SvhDriver silent(svh_model(), q);
  try {
    silent.start();
    FAIL() << "started against a silent hand";
  } catch (const DriverError& e) {
    EXPECT_NE(std::string(e.what()).find("SET_CONTROLLER_STATE"), std::string::npos) << e.what();
  }
  EXPECT_THROW(silent.home(), DriverError);  // not started
}

TEST_F(SvhDriverTest, StartRunsTheEnableSequence) {
  driver_ = std::make_unique<SvhDriver>(svh_model(), fast_options(peer_));
  driver_->start();
  const auto states = peer_.controller_states();
  ASSERT_EQ(states.size(), 1u + 3u + 2u * kSvhChannels);
  EXPECT_EQ(states[0].state, svh_disable_all_state());
  const auto reset = svh_fault_reset_sequence();
  for (size_t i = 0; i < 3; ++i) EXPECT_EQ(states[1 + i].state, reset[i]) << i;
  EXPECT_GE(states[2].t_s - states[1].t_s, 0.0018);  // ~2 ms between the three
  std::uint16_t mask = 0;
  for (int ch = 0; ch < kSvhChannels; ++ch) {
    mask = static_cast<std::uint16_t>(mask | (1u << ch));
    const auto& off = states[4 + 2 * static_cast<size_t>(ch)];
    const auto& on = states[5 + 2 * static_cast<size_t>(ch)];
    EXPECT_EQ(off.state,
              (SvhControllerState{0x1F, 0x1F, static_cast<std::uint16_t>(0x200 | mask), static_cast<std::uint16_t>(0x200 | mask), 0, 0}));
    EXPECT_EQ(on.state,
              (SvhControllerState{0x1F, 0x1F, static_cast<std::uint16_t>(0x200 | mask), static_cast<std::uint16_t>(0x200 | mask), 1, 1}));
    EXPECT_GE(on.t_s - off.t_s, 450e-6) << "the 500 µs delay, channel " << ch;
  }
  EXPECT_EQ(peer_.enabled_mask(), 0x1FF);
  for (int ch = 0; ch < kSvhChannels; ++ch) {
    EXPECT_FLOAT_EQ(peer_.position_settings(ch).dwmx, 0.2f * svh_default_position_settings()[static_cast<size_t>(ch)].dwmx) << ch;
    EXPECT_FLOAT_EQ(peer_.current_settings(ch).wmx, svh_default_current_settings()[static_cast<size_t>(ch)].wmx) << ch;
    EXPECT_FLOAT_EQ(peer_.current_settings(ch).wmn, -svh_default_current_settings()[static_cast<size_t>(ch)].wmx) << ch;
  }
  EXPECT_EQ(peer_.frames(SvhCommand::kGetFirmwareInfo), 1u);
  EXPECT_EQ(driver_->firmware().version_major, 2);
  EXPECT_STREQ(driver_->firmware().id.data(), "svh");
  EXPECT_TRUE(wait_for([&] { return peer_.frames(SvhCommand::kGetControlFeedbackAll) > 5; }, 1.0));
  EXPECT_EQ(peer_.host_frames_not_72_bytes(), 0u);
  EXPECT_EQ(peer_.bad_frames(), 0u);
  EXPECT_TRUE(driver_->faults().empty()) << all_faults(*driver_);
}

TEST_F(SvhDriverTest, CommandsAreRefusedBeforeHoming) {
  driver_ = std::make_unique<SvhDriver>(svh_model(), fast_options(peer_));
  driver_->start();
  HandDriverState s;
  ASSERT_TRUE(wait_for([&] { return driver_->read_state(s); }, 1.0));
  EXPECT_FALSE(s.ready);
  EXPECT_TRUE(std::isnan(s.actuators[0]));
  EXPECT_EQ(s.q.size(), svh_model().num_q());
  driver_->command(Eigen::VectorXd::Constant(kSvhChannels, 0.3));
  std::this_thread::sleep_for(50ms);
  EXPECT_EQ(driver_->stats().refused_unhomed, 1u);
  EXPECT_EQ(peer_.frames(SvhCommand::kSetControlCommandAll), 0u);  // only polling was sent
  EXPECT_GT(peer_.frames(SvhCommand::kGetControlFeedbackAll), 3u);
  for (int ch = 0; ch < kSvhChannels; ++ch) EXPECT_EQ(peer_.target(ch), peer_.options().start_ticks[static_cast<size_t>(ch)]);
  EXPECT_TRUE(has_fault(*driver_, "not homed")) << all_faults(*driver_);
  ASSERT_TRUE(driver_->read_state(s));
  EXPECT_TRUE(s.fault);
  SvhFeedbackAll fb;
  ASSERT_TRUE(driver_->read_feedback(fb));
  EXPECT_EQ(fb.position_ticks[0], peer_.options().start_ticks[0]);
}

// ---- homing and commands ----

TEST_F(SvhDriverTest, HomingFindsThePeersStops) {
  start_and_home(fast_options(peer_));
  const auto cal = driver_->calibration();
  for (int ch = 0; ch < kSvhChannels; ++ch) {
    const Expected e = expected_calibration(peer_, ch);
    const auto& c = cal[static_cast<size_t>(ch)];
    EXPECT_EQ(c.pos_min_ticks, e.pos_min) << svh_channel_name(ch);
    EXPECT_EQ(c.pos_max_ticks, e.pos_max) << svh_channel_name(ch);
    EXPECT_EQ(c.home_ticks, e.home) << svh_channel_name(ch);
    EXPECT_NEAR(c.rad_per_tick, e.rad_per_tick, 1e-15) << svh_channel_name(ch);
  }
  // Every channel goes home; the normal speed is set again.
  EXPECT_TRUE(wait_for(
      [&] {
        for (int ch = 0; ch < kSvhChannels; ++ch)
          if (std::abs(peer_.position(ch) - expected_calibration(peer_, ch).home) > 1) return false;
        return true;
      },
      1.0));
  for (int ch = 0; ch < kSvhChannels; ++ch)
    EXPECT_FLOAT_EQ(peer_.position_settings(ch).dwmx, svh_default_position_settings()[static_cast<size_t>(ch)].dwmx) << ch;
  HandDriverState s;
  ASSERT_TRUE(wait_for([&] { return driver_->read_state(s) && s.ready && std::abs(s.actuators[0] - 10000 * 0.97 / 170000) < 1e-4; }, 1.0));
  EXPECT_NEAR(s.actuators[3], 0.0, 1e-4);                   // index proximal: P − 8000 is past its stop, home clamps to pos_min
  EXPECT_NEAR(s.actuators[8], 23000 * 0.58 / 45000, 1e-4);  // spread: home 25000 below the stop, 23000 below pos_max
  EXPECT_FALSE(s.fault) << all_faults(*driver_);
}

TEST_F(SvhDriverTest, RadCommandsReachThePeerAsTicksAndReadBack) {
  start_and_home(fast_options(peer_));
  Eigen::VectorXd a(kSvhChannels);
  a << 0.5, 0.7, 1.0, 0.4, 0.2, 0.6, 0.9, 0.3, 0.25;
  driver_->command(a);
  std::array<std::int32_t, kSvhChannels> want{};
  for (int ch = 0; ch < kSvhChannels; ++ch) {
    const Expected e = expected_calibration(peer_, ch);
    want[static_cast<size_t>(ch)] = e.ref + static_cast<std::int32_t>(std::lround(a[ch] / e.rad_per_tick));
  }
  ASSERT_TRUE(wait_for(
      [&] {
        for (int ch = 0; ch < kSvhChannels; ++ch)
          if (std::abs(peer_.position(ch) - want[static_cast<size_t>(ch)]) > 1) return false;
        return true;
      },
      2.0));
  for (int ch = 0; ch < kSvhChannels; ++ch) EXPECT_EQ(peer_.target(ch), want[static_cast<size_t>(ch)]) << svh_channel_name(ch);
  HandDriverState s;
  ASSERT_TRUE(wait_for([&] { return driver_->read_state(s) && (s.actuators - a).cwiseAbs().maxCoeff() < 1e-4; }, 1.0));
  // q from the couplings: j3 = 1.01511 · Thumb_Flexion, index_spread = 0.5 · Finger_Spread.
  const HandModel& m = svh_model();
  EXPECT_NEAR(s.q[m.find_q("right_hand_j3")], 1.01511 * s.actuators[0], 1e-9);
  EXPECT_NEAR(s.q[m.find_q("right_hand_index_spread")], 0.5 * s.actuators[8], 1e-9);
  EXPECT_NEAR(s.q[m.find_q("right_hand_Pinky")], s.actuators[7], 1e-9);
  EXPECT_TRUE(s.ready);
}

// The tick's calls — command() and read_state() — allocate nothing in steady state (operator new and
// malloc counted on the calling thread; the emulator's thread allocates and is not counted).
TEST_F(SvhDriverTest, SteadyStateAllocatesNothing) {
  start_and_home(fast_options(peer_));
  Eigen::VectorXd a = Eigen::VectorXd::Constant(kSvhChannels, 0.2);
  HandDriverState s;
  driver_->command(a);
  ASSERT_TRUE(wait_for([&] { return driver_->read_state(s) && s.ready; }, 1.0));
  const auto cycles0 = driver_->stats().cycles;
  long allocations = 0;
  {
    test::CountAllocations count(test::CountAllocations::Scope::kThisThread);
    for (int k = 0; k < 300; ++k) {
      a[3] = 0.2 + 0.001 * (k % 50);
      driver_->command(a);
      driver_->read_state(s);
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    allocations = count.count();
  }
  EXPECT_GT(driver_->stats().cycles, cycles0 + 10);
  EXPECT_EQ(allocations, 0);
}

TEST_F(SvhDriverTest, CycleRateAtLeast100Hz) {
  SvhDriverOptions o = fast_options(peer_);
  o.rate_hz = 100.0;
  start_and_home(o);
  const auto p0 = peer_.frames(SvhCommand::kSetControlCommandAll);
  const auto d0 = driver_->stats().cycles;
  const auto t0 = std::chrono::steady_clock::now();
  std::this_thread::sleep_for(1s);
  const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double peer_hz = static_cast<double>(peer_.frames(SvhCommand::kSetControlCommandAll) - p0) / dt;
  const double driver_hz = static_cast<double>(driver_->stats().cycles - d0) / dt;
  EXPECT_GE(peer_hz, 97.0);
  EXPECT_LE(peer_hz, 103.0);
  EXPECT_GE(driver_hz, 97.0);
  EXPECT_GE(driver_->measured_rate_hz(), 98.0);
  EXPECT_LE(driver_->measured_rate_hz(), 102.0);
  EXPECT_EQ(driver_->stats().reply_timeouts, 0u);
}

TEST_F(SvhDriverTest, HigherRatesAreKept) {
  SvhDriverOptions o = fast_options(peer_);
  o.rate_hz = 400.0;
  o.reply_timeout_s = 0.002;
  driver_ = std::make_unique<SvhDriver>(svh_model(), o);
  driver_->start();
  const auto p0 = peer_.frames(SvhCommand::kGetControlFeedbackAll);
  std::this_thread::sleep_for(1s);
  const double peer_hz = static_cast<double>(peer_.frames(SvhCommand::kGetControlFeedbackAll) - p0);
  EXPECT_GE(peer_hz, 360.0);
  EXPECT_GE(driver_->measured_rate_hz(), 360.0);
}

TEST_F(SvhDriverTest, NanOutOfRangeAndWrongSizeCommands) {
  start_and_home(fast_options(peer_));
  Eigen::VectorXd a = Eigen::VectorXd::Constant(kSvhChannels, 0.3);
  driver_->command(a);
  ASSERT_TRUE(wait_for([&] { return peer_.target(0) == driver_->calibration()[0].clamp(driver_->calibration()[0].to_ticks(0.3)); }, 1.0));
  const std::int32_t t0 = peer_.target(0);
  peer_.clear_seen();
  // NaN keeps the previous target; out-of-range values are clamped, never sent past the limits.
  Eigen::VectorXd b(kSvhChannels);
  b << std::nan(""), 10.0, 10.0, -10.0, -10.0, 1e9, -1e9, std::numeric_limits<double>::infinity(), 10.0;
  driver_->command(b);
  const auto cal = driver_->calibration();
  const HandModel& m = svh_model();
  auto ticks = [&](int ch, double rad) { return cal[static_cast<size_t>(ch)].clamp(cal[static_cast<size_t>(ch)].to_ticks(rad)); };
  ASSERT_TRUE(wait_for([&] { return peer_.target(8) == cal[8].pos_min_ticks; }, 1.0));
  EXPECT_EQ(peer_.target(0), t0);             // NaN: kept
  EXPECT_EQ(peer_.target(7), ticks(7, 0.3));  // +inf is non-finite too: kept
  // The actuation file's limits first: thumb opposition's 0.9879 rad and the proximal 0.79849 rad lie
  // inside the homed ranges (0.99, 0.8) ...
  EXPECT_EQ(peer_.target(1), ticks(1, m.actuators[1].max));
  EXPECT_GT(peer_.target(1), cal[1].pos_min_ticks);
  EXPECT_EQ(peer_.target(5), ticks(5, m.actuators[5].max));
  EXPECT_LT(peer_.target(5), cal[5].pos_max_ticks);
  // ... then the homed range: the distal's 1.334 rad and the spread's 0.5829 rad lie past it (1.33, 0.58).
  EXPECT_EQ(peer_.target(2), cal[2].pos_min_ticks);  // closed end of a direction +1 channel
  EXPECT_EQ(peer_.target(8), cal[8].pos_min_ticks);
  EXPECT_EQ(peer_.target(3), cal[3].pos_min_ticks);  // open (0 rad) end of a direction −1 channel
  EXPECT_EQ(peer_.target(4), cal[4].pos_max_ticks);  // open end of a direction +1 channel
  EXPECT_EQ(peer_.target(6), cal[6].pos_max_ticks);
  for (int ch = 0; ch < kSvhChannels; ++ch) {
    const auto [lo, hi] = peer_.target_range_seen(ch);
    const Expected e = expected_calibration(peer_, ch);
    EXPECT_GE(lo, e.pos_min) << svh_channel_name(ch);
    EXPECT_LE(hi, e.pos_max) << svh_channel_name(ch);
  }
  // Wrong size: refused, latched, nothing sent.
  HandDriverState s;
  ASSERT_TRUE(driver_->read_state(s));
  EXPECT_FALSE(s.fault) << all_faults(*driver_);
  const auto before = peer_.target(5);
  driver_->command(Eigen::VectorXd::Constant(5, 0.1));
  std::this_thread::sleep_for(50ms);
  EXPECT_EQ(peer_.target(5), before);
  ASSERT_TRUE(driver_->read_state(s));
  EXPECT_TRUE(s.fault);
  EXPECT_TRUE(has_fault(*driver_, "5 actuator values, expected 9")) << all_faults(*driver_);
}

// ---- faults ----

TEST_F(SvhDriverTest, CorruptChecksumsAndGarbageAreCountedAndTheDriverKeepsGoing) {
  driver_ = std::make_unique<SvhDriver>(svh_model(), fast_options(peer_));
  driver_->start();
  ASSERT_TRUE(wait_for([&] { return driver_->stats().cycles > 5; }, 1.0));
  peer_.corrupt_replies(3);
  ASSERT_TRUE(wait_for([&] { return driver_->stats().checksum_errors >= 3; }, 1.0)) << all_faults(*driver_);
  const auto c0 = driver_->stats().cycles;
  ASSERT_TRUE(wait_for([&] { return driver_->stats().cycles > c0 + 10; }, 1.0));
  peer_.inject_garbage({0x00, 0x13, 0x4C, 0x4C, 0xAA, 0x01, 0x02, 0xFF, 0xFF, 0x55, 0x4C, 0x12});  // bogus length 0xFFFF
  ASSERT_TRUE(wait_for([&] { return driver_->stats().length_errors >= 1 && driver_->stats().garbage_bytes > 0; }, 1.0));
  std::vector<std::uint8_t> noise(300);
  for (size_t i = 0; i < noise.size(); ++i) noise[i] = static_cast<std::uint8_t>((i * 151 + 7) & 0xFF);
  peer_.inject_garbage(noise);
  const auto c1 = driver_->stats().cycles;
  ASSERT_TRUE(wait_for([&] { return driver_->stats().cycles > c1 + 20; }, 1.0));
  const SvhDriverStats st = driver_->stats();
  EXPECT_TRUE(st.link_up);
  EXPECT_EQ(st.link_losses, 0u);
  EXPECT_TRUE(has_fault(*driver_, "checksum: 3 received frame(s)")) << all_faults(*driver_);
  EXPECT_TRUE(has_fault(*driver_, "framing")) << all_faults(*driver_);
}

TEST_F(SvhDriverTest, DroppedRepliesAreNamedTimeouts) {
  driver_ = std::make_unique<SvhDriver>(svh_model(), fast_options(peer_));
  driver_->start();
  ASSERT_TRUE(wait_for([&] { return driver_->stats().cycles > 5; }, 1.0));
  EXPECT_FALSE(has_fault(*driver_, "reply timeout"));
  peer_.drop_replies(4);
  ASSERT_TRUE(wait_for([&] { return driver_->stats().reply_timeouts >= 4; }, 1.0));
  EXPECT_TRUE(has_fault(*driver_, "reply timeout: 4 replies missing after 5.0 ms (last to GET_CONTROL_FEEDBACK_ALL)"))
      << all_faults(*driver_);
  const auto c0 = driver_->stats().cycles;
  EXPECT_TRUE(wait_for([&] { return driver_->stats().cycles > c0 + 5; }, 1.0));
  EXPECT_EQ(driver_->stats().link_losses, 0u);  // 4 < link_loss_timeouts
}

TEST_F(SvhDriverTest, SilentHandIsALostLinkAndTheDriverReconnects) {
  start_and_home(fast_options(peer_));
  Eigen::VectorXd a = Eigen::VectorXd::Constant(kSvhChannels, 0.2);
  driver_->command(a);
  peer_.set_silent(true);
  ASSERT_TRUE(wait_for([&] { return !driver_->stats().link_up; }, 1.0));
  EXPECT_TRUE(has_fault(*driver_, "link lost 1 time(s)")) << all_faults(*driver_);
  EXPECT_TRUE(has_fault(*driver_, "10 replies in a row missing")) << all_faults(*driver_);
  HandDriverState s;
  ASSERT_TRUE(driver_->read_state(s));
  EXPECT_TRUE(s.fault);
  // It stops commanding: reconnect attempts only (the bring-up starts with SET_CONTROLLER_STATE).
  const auto silent0 = peer_.frames_while_silent(SvhCommand::kSetControlCommandAll);
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(peer_.frames_while_silent(SvhCommand::kSetControlCommandAll), silent0);
  EXPECT_GT(peer_.frames_while_silent(SvhCommand::kSetControllerState), 1u);
  // The hand comes back: the driver reconnects, re-enables, keeps its homing and follows new commands.
  peer_.set_silent(false);
  ASSERT_TRUE(wait_for([&] { return driver_->stats().link_up && driver_->stats().reconnects == 1; }, 2.0)) << all_faults(*driver_);
  EXPECT_EQ(peer_.enabled_mask(), 0x1FF);
  EXPECT_TRUE(driver_->homed());
  a[3] = 0.5;
  driver_->command(a);
  const auto cal = driver_->calibration();
  EXPECT_TRUE(wait_for([&] { return peer_.target(3) == cal[3].clamp(cal[3].to_ticks(0.5)); }, 1.0));
  EXPECT_TRUE(has_fault(*driver_, "reconnected 1 time(s)")) << all_faults(*driver_);
}

TEST_F(SvhDriverTest, HangUpIsALostLinkAndTheNewPtyIsFound) {
  driver_ = std::make_unique<SvhDriver>(svh_model(), fast_options(peer_));
  driver_->start();
  ASSERT_TRUE(wait_for([&] { return driver_->stats().cycles > 5; }, 1.0));
  peer_.hang_up();
  ASSERT_TRUE(wait_for([&] { return !driver_->stats().link_up; }, 0.5));
  EXPECT_LT(driver_->stats().reply_timeouts, 10u);  // seen as a hang-up, not as ten timeouts
  std::this_thread::sleep_for(100ms);               // reopening fails meanwhile (the link is gone)
  EXPECT_TRUE(has_fault(*driver_, "currently down")) << all_faults(*driver_);
  EXPECT_TRUE(has_fault(*driver_, "reopen")) << all_faults(*driver_);
  peer_.resume();
  ASSERT_TRUE(wait_for([&] { return driver_->stats().link_up && driver_->stats().reconnects == 1; }, 2.0)) << all_faults(*driver_);
  const auto c0 = driver_->stats().cycles;
  EXPECT_TRUE(wait_for([&] { return driver_->stats().cycles > c0 + 5; }, 1.0));
  EXPECT_EQ(peer_.enabled_mask(), 0x1FF);
}

TEST_F(SvhDriverTest, OverCurrentIsNamed) {
  driver_ = std::make_unique<SvhDriver>(svh_model(), fast_options(peer_));
  driver_->start();
  ASSERT_TRUE(wait_for([&] { return driver_->stats().cycles > 5; }, 1.0));
  EXPECT_FALSE(has_fault(*driver_, "over current"));
  peer_.set_current_override(2, -290);  // under the 300 mA limit: fine
  std::this_thread::sleep_for(50ms);
  EXPECT_EQ(driver_->stats().over_current, 0u);
  peer_.set_current_override(2, -420);
  ASSERT_TRUE(wait_for([&] { return driver_->stats().over_current > 0; }, 1.0));
  EXPECT_TRUE(has_fault(*driver_, "over current: Index_Finger_Distal read -420 mA, over its 300 mA limit")) << all_faults(*driver_);
}

TEST_F(SvhDriverTest, HomingTimeoutNamesTheChannel) {
  SvhDriverOptions o = fast_options(peer_);
  o.homing_timeout_s = 0.3;
  driver_ = std::make_unique<SvhDriver>(svh_model(), o);
  driver_->start();
  peer_.set_current_override(5, 0);  // middle proximal (homed second) never feels its stop
  try {
    driver_->home();
    FAIL() << "homing succeeded without a stop";
  } catch (const DriverError& e) {
    EXPECT_NE(std::string(e.what()).find("Middle_Finger_Proximal found no hard stop"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(driver_->homed());
  // It stops pushing (the target is where the finger is) and refuses commands.
  std::this_thread::sleep_for(30ms);
  EXPECT_EQ(peer_.target(5), peer_.position(5));
  driver_->command(Eigen::VectorXd::Constant(kSvhChannels, 0.1));
  EXPECT_EQ(driver_->stats().refused_unhomed, 1u);
  HandDriverState s;
  ASSERT_TRUE(driver_->read_state(s));
  EXPECT_FALSE(s.ready);
  EXPECT_TRUE(s.fault);
  EXPECT_TRUE(has_fault(*driver_, "homing: Middle_Finger_Proximal")) << all_faults(*driver_);
  // A second attempt with the stop felt again succeeds.
  peer_.set_current_override(5, std::nullopt);
  driver_->home();
  EXPECT_TRUE(driver_->homed());
}

TEST_F(SvhDriverTest, StopIsPromptAndSwitchesTheMotorsOff) {
  driver_ = std::make_unique<SvhDriver>(svh_model(), fast_options(peer_));
  driver_->start();
  ASSERT_TRUE(wait_for([&] { return driver_->stats().cycles > 5; }, 1.0));
  auto t0 = std::chrono::steady_clock::now();
  driver_->stop();
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 0.2);
  EXPECT_EQ(peer_.controller_states().back().state, svh_disable_all_state());
  EXPECT_EQ(peer_.enabled_mask(), 0);
  // Also while reconnecting (in the backoff wait or a bring-up attempt).
  SvhDriverOptions o = fast_options(peer_);
  o.reconnect_backoff_s = o.reconnect_backoff_max_s = 5.0;
  SvhDriver d(svh_model(), o);
  d.start();
  peer_.hang_up();
  ASSERT_TRUE(wait_for([&] { return !d.stats().link_up; }, 0.5));
  t0 = std::chrono::steady_clock::now();
  d.stop();
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 0.2);
  // And a restarted driver needs homing again.
  peer_.resume();
  driver_->start();
  EXPECT_FALSE(driver_->homed());
}

}  // namespace
}  // namespace telegrasp
