// Runs the telegrasp binary as a user would and captures its exit code, stdout and stderr.
#pragma once

#include <string>

namespace telegrasp::test {

struct CliRun {
  int code = -1;
  std::string out, err;
};

/// `telegrasp <args>` through the shell (args are not quoted further).
CliRun run_telegrasp(const std::string& args);

}  // namespace telegrasp::test
