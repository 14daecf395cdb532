// `telegrasp driver` end to end against a Robotiq Modbus peer the test starts on loopback, and the
// simulated gripper: activation, a commanded position reached and held, mode changes refused with a
// closed hand, exit codes 0 / 1 / 2.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/cli_run.hpp"
#include "support/robotiq_peer.hpp"

namespace telegrasp {
namespace {

using nlohmann::json;
using test::RobotiqPeer;
using test::run_telegrasp;

TEST(DriverCli, ActivatesCommandsAndLeavesTheRobotiqHolding) {
  for (auto transport : {RobotiqPeer::Transport::kTcp, RobotiqPeer::Transport::kRtu}) {
    RobotiqPeer peer(transport);
    const auto r = run_telegrasp("driver --gripper " + peer.uri() + " --activate --actuators 100,150,200,137 --json");
    ASSERT_EQ(r.code, 0) << r.out << r.err;
    const json j = json::parse(r.out);
    EXPECT_TRUE(j["reached"].get<bool>());
    EXPECT_EQ(j["actuators"]["finger_b"].get<double>(), 150.0);
    EXPECT_EQ(j["status"]["gIMC"].get<int>(), 3);
    EXPECT_GT(j["cycle_rate_hz"].get<double>(), transport == RobotiqPeer::Transport::kTcp ? 80.0 : 160.0) << r.out;
    // No release, no deactivation: the gripper is still activated and holding the position.
    const auto st = peer.status();
    EXPECT_TRUE(st.activated);
    EXPECT_EQ(st.position[1], 150);
    EXPECT_TRUE(peer.last_command().activate);
    EXPECT_EQ(peer.last_command().position[2], 200);
  }
}

TEST(DriverCli, StoppedOnContactCountsAsReached) {
  RobotiqPeer peer;
  peer.set_obstacle(0, 90);
  const auto r = run_telegrasp("driver --gripper " + peer.uri() + " --activate --actuators 200,0,0,137 --json");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const json j = json::parse(r.out);
  EXPECT_TRUE(j["stopped_on_contact"].get<bool>());
  EXPECT_NEAR(j["actuators"]["finger_a"].get<double>(), 90.0, 1.0);
}

TEST(DriverCli, DeviceRefusalsAndFaultsExitOne) {
  RobotiqPeer peer;
  // Not activated: a position cannot be commanded.
  auto r = run_telegrasp("driver --gripper " + peer.uri() + " --actuators 10,10,10,137 --json");
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("--activate"), std::string::npos) << r.err;
  // A closed hand: the firmware mode change is refused.
  r = run_telegrasp("driver --gripper " + peer.uri() + " --activate --actuators 120,120,120,137");
  ASSERT_EQ(r.code, 0) << r.err;
  r = run_telegrasp("driver --gripper " + peer.uri() + " --mode pinch --json");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("not open"), std::string::npos) << r.err;
  // A fault while moving.
  peer.inject_fault(0x0D);
  r = run_telegrasp("driver --gripper " + peer.uri() + " --actuators 0,0,0,137 --timeout 2 --json");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("activation fault"), std::string::npos) << r.out;
  // Nothing listening.
  r = run_telegrasp("driver --gripper robotiq_3f_tcp://127.0.0.1:1 --json");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("cannot connect"), std::string::npos) << r.err;
}

TEST(DriverCli, BadInputExitsTwo) {
  for (const char* args :
       {"driver", "driver --gripper bogus://x", "driver --gripper sim --actuators 1,2", "driver --gripper sim --actuators 300,0,0,0",
        "driver --gripper sim --mode pinch", "driver --gripper robotiq_3f_tcp://h:0", "driver --gripper robotiq_3f_tcp://h --home",
        "driver --gripper sim --timeout -1", "driver --gripper schunk_svh://ttyUSB0",
        "driver --gripper schunk_svh:///dev/null --activate"}) {
    const auto r = run_telegrasp(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find("error:"), std::string::npos) << args;
  }
}

// A self-colliding position is refused before anything moves: the SVH's fully curled fingers into a
// fully opposed thumb, and the Robotiq's B and C crossed by the scissor (both found with `telegrasp check`).
TEST(DriverCli, ASelfCollidingPositionIsRefused) {
  const auto probe = run_telegrasp("check --robot schunk_svh --actuators 0.97,0.98,1.33,0.79,1.33,0.79,0.98,0.98,0 --json");
  ASSERT_EQ(probe.code, 0) << probe.err;
  ASSERT_TRUE(json::parse(probe.out)["collision"].get<bool>()) << probe.out;
  const auto r = run_telegrasp("driver --gripper sim://schunk_svh --actuators 0.97,0.98,1.33,0.79,1.33,0.79,0.98,0.98,0 --json");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.err.find("into each other"), std::string::npos) << r.err;
  RobotiqPeer peer;
  const auto q = run_telegrasp("driver --gripper " + peer.uri() + " --activate --actuators 100,150,200,180");
  EXPECT_EQ(q.code, 2) << q.err;
  EXPECT_EQ(peer.max_requested()[1], 0);  // nothing was commanded
}

TEST(DriverCli, TheSimulatedGripperReachesAPosition) {
  const auto r = run_telegrasp("driver --gripper sim --activate --home --actuators 80,80,80,137 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_TRUE(j["reached"].get<bool>());
  EXPECT_NEAR(j["actuators"]["finger_a"].get<double>(), 80.0, 2.0);
}

}  // namespace
}  // namespace telegrasp
