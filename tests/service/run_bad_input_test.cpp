// `telegrasp run` on bad input (issue 22): the configuration, the gripper URI, the replayed recording.
// Each is refused before anything runs with exactly one `error:` line naming the file, the line and the
// field (or the command-line option), exit 2, and no session log left behind.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "support/cli_run.hpp"
#include "support/test_paths.hpp"
#include "telegrasp/runtime/service_config.hpp"

namespace telegrasp {
namespace {

namespace fs = std::filesystem;
using test::run_telegrasp;

int error_lines(const std::string& err) {
  int n = 0;
  std::istringstream in(err);
  for (std::string line; std::getline(in, line);) n += line.rfind("error:", 0) == 0;
  return n;
}

// Runs `run` with the configuration `yaml` (plus `extra` options) and expects it refused as bad input
// with one error line containing `expect`.
// `also`: a second part the line must contain (after a path the test does not spell).
void expect_refused(const std::string& yaml, const std::string& expect, const std::string& extra = "", const std::string& also = "") {
  const fs::path dir = test::temp_dir("run_bad_input");
  std::ofstream(dir / "cfg.yaml") << yaml;
  const fs::path session = dir / "s.log";
  const auto r =
      run_telegrasp("run --quiet --duration 1 --config " + (dir / "cfg.yaml").string() + " --session " + session.string() + " " + extra);
  EXPECT_EQ(r.code, 2) << yaml << extra << "\n" << r.err;
  EXPECT_EQ(error_lines(r.err), 1) << yaml << extra << "\n" << r.err;
  EXPECT_EQ(r.err.find("internal"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(expect), std::string::npos) << yaml << extra << "\n -> " << r.err << "\n expected: " << expect;
  EXPECT_NE(r.err.find(also), std::string::npos) << yaml << extra << "\n -> " << r.err << "\n expected: " << also;
  EXPECT_FALSE(fs::exists(session)) << yaml;
  fs::remove_all(dir);
}

// In-process: the message load_service_config throws for `yaml` (empty when it loads).
std::string config_error(const std::string& yaml) {
  const fs::path dir = test::temp_dir("run_config_error");
  std::ofstream(dir / "cfg.yaml") << yaml;
  std::string what;
  try {
    (void)load_service_config(dir / "cfg.yaml");
  } catch (const ConfigError& e) {
    what = e.what();
  }
  fs::remove_all(dir);
  return what;
}

TEST(RunBadInput, ConfigWithANonScalarKeyIsRefusedNamingItsLine) {
  expect_refused("rate_hz: 1000\n? [a, b]\n: 1\n", "cfg.yaml:2: (top level): a key that is a list; expected a plain name (one of: ");
  expect_refused("{x: 1}: 2\n", "cfg.yaml:1: (top level): a key that is a mapping; expected a plain name");
  expect_refused("operator:\n  device: simulated\n  ? {a: 1}\n  : 2\n",
                 "cfg.yaml:3: operator: a key that is a mapping; expected a plain name (one of: csv, device, gestures, seed, udp)");
  expect_refused("operator:\n  udp:\n    ? [1]\n    : 2\n", "cfg.yaml:3: operator.udp: a key that is a list; expected a plain name");
}

TEST(RunBadInput, ConfigWithADuplicateKeyIsRefusedNamingBothLines) {
  expect_refused("rate_hz: 1000\nmargin_m: 0.001\nrate_hz: 500\n",
                 "cfg.yaml:3: rate_hz: given twice (first at line 1); expected each key once");
  expect_refused("operator:\n  seed: 1\n  seed: 2\n", "cfg.yaml:3: operator.seed: given twice (first at line 2); expected each key once");
}

TEST(RunBadInput, ConfigFieldsOfTheWrongTypeOrNotFiniteAreRefusedNamingTheField) {
  expect_refused("margin_m: [1, 2]\n", "cfg.yaml:1: margin_m: expected a finite number, got a sequence");
  expect_refused("rate_hz: .nan\n", "cfg.yaml:1: rate_hz: expected a finite number, got '.nan'");
  expect_refused("\nduration_s: 1e999\n", "cfg.yaml:2: duration_s: expected a finite number, got '1e999'");
  expect_refused("stale_input_s: -.inf\n", "cfg.yaml:1: stale_input_s: expected a finite number");
  expect_refused("ik_iterations: 1.5\n", "cfg.yaml:1: ik_iterations: expected an integer, got '1.5'");
  expect_refused("feedback: maybe\n", "cfg.yaml:1: feedback: expected true or false, got 'maybe'");
  expect_refused("operator:\n  seed: -1\n", "cfg.yaml:2: operator.seed: expected a non-negative integer");
  expect_refused("hand: {a: 1}\n", "cfg.yaml:1: hand: expected a string, got a mapping");
  expect_refused("gripper:\n", "cfg.yaml:1: gripper: expected a string, got a null");
  expect_refused("sim: 3\n", "cfg.yaml:1: sim: expected a mapping, got '3'");
  expect_refused("operator: [simulated]\n", "cfg.yaml:1: operator: expected a mapping, got a sequence");
  expect_refused("rate_hz: 5\n", "cfg.yaml:1: rate_hz: expected 100 .. 4000 Hz");
  expect_refused("sim:\n  real_time_factor: 0\n", "cfg.yaml:2: sim.real_time_factor: expected 0.1 .. 10");
  expect_refused("mapper: telepathic\n", "cfg.yaml:1: mapper: expected contact_sphere, joint or pose, got 'telepathic'");
  expect_refused("- a\n- b\n", "cfg.yaml:1: (top level): expected a mapping of configuration fields, got a sequence");
  expect_refused("rate_hz: 1000\n---\nrate_hz: 500\n", "cfg.yaml:3: a second YAML document");
  expect_refused("ratehz: 1000\n", "cfg.yaml:1: (top level): unknown key 'ratehz'; expected one of: duration_s, feedback, gripper");
  // A value quoted in a message is a short printable excerpt, never the raw field.
  const std::string e = config_error("mapper: \"" + std::string(5000, 'x') + "\\x01\"\n");
  EXPECT_NE(e.find("cfg.yaml:1: mapper:"), std::string::npos) << e;
  EXPECT_LT(e.size(), 300u) << e;
  // A YAML syntax error naming a binary byte prints it escaped.
  const std::string b = config_error("rate_hz: \"\\\xff\"\n");
  EXPECT_NE(b.find("cfg.yaml:1: "), std::string::npos) << b;
  EXPECT_NE(b.find("\\xff"), std::string::npos) << b;
  EXPECT_EQ(b.find('\xff'), std::string::npos) << b;
  // Subnormal numbers are numbers.
  EXPECT_EQ(config_error("margin_m: 1e-310\n"), "");
}

TEST(RunBadInput, ConfigWithAnUnknownHandNamesTheFileLineAndField) {
  expect_refused("rate_hz: 1000\nhand: no_such_hand\n", "cfg.yaml:2: hand: 'no_such_hand' is not a bundled hand (expected one of");
  expect_refused("hand: /no/such/hand.yaml\n", "cfg.yaml:1: hand: '/no/such/hand.yaml': no such file");
  expect_refused("", "--robot: 'no_such_hand' is not a bundled hand", "--robot no_such_hand");
}

TEST(RunBadInput, ConfigWithABadUdpAddressNamesTheFileLineAndField) {
  const std::string head = "operator:\n  device: udp\n  udp:\n    key_file: /dev/null\n";
  expect_refused(head + "    bind: not-an-address\n", "cfg.yaml:5: operator.udp.bind: 'not-an-address' is not a dotted IPv4 address");
  expect_refused(head + "    bind: 10.1.2.3\n", "cfg.yaml:5: operator.udp.bind: '10.1.2.3' is not a loopback address");
  expect_refused(head + "    peer: example\n    peer_port: 9\n", "cfg.yaml:5: operator.udp.peer: 'example' is not a dotted IPv4 address");
  expect_refused(head + "    peer: 127.0.0.1\n", "operator.udp.peer_port: expected 1 .. 65535 with operator.udp.peer '127.0.0.1'");
  expect_refused(head + "    port: 70000\n", "cfg.yaml:5: operator.udp.port: expected 1 .. 65535");
  expect_refused("operator:\n  device: udp\n", "operator.udp.key_file: expected the pre-shared key file");
}

TEST(RunBadInput, UdpKeyFileThatCannotBeUsedNamesTheField) {
  const fs::path dir = test::temp_dir("run_bad_key");
  const std::string head = "operator:\n  device: udp\n  udp:\n    key_file: " + (dir / "key").string() + "\n";
  expect_refused(head, "cfg.yaml:4: operator.udp.key_file: '" + (dir / "key").string() + "': cannot read key file");
  std::ofstream(dir / "key") << std::string(64, 'a');
  fs::permissions(dir / "key", fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  expect_refused(head, "cfg.yaml:4: operator.udp.key_file: '" + (dir / "key").string() + "': key file is accessible by group or others");
  fs::remove_all(dir);
}

TEST(RunBadInput, MalformedGripperUriIsBadInputNamingTheField) {
  for (const std::string uri : {"robotiq_3f_tcp://127.0.0.1:0", "robotiq_3f_tcp://127.0.0.1:99999", "robotiq_3f_tcp://127.0.0.1:x",
                                "http://127.0.0.1", "robotiq_3f_tcp://", "robotiq_3f_tcp://:502", "robotiq_3f_tcp://a b:502",
                                "robotiq_3f_tcp://host/path", "garbage", "", "robotiq_3f_rtu://ttyUSB0", "schunk_svh://"}) {
    expect_refused("gripper: \"" + uri + "\"\n", "cfg.yaml:1: gripper: ");
    expect_refused("", "--gripper: ", "--gripper '" + uri + "'");
  }
  // The same URIs are bad input for `driver` too (one parser).
  const auto d = run_telegrasp("driver --gripper robotiq_3f_tcp://127.0.0.1:0");
  EXPECT_EQ(d.code, 2) << d.err;
}

TEST(RunBadInput, SimGripperWithAnUnknownArgumentIsRefused) {
  expect_refused("gripper: sim://garbage\n", "cfg.yaml:1: gripper: 'sim://garbage': unknown simulated hand 'garbage'");
  expect_refused("gripper: \"sim://\"\n", "cfg.yaml:1: gripper: 'sim://': unknown simulated hand ''");
  expect_refused("", "--gripper: 'sim:garbage'", "--gripper sim:garbage");
}

TEST(RunBadInput, SimGripperForAnotherHandThanTheConfiguredOneIsRefusedNamingBothFields) {
  expect_refused("hand: robotiq_3f\ngripper: sim://schunk_svh\n",
                 "cfg.yaml:2: gripper: 'sim://schunk_svh' simulates schunk_svh, but hand (", "", "cfg.yaml:1) is 'robotiq_3f'");
  expect_refused("gripper: sim://schunk_svh\n", "cfg.yaml:1: gripper: 'sim://schunk_svh' simulates schunk_svh, but hand (the default)");
  expect_refused("hand: schunk_svh\n", "--gripper: 'sim://robotiq_3f' simulates robotiq_3f, but hand (", "--gripper sim://robotiq_3f",
                 "cfg.yaml:1) is 'schunk_svh'");
  expect_refused("hand: schunk_svh\ngripper: robotiq_3f_tcp://127.0.0.1\n",
                 "cfg.yaml:2: gripper: 'robotiq_3f_tcp://127.0.0.1' is a robotiq_3f, but hand (", "", "cfg.yaml:1) is 'schunk_svh'");
  expect_refused(
      "", "simulates the bundled robotiq_3f, but --robot is the description",
      "--robot " + (fs::path(TELEGRASP_TEST_ROBOTS_DIR) / "robotiq_3f" / "actuation.yaml").string() + " --gripper sim://robotiq_3f");
  // The matching forms load.
  EXPECT_EQ(config_error("hand: schunk_svh\ngripper: sim://schunk_svh\n"), "");
  EXPECT_EQ(config_error("hand: schunk_svh\ngripper: sim\n"), "");
  EXPECT_EQ(config_error("gripper: sim://robotiq_3f\n"), "");
}

// ---- the replayed recording (operator.device: csv) ----

const char* kHeader = "t,thumb_x,thumb_y,thumb_z,index_x,index_y,index_z,middle_x,middle_y,middle_z\n";
std::string row(double t) {
  std::ostringstream s;
  s << t << ",0.02,0.01,0.05,0.03,-0.02,0.09,0.0,-0.02,0.1\n";
  return s.str();
}

// The configuration replaying `csv` (written unless null).
std::string replaying(const fs::path& dir, const char* csv) {
  if (csv) std::ofstream(dir / "rec.csv") << csv;
  return "operator:\n  device: csv\n  csv: " + (dir / "rec.csv").string() + "\n";
}

TEST(RunBadInput, ReplayRecordingMissingEmptyOrNotIncreasingIsBadInput) {
  const fs::path dir = test::temp_dir("run_bad_csv");
  fs::remove(dir / "rec.csv");
  expect_refused(replaying(dir, nullptr), "cfg.yaml:3: operator.csv: '" + (dir / "rec.csv").string() + "': no such file");
  expect_refused(replaying(dir, ""), "rec.csv: empty file");
  expect_refused(replaying(dir, kHeader), "rec.csv: no data rows after the header");
  const std::string back = std::string(kHeader) + row(0.0) + row(0.001) + row(0.0005);
  expect_refused(replaying(dir, back.c_str()), "rec.csv:4: time 0.0005 s is not after 0.001 s (line 3): column 't' must increase");
  const std::string same = std::string(kHeader) + row(0.0) + row(0.0);
  expect_refused(replaying(dir, same.c_str()), "rec.csv:3: time 0 s is not after 0 s (line 2): column 't'");
  const std::string nan = std::string(kHeader) + row(0.0) + "nan,0,0,0,0,0,0,0,0,0\n";
  expect_refused(replaying(dir, nan.c_str()), "rec.csv:3: time is not a finite number (column 't'");
  const std::string text = std::string(kHeader) + "0,zero,0,0,0,0,0,0,0,0\n";
  expect_refused(replaying(dir, text.c_str()), "rec.csv:2: column 'thumb_x': 'zero' is not a number");
  fs::remove(dir / "rec.csv");
  fs::create_directory(dir / "rec.csv");
  expect_refused(replaying(dir, nullptr), "cfg.yaml:3: operator.csv: '" + (dir / "rec.csv").string() + "' is a directory");
}

TEST(RunBadInput, ReplayRecordingWithAGapLongerThanTheMaximumIsRefusedNamingTheLine) {
  const fs::path dir = test::temp_dir("run_csv_gap");
  const std::string gap = std::string(kHeader) + row(0.0) + row(0.001) + row(1e6);
  expect_refused(replaying(dir, gap.c_str()) + "duration_s: 0\n",
                 "rec.csv:4: column 't': 1e+06 s is 1e+06 s after the previous sample (expected at most 60 s between samples)");
}

}  // namespace
}  // namespace telegrasp
