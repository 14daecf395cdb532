// (private to telegrasp::analysis) The validator's problem log: every problem counted in the report,
// the first few kept with their details, and each problem's time kept as a mark for the report's
// plots; problems of one kind on consecutive ticks form one run (listed and marked once, with its end).
#pragma once

#include <map>
#include <string>
#include <utility>

#include "telegrasp/analysis/validate.hpp"

namespace telegrasp::analysis_detail {

/// A figure in a problem's text: %.*g, "nan"/"inf"/"-inf" for non-finite values.
std::string figure(double v, int digits = 6);

class ProblemLog {
 public:
  /// Adds to report.problems, report.first_problems (up to options.max_first_problems) and
  /// report.marks (up to options.max_marks). Both references must outlive the log.
  ProblemLog(ValidationReport& report, const ValidationOptions& options) : r_(report), o_(options) {}
  /// One problem at time t. `seq`: the tick index for per-tick kinds (the same kind on consecutive
  /// ticks extends the previous run instead of listing a new problem), -1 for the others.
  void add(double t, const std::string& kind, const std::string& detail, long seq = -1);

 private:
  ValidationReport& r_;
  const ValidationOptions& o_;
  std::map<std::string, std::pair<long, std::size_t>> last_seq_;  // kind → (last tick index, its mark)
};

}  // namespace telegrasp::analysis_detail
