// Runs telegrasp command lines as isolated cases: each in a forked child, either in-process through
// telegrasp::cli::run_cli (cheap: no exec, no dynamic loading) or through the installed-style binary,
// with stdout/stderr captured, a wall-clock limit (a hang is killed and reported) and a signal seen as a
// signal. Several children run at once.
#pragma once

#include <string>
#include <vector>

namespace telegrasp::test {

struct CaseCommand {
  std::vector<std::string> args;  ///< after "telegrasp"
  std::string workdir;            ///< the child's current directory (outputs without a path land here)
};

struct CaseOutcome {
  int code = -1;           ///< exit status, or -1 when killed by a signal or the time limit
  int signal = 0;          ///< the signal that ended the child (0: it exited)
  bool timed_out = false;  ///< killed after the limit
  double seconds = 0.0;
  std::string out, err;
};

enum class CaseMode { kInProcess, kBinary };

/// Runs every command, at most `parallel` at once, each killed after limit_s seconds.
std::vector<CaseOutcome> run_cases(const std::vector<CaseCommand>& commands, CaseMode mode, int parallel, double limit_s);

}  // namespace telegrasp::test
