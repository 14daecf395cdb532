// The regression suite's reports: JUnit XML, the text and JSON summaries.
// (see telegrasp/regress/regress.hpp and docs/regress.md).
#include "telegrasp/regress/regress.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <limits>
#include <set>
#include <sstream>

#include "regress_support.hpp"

namespace telegrasp {

using namespace regress_detail;

// ---- reports ----

namespace {

struct SuiteStats {
  int tests = 0, failures = 0, errors = 0;
  double time_s = 0.0;
};

std::vector<std::pair<std::string, SuiteStats>> suites(const RegressReport& rep) {
  std::vector<std::pair<std::string, SuiteStats>> out;
  for (const CaseResult& c : rep.cases) {
    auto it = std::find_if(out.begin(), out.end(), [&](const auto& s) { return s.first == c.suite(); });
    if (it == out.end()) {
      out.push_back({c.suite(), {}});
      it = out.end() - 1;
    }
    ++it->second.tests;
    it->second.failures += c.error.empty() && !c.failures.empty();
    it->second.errors += !c.error.empty();
    it->second.time_s += c.time_s;
  }
  return out;
}

std::string shard_text(const ShardSpec& s) {
  if (s.source == "merge") return "merged shards";
  return s.whole() ? "whole corpus" : "shard " + describe_shard(s);
}

}  // namespace

std::string junit_xml(const RegressReport& rep) {
  std::ostringstream x;
  x << std::fixed << std::setprecision(6);
  const auto ss = suites(rep);
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x << "<testsuites name=\"telegrasp regress\" tests=\"" << rep.cases.size() << "\" failures=\"" << rep.failed() << "\" errors=\""
    << rep.errors() << "\" time=\"" << rep.wall_time_s << "\">\n";
  for (const auto& [name, st] : ss) {
    const std::string hand = name.substr(name.find('.') + 1);
    const auto setup = rep.setup_time_s.find(hand);
    x << "  <testsuite name=\"" << xml_escape(name) << "\" tests=\"" << st.tests << "\" failures=\"" << st.failures << "\" errors=\""
      << st.errors << "\" skipped=\"0\" time=\"" << st.time_s << "\">\n";
    x << "    <properties>\n      <property name=\"shard\" value=\"" << xml_escape(shard_text(rep.shard)) << "\"/>\n";
    if (setup != rep.setup_time_s.end()) x << "      <property name=\"hand_setup_time_s\" value=\"" << setup->second << "\"/>\n";
    x << "    </properties>\n";
    for (const CaseResult& c : rep.cases) {
      if (c.suite() != name) continue;
      x << "    <testcase classname=\"regress." << xml_escape(name) << "\" name=\"" << xml_escape(c.id) << "\" time=\"" << c.time_s << "\"";
      if (c.passed()) {
        x << "/>\n";
        continue;
      }
      x << ">\n";
      if (!c.error.empty()) {
        x << "      <error message=\"" << xml_escape(c.error) << "\" type=\"error\">" << xml_escape(c.error) << "</error>\n";
      } else {
        x << "      <failure message=\"" << xml_escape(c.failures.front()) << "\" type=\"regression\">"
          << xml_escape(join(c.failures, "\n")) << "</failure>\n";
      }
      x << "    </testcase>\n";
    }
    x << "  </testsuite>\n";
  }
  x << "</testsuites>\n";
  return x.str();
}

std::string summary_text(const RegressReport& rep) {
  std::ostringstream t;
  const int failed = rep.failed(), errors = rep.errors();
  const int passed = static_cast<int>(rep.cases.size()) - failed - errors;
  t << std::fixed << std::setprecision(2);
  t << "telegrasp regress: " << rep.cases.size() << " of " << rep.corpus_size << " cases (" << shard_text(rep.shard) << "): " << passed
    << " passed, " << failed << " failed, " << errors << " errors in " << rep.wall_time_s << " s\n";
  for (const auto& [name, st] : suites(rep))
    t << "  " << std::left << std::setw(28) << name << std::right << std::setw(4) << st.tests << " cases, " << std::setw(3)
      << st.tests - st.failures - st.errors << " passed  (" << st.time_s << " s)\n";
  for (const CaseResult& c : rep.cases) {
    if (c.passed()) continue;
    if (!c.error.empty()) t << "ERROR " << c.id << ": " << c.error << "\n";
    for (const auto& f : c.failures) t << "FAIL  " << c.id << ": " << f << "\n";
  }
  return t.str();
}

json summary_json(const RegressReport& rep) {
  json s = json::object();
  for (const auto& [name, st] : suites(rep))
    s[name] = {{"tests", st.tests}, {"failures", st.failures}, {"errors", st.errors}, {"time_s", st.time_s}};
  json failures = json::array();
  for (const CaseResult& c : rep.cases)
    if (!c.passed()) failures.push_back({{"id", c.id}, {"error", c.error}, {"failures", c.failures}});
  return json{{"cases", rep.cases.size()},
              {"corpus_size", rep.corpus_size},
              {"shard", {{"index", rep.shard.index}, {"count", rep.shard.count}, {"source", rep.shard.source}}},
              {"passed", static_cast<int>(rep.cases.size()) - rep.failed() - rep.errors()},
              {"failed", rep.failed()},
              {"errors", rep.errors()},
              {"wall_time_s", rep.wall_time_s},
              {"setup_time_s", rep.setup_time_s},
              {"suites", s},
              {"not_passed", failures}};
}

}  // namespace telegrasp
