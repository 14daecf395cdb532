// The validation report (`telegrasp validate --report FILE.html`): one self-contained HTML page (inline
// SVG and CSS, no scripts or external assets) with the validation figures and, over time, the
// area derivative dÂ/dt, the mode and supervisor state, the finger distances d̂0…d̂3, the clearance
// against the margin and the commands, with the problems the validation found marked in red.
// Series are downsampled for plotting to at most max_points per series (min/max per bucket, so
// spikes survive). The records are read through the schema (telegrasp/session/record_reader.hpp);
// the plots are drawn by SvgPlot (telegrasp/analysis/svg_plot.hpp).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "telegrasp/analysis/svg_plot.hpp"
#include "telegrasp/analysis/validate.hpp"

namespace telegrasp {

struct ReportOptions {
  std::string title = "telegrasp session";
  std::size_t max_points = 2000;  ///< per series
  int width_px = 1100;
  std::string source = "session";  ///< names the records in errors (a record that does not follow the schema)
};

/// The page for a session's records and their validation. Throws SessionLogError for records that do
/// not follow the schema (validate_session refuses the same records first).
std::string session_report_html(const std::vector<nlohmann::json>& records, const ValidationReport& report,
                                const ReportOptions& options = {});
/// Writes it whole (telegrasp/util/output_file.hpp: a temporary file renamed into place); throws
/// OutputFileError naming the path and the OS error when a write fails (nothing partial left behind),
/// OutputPathError for a path that cannot be an output, SessionLogError for records off the schema.
void write_session_report(const std::filesystem::path& path, const std::vector<nlohmann::json>& records, const ValidationReport& report,
                          const ReportOptions& options = {});

}  // namespace telegrasp
