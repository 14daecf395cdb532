#include "problems.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

namespace telegrasp::analysis_detail {

std::string figure(double v, int digits) {
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

void ProblemLog::add(double t, const std::string& kind, const std::string& detail, long seq) {
  ++r_.problems;
  auto& last = last_seq_[kind];
  const bool continues = seq >= 0 && last.first >= 0 && seq == last.first + 1;
  last.first = seq;
  if (continues) {
    if (last.second < r_.marks.size()) r_.marks[last.second].t_end = t;
    return;
  }
  if (r_.first_problems.size() < o_.max_first_problems) r_.first_problems.push_back({t, kind, detail, t});
  if (r_.marks.size() < o_.max_marks) {
    last.second = r_.marks.size();
    r_.marks.push_back({t, kind, {}, t});
  } else {
    last.second = std::numeric_limits<std::size_t>::max();
  }
}

}  // namespace telegrasp::analysis_detail
