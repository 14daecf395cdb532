// A Robotiq 3F over Modbus TCP named by host name (issue 22): libmodbus's TCP context takes an IPv4
// address only, so `localhost` (or any name) is resolved by the driver before it connects; a URI whose
// host is not a name or an address is refused by the parser, naming the part.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "support/robotiq_peer.hpp"
#include "support/test_paths.hpp"
#include "telegrasp/driver/robotiq_driver.hpp"

namespace telegrasp {
namespace {

TEST(RobotiqHost, LocalhostIsResolvedAndTheDriverConnectsToIt) {
  // localhost is a loopback address (127.0.0.0/8), whichever one this machine's /etc/hosts gives.
  EXPECT_EQ(resolve_robotiq_host("localhost").rfind("127.", 0), 0u) << resolve_robotiq_host("localhost");
  EXPECT_EQ(resolve_robotiq_host("127.0.0.1"), "127.0.0.1");
  test::RobotiqPeer peer;
  const RobotiqDriverOptions o = parse_robotiq_uri("robotiq_3f_tcp://localhost:" + std::to_string(peer.port()));
  EXPECT_EQ(o.host, "localhost");
  RobotiqDriver d(test::bundled("robotiq_3f"), o);
  ASSERT_NO_THROW(d.start());
  HandDriverState s;
  bool got = false;
  for (int i = 0; i < 2500 && !got; ++i) {  // up to 5 s on a loaded machine
    got = d.read_state(s);
    if (!got) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  EXPECT_TRUE(got);
  EXPECT_EQ(d.name(), "robotiq_3f_tcp://localhost:" + std::to_string(peer.port()));
  d.stop();
}

TEST(RobotiqHost, AHostThatIsNotANameOrAnAddressIsRefusedNamingIt) {
  for (const char* bad : {"robotiq_3f_tcp://a b", "robotiq_3f_tcp://host/path:502", "robotiq_3f_tcp://[::1]:502", "robotiq_3f_tcp://-x",
                          "robotiq_3f_tcp://:502"}) {
    try {
      (void)parse_robotiq_uri(bad);
      ADD_FAILURE() << bad << " accepted";
    } catch (const DriverError& e) {
      EXPECT_NE(std::string(e.what()).find("host:"), std::string::npos) << bad << " -> " << e.what();
    }
  }
}

}  // namespace
}  // namespace telegrasp
