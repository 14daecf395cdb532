// The Robotiq driver against a real Modbus peer started by the test (tests/support/robotiq_peer): a
// libmodbus server on loopback TCP and, for RTU, over bridged pseudo-terminals. Activation, individual
// finger control, the exchange rate against the device's limit, limits, faults, firmware mode changes
// only with the hand open, lost and silent links with reconnection, corrupt replies.
#include <gtest/gtest.h>

#include <tuple>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include "support/alloc_counter.hpp"
#include "support/robotiq_peer.hpp"
#include "support/test_paths.hpp"
#include "telegrasp/driver/robotiq_driver.hpp"

namespace telegrasp {
namespace {

using test::RobotiqPeer;
using namespace std::chrono_literals;

template <class Pred>
bool wait_until(Pred pred, double timeout_s = 5.0) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    if (pred()) return true;
    std::this_thread::sleep_for(2ms);
  }
  return pred();
}

bool has_fault(const HandDriver& d, const std::string& part) {
  for (const auto& f : d.faults())
    if (f.find(part) != std::string::npos) return true;
  return false;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[static_cast<size_t>(q * static_cast<double>(v.size() - 1))];
}

class RobotiqDriverTest : public ::testing::TestWithParam<RobotiqPeer::Transport> {
 protected:
  HandModel model = test::bundled("robotiq_3f");
};

TEST_P(RobotiqDriverTest, ActivatesAndEachFingerFollowsItsOwnCommand) {
  RobotiqPeer peer(GetParam());
  RobotiqDriver d(model, parse_robotiq_uri(peer.uri()));
  d.start();
  HandDriverState s;
  ASSERT_TRUE(wait_until([&] { return d.read_state(s); }));
  EXPECT_FALSE(s.ready);  // not activated yet
  // Commands before activation do not move the hand.
  d.command(Eigen::Vector4d(200, 200, 200, 137));
  std::this_thread::sleep_for(50ms);
  EXPECT_FALSE(peer.last_command().go);
  d.activate(5.0);
  EXPECT_TRUE(peer.status().activated);
  ASSERT_TRUE(wait_until([&] { return d.read_state(s) && s.ready; }));
  d.command(Eigen::Vector4d(100, 150, 200, 180));
  ASSERT_TRUE(wait_until([&] {
    const auto st = peer.status();
    return st.motion == robotiq::MotionStatus::kAllReached && st.position[0] == 100 && st.position[3] == 180;
  })) << int(peer.status().position[0]);
  const robotiq::Command c = peer.last_command();
  EXPECT_TRUE(c.individual_fingers && c.individual_scissor && c.go && c.activate);
  EXPECT_EQ(c.position, (std::array<std::uint8_t, 4>{100, 150, 200, 180}));
  ASSERT_TRUE(wait_until([&] { return d.read_state(s) && s.actuators[1] == 150; }));
  EXPECT_EQ(s.actuators, Eigen::Vector4d(100, 150, 200, 180));
  EXPECT_EQ(d.status().finger[robotiq::kC], robotiq::FingerStatus::kReached);
  // A finger stopped by an object reports contact and reads where it stopped.
  peer.set_obstacle(robotiq::kB, 170);
  d.command(Eigen::Vector4d(100, 230, 200, 180));
  ASSERT_TRUE(wait_until([&] { return d.status().finger[robotiq::kB] == robotiq::FingerStatus::kContactClosing; }));
  ASSERT_TRUE(d.read_state(s));
  EXPECT_NEAR(s.actuators[1], 170, 1.0);
  d.stop();
}

TEST_P(RobotiqDriverTest, ExchangesAtTheDevicesRateAndNeverFaster) {
  RobotiqPeer peer(GetParam());
  RobotiqDriver d(model, parse_robotiq_uri(peer.uri()));
  const double expect_hz = GetParam() == RobotiqPeer::Transport::kTcp ? 100.0 : 200.0;
  EXPECT_EQ(d.rate_hz(), expect_hz);
  d.start();
  std::this_thread::sleep_for(1500ms);
  const auto iv = peer.write_intervals_s();
  ASSERT_GT(iv.size(), static_cast<size_t>(expect_hz));
  const double period = 1.0 / expect_hz;
  std::printf("%s: median %.3f ms, p10 %.3f ms, p90 %.3f ms, measured %.1f Hz\n",
              GetParam() == RobotiqPeer::Transport::kTcp ? "tcp" : "rtu", 1e3 * median(iv), 1e3 * quantile(iv, 0.1),
              1e3 * quantile(iv, 0.9), d.measured_rate_hz());
  EXPECT_NEAR(median(iv), period, 0.1 * period);
  EXPECT_GT(quantile(iv, 0.1), 0.8 * period);  // paced, no bursts above the device's limit
  EXPECT_GT(d.measured_rate_hz(), 0.9 * expect_hz);
  EXPECT_LE(d.measured_rate_hz(), 1.05 * expect_hz);
  RobotiqDriverOptions too_fast = parse_robotiq_uri(peer.uri());
  too_fast.rate_hz = 2 * expect_hz;
  EXPECT_THROW(RobotiqDriver(model, too_fast), DriverError);
}

TEST_P(RobotiqDriverTest, CommandsAreClampedAndBadOnesNeverReachTheDevice) {
  RobotiqPeer peer(GetParam());
  RobotiqDriver d(model, parse_robotiq_uri(peer.uri()));
  d.start();
  d.activate(5.0);
  d.command(Eigen::Vector4d(300, -5, 120, 137));
  ASSERT_TRUE(wait_until([&] { return peer.last_command().go && peer.last_command().position[0] == 255; }));
  EXPECT_EQ(peer.last_command().position[1], 0);
  d.command(Eigen::Vector4d(std::nan(""), 40, std::numeric_limits<double>::infinity(), 137));  // non-finite: keep
  ASSERT_TRUE(wait_until([&] { return peer.last_command().position[1] == 40; }));
  EXPECT_EQ(peer.last_command().position[0], 255);
  EXPECT_EQ(peer.last_command().position[2], 120);
  d.command(Eigen::VectorXd::Constant(3, 10.0));  // wrong size: refused and named
  std::this_thread::sleep_for(50ms);
  EXPECT_EQ(peer.last_command().position[1], 40);
  EXPECT_TRUE(has_fault(d, "expected 4 actuator values"));
  const auto mx = peer.max_requested();
  for (int v : mx) EXPECT_LE(v, 255);
}

TEST_P(RobotiqDriverTest, AFaultStopsMotionIsNamedAndActivationClearsIt) {
  RobotiqPeer peer(GetParam());
  RobotiqDriver d(model, parse_robotiq_uri(peer.uri()));
  d.start();
  d.activate(5.0);
  d.command(Eigen::Vector4d(50, 50, 50, 137));
  ASSERT_TRUE(wait_until([&] { return peer.last_command().go; }));
  peer.inject_fault(0x0E);
  HandDriverState s;
  ASSERT_TRUE(wait_until([&] { return d.read_state(s) && s.fault; }));
  EXPECT_FALSE(s.ready);
  EXPECT_TRUE(has_fault(d, "scissor interference over 20 s"));
  ASSERT_TRUE(wait_until([&] { return !peer.last_command().go; }));  // motion stops being commanded
  d.command(Eigen::Vector4d(200, 200, 200, 137));
  std::this_thread::sleep_for(50ms);
  EXPECT_FALSE(peer.last_command().go);
  d.activate(5.0);  // reset (rACT = 0) then activation
  ASSERT_TRUE(wait_until([&] { return d.read_state(s) && s.ready && !s.fault; }));
  EXPECT_EQ(peer.status().fault, 0);
}

TEST_P(RobotiqDriverTest, FirmwareModeChangesOnlyWithTheHandOpen) {
  RobotiqPeer peer(GetParam());
  RobotiqDriver d(model, parse_robotiq_uri(peer.uri()));
  d.start();
  d.activate(5.0);
  d.command(Eigen::Vector4d(120, 120, 120, 137));
  ASSERT_TRUE(wait_until([&] { return peer.status().position[0] == 120; }));
  try {
    d.change_mode(robotiq::Mode::kPinch, 2.0);
    ADD_FAILURE() << "a mode change with a closed hand was accepted";
  } catch (const DriverError& e) {
    EXPECT_NE(std::string(e.what()).find("not open"), std::string::npos) << e.what();
  }
  EXPECT_EQ(peer.status().mode, robotiq::Mode::kBasic);
  d.command(Eigen::Vector4d(0, 0, 0, 137));
  ASSERT_TRUE(wait_until([&] { return d.status().position[0] == 0 && d.status().position[1] == 0 && d.status().position[2] == 0; }));
  d.change_mode(robotiq::Mode::kPinch, 5.0);
  EXPECT_EQ(peer.status().mode, robotiq::Mode::kPinch);
  EXPECT_FALSE(peer.ever_moved_during_mode_change());
  // After the change the driver is back in individual control, holding the measured positions.
  d.command(Eigen::Vector4d(30, 30, 30, 137));
  ASSERT_TRUE(wait_until([&] { return peer.last_command().individual_scissor && peer.status().position[0] == 30; }));
  // A blocked scissor: the change faults and the reason is reported.
  d.command(Eigen::Vector4d(0, 0, 0, 137));
  ASSERT_TRUE(wait_until([&] { return d.status().position[0] == 0; }));
  peer.set_scissor_blocked(true);
  try {
    d.change_mode(robotiq::Mode::kWide, 5.0);
    ADD_FAILURE() << "a blocked mode change succeeded";
  } catch (const DriverError& e) {
    EXPECT_NE(std::string(e.what()).find("scissor interference"), std::string::npos) << e.what();
  }
}

TEST_P(RobotiqDriverTest, ALostLinkStopsCommandingReconnectsAndHoldsWhereTheHandIs) {
  RobotiqPeer peer(GetParam());
  RobotiqDriverOptions o = parse_robotiq_uri(peer.uri());
  o.speed = 0;  // slow: the fingers are still moving when the link goes
  RobotiqDriver d(model, o);
  d.start();
  d.activate(5.0);
  d.command(Eigen::Vector4d(255, 0, 0, 137));
  ASSERT_TRUE(wait_until([&] { return peer.status().position[0] > 20; }));
  // Silence: replies stop; the driver times out, calls the link lost and reconnects when it answers.
  peer.set_silent(true);
  HandDriverState s;
  ASSERT_TRUE(wait_until([&] { return has_fault(d, "link lost"); }));
  EXPECT_TRUE(has_fault(d, "response timeout"));
  EXPECT_FALSE(d.link_up());
  const std::uint64_t writes_when_lost = peer.writes();
  std::this_thread::sleep_for(100ms);
  EXPECT_LE(peer.writes(), writes_when_lost + 1);  // commanding stopped
  peer.set_silent(false);
  ASSERT_TRUE(wait_until([&] { return d.link_up() && has_fault(d, "link restored"); }));
  // Back: it holds the measured position (not the stale 255) until the next command.
  ASSERT_TRUE(wait_until([&] { return peer.writes() > writes_when_lost + 3; }));
  const auto st = peer.status();
  EXPECT_LT(peer.last_command().position[0], 250);
  EXPECT_NEAR(peer.last_command().position[0], st.position[0], 2);
  EXPECT_FALSE(peer.last_command().go);
  d.command(Eigen::Vector4d(255, 0, 0, 137));
  ASSERT_TRUE(wait_until([&] { return peer.last_command().go && peer.last_command().position[0] == 255; }));
  if (GetParam() == RobotiqPeer::Transport::kTcp) {
    // A dropped connection: reconnects (a second accepted connection).
    const auto before = peer.connections();
    peer.drop_connection();
    ASSERT_TRUE(wait_until([&] { return peer.connections() > before && d.link_up(); }));
    ASSERT_TRUE(wait_until([&] { return d.read_state(s) && s.ready; }));
  }
}

// The tick's side — command() (a wrong-size one too) and read_state() — allocates nothing.
TEST_P(RobotiqDriverTest, TheTickSideAllocatesNothing) {
  RobotiqPeer peer(GetParam());
  RobotiqDriver d(model, parse_robotiq_uri(peer.uri()));
  d.start();
  d.activate(5.0);
  HandDriverState s;
  Eigen::VectorXd a = Eigen::Vector4d(50, 50, 50, 137), wrong = Eigen::VectorXd::Zero(3);
  d.command(a);
  ASSERT_TRUE(wait_until([&] { return d.read_state(s) && s.ready; }));
  long allocations = 0;
  {
    test::CountAllocations count(test::CountAllocations::Scope::kThisThread);
    for (int k = 0; k < 200; ++k) {
      a[0] = 50 + k % 20;
      d.command(a);
      if (k % 50 == 0) d.command(wrong);
      d.read_state(s);
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
    allocations = count.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_TRUE(has_fault(d, "expected 4 actuator values"));
}

TEST_P(RobotiqDriverTest, StopIsPrompt) {
  RobotiqPeer peer(GetParam());
  RobotiqDriver d(model, parse_robotiq_uri(peer.uri()));
  d.start();
  std::this_thread::sleep_for(50ms);
  const auto t0 = std::chrono::steady_clock::now();
  d.stop();
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 0.2);
}

INSTANTIATE_TEST_SUITE_P(Transports, RobotiqDriverTest, ::testing::Values(RobotiqPeer::Transport::kTcp, RobotiqPeer::Transport::kRtu),
                         [](const auto& p) { return p.param == RobotiqPeer::Transport::kTcp ? "Tcp" : "Rtu"; });

TEST(RobotiqDriver, CorruptRtuRepliesAreCountedAndTheLinkStays) {
  RobotiqPeer peer(RobotiqPeer::Transport::kRtu);
  RobotiqDriver d(test::bundled("robotiq_3f"), parse_robotiq_uri(peer.uri()));
  d.start();
  d.activate(5.0);
  peer.corrupt_replies(2);
  ASSERT_TRUE(wait_until([&] { return has_fault(d, "corrupt reply"); }));
  const auto c0 = d.cycles();
  ASSERT_TRUE(wait_until([&] { return d.cycles() > c0 + 20; }));
  EXPECT_FALSE(has_fault(d, "link lost"));
  EXPECT_TRUE(d.link_up());
}

TEST(RobotiqDriver, NoGripperIsAClearError) {
  const HandModel m = test::bundled("robotiq_3f");
  int port = 0;
  {
    RobotiqPeer peer;  // a port that was just free
    port = peer.port();
  }
  RobotiqDriverOptions o = parse_robotiq_uri("robotiq_3f_tcp://127.0.0.1:" + std::to_string(port));
  RobotiqDriver d(m, o);
  try {
    d.start();
    ADD_FAILURE() << "connected to nothing";
  } catch (const DriverError& e) {
    EXPECT_NE(std::string(e.what()).find("127.0.0.1:" + std::to_string(port)), std::string::npos) << e.what();
  }
  RobotiqDriver r(m, parse_robotiq_uri("robotiq_3f_rtu:///dev/telegrasp-no-such-tty"));
  EXPECT_THROW(r.start(), DriverError);
}

TEST(RobotiqDriver, UrisAndOptionsAreValidated) {
  RobotiqDriverOptions o = parse_robotiq_uri("robotiq_3f_tcp://10.0.0.5");
  EXPECT_EQ(o.host, "10.0.0.5");
  EXPECT_EQ(o.port, 502);
  EXPECT_EQ(o.unit, 2);
  o = parse_robotiq_uri("robotiq_3f_tcp://gripper.local:1502");
  EXPECT_EQ(o.port, 1502);
  o = parse_robotiq_uri("robotiq_3f_rtu:///dev/ttyUSB0");
  EXPECT_EQ(o.transport, RobotiqDriverOptions::Transport::kRtu);
  EXPECT_EQ(o.device, "/dev/ttyUSB0");
  EXPECT_EQ(o.slave, 9);
  EXPECT_EQ(o.baud, 115200);
  for (const char* bad : {"robotiq_3f_tcp://", "robotiq_3f_tcp://h:0", "robotiq_3f_tcp://h:99999", "robotiq_3f_tcp://h:x",
                          "robotiq_3f_rtu://ttyUSB0", "robotiq://h", "sim"})
    EXPECT_THROW(parse_robotiq_uri(bad), DriverError) << bad;
  EXPECT_THROW(RobotiqDriver(test::bundled("schunk_svh"), o), DriverError);  // not a Robotiq actuator layout
}

// Issue 22: a hand description whose Robotiq limits reach past the register byte would wrap (300 → 44
// counts, −10 → 246: nearly closed where open was asked), so such a model cannot drive the gripper.
TEST(RobotiqDriver, ActuatorLimitsOutsideTheRegisterByteAreRefused) {
  const RobotiqDriverOptions o = parse_robotiq_uri("robotiq_3f_tcp://127.0.0.1:1");
  for (auto [i, lo, hi] : {std::tuple{0, 0.0, 300.0}, std::tuple{3, -10.0, 255.0}}) {
    HandModel m = test::bundled("robotiq_3f");
    m.actuators[static_cast<size_t>(i)].min = lo;
    m.actuators[static_cast<size_t>(i)].max = hi;
    try {
      RobotiqDriver d(m, o);
      ADD_FAILURE() << "limits [" << lo << ", " << hi << "] accepted";
    } catch (const DriverError& e) {
      EXPECT_NE(std::string(e.what()).find(m.actuators[static_cast<size_t>(i)].name), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("[0, 255]"), std::string::npos) << e.what();
    }
  }
  HandModel wrong_unit = test::bundled("robotiq_3f");
  wrong_unit.actuators[0].unit = "rad";
  EXPECT_THROW(RobotiqDriver(wrong_unit, o), DriverError);
}

}  // namespace
}  // namespace telegrasp
