// The session log's record schema: every record kind survives a round trip through the log (the typed
// record and its bytes); a record missing a required field, or with a field of the wrong type, is
// refused with an error naming the file, the line and the field; null in number fields is a
// non-finite value; unknown fields and kinds are ignored; the field names are the format's.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

#include "telegrasp/session/record_reader.hpp"
#include "telegrasp/session/records.hpp"
#include "telegrasp/session/session_log.hpp"

namespace telegrasp {
namespace {

using nlohmann::json;
namespace rf = record_field;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

HeaderRecord sample_header() {
  HeaderRecord h;
  h.hand = "robotiq_3f";
  h.rate_hz = 1000.0;
  h.margin_m = 0.001;
  h.operator_device = "simulated \"quoted\" ünïcode";
  h.gripper = "sim";
  h.started_utc = "2024-01-01T00:00:00Z";
  h.config = "(embedded default)";
  SessionObject can;
  can.name = "can #0";
  can.shape = record_value::kShapeCylinder;
  can.radius = 0.033;
  can.length = 0.12;
  can.mass = 0.3;
  can.X_BO.p = {0.01, -0.02, 0.1};
  can.X_BO.R = {0, -1, 0, 1, 0, 0, 0, 0, 1};
  SessionObject box;
  box.name = "box";
  box.shape = record_value::kShapeBox;
  box.size = {{0.02, 0.03, 0.04}};
  box.mass = 0.05;
  SessionObject compound;  // no shape
  compound.name = "compound";
  compound.mass = 0.2;
  h.objects = {can, box, compound};
  return h;
}

TickRecord sample_tick() {
  TickRecord r;
  r.t = 0.123456789;
  r.a = {10.5, kNaN, 255.0, 1.0 / 3.0};
  r.target = {11.0, 12.0, 13.0, 14.0};
  r.measured = {};
  r.mode = "basic";
  r.state = record_value::kStateTransition;
  r.clearance_m = 0.0011;
  r.grasping = true;
  r.area_hat = 2e-3;
  r.area_rate = kNaN;
  r.d_hat = {0.05, kNaN, 0.03, 0.02};
  r.work_us = 4.5;
  return r;
}

SampleRecord sample_sample() {
  SampleRecord r;
  r.t = 0.5;
  r.seq = 18446744073709551615ull;  // the largest: JSON's unsigned integers keep it
  r.tips = {std::array<double, 3>{0.01, 0.02, 0.03}, std::nullopt, std::array<double, 3>{kNaN, 0.1, 0.2}, std::nullopt,
            std::array<double, 3>{-0.01, 0.0, 1e-300}};
  r.glove = {0.1, 0.2, kNaN};
  return r;
}

PlanRecord sample_plan() {
  PlanRecord r;
  r.t = 4.622;
  r.from_mode = "basic";
  r.to_mode = "pinch";
  r.from = {1, 2, 3, 4};
  r.goal = {5, 6, 7, 8};
  r.status = record_value::kPlanSolved;
  r.reason = "";
  r.waypoints = {{1, 2, 3, 4}, {3, 4, 5, 6}, {5, 6, 7, 8}};
  r.times_s = {0.0, 0.1, 0.25};
  r.min_clearance_m = 0.0021;
  r.planning_s = 0.004;
  return r;
}

// Whether two values are the same, NaN equal to NaN.
bool same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }
template <class V>
bool same(const V& a, const V& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!same(a[i], b[i])) return false;
  return true;
}

// The record through the log's text (format, parse) and back into its type.
template <class Record>
Record through_log(const Record& r) {
  const std::string text = format_session_line(json(sample_header())) + format_session_line(json(r));
  const SessionLog log = parse_session(text, "rt.log");
  EXPECT_EQ(log.records.size(), 2u);
  EXPECT_FALSE(log.truncated);
  const Record back = read_record<Record>(log.records.back(), "rt.log:2");
  // The bytes too: the record read back writes the same line.
  EXPECT_EQ(format_session_line(json(back)), format_session_line(json(r)));
  return back;
}

TEST(SessionRecords, HeaderRoundTrip) {
  const HeaderRecord h = sample_header();
  const HeaderRecord back = read_record<HeaderRecord>(parse_session(format_session_line(json(h)), "h.log").records[0], "h.log:1");
  EXPECT_EQ(format_session_line(json(back)), format_session_line(json(h)));
  EXPECT_EQ(back.format, kSessionFormat);
  EXPECT_EQ(back.hand, h.hand);
  EXPECT_FALSE(back.actuation);
  EXPECT_EQ(back.rate_hz, 1000.0);
  EXPECT_EQ(back.margin_m, 0.001);
  EXPECT_EQ(back.operator_device, h.operator_device);
  EXPECT_EQ(back.gripper, h.gripper);
  EXPECT_EQ(back.config, h.config);
  EXPECT_EQ(back.started_utc, h.started_utc);
  ASSERT_EQ(back.objects.size(), 3u);
  EXPECT_EQ(back.objects[0].name, "can #0");
  EXPECT_EQ(back.objects[0].shape, record_value::kShapeCylinder);
  EXPECT_EQ(back.objects[0].radius, 0.033);
  EXPECT_EQ(back.objects[0].length, 0.12);
  EXPECT_FALSE(back.objects[0].size);
  EXPECT_EQ(back.objects[0].mass, 0.3);
  EXPECT_EQ(back.objects[0].X_BO.p, h.objects[0].X_BO.p);
  EXPECT_EQ(back.objects[0].X_BO.R, h.objects[0].X_BO.R);
  EXPECT_EQ(back.objects[1].size, h.objects[1].size);
  EXPECT_FALSE(back.objects[1].radius);
  EXPECT_FALSE(back.objects[2].shape);
  // An actuation file instead of a bundled hand; optional fields left out stay out.
  HeaderRecord a = h;
  a.hand.reset();
  a.actuation = "/some/where/actuation.yaml";
  a.gripper.reset();
  a.config.reset();
  const json ja = a;
  EXPECT_FALSE(ja.contains(rf::kHand));
  EXPECT_FALSE(ja.contains(rf::kGripper));
  EXPECT_FALSE(ja.contains(rf::kConfig));
  const HeaderRecord back_a = ja.get<HeaderRecord>();
  EXPECT_EQ(back_a.actuation, a.actuation);
  EXPECT_FALSE(back_a.hand);
  EXPECT_FALSE(back_a.gripper);
}

TEST(SessionRecords, TickRoundTrip) {
  const TickRecord r = sample_tick();
  const TickRecord b = through_log(r);
  EXPECT_EQ(b.t, r.t);
  EXPECT_TRUE(same(b.a, r.a));
  EXPECT_TRUE(std::isnan(b.a[1]));  // written as null
  EXPECT_TRUE(same(b.target, r.target));
  EXPECT_TRUE(b.measured.empty());
  EXPECT_EQ(b.mode, r.mode);
  EXPECT_EQ(b.state, r.state);
  EXPECT_EQ(b.clearance_m, r.clearance_m);
  EXPECT_TRUE(b.grasping);
  EXPECT_EQ(b.area_hat, r.area_hat);
  EXPECT_TRUE(std::isnan(b.area_rate));
  EXPECT_TRUE(same(b.d_hat, r.d_hat));
  EXPECT_EQ(b.work_us, r.work_us);
}

TEST(SessionRecords, SampleRoundTrip) {
  const SampleRecord r = sample_sample();
  const SampleRecord b = through_log(r);
  EXPECT_EQ(b.t, r.t);
  EXPECT_EQ(b.seq, r.seq);
  ASSERT_EQ(b.tips.size(), 5u);
  for (std::size_t f = 0; f < 5; ++f) {
    ASSERT_EQ(b.tips[f].has_value(), r.tips[f].has_value()) << f;
    if (r.tips[f]) {
      EXPECT_TRUE(same(*b.tips[f], *r.tips[f])) << f;
    }
  }
  EXPECT_TRUE(same(b.glove, r.glove));
}

TEST(SessionRecords, IntentPlanFeedbackRoundTrip) {
  const IntentRecord i = through_log(IntentRecord{1.5, record_value::kGraspEnd, "scissor"});
  EXPECT_EQ(i.t, 1.5);
  EXPECT_EQ(i.event, record_value::kGraspEnd);
  EXPECT_EQ(i.mode, "scissor");

  const PlanRecord p = sample_plan();
  const PlanRecord b = through_log(p);
  EXPECT_TRUE(b.solved());
  EXPECT_EQ(b.t, p.t);
  EXPECT_EQ(b.from_mode, p.from_mode);
  EXPECT_EQ(b.to_mode, p.to_mode);
  EXPECT_TRUE(same(b.from, p.from));
  EXPECT_TRUE(same(b.goal, p.goal));
  EXPECT_EQ(b.reason, p.reason);
  ASSERT_EQ(b.waypoints.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_TRUE(same(b.waypoints[k], p.waypoints[k]));
  EXPECT_TRUE(same(b.times_s, p.times_s));
  EXPECT_EQ(b.min_clearance_m, p.min_clearance_m);
  EXPECT_EQ(b.planning_s, p.planning_s);
  // A refused plan as the planner reports it (no trajectory: non-finite clearance).
  PlanRecord refused = p;
  refused.status = record_value::kPlanRefused;
  refused.reason = "goal in collision";
  refused.waypoints.clear();
  refused.times_s.clear();
  refused.min_clearance_m = kNaN;
  const PlanRecord rb = through_log(refused);
  EXPECT_FALSE(rb.solved());
  EXPECT_TRUE(rb.waypoints.empty());
  EXPECT_TRUE(std::isnan(rb.min_clearance_m));

  FeedbackRecord fb{2.0, {{0.1, 0.2, 0.3}, {0, 0, 0}, {kNaN, 1, 2}, {0, 0, -1}, {5, 5, 5}}, {0, 1, 2, 3, 4}};
  const FeedbackRecord fbb = through_log(fb);
  EXPECT_EQ(fbb.t, 2.0);
  ASSERT_EQ(fbb.forces.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k) EXPECT_TRUE(same(fbb.forces[k], fb.forces[k]));
  EXPECT_EQ(fbb.vibration, fb.vibration);
}

TEST(SessionRecords, HoldHoldCheckEventSummaryRoundTrip) {
  const HoldRecord h = through_log(HoldRecord{5.234, "ball #1", "precision_sphere", true, {100, 110, 120, 140}});
  EXPECT_EQ(h.t, 5.234);
  EXPECT_EQ(h.object, "ball #1");
  EXPECT_EQ(h.grasp, "precision_sphere");
  EXPECT_TRUE(h.active);
  EXPECT_EQ(h.a, (std::vector<double>{100, 110, 120, 140}));
  const HoldRecord end = through_log(HoldRecord{6.0, "ball #1", "precision_sphere", false, {}});
  EXPECT_FALSE(end.active);
  EXPECT_TRUE(end.a.empty());

  const HoldCheckRecord c = through_log(HoldCheckRecord{1.8, "can #0", "medium_wrap", false, 0.012, kNaN, "dropped"});
  EXPECT_EQ(c.t, 1.8);
  EXPECT_EQ(c.object, "can #0");
  EXPECT_EQ(c.grasp, "medium_wrap");
  EXPECT_FALSE(c.held);
  EXPECT_EQ(c.slip_m, 0.012);
  EXPECT_TRUE(std::isnan(c.rotation_rad));
  EXPECT_EQ(c.reason, "dropped");

  const EventRecord e = through_log(EventRecord{0.25, "estop", "button ✋\nnewline"});
  EXPECT_EQ(e.t, 0.25);
  EXPECT_EQ(e.what, "estop");
  EXPECT_EQ(e.detail, "button ✋\nnewline");

  SummaryRecord s;
  s.fields = {{"ticks", 12000}, {"tick", {{"p99", 35.9}}}, {"end", "duration reached"}};
  const SummaryRecord sb = through_log(s);
  EXPECT_EQ(sb.fields, s.fields);
  EXPECT_FALSE(sb.fields.contains(rf::kKind));
  EXPECT_EQ(json(sb)[rf::kKind], record_kind::kSummary);
}

// Every record kind, as the writer writes it, with the fields the reader requires.
struct KindCase {
  const char* kind;
  json record;
  std::vector<std::string> required;  // removing one of these is refused
  std::vector<std::string> optional;  // removing one of these is fine
};

std::vector<KindCase> kind_cases() {
  PlanRecord refused = sample_plan();
  refused.status = record_value::kPlanRefused;
  return {
      {record_kind::kTick,
       sample_tick(),
       {"t", "a", "target", "measured", "mode", "state", "clearance_m", "grasping", "area_hat", "area_rate", "d_hat", "work_us"},
       {}},
      {record_kind::kSample, sample_sample(), {"t", "seq", "tips", "glove"}, {}},
      {record_kind::kIntent, IntentRecord{1.0, record_value::kGraspStart, "basic"}, {"t", "event", "mode"}, {}},
      {record_kind::kPlan,
       sample_plan(),
       {"t", "from_mode", "to_mode", "status", "reason", "waypoints", "times_s", "min_clearance_m", "planning_s"},
       {"from", "goal"}},
      {record_kind::kPlan,
       refused,
       {"t", "from_mode", "to_mode", "status", "reason"},
       {"from", "goal", "waypoints", "times_s", "min_clearance_m", "planning_s"}},
      {record_kind::kFeedback, FeedbackRecord{2.0, {{1, 2, 3}}, {1}}, {"t", "forces", "vibration"}, {}},
      {record_kind::kHold, HoldRecord{3.0, "can", "medium_wrap", true, {1, 2, 3, 4}}, {"t", "object", "grasp", "active", "a"}, {}},
      {record_kind::kHoldCheck,
       HoldCheckRecord{4.0, "can", "medium_wrap", true, 0.001, 0.01, ""},
       {"t", "object", "grasp", "held", "slip_m", "rotation_rad", "reason"},
       {}},
      {record_kind::kEvent, EventRecord{5.0, "halt", "no input"}, {"t", "what", "detail"}, {}},
  };
}

// Reads header + record (as line 2 of "bad.log"); the error's message, or "" when it was accepted.
std::string refusal(const json& record) {
  const std::vector<json> records{json(sample_header()), record};
  try {
    read_records(records, "bad.log");
    return {};
  } catch (const SessionLogError& e) {
    return e.what();
  }
}

TEST(SessionRecords, TheWritersFieldsAreExactlyTheSchemas) {
  // The writer writes every field it has; the reader requires the required ones, tolerates the rest.
  for (const KindCase& c : kind_cases()) {
    std::set<std::string> written;
    for (const auto& [key, value] : c.record.items()) written.insert(key);
    std::set<std::string> listed{rf::kKind};
    listed.insert(c.required.begin(), c.required.end());
    listed.insert(c.optional.begin(), c.optional.end());
    EXPECT_EQ(written, listed) << c.kind << ": " << c.record.dump();
    EXPECT_EQ(refusal(c.record), "") << c.kind;
  }
}

TEST(SessionRecords, AMissingFieldIsRefusedNamingLineAndField) {
  for (const KindCase& c : kind_cases()) {
    for (const std::string& field : c.required) {
      json r = c.record;
      r.erase(field);
      const std::string want = std::string("bad.log:2: ") + c.kind + "." + field + ": missing";
      EXPECT_EQ(refusal(r), want) << r.dump();
    }
    for (const std::string& field : c.optional) {
      json r = c.record;
      r.erase(field);
      EXPECT_EQ(refusal(r), "") << c.kind << " without " << field;
    }
  }
  // The header's (line 1).
  const json h = sample_header();
  for (const char* field : {"format", "rate_hz", "margin_m", "operator", "objects", "started_utc"}) {
    json bad = h;
    bad.erase(field);
    try {
      read_records(std::vector<json>{bad}, "bad.log");
      ADD_FAILURE() << "accepted a header without " << field;
    } catch (const SessionLogError& e) {
      EXPECT_EQ(std::string(e.what()), std::string("bad.log:1: header.") + field + ": missing");
    }
  }
  json no_hand = h;
  no_hand.erase(rf::kHand);
  EXPECT_THROW(no_hand.get<HeaderRecord>(), SessionRecordError);
  try {
    read_records(std::vector<json>{no_hand}, "bad.log");
  } catch (const SessionLogError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("bad.log:1: header.hand: expected a bundled hand name", 0), 0u) << e.what();
  }
  for (const char* field : {"name", "mass", "X_BO"}) {
    json bad = h;
    bad[rf::kObjects][0].erase(field);
    try {
      read_records(std::vector<json>{bad}, "bad.log");
      ADD_FAILURE() << "accepted an object without " << field;
    } catch (const SessionLogError& e) {
      EXPECT_EQ(std::string(e.what()), std::string("bad.log:1: header.objects[0].") + field + ": missing");
    }
  }
}

TEST(SessionRecords, AFieldOfTheWrongTypeIsRefusedNamingLineAndField) {
  for (const KindCase& c : kind_cases()) {
    for (const std::string& field : c.required) {
      json r = c.record;
      r[field] = json::object();  // no field of these kinds is an object
      const std::string want = std::string("bad.log:2: ") + c.kind + "." + field + ": expected";
      EXPECT_EQ(refusal(r).rfind(want, 0), 0u) << refusal(r) << " (want " << want << ")";
    }
  }
  // Inside arrays and objects the index and the sub-field are named.
  json t = sample_tick();
  t[rf::kActuators][2] = "x";
  EXPECT_EQ(refusal(t), "bad.log:2: tick.a[2]: expected a number (or null)");
  json s = sample_sample();
  s[rf::kTips][2] = {1.0, 2.0};
  EXPECT_EQ(refusal(s), "bad.log:2: sample.tips[2]: expected 3 numbers");
  s = sample_sample();
  s[rf::kSeq] = -1;
  EXPECT_EQ(refusal(s), "bad.log:2: sample.seq: expected a non-negative integer");
  json p = sample_plan();
  p[rf::kWaypoints][1][0] = true;
  EXPECT_EQ(refusal(p), "bad.log:2: plan.waypoints[1][0]: expected a number (or null)");
  p = sample_plan();
  p[rf::kStatus] = "maybe";
  EXPECT_EQ(refusal(p), "bad.log:2: plan.status: expected \"solved\" or \"refused\"");
  json hd = sample_header();
  hd[rf::kObjects][0][rf::kPoseBO][rf::kRotation].erase(0);
  try {
    read_records(std::vector<json>{hd}, "bad.log");
    ADD_FAILURE();
  } catch (const SessionLogError& e) {
    EXPECT_EQ(std::string(e.what()), "bad.log:1: header.objects[0].X_BO.R: expected 9 numbers (row-major)");
  }
  hd = sample_header();
  hd[rf::kFormat] = "telegrasp-session/2";
  try {
    read_records(std::vector<json>{hd}, "bad.log");
    ADD_FAILURE();
  } catch (const SessionLogError& e) {
    EXPECT_EQ(std::string(e.what()), "bad.log:1: header.format: expected \"telegrasp-session/1\"");
  }
  // Time is never null: the reader needs it for the speed check.
  t = sample_tick();
  t[rf::kTime] = nullptr;
  EXPECT_EQ(refusal(t), "bad.log:2: tick.t: expected a number");
  // The wrong kind for the type asked for.
  EXPECT_THROW(json(sample_tick()).get<SampleRecord>(), SessionRecordError);
  try {
    read_record<SampleRecord>(json(sample_tick()), "x.log:7");
    ADD_FAILURE();
  } catch (const SessionLogError& e) {
    EXPECT_EQ(std::string(e.what()), "x.log:7: sample: expected a \"sample\" record, got \"tick\"");
  }
}

TEST(SessionRecords, ALogReadsIntoRecordsByKindWithTheirLines) {
  std::string text = format_session_line(json(sample_header()));
  text += format_session_line(json(sample_tick()));
  text += format_session_line(json(sample_sample()));
  json future = {{rf::kKind, "future_kind"}, {rf::kTime, 1.0}, {"x", 1}};
  text += format_session_line(future);
  json tick = sample_tick();
  tick["unknown_field"] = {1, 2};  // ignored
  text += format_session_line(tick);
  text += format_session_line(json(sample_plan()));
  text += format_session_line(json(EventRecord{2.0, "overrun", ""}));
  text += format_session_line(json(SummaryRecord{{{"ticks", 2}}}));
  const SessionRecords r = read_records(parse_session(text, "ok.log"));
  EXPECT_EQ(r.records, 8u);
  EXPECT_EQ(r.ticks.size(), 2u);
  EXPECT_EQ(r.ticks[1].index, 4u);
  EXPECT_EQ(r.where(r.ticks[1].index), "ok.log:5");
  EXPECT_EQ(r.samples.size(), 1u);
  EXPECT_EQ(r.plans.size(), 1u);
  EXPECT_EQ(r.events.size(), 1u);
  EXPECT_EQ(r.unknown, 1u);
  ASSERT_TRUE(r.summary);
  EXPECT_EQ(r.summary->record.fields["ticks"], 2);
  // Not a log: no header first, a second header, no records.
  const std::vector<json> no_header{json(sample_tick())};
  EXPECT_THROW(read_records(no_header, "x.log"), SessionLogError);
  try {
    read_records(std::vector<json>{json(sample_header()), json(sample_tick()), json(sample_header())}, "x.log", {1, 3, 9});
    ADD_FAILURE();
  } catch (const SessionLogError& e) {
    EXPECT_EQ(std::string(e.what()), "x.log:9: a second header");
  }
  EXPECT_THROW(read_records(std::vector<json>{}, "x.log"), SessionLogError);
}

// The names are the format's: what the service has always written (docs/session_log.md). A rename in
// the schema would make old logs unreadable, so the names are spelled out here once more.
TEST(SessionRecords, NamesAreTheFormats) {
  EXPECT_STREQ(kSessionFormat, "telegrasp-session/1");
  auto keys = [](const json& j) {
    std::set<std::string> out;
    for (const auto& [key, value] : j.items()) out.insert(key);
    return out;
  };
  using S = std::set<std::string>;
  EXPECT_EQ(keys(json(sample_header())),
            (S{"k", "format", "hand", "rate_hz", "margin_m", "operator", "gripper", "objects", "started_utc", "config"}));
  EXPECT_EQ(keys(json(sample_header())["objects"][0]), (S{"name", "shape", "radius", "length", "mass", "X_BO"}));
  EXPECT_EQ(keys(json(sample_header())["objects"][1]), (S{"name", "shape", "size", "mass", "X_BO"}));
  EXPECT_EQ(keys(json(sample_header())["objects"][0]["X_BO"]), (S{"p", "R"}));
  EXPECT_EQ(keys(json(sample_tick())), (S{"k", "t", "a", "target", "measured", "mode", "state", "clearance_m", "grasping", "area_hat",
                                          "area_rate", "d_hat", "work_us"}));
  EXPECT_EQ(keys(json(sample_sample())), (S{"k", "t", "seq", "tips", "glove"}));
  EXPECT_EQ(keys(json(IntentRecord{})), (S{"k", "t", "event", "mode"}));
  EXPECT_EQ(keys(json(sample_plan())), (S{"k", "t", "from_mode", "to_mode", "from", "goal", "status", "reason", "waypoints", "times_s",
                                          "min_clearance_m", "planning_s"}));
  EXPECT_EQ(keys(json(FeedbackRecord{})), (S{"k", "t", "forces", "vibration"}));
  EXPECT_EQ(keys(json(HoldRecord{})), (S{"k", "t", "object", "grasp", "active", "a"}));
  EXPECT_EQ(keys(json(HoldCheckRecord{})), (S{"k", "t", "object", "grasp", "held", "slip_m", "rotation_rad", "reason"}));
  EXPECT_EQ(keys(json(EventRecord{})), (S{"k", "t", "what", "detail"}));
  const std::vector<std::pair<const char*, const char*>> kinds{{record_kind::kHeader, "header"}, {record_kind::kTick, "tick"},
                                                               {record_kind::kSample, "sample"}, {record_kind::kIntent, "intent"},
                                                               {record_kind::kPlan, "plan"},     {record_kind::kFeedback, "feedback"},
                                                               {record_kind::kHold, "hold"},     {record_kind::kHoldCheck, "hold_check"},
                                                               {record_kind::kEvent, "event"},   {record_kind::kSummary, "summary"}};
  for (const auto& [constant, name] : kinds) EXPECT_STREQ(constant, name);
  EXPECT_STREQ(record_value::kNoMode, "none");
  EXPECT_STREQ(record_value::kStateTransition, "transition");
  EXPECT_STREQ(record_value::kPlanSolved, "solved");
  EXPECT_STREQ(record_value::kPlanRefused, "refused");
  EXPECT_STREQ(record_value::kGraspStart, "grasp_start");
  EXPECT_STREQ(record_value::kGraspEnd, "grasp_end");
  // JSON types: integers stay integers, doubles doubles (1000.0 is written "1000.0").
  const json h = sample_header();
  EXPECT_TRUE(h["rate_hz"].is_number_float());
  EXPECT_TRUE(json(sample_sample())["seq"].is_number_unsigned());
  EXPECT_TRUE(json(FeedbackRecord{0.0, {}, {1}})["vibration"][0].is_number_integer());
}

}  // namespace
}  // namespace telegrasp
