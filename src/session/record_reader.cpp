#include "telegrasp/session/record_reader.hpp"

namespace telegrasp {

using nlohmann::json;

std::string SessionRecords::where(std::size_t index) const {
  const std::size_t line = index < lines.size() ? lines[index] : index + 1;
  return source + ":" + std::to_string(line);
}

SessionRecords read_records(const std::vector<json>& records, const std::string& source, const std::vector<std::size_t>& lines) {
  SessionRecords out;
  out.source = source;
  out.lines = lines;
  out.records = records.size();
  if (records.empty()) throw SessionLogError(source + ": no records (a session log starts with a header)");
  const std::string* first = record_kind_of(records.front());
  if (first == nullptr || *first != record_kind::kHeader)
    throw SessionLogError(out.where(0) + ": the first record is not a header (not a session log?)");
  out.header = read_record<HeaderRecord>(records.front(), out.where(0));

  for (std::size_t i = 1; i < records.size(); ++i) {
    const json& r = records[i];
    const std::string* kind = record_kind_of(r);
    if (kind == nullptr) throw SessionLogError(out.where(i) + ": record without \"" + record_field::kKind + "\"");
    const std::string& k = *kind;
    auto add = [&](auto& list) {
      using Record = decltype(list.front().record);
      list.push_back({i, read_record<Record>(r, out.where(i))});
    };
    if (k == record_kind::kTick) add(out.ticks);
    else if (k == record_kind::kSample) add(out.samples);
    else if (k == record_kind::kIntent) add(out.intents);
    else if (k == record_kind::kPlan) add(out.plans);
    else if (k == record_kind::kFeedback) add(out.feedback);
    else if (k == record_kind::kHold) add(out.holds);
    else if (k == record_kind::kHoldCheck) add(out.hold_checks);
    else if (k == record_kind::kEvent) add(out.events);
    else if (k == record_kind::kSummary) out.summary = Located<SummaryRecord>{i, read_record<SummaryRecord>(r, out.where(i))};
    else if (k == record_kind::kHeader) throw SessionLogError(out.where(i) + ": a second header");
    else {  // a kind from a later version: only its time is checked
      const auto t = r.find(record_field::kTime);
      if (t == r.end() || !t->is_number())
        throw SessionLogError(out.where(i) + ": " + k + "." + record_field::kTime + ": expected a number");
      ++out.unknown;
    }
  }
  return out;
}

SessionRecords read_records(const SessionLog& log) { return read_records(log.records, log.path.string(), log.record_lines); }

}  // namespace telegrasp
