// `telegrasp validate SESSION [--report FILE.html] [--json]`: offline validation of a session log
// (telegrasp/analysis/validate.hpp, docs/session_log.md). Exit 0 when the log was read and nothing was
// found (truncated or not), 3 when problems were found (the output says what, prominently), 2 for a
// corrupt log or bad input, 1 when the report could not be written. The report is written whatever
// validate finds (exit 0 or 3): to a temporary file renamed into place, never onto the log itself.
#include <iostream>
#include <optional>
#include <string>

#include "cli_support.hpp"
#include "commands.hpp"
#include "telegrasp/analysis/report.hpp"
#include "telegrasp/analysis/validate.hpp"
#include "telegrasp/session/record_reader.hpp"
#include "telegrasp/session/session_log.hpp"
#include "telegrasp/util/output_file.hpp"

namespace telegrasp::cli {

int cmd_validate(const std::string& session, const std::optional<std::string>& report_path, bool json) {
  return run_guarded([&]() -> int {
    if (report_path) {
      check_output_path(*report_path, "--report");
      refuse_output_onto_input(*report_path, "--report", session, "SESSION");
      refuse_output_onto_input(*report_path, "--report", session_summary_path(session), "SESSION's summary");
    }
    SessionLog log;
    ValidationReport report;
    try {
      log = read_session(session);
      report = validate_session(log);
      if (report_path) {
        // The hand's actuation file the header names is an input too.
        const HeaderRecord header = read_records(log).header;
        if (header.actuation) refuse_output_onto_input(*report_path, "--report", *header.actuation, "header's actuation");
        // And every file of the hand it names (a bundled name included: its URDF and actuation file).
        refuse_output_onto_hand(*report_path, "--report", load_session_hand(header, session));
        ReportOptions ro;
        ro.title = "telegrasp session " + session;
        write_session_report(*report_path, log.records, report, ro);
      }
    } catch (const SessionLogError& e) {
      throw InputError(e.what());
    }
    if (json) {
      nlohmann::json j = report.to_json();
      j["session"] = session;
      if (report_path) j["report"] = *report_path;
      if (log.truncated) j["truncation"] = log.truncation;
      std::cout << j.dump(2) << "\n";
    } else {
      std::cout << report.to_text();
      if (log.truncated) std::cout << "note: " << log.truncation << "\n";
      if (report_path) std::cout << "report: " << *report_path << "\n";
    }
    if (!report.clean()) {
      std::cerr << "warning: " << report.problems << " problem(s) found in " << session << "\n";
      return 3;
    }
    return 0;
  });
}

}  // namespace telegrasp::cli
