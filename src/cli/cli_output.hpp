// The commands that write files: run_guarded (bad input → one "error:" line, exit 2) plus the output
// rule of telegrasp/util/output_file.hpp — a write that failed (a full disk, /dev/full, an I/O error)
// is a runtime fault: one "error:" line naming the file and the OS error, exit 1. Output paths that
// cannot be outputs (a directory, a missing directory, one of the command's inputs) are bad input
// (OutputPathError is a std::invalid_argument: exit 2 through run_guarded).
#pragma once

#include <functional>
#include <iostream>

#include "cli_support.hpp"
#include "telegrasp/util/output_file.hpp"

namespace telegrasp::cli {

inline int run_guarded_output(const std::function<int()>& body) {
  try {
    return run_guarded(body);
  } catch (const OutputFileError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace telegrasp::cli
