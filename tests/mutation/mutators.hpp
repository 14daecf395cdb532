// Seeded structured mutations of telegrasp's input formats, each with what a correct program must do
// with it: the exit statuses allowed, and whether it is neutral (the same meaning as the unmutated
// input, so the same result). The generators parse with libraries the code under test does not use for
// the purpose (tinyxml2 re-serialisation, yaml-cpp's emitter, zlib's CRC), so a mutant is what it
// claims to be.
#pragma once

#include <cstdint>
#include <random>
#include <set>
#include <string>
#include <vector>

namespace telegrasp::test {

struct Mutant {
  std::string name;       ///< what was done, for the failure message
  std::string text;       ///< the mutated file
  std::set<int> allowed;  ///< exit statuses a correct program may give
  bool neutral = false;   ///< same meaning as the base: same status and same output
};

inline const std::set<int> kReject{2};
inline const std::set<int> kUsedOrRejected{0, 2};

/// What the generic byte-level mutations mean for a format.
struct TextRules {
  bool bom_neutral = true;                  ///< a UTF-8 byte order mark in front changes nothing
  bool crlf_neutral = true;                 ///< CRLF line ends change nothing
  std::set<int> damaged = kUsedOrRejected;  ///< truncation, bit flips, binary bytes, deleted or repeated lines
  std::set<int> empty = kReject;            ///< an empty file
};

/// Truncation, bit flips, binary bytes, NULs, BOM, CRLF, empty, deleted/duplicated/swapped lines.
std::vector<Mutant> text_mutants(const std::string& base, const TextRules& rules, std::mt19937_64& rng, int count);

/// URDF: numbers in attributes (NaN, inf, 1e400, words, subnormal, huge, wrong counts), removed,
/// duplicated and reordered elements, removed attributes, cycles, second parents, dangling and
/// self references, unknown joint types, extension elements. The base is re-serialised by tinyxml2
/// first (xml_base()), so neutral mutants compare against the same bytes' meaning.
std::string xml_base(const std::string& urdf);
std::vector<Mutant> urdf_mutants(const std::string& urdf, std::mt19937_64& rng, int count);

/// YAML documents (actuation, calibration, service config): numeric scalars made NaN/inf/huge/words/
/// subnormal, scalars turned into maps or sequences and back, keys removed, duplicated, reordered,
/// unknown keys added (unknown_keys: the statuses allowed for them), non-scalar keys. The base is
/// re-emitted by yaml-cpp first (yaml_base()).
std::string yaml_base(const std::string& yaml);
std::vector<Mutant> yaml_mutants(const std::string& yaml, const std::set<int>& unknown_keys, std::mt19937_64& rng, int count);

/// CSV with a header row: cells made NaN/inf/huge/words/empty/subnormal, columns deleted, duplicated
/// and reordered, rows shortened, lengthened, swapped, repeated, deleted. `time_column` is the column
/// that must increase; `nan_is_dropped` when the format reads "nan" as a dropped value (the operator
/// CSV) rather than bad input.
struct CsvRules {
  std::string time_column = "t";
  bool nan_is_dropped = false;
  std::set<int> unknown_column = kUsedOrRejected;
  /// Every finite number is a valid value outside the time column (positions, angles: no range), so a
  /// subnormal, zero or negative zero there must be used (exit 0), not refused.
  bool any_finite_value = false;
};
std::vector<Mutant> csv_mutants(const std::string& csv, const CsvRules& rules, std::mt19937_64& rng, int count);

/// The session log (docs/session_log.md): records with a recomputed CRC whose fields are removed, of the
/// wrong type, null (NaN) or huge; duplicated, swapped and deleted records; bit flips without a new CRC;
/// reordered fields and unknown fields and kinds (neutral). Allowed statuses are validate's: 0 clean,
/// 2 bad input, 3 problems found.
std::vector<Mutant> session_log_mutants(const std::string& log, std::mt19937_64& rng, int count);

/// The session log line for a JSON text (CRC-32 of the text, 8 lowercase hex digits, a space, the text).
std::string session_log_line(const std::string& json_text);

}  // namespace telegrasp::test
