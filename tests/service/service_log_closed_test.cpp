// The service's session log, once it exists, is always closed with the summary (issue 22, cause 9):
// a stop requested before run() ends the run at start-up, a fault while bringing the hand up ends the
// log with a summary saying so before it is reported, and a service destroyed without run() still
// closes its log.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <fstream>

#include "support/test_paths.hpp"
#include "telegrasp/driver/hand_driver.hpp"
#include "telegrasp/runtime/service.hpp"
#include "telegrasp/session/session_log.hpp"

namespace telegrasp {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The log read to its end: header first, summary last (equal to the summary file). Returns the summary.
json closed_summary(const fs::path& session) {
  const SessionLog log = read_session(session);
  EXPECT_FALSE(log.truncated) << log.truncation;
  if (log.records.size() < 2) {
    ADD_FAILURE() << session << ": " << log.records.size() << " records";
    return {};
  }
  EXPECT_EQ(log.records.front()["k"], "header");
  EXPECT_EQ(log.records.back()["k"], "summary");
  std::ifstream in(session.string() + ".summary.json");
  EXPECT_EQ(json::parse(in, nullptr, false), log.records.back());
  return log.records.back();
}

ServiceConfig quick() {
  ServiceConfig c;
  c.duration_s = 1.0;
  return c;
}

TEST(ServiceLogClosed, AStopRequestedBeforeRunEndsTheRunAtStartUpWithTheSummary) {
  const fs::path dir = test::temp_dir("service_stop_early");
  RunControl control;
  TeleopService service(quick(), dir / "s.log", &control);
  control.stop = true;
  const json s = service.run();
  EXPECT_EQ(s["end"], "stop requested (signal) during start-up: the hand was not commanded");
  EXPECT_EQ(s["tick"]["ticks"], 0);
  EXPECT_EQ(closed_summary(dir / "s.log"), s);
  fs::remove_all(dir);
}

TEST(ServiceLogClosed, AnEstopRequestedBeforeRunIsLatchedAndTheHandNeverCommanded) {
  const fs::path dir = test::temp_dir("service_estop_early");
  RunControl control;
  TeleopService service(quick(), dir / "s.log", &control);
  control.estop = true;
  const json s = service.run();
  EXPECT_TRUE(s["safety"]["estop"].get<bool>());
  EXPECT_EQ(s["end"], "duration reached");
  const SessionLog log = read_session(dir / "s.log");
  json first;
  int ticks = 0;
  for (const json& r : log.records) {
    if (r["k"] != "tick") continue;
    if (first.is_null()) first = r["a"];
    ++ticks;
    EXPECT_EQ(r["a"], first) << "commanded after the e-stop";
  }
  EXPECT_GT(ticks, 500);
  fs::remove_all(dir);
}

TEST(ServiceLogClosed, AFaultBringingTheHandUpEndsTheLogWithTheSummaryBeforeItIsReported) {
  // A loopback port nothing listens on.
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&sa), sizeof sa), 0);
  socklen_t len = sizeof sa;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&sa), &len);
  ::close(fd);
  const fs::path dir = test::temp_dir("service_fault_early");
  ServiceConfig c = quick();
  c.gripper = "robotiq_3f_tcp://127.0.0.1:" + std::to_string(ntohs(sa.sin_port));
  TeleopService service(c, dir / "s.log");
  EXPECT_THROW((void)service.run(), DriverError);
  const json s = closed_summary(dir / "s.log");
  EXPECT_EQ(s["end"].get<std::string>().rfind("start-up fault: ", 0), 0u) << s["end"];
  EXPECT_NE(s["end"].get<std::string>().find("cannot connect"), std::string::npos) << s["end"];
  fs::remove_all(dir);
}

TEST(ServiceLogClosed, AServiceDestroyedWithoutRunStillClosesItsLog) {
  const fs::path dir = test::temp_dir("service_not_run");
  { TeleopService service(quick(), dir / "s.log"); }
  const json s = closed_summary(dir / "s.log");
  EXPECT_EQ(s["end"], "not run (the service was destroyed before run())");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace telegrasp
