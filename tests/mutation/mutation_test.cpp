// The mutation suite (issue 22): for every input format a seeded generator applies structured
// mutations and each mutant is run through the command that reads it — in a forked child through
// run_cli (thousands of cases) and through the binary (a few hundred). For each case: no signal, no
// hang, the inputs unchanged; exit 2 with exactly one stderr line, `error: ...`, naming the file (at most 1 KiB
// and printable), or the statuses that mean the command ran; a neutral mutant (CRLF, BOM, reordered
// elements, ignored extensions) gives the unmutated input's status and output.
// TELEGRASP_MUTATION_SCALE multiplies the case counts (`ctest -L full` runs 10x).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "mutation/case_runner.hpp"
#include "mutation/mutators.hpp"
#include "support/cli_run.hpp"
#include "support/test_paths.hpp"

namespace telegrasp::test {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
void write(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

int scale() {
  const char* s = std::getenv("TELEGRASP_MUTATION_SCALE");
  return s ? std::max(1, std::atoi(s)) : 1;
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  if (from.empty()) return s;
  for (size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) s.replace(at, from.size(), to);
  return s;
}

// stdout for comparison: each line that is a JSON document without the ignored keys (at any depth).
std::string comparable(const std::string& out, const std::set<std::string>& ignore) {
  std::function<void(nlohmann::json&)> strip = [&](nlohmann::json& j) {
    if (j.is_object()) {
      for (const auto& k : ignore) j.erase(k);
      for (auto& [k, v] : j.items()) strip(v);
    } else if (j.is_array()) {
      for (auto& v : j) strip(v);
    }
  };
  if (ignore.empty()) return out;
  const auto whole = nlohmann::json::parse(out, nullptr, false);
  if (!whole.is_discarded()) {
    nlohmann::json j = whole;
    strip(j);
    return j.dump();
  }
  std::string result;
  std::istringstream in(out);
  for (std::string l; std::getline(in, l);) {
    auto j = nlohmann::json::parse(l, nullptr, false);
    if (j.is_discarded()) {
      result += l + "\n";
    } else {
      strip(j);
      result += j.dump() + "\n";
    }
  }
  return result;
}

std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) out.push_back(l);
  return out;
}

/// One input format and the command that reads it.
struct Suite {
  std::string format;                             ///< for messages
  std::string file;                               ///< the mutated file's name in the case's input directory
  std::map<std::string, std::string> companions;  ///< other inputs written beside it (name → content)
  std::function<std::vector<std::string>(const fs::path& in, const fs::path& out)> args;
  std::set<int> ran{0};               ///< statuses meaning the command ran (validate: 0 and 3)
  bool compare_output = true;         ///< neutral mutants give the same stdout
  std::set<std::string> ignore_keys;  ///< JSON keys left out of that comparison (timings, counts of records)
  double limit_s = 30.0;
};

struct Tally {
  std::map<int, int> by_code;
  std::vector<std::string> failures;
};

void check_case(const Suite& s, const Mutant& m, const CaseOutcome& o, const CaseOutcome& base, const fs::path& in, const fs::path& out,
                const fs::path& base_in, const fs::path& base_out, const std::map<std::string, std::string>& inputs, Tally& t) {
  std::ostringstream why;
  auto fail = [&](const std::string& what) { why << (why.tellp() ? "; " : "") << what; };
  const std::string err = replace_all(replace_all(o.err, in.string(), "<in>"), out.string(), "<out>");
  if (o.timed_out) fail("did not finish in " + std::to_string(static_cast<int>(s.limit_s)) + " s (a hang)");
  else if (o.signal) fail("killed by signal " + std::to_string(o.signal));
  ++t.by_code[o.signal ? -o.signal : o.code];
  for (const auto& [name, content] : inputs)
    if (read(in / name) != content) fail("input " + name + " was changed");
  const auto errs = lines_of(o.err);
  int error_lines = 0;
  for (const auto& l : errs) error_lines += l.rfind("error:", 0) == 0;
  if (!o.signal && !o.timed_out) {
    if (m.neutral) {
      if (o.code != base.code)
        fail("neutral, but status " + std::to_string(o.code) + " where the unmutated input gives " + std::to_string(base.code));
      else if (s.compare_output) {
        const std::string a = replace_all(replace_all(o.out, in.string(), "<in>"), out.string(), "<out>");
        const std::string b = replace_all(replace_all(base.out, base_in.string(), "<in>"), base_out.string(), "<out>");
        if (comparable(a, s.ignore_keys) != comparable(b, s.ignore_keys))
          fail("neutral, but the output differs from the unmutated input's");
      }
    } else if (!m.allowed.count(o.code)) {
      std::string allowed;
      for (int c : m.allowed) allowed += (allowed.empty() ? "" : "/") + std::to_string(c);
      fail("status " + std::to_string(o.code) + ", expected " + allowed);
    }
    if (o.code == 2) {
      if (errs.size() != 1 || error_lines != 1) {
        fail("exit 2 with " + std::to_string(errs.size()) + " stderr lines (" + std::to_string(error_lines) +
             " 'error:'), expected exactly one 'error:' line");
      }
      if (!errs.empty()) {
        const std::string& e = errs.front();
        bool names_input = false;
        for (const auto& [name, content] : inputs) names_input = names_input || e.find(name) != std::string::npos;
        if (!names_input) fail("the error does not name the file");
        if (e.size() > 1024) fail("the error line is " + std::to_string(e.size()) + " characters");
        for (char c : e)
          if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) {
            fail("the error line holds unprintable bytes");
            break;
          }
      }
    } else if (s.ran.count(o.code) && error_lines > 0) {
      fail("status " + std::to_string(o.code) + " but an 'error:' line");
    }
  }
  if (why.tellp()) {
    std::string first = errs.empty() ? "(no stderr)" : replace_all(errs.front(), in.string(), "<in>");
    if (first.size() > 300) first = first.substr(0, 300) + "...";
    t.failures.push_back(s.format + ": " + m.name + ": " + why.str() + "\n      stderr: " + first + "\n      case: " + in.string());
  }
}

/// Runs the unmutated input and every mutant; expects every case to pass. Failing cases' directories
/// are kept (named in the failure) to reproduce them.
void run_suite(const Suite& s, const std::string& base_text, const std::vector<Mutant>& mutants, CaseMode mode) {
  const fs::path root = temp_dir("mutation_" + s.format + (mode == CaseMode::kBinary ? "_bin" : ""));
  std::vector<CaseCommand> cmds;
  std::vector<std::map<std::string, std::string>> inputs;
  auto prepare = [&](const std::string& name, const std::string& text) {
    const fs::path in = root / name / "in", out = root / name / "out";
    fs::create_directories(in);
    fs::create_directories(out);
    std::map<std::string, std::string> files = s.companions;
    files[s.file] = text;
    for (const auto& [f, content] : files) write(in / f, content);
    inputs.push_back(files);
    cmds.push_back({s.args(in, out), out.string()});
  };
  prepare("base", base_text);
  for (size_t i = 0; i < mutants.size(); ++i) prepare("case" + std::to_string(i), mutants[i].text);
  const auto outcomes = run_cases(cmds, mode, 2, s.limit_s);
  const CaseOutcome& base = outcomes[0];
  ASSERT_TRUE(s.ran.count(base.code) && base.code == *s.ran.begin())
      << s.format << ": the unmutated input gives status " << base.code << " (signal " << base.signal << "): " << base.err;
  Tally t;
  for (size_t i = 0; i < mutants.size(); ++i) {
    const fs::path in = root / ("case" + std::to_string(i)) / "in", out = root / ("case" + std::to_string(i)) / "out";
    const size_t before = t.failures.size();
    check_case(s, mutants[i], outcomes[i + 1], base, in, out, root / "base" / "in", root / "base" / "out", inputs[i + 1], t);
    if (t.failures.size() == before) fs::remove_all(root / ("case" + std::to_string(i)));
  }
  std::ostringstream summary;
  summary << s.format << (mode == CaseMode::kBinary ? " (binary)" : " (in-process)") << ": " << mutants.size() << " mutants;";
  std::vector<double> times;
  for (size_t i = 1; i < outcomes.size(); ++i) times.push_back(outcomes[i].seconds);
  std::sort(times.begin(), times.end());
  auto at = [&](double q) { return times.empty() ? 0.0 : 1e3 * times[static_cast<size_t>(q * static_cast<double>(times.size() - 1))]; };
  summary << " case time p50 " << static_cast<int>(at(0.5)) << " ms, p99 " << static_cast<int>(at(0.99)) << " ms, max "
          << static_cast<int>(at(1.0)) << " ms;";
  for (const auto& [code, n] : t.by_code)
    summary << " " << (code < 0 ? "signal " + std::to_string(-code) : "exit " + std::to_string(code)) << " x" << n;
  std::cout << summary.str() << "\n";
  std::ostringstream f;
  for (size_t i = 0; i < t.failures.size() && i < 40; ++i) f << "  " << t.failures[i] << "\n";
  EXPECT_TRUE(t.failures.empty()) << t.failures.size() << " of " << mutants.size() << " cases failed:\n" << f.str();
  if (t.failures.empty()) fs::remove_all(root);
}

std::vector<Mutant> concat(std::vector<Mutant> a, const std::vector<Mutant>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// n of v spread over it (structured and byte-level mutants alike).
std::vector<Mutant> take(const std::vector<Mutant>& v, size_t n) {
  std::vector<Mutant> out;
  for (size_t i = 0; i < n && i < v.size(); ++i) out.push_back(v[i * v.size() / std::min(n, v.size())]);
  return out;
}

// ---- the formats --------------------------------------------------------------------------------

fs::path robot_file(const std::string& hand, const std::string& file) { return fs::path(TELEGRASP_TEST_ROBOTS_DIR) / hand / file; }

Suite urdf_suite(const std::string& hand) {
  Suite s;
  s.format = hand + "_urdf";
  s.file = hand + ".urdf";
  s.companions["actuation.yaml"] = read(robot_file(hand, "actuation.yaml"));
  s.args = [file = s.file](const fs::path& in, const fs::path&) {
    return std::vector<std::string>{"check", "--robot", (in / file).string(), "--json"};
  };
  return s;
}
std::vector<Mutant> urdf_cases(const std::string& hand, int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const std::string base = xml_base(read(robot_file(hand, hand + ".urdf")));
  TextRules rules;  // XML: a BOM and CRLF change nothing
  return concat(urdf_mutants(base, rng, n), text_mutants(base, rules, rng, std::max(8, n / 10)));
}

Suite actuation_suite(const std::string& hand) {
  Suite s;
  s.format = hand + "_actuation";
  s.file = "actuation.yaml";
  s.companions[hand + ".urdf"] = read(robot_file(hand, hand + ".urdf"));
  s.args = [](const fs::path& in, const fs::path&) {
    return std::vector<std::string>{"check", "--robot", (in / "actuation.yaml").string(), "--json"};
  };
  return s;
}
std::vector<Mutant> yaml_cases(const std::string& base, const std::set<int>& unknown_keys, int n, std::uint64_t seed,
                               const std::set<int>& empty = kReject) {
  std::mt19937_64 rng(seed);
  TextRules rules;
  rules.empty = empty;
  return concat(yaml_mutants(base, unknown_keys, rng, n), text_mutants(base, rules, rng, std::max(8, n / 10)));
}

// A short simulated operator recording (the intent CSV), made once by the binary.
const std::string& operator_csv() {
  static const std::string csv = [] {
    const fs::path dir = temp_dir("mutation_inputs");
    const auto r = run_telegrasp("simulate-operator --seed 3 --gestures 1 --output " + (dir / "op.csv").string());
    if (r.code != 0) throw std::runtime_error("simulate-operator: " + r.err);
    // Every third sample: the same format, a third of the size.
    std::istringstream in(read(dir / "op.csv"));
    std::string out, line;
    for (int i = 0; std::getline(in, line); ++i)
      if (i == 0 || i % 3 == 1) out += line + "\n";
    return out;
  }();
  return csv;
}

const std::string& calibration_yaml() {
  static const std::string yaml = [] {
    const fs::path dir = temp_dir("mutation_inputs_cal");
    write(dir / "op.csv", operator_csv());
    const auto r = run_telegrasp("calibrate --input " + (dir / "op.csv").string() + " --output " + (dir / "cal.yaml").string());
    if (r.code != 0) throw std::runtime_error("calibrate: " + r.err);
    return read(dir / "cal.yaml");
  }();
  return yaml;
}

// A tactile CSV for the Robotiq: the zero row, then presses growing on finger A's cells, with the
// hand closing.
std::string tactile_csv() {
  std::string csv = "t,finger_a,finger_b,finger_c,scissor";
  for (const char* f : {"finger_a", "finger_b", "finger_c"})
    for (int k = 0; k < 4; ++k) csv += std::string(",") + f + "_c" + std::to_string(k);
  csv += "\n";
  for (int i = 0; i < 40; ++i) {
    std::ostringstream row;
    row << 0.0167 * i << "," << 100 + i << "," << 100 + i << "," << 100 + i << ",132.3";
    for (int c = 0; c < 12; ++c) row << "," << (c < 4 ? 800 + 3 * i : 800) + (c % 3);
    csv += row.str() + "\n";
  }
  return csv;
}

const std::string& session_log() {
  static const std::string log = [] {
    const fs::path dir = temp_dir("mutation_inputs_log");
    fs::remove(dir / "s.log");
    fs::remove(dir / "s.log.summary.json");
    const auto r = run_telegrasp("run --duration 0.3 --quiet --session " + (dir / "s.log").string());
    if (r.code != 0) throw std::runtime_error("run: " + r.err);
    return read(dir / "s.log");
  }();
  return log;
}

const char* kServiceConfig = R"(hand: robotiq_3f
gripper: sim
duration_s: 0.2
rate_hz: 1000
margin_m: 0.001
stale_input_s: 0.05
halt_after_s: 0.5
mapper: contact_sphere
ik_iterations: 15
feedback: true
hold_validation: false
task_objects: false
realtime_priority: false
operator:
  device: simulated
  seed: 2
  gestures: 1
  udp:
    bind: 127.0.0.1
    port: 7400
    allow_remote: false
sim:
  real_time_factor: 1
)";

Suite config_suite() {
  Suite s;
  s.format = "service_config";
  s.file = "config.yaml";
  s.args = [](const fs::path& in, const fs::path& out) {
    return std::vector<std::string>{"run",    "--config",  (in / "config.yaml").string(), "--duration", "0.2", "--quiet",
                                    "--json", "--session", (out / "s.log").string()};
  };
  s.compare_output = false;  // a run's summary has its timing in it
  s.limit_s = 40.0;
  return s;
}

Suite calibration_suite() {
  Suite s;
  s.format = "calibration";
  s.file = "cal.yaml";
  s.companions["op.csv"] = operator_csv();
  s.args = [](const fs::path& in, const fs::path&) {
    return std::vector<std::string>{"detect", "--input", (in / "op.csv").string(), "--calibration", (in / "cal.yaml").string(), "--json"};
  };
  return s;
}

Suite operator_csv_suite() {
  Suite s;
  s.format = "operator_csv";
  s.file = "op.csv";
  s.args = [](const fs::path& in, const fs::path&) {
    return std::vector<std::string>{"detect", "--input", (in / "op.csv").string(), "--json"};
  };
  return s;
}
std::vector<Mutant> operator_csv_cases(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  CsvRules rules;
  rules.nan_is_dropped = true;    // "nan" marks a dropped value (docs/intent.md)
  rules.any_finite_value = true;  // positions in m, angles in rad: no range
  TextRules text;
  return concat(csv_mutants(operator_csv(), rules, rng, n), text_mutants(operator_csv(), text, rng, std::max(8, n / 10)));
}

Suite tactile_suite() {
  Suite s;
  s.format = "tactile_csv";
  s.file = "tactile.csv";
  s.args = [](const fs::path& in, const fs::path&) {
    return std::vector<std::string>{"feedback", "--robot", "robotiq_3f", "--input", (in / "tactile.csv").string(), "--json"};
  };
  return s;
}
std::vector<Mutant> tactile_cases(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  CsvRules rules;
  TextRules text;
  return concat(csv_mutants(tactile_csv(), rules, rng, n), text_mutants(tactile_csv(), text, rng, std::max(8, n / 10)));
}

Suite session_suite() {
  Suite s;
  s.format = "session_log";
  s.file = "s.log";
  s.args = [](const fs::path& in, const fs::path&) { return std::vector<std::string>{"validate", (in / "s.log").string(), "--json"}; };
  s.ran = {0, 3};
  s.ignore_keys = {"validation_s", "records"};  // its own run time; an ignored record is still a record
  return s;
}
std::vector<Mutant> session_cases(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  TextRules text;
  // A checksummed machine format: CRLF or a BOM change the checksummed bytes, so they are damage
  // (read as corruption, or dropped as a torn end), not neutral.
  text.bom_neutral = text.crlf_neutral = false;
  text.damaged = {0, 2, 3};
  text.empty = {2};
  return concat(session_log_mutants(session_log(), rng, n), text_mutants(session_log(), text, rng, std::max(8, n / 10)));
}

// ---- in-process: thousands of cases -------------------------------------------------------------

TEST(Mutation, RobotiqUrdf) {
  run_suite(urdf_suite("robotiq_3f"), xml_base(read(robot_file("robotiq_3f", "robotiq_3f.urdf"))),
            urdf_cases("robotiq_3f", 450 * scale(), 11), CaseMode::kInProcess);
}

TEST(Mutation, SvhUrdf) {
  run_suite(urdf_suite("schunk_svh"), xml_base(read(robot_file("schunk_svh", "schunk_svh.urdf"))),
            urdf_cases("schunk_svh", 200 * scale(), 12), CaseMode::kInProcess);
}

TEST(Mutation, RobotiqActuationYaml) {
  const std::string base = yaml_base(read(robot_file("robotiq_3f", "actuation.yaml")));
  run_suite(actuation_suite("robotiq_3f"), base, yaml_cases(base, kUsedOrRejected, 300 * scale(), 13), CaseMode::kInProcess);
}

TEST(Mutation, SvhActuationYaml) {
  const std::string base = yaml_base(read(robot_file("schunk_svh", "actuation.yaml")));
  run_suite(actuation_suite("schunk_svh"), base, yaml_cases(base, kUsedOrRejected, 150 * scale(), 14), CaseMode::kInProcess);
}

TEST(Mutation, ServiceConfig) {
  const std::string base = yaml_base(kServiceConfig);
  // Unknown keys are errors (docs/service.md); an empty file (or one of comments only) is every default.
  run_suite(config_suite(), base, yaml_cases(base, kReject, 40 * scale(), 15, kUsedOrRejected), CaseMode::kInProcess);
}

TEST(Mutation, CalibrationYaml) {
  const std::string base = yaml_base(calibration_yaml());
  run_suite(calibration_suite(), base, yaml_cases(base, kUsedOrRejected, 200 * scale(), 16), CaseMode::kInProcess);
}

TEST(Mutation, OperatorCsv) {
  run_suite(operator_csv_suite(), operator_csv(), operator_csv_cases(400 * scale(), 17), CaseMode::kInProcess);
}

TEST(Mutation, TactileCsv) { run_suite(tactile_suite(), tactile_csv(), tactile_cases(300 * scale(), 18), CaseMode::kInProcess); }

TEST(Mutation, SessionLog) { run_suite(session_suite(), session_log(), session_cases(300 * scale(), 19), CaseMode::kInProcess); }

// ---- through the binary: a few hundred ----------------------------------------------------------

TEST(MutationBinary, EveryFormat) {
  const int n = 45 * scale();
  run_suite(urdf_suite("robotiq_3f"), xml_base(read(robot_file("robotiq_3f", "robotiq_3f.urdf"))), take(urdf_cases("robotiq_3f", n, 21), n),
            CaseMode::kBinary);
  const std::string act = yaml_base(read(robot_file("schunk_svh", "actuation.yaml")));
  run_suite(actuation_suite("schunk_svh"), act, take(yaml_cases(act, kUsedOrRejected, n, 22), n), CaseMode::kBinary);
  const std::string cfg = yaml_base(kServiceConfig);
  run_suite(config_suite(), cfg, take(yaml_cases(cfg, kReject, n / 3, 23, kUsedOrRejected), n / 3), CaseMode::kBinary);
  const std::string cal = yaml_base(calibration_yaml());
  run_suite(calibration_suite(), cal, take(yaml_cases(cal, kUsedOrRejected, n, 24), n), CaseMode::kBinary);
  run_suite(operator_csv_suite(), operator_csv(), take(operator_csv_cases(n, 25), n), CaseMode::kBinary);
  run_suite(tactile_suite(), tactile_csv(), take(tactile_cases(n, 26), n), CaseMode::kBinary);
  run_suite(session_suite(), session_log(), take(session_cases(n, 27), n), CaseMode::kBinary);
}

}  // namespace
}  // namespace telegrasp::test
