// Issue 22, output files and the session log's files, through the binary as a user runs it: the session
// log and its summary are created exclusively (two runs on one --session path: one runs, one refuses);
// validate --report never lands on the log it validates; write errors exit 1 with one error line and
// leave nothing partial; no command writes to one of its own inputs; regress --merge takes a directory;
// map --mapper joint needs glove columns; a duplicated or backward tick is a validation problem (exit 3).
#include <sys/stat.h>
#include <sys/wait.h>

#include <gtest/gtest.h>

#include <zlib.h>
#include <cstdio>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "support/cli_run.hpp"
#include "support/test_paths.hpp"
#include "telegrasp/regress/regress.hpp"
#include "telegrasp/session/session_log.hpp"

namespace telegrasp {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;
using test::run_telegrasp;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void spit(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

long error_lines(const std::string& err) {
  long n = 0;
  std::istringstream in(err);
  for (std::string line; std::getline(in, line);) n += line.rfind("error:", 0) == 0 ? 1 : 0;
  return n;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

// One short run of the embedded default, shared by the tests that need a real session log (copied).
const fs::path& base_session() {
  static const fs::path p = [] {
    const fs::path dir = test::temp_dir("outputs_base");
    const fs::path s = dir / "base.log";
    const auto r = run_telegrasp("run --duration 1 --quiet --session " + s.string());
    EXPECT_EQ(r.code, 0) << r.err;
    return s;
  }();
  return p;
}

// A small simulated operator recording (with glove columns), made once.
const fs::path& operator_csv() {
  static const fs::path p = [] {
    const fs::path dir = test::temp_dir("outputs_op");
    const auto r = run_telegrasp("simulate-operator --gestures 2 --output " + (dir / "op.csv").string());
    EXPECT_EQ(r.code, 0) << r.err;
    return dir / "op.csv";
  }();
  return p;
}

// ---- cause 3: the session log and its summary ----

TEST(SessionFiles, ASecondRunOnTheSameSessionPathRefusesAndTheFirstLogStaysIntact) {
  const auto dir = test::temp_dir("outputs_twice");
  const fs::path s = dir / "s.log";
  const auto first = run_telegrasp("run --duration 1 --quiet --session " + s.string());
  ASSERT_EQ(first.code, 0) << first.err;
  const std::string log = slurp(s), summary = slurp(s.string() + ".summary.json");
  const auto second = run_telegrasp("run --duration 1 --quiet --session " + s.string());
  EXPECT_EQ(second.code, 2);
  EXPECT_EQ(error_lines(second.err), 1) << second.err;
  EXPECT_NE(second.err.find("error: " + s.string() + ": a session log already exists there"), std::string::npos) << second.err;
  EXPECT_EQ(slurp(s), log);
  EXPECT_EQ(slurp(s.string() + ".summary.json"), summary);
  const auto v = run_telegrasp("validate " + s.string() + " --json");
  EXPECT_EQ(v.code, 0) << v.err;
  EXPECT_EQ(entries(dir), (std::vector<std::string>{"s.log", "s.log.summary.json"}));
}

TEST(SessionFiles, TwoConcurrentRunsOnOneSessionPathOneRunsOneRefuses) {
  const auto dir = test::temp_dir("outputs_race");
  const fs::path s = dir / "s.log";
  test::CliRun a, b;
  std::thread ta([&] { a = run_telegrasp("run --duration 1 --quiet --session " + s.string()); });
  std::thread tb([&] { b = run_telegrasp("run --duration 1 --quiet --session " + s.string()); });
  ta.join();
  tb.join();
  EXPECT_EQ(std::min(a.code, b.code), 0) << a.err << b.err;
  EXPECT_EQ(std::max(a.code, b.code), 2) << a.err << b.err;
  const std::string& refused = a.code == 2 ? a.err : b.err;
  EXPECT_NE(refused.find("already exists"), std::string::npos) << refused;
  // The log is the one run's, whole: one header, checksums good, validates clean.
  const auto v = run_telegrasp("validate " + s.string() + " --json");
  ASSERT_EQ(v.code, 0) << v.err;
  EXPECT_FALSE(json::parse(v.out)["truncated"].get<bool>());
  const std::string log = slurp(s);
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), json::parse(v.out)["records"].get<long>());
  EXPECT_TRUE(fs::exists(s.string() + ".summary.json"));
}

TEST(SessionFiles, AnExistingSummaryAloneRefusesTheRunAndIsKept) {
  const auto dir = test::temp_dir("outputs_summary");
  const fs::path s = dir / "s.log";
  spit(s.string() + ".summary.json", "{\"precious\": true}\n");
  const auto r = run_telegrasp("run --duration 1 --quiet --session " + s.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(error_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(s.string() + ".summary.json: a session summary already exists there"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(s.string() + ".summary.json"), "{\"precious\": true}\n");
  EXPECT_EQ(entries(dir), (std::vector<std::string>{"s.log.summary.json"}));  // no log was started
}

TEST(SessionFiles, ARunWhoseSetUpFailsLeavesNoLogBehind) {
  const auto dir = test::temp_dir("outputs_setup_fails");
  const fs::path s = dir / "s.log";
  const auto r = run_telegrasp("run --duration 1 --quiet --robot no_such_hand --session " + s.string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(entries(dir).empty());  // the reserved log is removed again: the path stays free
}

// ---- cause 4: validate --report ----

TEST(ValidateReport, OntoTheSessionLogItValidatesIsRefusedAndTheLogIsUnchanged) {
  const auto dir = test::temp_dir("outputs_report_onto_log");
  const fs::path s = dir / "s.log";
  fs::copy_file(base_session(), s);
  fs::create_hard_link(s, dir / "same-inode.html");
  const std::string before = slurp(s);
  for (const fs::path& report : {s, dir / "." / "s.log", dir / "same-inode.html"}) {
    const auto r = run_telegrasp("validate " + s.string() + " --report " + report.string());
    EXPECT_EQ(r.code, 2) << report;
    EXPECT_EQ(error_lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("--report " + report.string() + " is the SESSION"), std::string::npos) << r.err;
    EXPECT_EQ(slurp(s), before);
  }
  EXPECT_EQ(entries(dir), (std::vector<std::string>{"s.log", "same-inode.html"}));
}

// The header of a run on a hand given as an actuation file names that file: an input of validate too.
TEST(ValidateReport, OntoTheActuationFileTheHeaderNamesIsRefused) {
  const auto dir = test::temp_dir("outputs_report_onto_hand");
  fs::copy(test::robots_dir() / "robotiq_3f", dir / "hand", fs::copy_options::recursive);
  const fs::path act = dir / "hand" / "actuation.yaml";
  const auto run = run_telegrasp("run --duration 1 --quiet --robot " + act.string() + " --session " + (dir / "s.log").string());
  ASSERT_EQ(run.code, 0) << run.err;
  const std::string before = slurp(act);
  const auto r = run_telegrasp("validate " + (dir / "s.log").string() + " --report " + act.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(error_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("is the header's actuation file"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(act), before);
}

TEST(ValidateReport, IsWrittenWholeOverAnOldReportWhateverValidateFinds) {
  const auto dir = test::temp_dir("outputs_report");
  const fs::path s = dir / "s.log";
  fs::copy_file(base_session(), s);
  spit(dir / "r.html", "an old report\n");
  auto r = run_telegrasp("validate " + s.string() + " --report " + (dir / "r.html").string());
  EXPECT_EQ(r.code, 0) << r.err;
  std::string html = slurp(dir / "r.html");
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u) << html.substr(0, 100);
  EXPECT_NE(html.find("</html>"), std::string::npos);
  // With problems found (a duplicated tick): exit 3, and the report is still written.
  auto lines = lines_of(slurp(s));
  const auto tick =
      std::find_if(lines.begin() + 1, lines.end(), [](const std::string& l) { return l.find("\"k\":\"tick\"") != std::string::npos; });
  ASSERT_NE(tick, lines.end());
  lines.insert(tick, *tick);
  spit(dir / "dup.log", joined(lines));
  r = run_telegrasp("validate " + (dir / "dup.log").string() + " --report " + (dir / "r2.html").string());
  EXPECT_EQ(r.code, 3) << r.err;
  html = slurp(dir / "r2.html");
  EXPECT_NE(html.find("</html>"), std::string::npos);
  EXPECT_EQ(entries(dir), (std::vector<std::string>{"dup.log", "r.html", "r2.html", "s.log"}));
  // A report that cannot be written: exit 1, one error line naming the file and the OS error.
  r = run_telegrasp("validate " + s.string() + " --report /dev/full");
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(error_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("error: /dev/full: cannot write: No space left on device"), std::string::npos) << r.err;
}

// ---- cause 6 of the part: ticks out of order ----

TEST(ValidateTicks, ADuplicatedTickRecordIsAProblemNamingItsLine) {
  const auto dir = test::temp_dir("outputs_dup_tick");
  auto lines = lines_of(slurp(base_session()));
  std::size_t k = 0;
  for (std::size_t i = 1; i < lines.size() && k == 0; ++i)
    if (lines[i].find("\"k\":\"tick\"") != std::string::npos && i > 200) k = i;
  ASSERT_GT(k, 0u);
  lines.insert(lines.begin() + static_cast<long>(k) + 1, lines[k]);  // line k + 2 (1-based) repeats line k + 1
  spit(dir / "dup.log", joined(lines));
  const auto r = run_telegrasp("validate " + (dir / "dup.log").string() + " --json");
  EXPECT_EQ(r.code, 3) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["problems"].get<long>(), 1) << r.out.substr(0, 3000);
  ASSERT_FALSE(j["first_problems"].empty());
  const std::string detail = j["first_problems"][0]["detail"].get<std::string>();
  EXPECT_EQ(j["first_problems"][0]["kind"], "time");
  EXPECT_NE(detail.find("duplicated tick"), std::string::npos) << detail;
  EXPECT_NE(detail.find("dup.log:" + std::to_string(k + 2) + ", after " + (dir / "dup.log").string() + ":" + std::to_string(k + 1)),
            std::string::npos)
      << detail;
  EXPECT_NE(r.err.find("warning: 1 problem(s) found"), std::string::npos) << r.err;
}

// Issue 16: tick records carry their number; records lost on the way to the log (a ring overflow, a
// deleted line) are a problem, not an unseen hole in what was checked.
TEST(ValidateTicks, MissingTickRecordsAreAProblemNamingTheGap) {
  const auto dir = test::temp_dir("outputs_lost_ticks");
  auto lines = lines_of(slurp(base_session()));
  std::vector<std::size_t> ticks;
  for (std::size_t i = 1; i < lines.size(); ++i)
    if (lines[i].find("\"k\":\"tick\"") != std::string::npos) ticks.push_back(i);
  ASSERT_GT(ticks.size(), 100u);
  ASSERT_NE(lines[ticks[40]].find("\"i\":"), std::string::npos) << "tick records carry no index";
  for (int n = 0; n < 3; ++n) lines.erase(lines.begin() + static_cast<long>(ticks[41]));  // three ticks (no other record between?)
  // What was erased must be ticks only: the lines that followed tick 40 were ticks 41..43.
  ASSERT_TRUE(ticks[42] == ticks[41] + 1 && ticks[43] == ticks[42] + 1) << "records between the ticks";
  spit(dir / "lost.log", joined(lines));
  const auto r = run_telegrasp("validate " + (dir / "lost.log").string() + " --json");
  EXPECT_EQ(r.code, 3) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["lost_ticks"].get<long>(), 1) << r.out.substr(0, 3000);
  bool named = false;
  for (const auto& p : j["first_problems"])
    named |= p["kind"] == "lost" &&
             p["detail"].get<std::string>().find("3 tick record(s) missing between tick 40 and tick 44") != std::string::npos;
  EXPECT_TRUE(named) << r.out.substr(0, 3000);
}

// Found by the 10x mutation suite: the first tick record with a negative time had no predecessor to be
// out of order with and validated clean.
TEST(ValidateTicks, ANegativeTickTimeIsAProblemEvenOnTheFirstTick) {
  const auto dir = test::temp_dir("outputs_negative_tick");
  auto lines = lines_of(slurp(base_session()));
  std::size_t k = 0;
  for (std::size_t i = 1; i < lines.size() && k == 0; ++i)
    if (lines[i].find("\"k\":\"tick\"") != std::string::npos) k = i;
  ASSERT_GT(k, 0u);
  json j = json::parse(lines[k].substr(9));
  j["t"] = -5.0;
  const std::string text = j.dump();
  char crc[16];
  std::snprintf(crc, sizeof crc, "%08lx", crc32(0L, reinterpret_cast<const Bytef*>(text.data()), static_cast<uInt>(text.size())));
  lines[k] = std::string(crc) + " " + text;
  spit(dir / "neg.log", joined(lines));
  const auto r = run_telegrasp("validate " + (dir / "neg.log").string() + " --json");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.out.find("negative time: t = -5 s"), std::string::npos) << r.out.substr(0, 3000);
}

TEST(ValidateTicks, ATickThatGoesBackIsAProblemNamingItsLine) {
  const auto dir = test::temp_dir("outputs_back_tick");
  auto lines = lines_of(slurp(base_session()));
  std::vector<std::size_t> ticks;
  for (std::size_t i = 1; i < lines.size(); ++i)
    if (lines[i].find("\"k\":\"tick\"") != std::string::npos) ticks.push_back(i);
  ASSERT_GT(ticks.size(), 400u);
  const std::size_t a = ticks[300], b = ticks[301];
  std::swap(lines[a], lines[b]);  // the later tick first: the next one goes back
  spit(dir / "back.log", joined(lines));
  const auto r = run_telegrasp("validate " + (dir / "back.log").string() + " --json");
  EXPECT_EQ(r.code, 3) << r.err;
  const json j = json::parse(r.out);
  bool found = false;
  for (const json& p : j["first_problems"]) {
    const std::string d = p["detail"].get<std::string>();
    if (p["kind"] == "time" && d.find("time went back") != std::string::npos &&
        d.find("back.log:" + std::to_string(b + 1)) != std::string::npos)
      found = true;
  }
  EXPECT_TRUE(found) << r.out.substr(0, 3000);
}

// A header naming a hand the file system cannot even look up (a 3000-character name) is an unknown
// hand, named in one short line, not a filesystem error echoing the whole name.
TEST(ValidateTicks, AHeaderHandNameTooLongForTheFileSystemIsAnUnknownHand) {
  const auto dir = test::temp_dir("outputs_long_hand");
  auto lines = lines_of(slurp(base_session()));
  json header = json::parse(lines[0].substr(9));
  header["hand"] = std::string(3000, 'h');
  std::string first = format_session_line(header);
  first.pop_back();
  lines[0] = first;
  spit(dir / "long.log", joined(lines));
  const auto r = run_telegrasp("validate " + (dir / "long.log").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(error_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("error: " + (dir / "long.log").string() + ":1: header.hand: unknown hand 'hhhh"), std::string::npos) << r.err;
  EXPECT_LT(r.err.size(), 400u) << r.err;
}

// ---- cause 5: write errors, outputs onto inputs ----

TEST(WriteErrors, CalibrateToDevFullExits1WithOneErrorLine) {
  const auto r = run_telegrasp("calibrate --input " + operator_csv().string() + " --output /dev/full");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_EQ(error_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("error: /dev/full: cannot write: No space left on device"), std::string::npos) << r.err;
  EXPECT_EQ(r.out.find("wrote"), std::string::npos) << r.out;
}

TEST(WriteErrors, SimulateOperatorLabelsToDevFullExits1WithOneErrorLine) {
  const auto dir = test::temp_dir("outputs_labels_full");
  const auto r = run_telegrasp("simulate-operator --gestures 2 --output " + (dir / "op.csv").string() + " --labels /dev/full");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_EQ(error_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("error: /dev/full: cannot write: No space left on device"), std::string::npos) << r.err;
  // To /dev/null (a device, never renamed over) it succeeds.
  const auto ok = run_telegrasp("simulate-operator --gestures 2 --output /dev/null --labels /dev/null");
  EXPECT_EQ(ok.code, 0) << ok.err;
  struct stat st {};
  ASSERT_EQ(::stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
}

// A write that fails part-way on a regular file (the shell's file-size limit stands in for a full disk):
// exit 1, and neither the target nor a temporary file is left.
TEST(WriteErrors, AFailedWriteLeavesNoPartialFileAndNoTemporaryFile) {
  const auto dir = test::temp_dir("outputs_fsize");
  const std::string cmd = "trap '' XFSZ; ulimit -f 8; " + test::telegrasp_binary().string() + " simulate-operator --gestures 6 --output " +
                          (dir / "op.csv").string() + " --labels " + (dir / "labels.jsonl").string() + " >" + (dir / "out").string() +
                          " 2>" + (dir / "err").string();
  const int status = std::system(("/bin/bash -c \"" + cmd + "\"").c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  const std::string err = slurp(dir / "err");
  EXPECT_EQ(error_lines(err), 1) << err;
  EXPECT_NE(err.find("op.csv: cannot write: File too large"), std::string::npos) << err;
  EXPECT_EQ(entries(dir), (std::vector<std::string>{"err", "out"}));
}

TEST(WriteErrors, MapOutputOntoItsInputIsRefusedAndTheInputUnchanged) {
  const auto dir = test::temp_dir("outputs_map_onto_input");
  const fs::path in = dir / "rec.csv";
  fs::copy_file(operator_csv(), in);
  fs::create_hard_link(in, dir / "alias.csv");
  const std::string before = slurp(in);
  for (const fs::path& out : {in, dir / "." / "rec.csv", dir / "alias.csv"}) {
    const auto r = run_telegrasp("map --input " + in.string() + " --robot robotiq_3f --output " + out.string());
    EXPECT_EQ(r.code, 2) << out;
    EXPECT_EQ(error_lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("--output " + out.string() + " is the --input file"), std::string::npos) << r.err;
    EXPECT_EQ(slurp(in), before);
  }
  // And calibrate likewise.
  const auto c = run_telegrasp("calibrate --input " + in.string() + " --output " + in.string());
  EXPECT_EQ(c.code, 2);
  EXPECT_NE(c.err.find("is the --input file"), std::string::npos) << c.err;
  EXPECT_EQ(slurp(in), before);
  EXPECT_EQ(entries(dir), (std::vector<std::string>{"alias.csv", "rec.csv"}));
}

// /dev/stdout redirected to a regular file (as run_telegrasp does) is written through the process's own
// descriptor: the CSV and then the command's summary line, nothing overwritten, /dev/stdout untouched.
TEST(WriteErrors, AnOutputToDevStdoutIsWrittenInPlace) {
  const auto r = run_telegrasp("map --input " + operator_csv().string() + " --robot robotiq_3f --output /dev/stdout");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("t,mode,", 0), 0u) << r.out.substr(0, 200);
  EXPECT_NE(r.out.find("\nmapped "), std::string::npos) << r.out.substr(r.out.size() > 300 ? r.out.size() - 300 : 0);
  EXPECT_TRUE(fs::is_symlink("/dev/stdout"));
}

TEST(WriteErrors, TwoOutputsOnOneFileAreRefused) {
  const auto dir = test::temp_dir("outputs_same_output");
  const auto r =
      run_telegrasp("simulate-operator --gestures 2 --output " + (dir / "x").string() + " --labels " + (dir / "." / "x").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("is the same file as --output"), std::string::npos) << r.err;
  EXPECT_TRUE(entries(dir).empty());
}

TEST(WriteErrors, AnOutputInAMissingDirectoryIsBadInputBeforeAnyWork) {
  const auto r = run_telegrasp("calibrate --input " + operator_csv().string() + " --output /no/such/dir/cal.yaml");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(error_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("--output /no/such/dir/cal.yaml: no directory '/no/such/dir'"), std::string::npos) << r.err;
}

// simulate-operator writes --output and --labels as a pair: when the labels cannot be written, the
// operator CSV is not left behind — a new one is removed, a previous one keeps its content — and no
// temporary or backup file remains.
TEST(WriteErrors, SimulateOperatorLeavesNeitherOutputWhenTheLabelsFail) {
  const auto dir = test::temp_dir("outputs_pair");
  // Labels to a device (written first, as a device write cannot be taken back).
  auto r = run_telegrasp("simulate-operator --gestures 2 --output " + (dir / "new.csv").string() + " --labels /dev/full");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_EQ(error_lines(r.err), 1) << r.err;
  EXPECT_EQ(entries(dir), std::vector<std::string>{}) << "the complete operator CSV was left behind";
  spit(dir / "op.csv", "previous\n");
  r = run_telegrasp("simulate-operator --gestures 2 --output " + (dir / "op.csv").string() + " --labels /dev/full");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(slurp(dir / "op.csv") == "previous\n") << "the previous operator CSV was replaced";
  // Labels to a regular file that cannot be replaced (immutable: even root's rename fails), written
  // after the operator CSV: the CSV is taken back.
  spit(dir / "labels.jsonl", "old labels\n");
  if (std::system(("chattr +i " + (dir / "labels.jsonl").string() + " 2>/dev/null").c_str()) != 0) {
    fs::remove_all(dir);
    GTEST_SKIP() << "chattr +i is not available here";
  }
  r = run_telegrasp("simulate-operator --gestures 2 --output " + (dir / "op.csv").string() + " --labels " +
                    (dir / "labels.jsonl").string());
  const auto r_new = run_telegrasp("simulate-operator --gestures 2 --output " + (dir / "new.csv").string() + " --labels " +
                                   (dir / "labels.jsonl").string());
  EXPECT_EQ(std::system(("chattr -i " + (dir / "labels.jsonl").string()).c_str()), 0);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_EQ(error_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("labels.jsonl: cannot"), std::string::npos) << r.err;
  EXPECT_TRUE(slurp(dir / "op.csv") == "previous\n") << "the previous operator CSV was replaced";
  EXPECT_EQ(r_new.code, 1) << r_new.out;
  EXPECT_EQ(slurp(dir / "labels.jsonl"), "old labels\n");
  EXPECT_EQ(entries(dir), (std::vector<std::string>{"labels.jsonl", "op.csv"}));
  // Both writable: both written.
  r = run_telegrasp("simulate-operator --gestures 2 --output " + (dir / "op.csv").string() + " --labels " +
                    (dir / "labels.jsonl").string());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(slurp(dir / "op.csv").rfind("t,", 0) == 0) << "the new operator CSV was not written";
  EXPECT_NE(slurp(dir / "labels.jsonl"), "old labels\n");
  EXPECT_EQ(entries(dir), (std::vector<std::string>{"labels.jsonl", "op.csv"}));
  fs::remove_all(dir);
}

// ---- map --mapper joint without glove columns ----

TEST(MapJoint, ACsvWithoutGloveColumnsIsRefusedNamingTheMissingColumns) {
  const auto dir = test::temp_dir("outputs_map_joint");
  std::ostringstream csv;
  csv << "# fingertips only\nt,thumb_x,thumb_y,thumb_z,index_x,index_y,index_z,middle_x,middle_y,middle_z\n";
  for (int i = 0; i < 50; ++i) csv << i * 0.01 << ",0.02,0.05,0.01,0.0,0.1,0.02,0.02,0.1,0.02\n";
  spit(dir / "tips.csv", csv.str());
  const auto r = run_telegrasp("map --input " + (dir / "tips.csv").string() + " --robot robotiq_3f --mapper joint --output " +
                               (dir / "out.csv").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_EQ(error_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("error: " + (dir / "tips.csv").string() + ":2: --mapper joint"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no glove columns (missing: thumb_cmc_abduction,"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("little_dip"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out.csv"));
  // With glove columns the joint mapper maps.
  const auto ok = run_telegrasp("map --input " + operator_csv().string() + " --robot robotiq_3f --mapper joint --json --output " +
                                (dir / "ok.csv").string());
  ASSERT_EQ(ok.code, 0) << ok.err;
  EXPECT_LT(json::parse(ok.out)["held"].get<long>(), json::parse(ok.out)["samples"].get<long>());
}

// ---- regress --merge DIR ----

// Cheap shard results files (the cases' ids with the golden metrics, without running them), written
// as --output writes them.
void write_shard_results(const fs::path& dir, int n) {
  RegressRunner runner{RegressOptions{}};
  const json golden = load_golden(default_golden_path());
  for (int i = 0; i < n; ++i) {
    RegressReport r;
    r.shard = {i, n, "--shard"};
    r.corpus_size = static_cast<int>(runner.corpus().size());
    r.options = runner.options_json();
    for (const RegressCase& c : runner.shard(r.shard)) {
      CaseResult cr;
      cr.id = c.id;
      cr.hand = c.hand;
      cr.part = c.part;
      cr.index = c.index;
      cr.metrics = golden_case(golden, c.id)->at("metrics");
      r.cases.push_back(cr);
    }
    spit(dir / ("shard-" + std::to_string(i) + ".json"), report_json(r).dump(2) + "\n");
  }
}

TEST(RegressMerge, ADirectoryMeansTheResultsFilesInIt) {
  const auto dir = test::temp_dir("outputs_merge_dir");
  write_shard_results(dir, 3);
  spit(dir / "shard-0.xml", "<testsuites/>\n");  // the shards' JUnit files beside them are not results
  spit(dir / "notes.txt", "not a results file\n");
  const auto r = run_telegrasp("regress --merge " + dir.string() + " --json --junit " + (dir / "merged.xml").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const json s = json::parse(r.out);
  EXPECT_EQ(s["cases"].get<long>(), static_cast<long>(load_golden(default_golden_path())["cases"].size())) << r.out;
  EXPECT_TRUE(fs::exists(dir / "merged.xml"));
  // The same merge's --output inside the directory it merges is one of its inputs the next time.
  const auto o1 = run_telegrasp("regress --merge " + dir.string() + " --output " + (dir / "merged.json").string());
  ASSERT_EQ(o1.code, 0) << o1.err;
  const auto o2 = run_telegrasp("regress --merge " + dir.string() + " --output " + (dir / "merged.json").string());
  EXPECT_EQ(o2.code, 2);
  EXPECT_NE(o2.err.find("is the --merge file"), std::string::npos) << o2.err;
}

TEST(RegressMerge, AnEmptyDirectoryOrOneWithoutResultsFilesIsRefusedNamingIt) {
  const auto dir = test::temp_dir("outputs_merge_empty");
  auto r = run_telegrasp("regress --merge " + dir.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(error_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("error: --merge " + dir.string() + ": the directory holds no results files"), std::string::npos) << r.err;
  spit(dir / "shard-0.xml", "<testsuites/>\n");
  r = run_telegrasp("regress --merge " + dir.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("holds no results files"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("internal"), std::string::npos) << r.err;
  r = run_telegrasp("regress --merge " + (dir / "missing").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no such file or directory"), std::string::npos) << r.err;
}

// Found by review: the same-file check compared only the paths given on the command line, so map could
// replace the URDF an actuation file names and validate --report the run's summary.
TEST(WriteErrors, MapOutputOntoTheHandsUrdfIsRefusedAndTheUrdfUnchanged) {
  const auto dir = test::temp_dir("outputs_map_onto_urdf");
  for (const char* f : {"robotiq_3f.urdf", "actuation.yaml"}) fs::copy_file(test::robots_dir() / "robotiq_3f" / f, dir / f);
  const std::string before = slurp(dir / "robotiq_3f.urdf");
  const auto r = run_telegrasp("map --input " + operator_csv().string() + " --robot " + (dir / "actuation.yaml").string() + " --output " +
                               (dir / "robotiq_3f.urdf").string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(error_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("is the hand's URDF file"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(dir / "robotiq_3f.urdf"), before);
}

TEST(ValidateReport, OntoTheSessionsSummaryIsRefusedAndTheSummaryUnchanged) {
  const auto dir = test::temp_dir("outputs_report_onto_summary");
  const fs::path s = dir / "s.log";
  fs::copy_file(base_session(), s);
  fs::copy_file(fs::path(base_session().string() + ".summary.json"), dir / "s.log.summary.json");
  const std::string before = slurp(dir / "s.log.summary.json");
  const auto r = run_telegrasp("validate " + s.string() + " --report " + (dir / "s.log.summary.json").string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(error_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("is the SESSION's summary file"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(dir / "s.log.summary.json"), before);
}

TEST(SessionFiles, ASessionPathWithANewlineGivesOnePrintableErrorLine) {
  const auto dir = test::temp_dir("outputs_session_newline");
  const auto r = run_telegrasp("run --duration 0.1 --quiet --session '" + (dir / "no\ndir" / "x.log").string() + "'");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(lines_of(r.err).size(), 1u) << r.err;
  EXPECT_NE(r.err.find("no\\x0Adir"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace telegrasp
