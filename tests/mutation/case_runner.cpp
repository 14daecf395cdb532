#include "mutation/case_runner.hpp"

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "commands.hpp"

namespace telegrasp::test {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The child: stdout/stderr to files, a memory ceiling (an alias bomb must not take the machine), then
// the command. Never returns.
[[noreturn]] void child(const CaseCommand& c, CaseMode mode, const fs::path& out, const fs::path& err) {
  const int fo = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const int fe = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fo < 0 || fe < 0 || ::dup2(fo, 1) < 0 || ::dup2(fe, 2) < 0) ::_exit(120);
  ::close(fo);
  ::close(fe);
  const int devnull = ::open("/dev/null", O_RDONLY);
  if (devnull >= 0) ::dup2(devnull, 0);
  if (!c.workdir.empty() && ::chdir(c.workdir.c_str()) != 0) ::_exit(121);
  rlimit mem{};
  mem.rlim_cur = mem.rlim_max = 6ull << 30;
  ::setrlimit(RLIMIT_AS, &mem);
  std::vector<std::string> args{"telegrasp"};
  args.insert(args.end(), c.args.begin(), c.args.end());
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  if (mode == CaseMode::kBinary) {
    ::execv(TELEGRASP_TEST_BINARY, argv.data());
    ::_exit(122);
  }
  // Default signal dispositions, as a fresh process would have them.
  for (int s : {SIGINT, SIGTERM, SIGUSR1, SIGPIPE}) std::signal(s, SIG_DFL);
  const int code = telegrasp::cli::run_cli(static_cast<int>(args.size()), argv.data());
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  ::_exit(code);
}

struct Running {
  pid_t pid = -1;
  size_t index = 0;
  Clock::time_point start;
  fs::path out, err;
  bool killed = false;
};

}  // namespace

std::vector<CaseOutcome> run_cases(const std::vector<CaseCommand>& commands, CaseMode mode, int parallel, double limit_s) {
  std::vector<CaseOutcome> outcomes(commands.size());
  const fs::path scratch = fs::temp_directory_path() / ("telegrasp_cases_" + std::to_string(::getpid()));
  fs::create_directories(scratch);
  std::vector<Running> running;
  size_t next = 0;
  std::cout.flush();
  std::fflush(nullptr);  // nothing buffered in the parent may be written twice by a child
  auto reap = [&](Running& r, int status) {
    CaseOutcome& o = outcomes[r.index];
    o.seconds = std::chrono::duration<double>(Clock::now() - r.start).count();
    if (WIFEXITED(status)) {
      o.code = WEXITSTATUS(status);
    } else if (WIFSIGNALED(status)) {
      o.signal = WTERMSIG(status);
    }
    o.timed_out = r.killed;
    o.out = slurp(r.out);
    o.err = slurp(r.err);
    fs::remove(r.out);
    fs::remove(r.err);
  };
  while (next < commands.size() || !running.empty()) {
    while (next < commands.size() && static_cast<int>(running.size()) < parallel) {
      Running r;
      r.index = next;
      r.out = scratch / (std::to_string(next) + ".out");
      r.err = scratch / (std::to_string(next) + ".err");
      r.start = Clock::now();
      r.pid = ::fork();
      if (r.pid < 0) throw std::runtime_error("fork failed");
      if (r.pid == 0) child(commands[next], mode, r.out, r.err);
      running.push_back(r);
      ++next;
    }
    bool progressed = false;
    for (size_t i = 0; i < running.size();) {
      int status = 0;
      const pid_t w = ::waitpid(running[i].pid, &status, WNOHANG);
      if (w == running[i].pid) {
        reap(running[i], status);
        running.erase(running.begin() + static_cast<std::ptrdiff_t>(i));
        progressed = true;
        continue;
      }
      if (!running[i].killed && std::chrono::duration<double>(Clock::now() - running[i].start).count() > limit_s) {
        ::kill(running[i].pid, SIGKILL);
        running[i].killed = true;
      }
      ++i;
    }
    if (!progressed) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  fs::remove_all(scratch);
  return outcomes;
}

}  // namespace telegrasp::test
