// telegrasp — dexterous teleoperation of robot hands (the command line; docs/ and `telegrasp --help`).
#include <signal.h>

#include <cstring>

#include "commands.hpp"

namespace {

// `telegrasp run` treats SIGINT/SIGTERM as a clean stop and SIGUSR1 as the e-stop from its first moment:
// the three are blocked here, as early as the program can run code (an ELF constructor of the
// executable, before its other static initialisation and main), and stay pending until cmd_run has
// installed its handlers and unblocks them. Other commands keep the default dispositions.
bool is_run(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (argv[i][0] == '-') continue;  // global flags before the command (--json)
    return std::strcmp(argv[i], "run") == 0;
  }
  return false;
}

__attribute__((constructor(101))) void hold_run_signals(int argc, char** argv, char**) {
  if (argv == nullptr || !is_run(argc, argv)) return;
  sigset_t set;
  sigemptyset(&set);
  for (int s : {SIGINT, SIGTERM, SIGUSR1}) sigaddset(&set, s);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

}  // namespace

int main(int argc, char** argv) { return telegrasp::cli::run_cli(argc, argv); }
