// The validation report (`telegrasp validate --report FILE.html`): one self-contained HTML page (inline
// SVG and CSS, no scripts or external assets) with the validation figures and, over time, the
// area derivative dÂ/dt, the mode and supervisor state, the finger distances d̂0…d̂3, the clearance
// against the margin and the commands, with the problems the validation found marked in red.
// Series are downsampled for plotting to at most max_points per series (min/max per bucket, so
// spikes survive).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "telegrasp/analysis/validate.hpp"

namespace telegrasp {

struct ReportOptions {
  std::string title = "telegrasp session";
  std::size_t max_points = 2000;  ///< per series
  int width_px = 1100;
};

/// The page for a session's records and their validation.
std::string session_report_html(const std::vector<nlohmann::json>& records, const ValidationReport& report,
                                const ReportOptions& options = {});
/// Writes it; throws SessionLogError naming the path when it cannot.
void write_session_report(const std::filesystem::path& path, const std::vector<nlohmann::json>& records,
                          const ValidationReport& report, const ReportOptions& options = {});

/// Min/max-preserving downsampling of a series (NaN values are gaps and stay gaps): at most about
/// max_points points, each bucket represented by its minimum and maximum in time order.
void downsample_minmax(const std::vector<double>& t, const std::vector<double>& v, std::size_t max_points,
                       std::vector<double>& t_out, std::vector<double>& v_out);

}  // namespace telegrasp
