// The session log: writer/reader round trip, torn last records, corruption with line numbers, the CRC
// (checked independently with zlib), the flush policy and the atomic summary.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "support/test_paths.hpp"
#include "telegrasp/session/records.hpp"
#include "telegrasp/session/session_log.hpp"

namespace telegrasp {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;
namespace rf = record_field;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void spit(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << text;
}

std::vector<json> sample_records(int n) {
  std::vector<json> r;
  r.push_back({{rf::kKind, record_kind::kHeader},
               {rf::kFormat, kSessionFormat},
               {rf::kHand, "robotiq_3f"},
               {rf::kRateHz, 1000},
               {rf::kMarginM, 0.001},
               {rf::kOperator, "simulated \"quoted\" ünïcode\nnewline"},
               {rf::kObjects, json::array()}});
  for (int i = 0; i < n; ++i) {
    json t = {{rf::kKind, i % 3 == 0 ? record_kind::kSample : record_kind::kTick},
              {rf::kTime, i * 1e-3 + 1e-12},
              {rf::kActuators, {0.1 * i, 1e-300, -2.5, 255.0}},
              {rf::kMode, "basic"},
              {rf::kGrasping, i % 2 == 0},
              {rf::kDHat, {0.01, nullptr, 0.03, 1.0 / 3.0}}};
    r.push_back(t);
  }
  r.push_back({{rf::kKind, record_kind::kSummary}, {"ticks", n}});
  return r;
}

fs::path write_log(const fs::path& dir, const std::vector<json>& records, const FlushPolicy& policy = {}) {
  const fs::path p = dir / "session.log";
  SessionLogWriter w(policy);
  w.open(p);
  for (const auto& r : records) w.append(r);
  w.close();
  return p;
}

TEST(SessionLog, RoundTrip) {
  const auto dir = test::temp_dir("session_log_rt");
  const auto records = sample_records(50);
  const fs::path p = write_log(dir, records);
  const SessionLog log = read_session(p);
  EXPECT_FALSE(log.truncated);
  EXPECT_EQ(log.lines, records.size());
  ASSERT_EQ(log.records.size(), records.size());
  for (std::size_t i = 0; i < records.size(); ++i) {
    EXPECT_EQ(log.records[i], records[i]) << "record " << i;
    EXPECT_EQ(log.record_lines[i], i + 1);
  }
  // Doubles survive exactly (the validator's continuity test relies on it).
  EXPECT_EQ(log.records[2][rf::kTime].get<double>(), 1 * 1e-3 + 1e-12);
  EXPECT_EQ(log.records[4][rf::kDHat][3].get<double>(), 1.0 / 3.0);
}

TEST(SessionLog, CrcIsZlibCrc32OfTheJsonText) {
  const auto dir = test::temp_dir("session_log_crc");
  const json rec = {{rf::kKind, record_kind::kEvent}, {rf::kTime, 1.25}, {rf::kWhat, "estop"}, {rf::kDetail, "button ✋"}};
  const fs::path p = write_log(dir, {rec});
  const std::string text = slurp(p);
  ASSERT_FALSE(text.empty());
  ASSERT_EQ(text.back(), '\n');
  ASSERT_EQ(std::count(text.begin(), text.end(), '\n'), 1);
  ASSERT_GT(text.size(), 10u);
  EXPECT_EQ(text[8], ' ');
  const std::string hex = text.substr(0, 8);
  for (char c : hex) EXPECT_TRUE((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f')) << hex;
  const std::string js = text.substr(9, text.size() - 10);
  EXPECT_EQ(json::parse(js), rec);
  const uLong crc = crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(js.data()), static_cast<uInt>(js.size()));
  char want[9];
  std::snprintf(want, sizeof want, "%08lx", crc);
  EXPECT_EQ(hex, std::string(want));
  EXPECT_EQ(format_session_line(rec), text);
  // The well-known check value of CRC-32: "123456789" → cbf43926.
  EXPECT_EQ(session_crc32("123456789"), 0xcbf43926u);
}

TEST(SessionLog, TornWriteAtEveryOffsetKeepsEveryCompleteRecord) {
  const auto dir = test::temp_dir("session_log_torn");
  const auto records = sample_records(12);
  const fs::path p = write_log(dir, records);
  const std::string full = slurp(p);
  std::vector<std::size_t> line_end;  // offset just past each '\n'
  for (std::size_t i = 0; i < full.size(); ++i)
    if (full[i] == '\n') line_end.push_back(i + 1);
  ASSERT_EQ(line_end.size(), records.size());
  const fs::path cut = dir / "cut.log";
  int checked = 0;
  for (std::size_t n = 1; n < full.size(); ++n) {
    const std::size_t complete = static_cast<std::size_t>(std::upper_bound(line_end.begin(), line_end.end(), n) - line_end.begin());
    const bool at_boundary = std::binary_search(line_end.begin(), line_end.end(), n);
    SessionLog log;
    if (n % 50 == 0) {  // through the file system (the rest in memory: the same parser)
      spit(cut, full.substr(0, n));
      ASSERT_NO_THROW(log = read_session(cut)) << "cut at " << n;
    } else {
      ASSERT_NO_THROW(log = parse_session(std::string_view(full).substr(0, n), cut.string())) << "cut at " << n;
    }
    EXPECT_EQ(log.truncated, !at_boundary) << "cut at " << n;
    ASSERT_EQ(log.records.size(), complete) << "cut at " << n;
    for (std::size_t i = 0; i < complete; ++i) ASSERT_EQ(log.records[i], records[i]) << "cut at " << n;
    EXPECT_EQ(log.lines, complete + (at_boundary ? 0 : 1));
    if (!at_boundary) {
      EXPECT_NE(log.truncation.find(":" + std::to_string(complete + 1) + ":"), std::string::npos) << log.truncation;
    }
    ++checked;
  }
  EXPECT_GT(checked, 1000);
}

TEST(SessionLog, TornLastLineWithNewlineButBadChecksumIsTruncation) {
  const auto dir = test::temp_dir("session_log_torn2");
  const auto records = sample_records(5);
  const fs::path p = write_log(dir, records);
  std::string text = slurp(p);
  // A last line of zeros (a file system that extended the file before the data reached it).
  text += std::string(40, '\0') + "\n";
  spit(p, text);
  const SessionLog log = read_session(p);
  EXPECT_TRUE(log.truncated);
  EXPECT_EQ(log.records.size(), records.size());
  // The same damage on the real last record.
  text = slurp(dir / "session.log");
  text.resize(text.size() - 41);
  text[text.size() - 5] ^= 0x01;
  spit(p, text);
  const SessionLog log2 = read_session(p);
  EXPECT_TRUE(log2.truncated);
  EXPECT_EQ(log2.records.size(), records.size() - 1);
}

TEST(SessionLog, CorruptMiddleRecordNamesTheLine) {
  const auto dir = test::temp_dir("session_log_corrupt");
  const auto records = sample_records(10);
  const fs::path p = write_log(dir, records);
  const std::string full = slurp(p);
  std::vector<std::size_t> line_start{0};
  for (std::size_t i = 0; i + 1 < full.size(); ++i)
    if (full[i] == '\n') line_start.push_back(i + 1);
  ASSERT_EQ(line_start.size(), records.size());
  const fs::path bad = dir / "bad.log";
  for (std::size_t line = 0; line + 1 < records.size(); ++line) {  // every line but the last
    const std::size_t len = (line + 1 < line_start.size() ? line_start[line + 1] : full.size()) - line_start[line] - 1;
    for (std::size_t off : {std::size_t{0}, std::size_t{3}, std::size_t{8}, std::size_t{9}, len / 2, len - 1}) {
      std::string text = full;
      char& c = text[line_start[line] + off];
      c = static_cast<char>(c ^ 0x01);
      if (c == '\n') continue;
      spit(bad, text);
      try {
        read_session(bad);
        ADD_FAILURE() << "no error for a flipped byte at line " << line + 1 << " offset " << off;
      } catch (const SessionLogError& e) {
        const std::string want = bad.string() + ":" + std::to_string(line + 1) + ":";
        EXPECT_EQ(std::string(e.what()).rfind(want, 0), 0u) << e.what() << " (want " << want << ")";
      }
    }
  }
  // The same flip on the last line is a torn write, not corruption.
  std::string text = full;
  text[line_start.back() + 20] ^= 0x01;
  spit(bad, text);
  EXPECT_TRUE(read_session(bad).truncated);
}

TEST(SessionLog, RecordsWithoutKindOrTimeAreCorrupt) {
  const auto dir = test::temp_dir("session_log_kt");
  for (const json& bad :
       {json{{rf::kTime, 1.0}}, json{{rf::kKind, record_kind::kTick}}, json{{rf::kKind, 3}, {rf::kTime, 1.0}}, json::array({1, 2})}) {
    const fs::path p = dir / "kt.log";
    std::string text = format_session_line({{rf::kKind, record_kind::kHeader}, {rf::kFormat, kSessionFormat}});
    text += format_session_line(bad);  // format_session_line itself does not judge
    text += format_session_line({{rf::kKind, "future_kind"}, {rf::kTime, 2.0}, {"x", 1}});
    spit(p, text);
    try {
      read_session(p);
      ADD_FAILURE() << "accepted " << bad.dump();
    } catch (const SessionLogError& e) {
      EXPECT_NE(std::string(e.what()).find(":2:"), std::string::npos) << e.what();
    }
  }
  // Unknown kinds with a time are fine; header and summary need no time.
  const fs::path p = dir / "ok.log";
  spit(p, format_session_line({{rf::kKind, record_kind::kHeader}}) + format_session_line({{rf::kKind, "future_kind"}, {rf::kTime, 2.0}}) +
              format_session_line({{rf::kKind, record_kind::kSummary}}));
  EXPECT_EQ(read_session(p).records.size(), 3u);
}

TEST(SessionLog, ErrorsNameThePath) {
  const auto dir = test::temp_dir("session_log_err");
  const fs::path missing = dir / "nope" / "x.log";
  try {
    read_session(missing);
    ADD_FAILURE();
  } catch (const SessionLogError& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
  }
  SessionLogWriter w;
  try {
    w.open(missing);
    ADD_FAILURE();
  } catch (const SessionLogError& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
  }
  EXPECT_THROW(w.append({{rf::kKind, record_kind::kTick}, {rf::kTime, 0.0}}), SessionLogError);
  EXPECT_THROW(read_session(dir), SessionLogError);
  // A file that is not a session log: error on line 1.
  spit(dir / "text.log", "hello\nworld\n");
  try {
    read_session(dir / "text.log");
    ADD_FAILURE();
  } catch (const SessionLogError& e) {
    EXPECT_NE(std::string(e.what()).find("text.log:1:"), std::string::npos) << e.what();
  }
}

TEST(SessionLog, FlushPolicy) {
  const auto dir = test::temp_dir("session_log_flush");
  const fs::path p = dir / "f.log";
  {
    FlushPolicy lazy;
    lazy.max_buffered_bytes = 1 << 20;
    lazy.max_interval_s = 1e9;
    SessionLogWriter w(lazy);
    w.open(p);
    for (int i = 0; i < 10; ++i) w.append({{rf::kKind, record_kind::kTick}, {rf::kTime, i * 1e-3}});
    EXPECT_EQ(fs::file_size(p), 0u);  // still buffered
    w.flush();
    EXPECT_EQ(read_session(p).records.size(), 10u);
    w.append({{rf::kKind, record_kind::kTick}, {rf::kTime, 1.0}});
  }  // the destructor closes (and flushes)
  EXPECT_EQ(read_session(p).records.size(), 11u);
  {
    FlushPolicy eager;
    eager.max_buffered_bytes = 1;
    SessionLogWriter w(eager);
    EXPECT_THROW(w.open(p), SessionLogExistsError);  // never truncates an existing log
    EXPECT_EQ(read_session(p).records.size(), 11u);
    fs::remove(p);
    w.open(p);
    w.append({{rf::kKind, record_kind::kTick}, {rf::kTime, 0.0}});
    EXPECT_EQ(read_session(p).records.size(), 1u);
    EXPECT_EQ(w.records_written(), 1u);
    w.close();
  }
}

TEST(SessionLog, SummaryIsWrittenAtomically) {
  const auto dir = test::temp_dir("session_log_summary");
  const fs::path p = dir / "session.summary.json";
  SessionLogWriter::write_summary(p, {{"ticks", 5}, {"ok", true}});
  EXPECT_THROW(SessionLogWriter::write_summary(p, {{"ticks", 6}, {"ok", true}}), SessionLogExistsError);  // never replaced
  std::ifstream in(p);
  EXPECT_EQ(json::parse(in)["ticks"], 5);
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1);  // no temporary left behind
  EXPECT_THROW(SessionLogWriter::write_summary(dir / "no" / "such" / "dir.json", {}), SessionLogError);
}

}  // namespace
}  // namespace telegrasp
