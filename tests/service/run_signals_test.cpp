// `telegrasp run` and its signals at any moment (issue 22, cause 9): SIGINT / SIGTERM from the first
// instant of the process on is a clean stop (exit 0, the session log read to its end with the summary
// as its last record, <session>.summary.json saying how the run ended); SIGUSR1 is the e-stop (latched:
// the summary says so and no command changes after it). The binary is spawned and signalled at delays
// from 0 to 1 s, through start-up (configuration, the hand, planners, the log, the hand's bring-up) and
// into the tick loop.
//
// A process cannot handle a signal before it runs at all. `telegrasp` is a static front door
// (src/cli/launcher.cpp) that blocks the three signals within a millisecond of its exec and then
// executes telegrasp-core, whose libraries take tens of ms to load (hundreds on a loaded machine); the
// blocked signals stay pending until `run` installs its handlers and unblocks them. So each delay is
// tried three ways: counted from the spawn with the signals blocked at spawn (a signal at 0 ms);
// counted from the spawn with nothing blocked, as from a shell (from 150 ms: the front door's own
// exec must have run, also on a loaded machine; before the front door this failed up to ~80 ms);
// and counted from the moment the handlers exist (/proc/PID/status SigCgt).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "support/test_paths.hpp"
#include "telegrasp/session/session_log.hpp"

extern char** environ;

namespace telegrasp {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct Outcome {
  bool exited = false;
  int code = -1;
  int signal = 0;
  bool hung = false;
};

// Whether pid has a handler for sig (its SigCgt mask).
bool catches(pid_t pid, int sig) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("SigCgt:", 0) == 0) return (std::stoull(line.substr(7), nullptr, 16) >> (sig - 1)) & 1U;
  return false;
}

enum class Start { kBlockedAtSpawn, kFromSpawn, kFromHandlers };
std::string describe(Start s) {
  return s == Start::kBlockedAtSpawn ? " from the spawn (blocked)"
         : s == Start::kFromSpawn    ? " from the spawn (as from a shell)"
                                     : " from the handlers";
}

// Spawns `telegrasp run ...`, sends `sig` delay_ms after the spawn (the signals blocked at spawn or not)
// or after the handler exists, waits (at most 60 s).
Outcome run_and_signal(const fs::path& dir, int sig, int delay_ms, Start start) {
  const bool blocked = start == Start::kBlockedAtSpawn;
  const std::string bin = test::telegrasp_binary().string(), session = (dir / "s.log").string(), out = (dir / "out").string(),
                    err = (dir / "err").string();
  std::vector<std::string> args = {bin, "run", "--quiet", "--json", "--duration", "2", "--session", session};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t mask, dfl;
  sigemptyset(&mask);
  if (blocked) {
    sigaddset(&mask, SIGINT);
    sigaddset(&mask, SIGTERM);
    sigaddset(&mask, SIGUSR1);
  }
  sigemptyset(&dfl);
  sigaddset(&dfl, SIGINT);
  sigaddset(&dfl, SIGTERM);
  sigaddset(&dfl, SIGUSR1);
  posix_spawnattr_setsigmask(&attr, &mask);
  posix_spawnattr_setsigdefault(&attr, &dfl);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, bin.c_str(), &fa, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  Outcome o;
  if (rc != 0) return o;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (start == Start::kFromHandlers && !catches(pid, sig) && std::chrono::steady_clock::now() < give_up)
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  if (delay_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
  kill(pid, sig);
  int status = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      o.hung = true;
      return o;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  o.exited = WIFEXITED(status);
  o.code = o.exited ? WEXITSTATUS(status) : -1;
  o.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  return o;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The run ended cleanly: exit 0, a complete log ending with the summary, the summary file. Returns it.
json expect_clean_end(const fs::path& dir, const Outcome& o, const std::string& what) {
  EXPECT_FALSE(o.hung) << what;
  EXPECT_TRUE(o.exited) << what << ": killed by signal " << o.signal;
  EXPECT_EQ(o.code, 0) << what << ": " << slurp(dir / "err");
  SessionLog log;
  try {
    log = read_session(dir / "s.log");
  } catch (const std::exception& e) {
    ADD_FAILURE() << what << ": " << e.what();
    return {};
  }
  EXPECT_FALSE(log.truncated) << what << ": " << log.truncation;
  EXPECT_GE(log.records.size(), 2u) << what;
  if (log.records.size() < 2) return {};
  EXPECT_EQ(log.records.front()["k"], "header") << what;
  EXPECT_EQ(log.records.back()["k"], "summary") << what;
  EXPECT_TRUE(fs::exists(dir / "s.log.summary.json")) << what;
  const json summary = json::parse(slurp(dir / "s.log.summary.json"), nullptr, false);
  EXPECT_FALSE(summary.is_discarded()) << what;
  EXPECT_EQ(summary, log.records.back()) << what;
  // With --json, stdout is the summary too.
  EXPECT_EQ(json::parse(slurp(dir / "out"), nullptr, false), summary) << what;
  // After an e-stop event the command never changes.
  bool estopped = false;
  json held;
  for (const json& r : log.records) {
    if (r["k"] == "event" && r["what"] == "estop") estopped = true;
    if (r["k"] != "tick" || !estopped) continue;
    if (held.is_null()) held = r["a"];
    EXPECT_EQ(r["a"], held) << what << ": commanded after the e-stop";
  }
  return summary;
}

const int kDelaysMs[] = {0, 30, 150, 400, 1000};

TEST(RunSignals, SigintOrSigtermAtAnyMomentIncludingStartUpIsACleanStop) {
  for (int sig : {SIGINT, SIGTERM})
    for (int delay : kDelaysMs)
      for (Start start : {Start::kBlockedAtSpawn, Start::kFromSpawn, Start::kFromHandlers}) {
        if (start == Start::kFromSpawn && delay < 150) continue;
        const std::string what =
            std::string(sig == SIGINT ? "SIGINT" : "SIGTERM") + " at " + std::to_string(delay) + " ms" + describe(start);
        const fs::path dir = test::temp_dir("run_signal_stop");
        const Outcome o = run_and_signal(dir, sig, delay, start);
        const json s = expect_clean_end(dir, o, what);
        if (s.is_null()) continue;
        // Stopped at once: during start-up, or at the next tick (the 2 s run outlasts the last delay).
        const std::string end = s["end"].get<std::string>();
        EXPECT_EQ(end.rfind("stop requested (signal)", 0), 0u) << what << ": " << end;
        EXPECT_LT(s["duration_s"].get<double>(), 1.9) << what;
        EXPECT_FALSE(s["safety"]["estop"].get<bool>()) << what;
        fs::remove_all(dir);
      }
}

TEST(RunSignals, Sigusr1AtAnyMomentIncludingStartUpIsTheEstop) {
  for (int delay : kDelaysMs)
    for (Start start : {Start::kBlockedAtSpawn, Start::kFromSpawn, Start::kFromHandlers}) {
      if (start == Start::kFromSpawn && delay < 150) continue;
      const std::string what = "SIGUSR1 at " + std::to_string(delay) + " ms" + describe(start);
      const fs::path dir = test::temp_dir("run_signal_estop");
      const Outcome o = run_and_signal(dir, SIGUSR1, delay, start);
      const json s = expect_clean_end(dir, o, what);
      if (s.is_null()) continue;
      // The e-stop holds the hand; the run goes on to its end (2 s outlast the last delay).
      EXPECT_TRUE(s["safety"]["estop"].get<bool>()) << what << ": " << s.dump();
      EXPECT_EQ(s["end"], "duration reached") << what;
      fs::remove_all(dir);
    }
}

}  // namespace
}  // namespace telegrasp
