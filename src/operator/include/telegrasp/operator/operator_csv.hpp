// Operator recordings as CSV (the input of `telegrasp detect`, `map`, `calibrate`).
//
// Header (any column order, extra unknown columns rejected so typos do not pass silently):
//   t                                   s, strictly increasing
//   thumb_x,thumb_y,thumb_z, index_*, middle_*   fingertips in the device frame, m (required unless
//                                       every glove joint is given)
//   ring_*, pinky_*                     optional fingertips
//   <human_hand joint>                  optional glove joint angles in rad, named as the human_hand
//                                       model's joints (thumb_cmc_abduction, index_mcp, ...)
// Lines starting with '#' and blank lines are skipped. Values may be "nan" (a dropped device value:
// the pipeline rejects that sample and holds its last output); anything else that is not a number,
// a wrong field count, or a time that is not increasing is an error naming the file and line.
#pragma once

#include <filesystem>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "telegrasp/operator/operator_sample.hpp"

namespace telegrasp {

struct CsvError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct OperatorRecording {
  std::vector<OperatorSample> samples;
  bool has_positions = false;              ///< thumb, index and middle columns present
  bool has_glove = false;                  ///< every glove joint column present
  std::vector<std::string> glove_columns;  ///< the glove joints present (possibly a subset)
  std::vector<int> lines;                  ///< the file's line (1-based) each sample came from
};

/// The 20 glove joint names in human_hand actuator order.
std::span<const char* const> glove_joint_names();

/// Reads and validates a recording. When the file has glove joints but no fingertip columns, the
/// caller runs them through the human-hand FK (GloveFk) to get fingertips.
OperatorRecording read_operator_csv(const std::filesystem::path& path);

/// A CSV field without surrounding blanks (space, tab, CR); the fields of a line split at commas, each
/// trimmed (no quoting: the project's CSVs carry numbers and names). Shared by the project's CSV readers.
std::string csv_trim(const std::string& s);
std::vector<std::string> csv_split_fields(const std::string& line);

/// Writes samples (fingertips present in the first sample decide the columns; glove joints when
/// with_glove). Full double precision. Written whole (telegrasp/util/output_file.hpp): throws
/// OutputFileError when a write fails (nothing partial left), OutputPathError for a path that cannot be an output.
void write_operator_csv(const std::filesystem::path& path, std::span<const OperatorSample> samples, bool with_glove);

}  // namespace telegrasp
