// `telegrasp run` end to end: the embedded default (shortened) detects the scripted grasps and plans
// the mode transitions with the simulated Robotiq; stale input freezes then halts the hand; SIGINT ends
// the run cleanly with a complete log; SIGUSR1 is the e-stop; bad configurations name file, line and field.
#include <gtest/gtest.h>

#include <algorithm>

#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "support/cli_run.hpp"
#include "support/robotiq_peer.hpp"
#include "support/test_paths.hpp"
#include "telegrasp/model/loader.hpp"
#include "telegrasp/operator/operator_csv.hpp"
#include "telegrasp/operator/simulated_operator.hpp"

namespace telegrasp {
namespace {

using nlohmann::json;
using test::run_telegrasp;

std::vector<json> read_log(const std::filesystem::path& p) {
  std::vector<json> out;
  std::ifstream in(p);
  std::string line;
  while (std::getline(in, line)) out.push_back(json::parse(line.substr(9)));
  return out;
}

TEST(RunCli, TheEmbeddedDefaultDetectsGraspsAndSwitchesModesSafely) {
  const auto dir = test::temp_dir("run_default");
  const auto session = dir / "s.log";
  const auto r = run_telegrasp("run --duration 14 --quiet --json --session " + session.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const json s = json::parse(r.out);
  EXPECT_GE(s["grasps"]["scripted"].get<int>(), 3);
  EXPECT_GE(s["grasps"]["matched"].get<int>(), s["grasps"]["scripted"].get<int>() - 1) << s.dump();
  EXPECT_GE(s["mode_switches"].get<int>(), 2);
  EXPECT_GE(s["transitions"]["planned"].get<int>(), 2);
  EXPECT_GT(s["min_clearance_m"].get<double>(), 0.0);
  EXPECT_GE(s["holds"]["validated"].get<int>(), 1);
  EXPECT_EQ(s["log_records_dropped"].get<int>(), 0);
  EXPECT_GE(s["tick"]["ticks"].get<int>(), 13000);
  // The log: header first, summary last, one tick record per tick; every command within the limits.
  const auto log = read_log(session);
  ASSERT_GT(log.size(), 14000u);
  EXPECT_EQ(log.front()["k"], "header");
  EXPECT_EQ(log.back()["k"], "summary");
  const HandModel m = test::bundled("robotiq_3f");
  long ticks = 0, plans = 0;
  for (const json& j : log) {
    if (j["k"] == "plan") ++plans;
    if (j["k"] != "tick") continue;
    ++ticks;
    const auto a = j["a"].get<std::vector<double>>();
    ASSERT_EQ(a.size(), 4u);
    for (int i = 0; i < 4; ++i) {
      EXPECT_GE(a[static_cast<size_t>(i)], m.actuators[static_cast<size_t>(i)].min);
      EXPECT_LE(a[static_cast<size_t>(i)], m.actuators[static_cast<size_t>(i)].max);
    }
  }
  EXPECT_EQ(ticks, s["tick"]["ticks"].get<long>());
  EXPECT_GE(plans, s["transitions"]["planned"].get<long>());
  EXPECT_TRUE(std::filesystem::exists(session.string() + ".summary.json"));
  // The independent offline re-check of the same session finds nothing.
  const auto v = run_telegrasp("validate " + session.string() + " --json --report " + (dir / "report.html").string());
  ASSERT_EQ(v.code, 0) << v.err;
  const json j = json::parse(v.out);
  EXPECT_EQ(j["commands"].get<long>(), ticks);
  EXPECT_EQ(j["collisions"].get<long>(), 0);
  EXPECT_EQ(j["limit_violations"].get<long>(), 0);
  EXPECT_EQ(j["discontinuities"].get<long>(), 0) << v.out.substr(0, 2000);
  EXPECT_FALSE(j["truncated"].get<bool>());
  EXPECT_GE(j["transitions"].get<long>(), 1);
  EXPECT_TRUE(std::filesystem::exists(dir / "report.html"));
}

TEST(RunCli, StaleInputFreezesThenHalts) {
  // A recording that stops after 2 s while the run goes on to 3.5 s.
  const auto dir = test::temp_dir("run_stale");
  const HandModel human = test::bundled("human_hand");
  Rng rng(3);
  SimulatedOperator op(human, OperatorProfile::draw(3), SimulatedOperator::balanced_script(4, rng));
  std::vector<OperatorSample> all = op.generate(), first;
  for (const auto& s : all)
    if (s.t <= 2.0) first.push_back(s);
  write_operator_csv(dir / "short.csv", first, true);
  std::ofstream(dir / "cfg.yaml") << "operator:\n  device: csv\n  csv: " << (dir / "short.csv").string() << "\nduration_s: 3.5\n";
  const auto session = dir / "s.log";
  const auto r = run_telegrasp("run --quiet --json --config " + (dir / "cfg.yaml").string() + " --session " + session.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const json s = json::parse(r.out);
  EXPECT_EQ(s["safety"]["stale_input_events"].get<int>(), 1);
  EXPECT_EQ(s["safety"]["halts"].get<int>(), 1);
  // After the freeze the command never changes.
  double t_stale = -1;
  std::vector<double> frozen;
  int changed = 0;
  for (const json& j : read_log(session)) {
    if (j["k"] == "event" && j["what"] == "stale_input") t_stale = j["t"].get<double>();
    if (j["k"] != "tick" || t_stale < 0 || j["t"].get<double>() < t_stale) continue;
    const auto a = j["a"].get<std::vector<double>>();
    if (frozen.empty()) frozen = a;
    changed += a != frozen;
    EXPECT_TRUE(j["state"] == "frozen" || j["state"] == "halted") << j.dump();
  }
  EXPECT_GT(t_stale, 2.0);
  EXPECT_LT(t_stale, 2.2);
  EXPECT_EQ(changed, 0);
}

TEST(RunCli, SigintStopsCleanlyAndSigusr1IsTheEstop) {
  const auto dir = test::temp_dir("run_signals");
  const auto session = dir / "s.log";
  // SIGUSR1 at ~3 s, SIGINT at ~5 s, in a run that would last 60 s.
  const auto out = dir / "summary.json";
  const auto r = run_telegrasp("run --quiet --json --duration 60 --session " + session.string() + " > " + out.string() +
                               " & p=$!; sleep 4; kill -USR1 $p; sleep 1.5; kill -INT $p; wait $p");
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(out);
  const json s = json::parse(in);
  EXPECT_EQ(s["end"], "stop requested (signal)");
  EXPECT_TRUE(s["safety"]["estop"].get<bool>());
  EXPECT_LT(s["duration_s"].get<double>(), 20.0);
  const auto log = read_log(session);
  EXPECT_EQ(log.back()["k"], "summary");  // complete, nothing torn
  double t_estop = -1;
  std::vector<double> held;
  int changed = 0;
  for (const json& j : log) {
    if (j["k"] == "event" && j["what"] == "estop") t_estop = j["t"].get<double>();
    if (j["k"] != "tick" || t_estop < 0) continue;
    const auto a = j["a"].get<std::vector<double>>();
    if (held.empty()) held = a;
    changed += a != held;
  }
  EXPECT_GT(t_estop, 0.0);
  EXPECT_EQ(changed, 0);
}

// The service with the real Robotiq driver against the Modbus peer: activation, the fingers follow the
// operator through individual control at the device's rate; when the gripper goes silent the service
// halts commanding (a driver fault), still ends with its log and summary, and exits 1 (a device fault
// stopped commanding) with one error line.
TEST(RunCli, DrivesARobotiqOverModbusAndHaltsWhenItsLinkIsLost) {
  test::RobotiqPeer peer;
  const auto dir = test::temp_dir("run_robotiq");
  std::ofstream(dir / "cfg.yaml") << "gripper: " << peer.uri() << "\nduration_s: 7\n";
  std::thread silence([&] {
    std::this_thread::sleep_for(std::chrono::seconds(5));
    peer.set_silent(true);
  });
  const auto r = run_telegrasp("run --quiet --json --config " + (dir / "cfg.yaml").string() + " --session " + (dir / "s.log").string());
  silence.join();
  ASSERT_EQ(r.code, 1) << r.err;
  EXPECT_EQ(r.err.rfind("error: the hand's driver reported a fault", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  const json s = json::parse(r.out);
  EXPECT_TRUE(s.contains("fault")) << s.dump();
  EXPECT_TRUE(peer.status().activated);
  EXPECT_TRUE(peer.last_command().individual_fingers && peer.last_command().individual_scissor);
  EXPECT_GT(peer.writes(), 200u);          // ~100 Hz for the seconds before the silence
  EXPECT_GT(peer.max_requested()[0], 20);  // finger A closed with the operator
  EXPECT_GE(s["driver_fault_events"].get<int>(), 1) << s.dump();
  bool lost = false;
  for (const auto& f : s["driver_faults"]) lost |= f.get<std::string>().find("link lost") != std::string::npos;
  EXPECT_TRUE(lost) << s.dump();
}

TEST(RunCli, BadConfigurationsNameTheFileLineAndField) {
  const auto dir = test::temp_dir("run_config");
  struct Case {
    const char* yaml;
    const char* expect;
  } cases[] = {
      {"rate_hz: 5\n", "rate_hz"},
      {"ratehz: 1000\n", "cfg.yaml:1: (top level): unknown key 'ratehz'; expected one of: "},
      {"operator:\n  device: telepathy\n", "operator.device"},
      {"operator:\n  device: csv\n", "operator.csv"},
      {"operator:\n  bogus: 1\n", "cfg.yaml:2: operator: unknown key 'bogus'; expected one of: csv, device, gestures, seed, udp"},
      {"margin_m: [1, 2]\n", "margin_m: expected a finite number, got a sequence"},
      {"gripper: ftp://x\n", "gripper"},
      {"hand: no_such_hand\n", "no_such_hand"},
      {"rate_hz: [\n", "cfg.yaml:"},
  };
  for (const Case& c : cases) {
    std::ofstream(dir / "cfg.yaml") << c.yaml;
    const auto r = run_telegrasp("run --quiet --config " + (dir / "cfg.yaml").string() + " --session " + (dir / "s.log").string());
    EXPECT_EQ(r.code, 2) << c.yaml << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.yaml << " -> " << r.err;
  }
  EXPECT_EQ(run_telegrasp("run --config /no/such/file.yaml").code, 2);
  // An existing session log is never overwritten.
  std::ofstream(dir / "old.log") << "precious\n";
  const auto o = run_telegrasp("run --quiet --duration 1 --session " + (dir / "old.log").string());
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("already exists"), std::string::npos) << o.err;
  std::ifstream old(dir / "old.log");
  std::string content;
  std::getline(old, content);
  EXPECT_EQ(content, "precious");
  // An unwritable session path is an error before anything runs.
  const auto r = run_telegrasp("run --quiet --duration 1 --session /no/such/dir/s.log");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("/no/such/dir/s.log"), std::string::npos) << r.err;
}

// Issue 16: a session of a hand given as a URDF records that .urdf path in its header; validate read it
// as an actuation YAML file and refused every such session (exit 2).
TEST(RunCli, ASessionOfAHandGivenAsAUrdfValidates) {
  const auto dir = test::temp_dir("run_urdf_hand");
  for (const char* f : {"robotiq_3f.urdf", "actuation.yaml"}) std::filesystem::copy_file(test::robots_dir() / "robotiq_3f" / f, dir / f);
  const auto session = dir / "s.log";
  const auto r =
      run_telegrasp("run --quiet --duration 0.5 --robot " + (dir / "robotiq_3f.urdf").string() + " --session " + session.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto v = run_telegrasp("validate " + session.string() + " --json");
  EXPECT_EQ(v.code, 0) << v.err;
  const json j = json::parse(v.out);
  EXPECT_EQ(j["hand"], "robotiq_3f");
  EXPECT_GT(j["ticks"].get<int>(), 100);
  EXPECT_EQ(j["problems"], 0) << v.out;
}

}  // namespace
}  // namespace telegrasp
