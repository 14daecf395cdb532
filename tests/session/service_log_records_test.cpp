// A session log written by the current service (the embedded default, shortened) reads back through
// the schema: every record converts to its typed record and writes back the same bytes, and the
// records' counts match the run's summary (ticks, log records, plans, grasps, hold checks, events).
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "support/test_paths.hpp"
#include "telegrasp/runtime/service.hpp"
#include "telegrasp/session/record_reader.hpp"
#include "telegrasp/session/records.hpp"
#include "telegrasp/session/session_log.hpp"

namespace telegrasp {
namespace {

using nlohmann::json;

// The record at `index` converted to its type and back to JSON (the kind decides the type).
json typed_round_trip(const json& record, const std::string& where) {
  const std::string* kind = record_kind_of(record);
  if (kind == nullptr) return nullptr;
  const std::string& k = *kind;
  if (k == record_kind::kHeader) return read_record<HeaderRecord>(record, where);
  if (k == record_kind::kTick) return read_record<TickRecord>(record, where);
  if (k == record_kind::kSample) return read_record<SampleRecord>(record, where);
  if (k == record_kind::kIntent) return read_record<IntentRecord>(record, where);
  if (k == record_kind::kPlan) return read_record<PlanRecord>(record, where);
  if (k == record_kind::kFeedback) return read_record<FeedbackRecord>(record, where);
  if (k == record_kind::kHold) return read_record<HoldRecord>(record, where);
  if (k == record_kind::kHoldCheck) return read_record<HoldCheckRecord>(record, where);
  if (k == record_kind::kEvent) return read_record<EventRecord>(record, where);
  if (k == record_kind::kSummary) return read_record<SummaryRecord>(record, where);
  ADD_FAILURE() << where << ": the service wrote a kind the schema does not know: " << k;
  return nullptr;
}

TEST(ServiceLog, ReadsBackIntoRecordsThatMatchTheSummary) {
  const auto dir = test::temp_dir("service_log_records");
  const auto session = dir / "s.log";
  ServiceConfig config;
  config.duration_s = 6.0;  // the first grasp, a mode switch with its plan, hold checks
  json summary;
  {
    TeleopService service(config, session);
    summary = service.run();
  }
  ASSERT_EQ(summary["log_records_dropped"].get<long>(), 0) << summary.dump();

  // Every line: typed and back, byte for byte.
  std::ifstream in(session, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  const SessionLog log = parse_session(text.str(), session.string());
  ASSERT_FALSE(log.truncated) << log.truncation;
  std::istringstream lines(text.str());
  std::string line;
  for (std::size_t i = 0; std::getline(lines, line); ++i) {
    ASSERT_LT(i, log.records.size());
    const std::string where = session.string() + ":" + std::to_string(i + 1);
    EXPECT_EQ(format_session_line(typed_round_trip(log.records[i], where)), line + "\n") << where;
  }

  const SessionRecords r = read_records(log);
  ASSERT_TRUE(r.summary);
  EXPECT_EQ(r.summary->index, r.records - 1);  // the last record
  const json& s = r.summary->record.fields;
  EXPECT_EQ(s, [&] {
    json body = summary;
    body.erase(record_field::kKind);
    return body;
  }());
  EXPECT_EQ(r.header.hand, config.hand);
  EXPECT_EQ(r.header.rate_hz, config.rate_hz);
  EXPECT_EQ(r.header.margin_m, config.margin_m);
  EXPECT_EQ(r.unknown, 0u);
  EXPECT_EQ(static_cast<long>(r.records), s["log_records"].get<long>());
  EXPECT_EQ(static_cast<long>(r.ticks.size()), s["tick"]["ticks"].get<long>());
  EXPECT_GT(r.ticks.size(), 5000u);
  EXPECT_EQ(static_cast<long>(r.plans.size()), s["transitions"]["planned"].get<long>());
  const auto grasp_starts =
      std::count_if(r.intents.begin(), r.intents.end(), [](const auto& x) { return x.record.event == record_value::kGraspStart; });
  EXPECT_EQ(grasp_starts, s["grasps"]["detected"].get<long>());
  EXPECT_GE(grasp_starts, 1);
  EXPECT_EQ(static_cast<long>(r.hold_checks.size()), s["holds"]["validated"].get<long>());
  const auto held = std::count_if(r.hold_checks.begin(), r.hold_checks.end(), [](const auto& x) { return x.record.held; });
  EXPECT_EQ(held, s["holds"]["held"].get<long>());
  auto events = [&](const std::string& what) {
    return std::count_if(r.events.begin(), r.events.end(), [&](const auto& x) { return x.record.what == what; });
  };
  EXPECT_EQ(events("stale_input"), s["safety"]["stale_input_events"].get<long>());
  EXPECT_EQ(events("halt"), s["safety"]["halts"].get<long>());
  EXPECT_EQ(events("overrun"), s["tick"]["overruns"].get<long>());
  // Every tick's command has the hand's actuators; times increase.
  for (std::size_t k = 0; k < r.ticks.size(); ++k) {
    ASSERT_EQ(r.ticks[k].record.a.size(), 4u) << r.where(r.ticks[k].index);
    if (k > 0) {
      ASSERT_GT(r.ticks[k].record.t, r.ticks[k - 1].record.t) << r.where(r.ticks[k].index);
    }
  }
}

}  // namespace
}  // namespace telegrasp
