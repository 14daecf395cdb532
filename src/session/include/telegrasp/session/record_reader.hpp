// A whole session log as typed records (telegrasp/session/records.hpp), sorted by kind in file order,
// each with its index in the log so that errors and findings can name its line.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "telegrasp/session/records.hpp"
#include "telegrasp/session/session_log.hpp"

namespace telegrasp {

/// A record and where it was: `index` into the log's records (SessionRecords::where names its line).
template <class Record>
struct Located {
  std::size_t index = 0;
  Record record;
};

struct SessionRecords {
  std::string source;              ///< names the log in messages
  std::vector<std::size_t> lines;  ///< 1-based line of each record (empty: index + 1)
  std::size_t records = 0;         ///< records in the log, every kind counted

  HeaderRecord header;  ///< the first record
  std::vector<Located<TickRecord>> ticks;
  std::vector<Located<SampleRecord>> samples;
  std::vector<Located<IntentRecord>> intents;
  std::vector<Located<PlanRecord>> plans;
  std::vector<Located<FeedbackRecord>> feedback;
  std::vector<Located<HoldRecord>> holds;
  std::vector<Located<HoldCheckRecord>> hold_checks;
  std::vector<Located<EventRecord>> events;
  std::optional<Located<SummaryRecord>> summary;  ///< the last summary record, when there is one
  std::size_t unknown = 0;                        ///< records of kinds this version does not know (skipped)

  /// "SOURCE:LINE" of the record at `index`.
  std::string where(std::size_t index) const;
};

/// Reads every record into its typed form. The first record must be the header and no other may be
/// one; records of unknown kinds need only a number "t" (forward compatible). Throws SessionLogError
/// "SOURCE:LINE: KIND.FIELD: why" for the first record that does not follow the schema, and
/// "SOURCE: no records …" for an empty log.
SessionRecords read_records(const std::vector<nlohmann::json>& records, const std::string& source,
                            const std::vector<std::size_t>& lines = {});
/// The same for a log read by read_session (its path and line numbers).
SessionRecords read_records(const SessionLog& log);

}  // namespace telegrasp
