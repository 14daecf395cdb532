#include "telegrasp/session/session_log.hpp"

#include "telegrasp/session/records.hpp"
#include "telegrasp/util/output_file.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <utility>

namespace telegrasp {
namespace fs = std::filesystem;

namespace {

std::string errno_text(int err) { return std::strerror(err); }

// Writes all of [data, data + n) to fd; false with errno on failure.
bool write_all(int fd, const char* data, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, data, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;  // upper case is not the format
}

std::string hex8(std::uint32_t v) {
  char buf[9];
  std::snprintf(buf, sizeof buf, "%08x", static_cast<unsigned>(v));
  return std::string(buf, 8);
}

}  // namespace

std::uint32_t session_crc32(std::string_view bytes) {
  uLong crc = crc32(0L, Z_NULL, 0);
  // zlib takes uInt lengths: feed large inputs in pieces.
  const auto* p = reinterpret_cast<const Bytef*>(bytes.data());
  std::size_t n = bytes.size();
  while (n > 0) {
    const uInt chunk = static_cast<uInt>(std::min<std::size_t>(n, 1u << 30));
    crc = crc32(crc, p, chunk);
    p += chunk;
    n -= chunk;
  }
  return static_cast<std::uint32_t>(crc);
}

std::string format_session_line(const nlohmann::json& record) {
  const std::string text = record.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string line;
  line.reserve(text.size() + 10);
  line += hex8(session_crc32(text));
  line += ' ';
  line += text;
  line += '\n';
  return line;
}

// ---- writer ----

fs::path session_summary_path(const fs::path& log) {
  fs::path p = log;
  p += ".summary.json";
  return p;
}

SessionLogWriter::~SessionLogWriter() {
  try {
    close();
  } catch (const SessionLogError&) {
    // destructors do not throw; close() explicitly to see the error
  }
}

SessionLogWriter::SessionLogWriter(SessionLogWriter&& other) noexcept { *this = std::move(other); }

SessionLogWriter& SessionLogWriter::operator=(SessionLogWriter&& other) noexcept {
  if (this == &other) return *this;
  release();
  policy_ = other.policy_;
  fd_ = std::exchange(other.fd_, -1);
  path_ = std::move(other.path_);
  buffer_ = std::move(other.buffer_);
  records_ = std::exchange(other.records_, 0);
  bytes_ = std::exchange(other.bytes_, 0);
  last_flush_ = other.last_flush_;
  other.buffer_.clear();
  return *this;
}

void SessionLogWriter::release() noexcept {
  if (fd_ < 0) return;
  ::close(fd_);
  fd_ = -1;
  if (records_ == 0) ::unlink(path_.c_str());  // reserved by open(), never written: not a session log
  buffer_.clear();
}

void SessionLogWriter::open(const fs::path& path) {
  close();
  const fs::path summary = session_summary_path(path);
  std::error_code ec;
  const std::string exists = path.string() + ": a session log already exists there (nothing is overwritten: choose another --session)";
  if (fs::exists(fs::symlink_status(path, ec))) throw SessionLogExistsError(exists);
  if (fs::exists(fs::symlink_status(summary, ec)))
    throw SessionLogExistsError(summary.string() +
                                ": a session summary already exists there (nothing is overwritten: choose another --session)");
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) {
    const int e = errno;
    if (e == EEXIST) throw SessionLogExistsError(exists);  // created meanwhile
    throw SessionLogError(path.string() + ": cannot create the session log: " + errno_text(e));
  }
  fd_ = fd;
  path_ = path;
  buffer_.clear();
  buffer_.reserve(policy_.max_buffered_bytes + 4096);
  records_ = bytes_ = 0;
  last_flush_ = std::chrono::steady_clock::now();
}

void SessionLogWriter::append(const nlohmann::json& record) {
  if (fd_ < 0) throw SessionLogError("session log: append() before open()");
  if (!record.is_object()) throw SessionLogError(path_.string() + ": a record must be a JSON object");
  buffer_ += format_session_line(record);
  ++records_;
  const auto now = std::chrono::steady_clock::now();
  if (buffer_.size() >= policy_.max_buffered_bytes || std::chrono::duration<double>(now - last_flush_).count() >= policy_.max_interval_s)
    flush();
}

void SessionLogWriter::flush() {
  if (fd_ < 0) return;
  last_flush_ = std::chrono::steady_clock::now();
  if (buffer_.empty()) return;
  if (!write_all(fd_, buffer_.data(), buffer_.size()))
    throw SessionLogError(path_.string() + ": cannot write the session log: " + errno_text(errno));
  bytes_ += buffer_.size();
  buffer_.clear();
}

void SessionLogWriter::close() {
  if (fd_ < 0) return;
  if (records_ == 0) return release();
  std::string error;
  try {
    flush();
  } catch (const SessionLogError& e) {
    error = e.what();
  }
  if (error.empty() && policy_.sync_on_close && ::fdatasync(fd_) != 0 && errno != EINVAL && errno != EROFS)
    error = path_.string() + ": cannot sync the session log: " + errno_text(errno);
  if (::close(fd_) != 0 && error.empty()) error = path_.string() + ": cannot close the session log: " + errno_text(errno);
  fd_ = -1;
  buffer_.clear();
  if (!error.empty()) throw SessionLogError(error);
}

void SessionLogWriter::write_summary(const fs::path& path, const nlohmann::json& summary) {
  const std::string text = summary.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  std::error_code ec;
  if (fs::exists(fs::symlink_status(path, ec)))
    throw SessionLogExistsError(path.string() + ": a session summary already exists there (nothing is overwritten)");
  try {
    write_output_file(path, text, OutputReplace::kNoReplace);
  } catch (const OutputPathError& e) {
    if (fs::exists(fs::symlink_status(path, ec))) throw SessionLogExistsError(std::string(e.what()) + " (the session summary)");
    throw SessionLogError(std::string(e.what()) + " (the session summary)");
  } catch (const OutputFileError& e) {
    throw SessionLogError(std::string(e.what()) + " (the session summary)");
  }
}

// ---- reader ----

namespace {

// Checks one line (without its '\n'); empty string when fine, else the reason. Fills `out`.
std::string parse_line(std::string_view line, nlohmann::json& out) {
  if (line.size() < 10) return line.empty() ? "empty line" : "line too short for a record";
  std::uint32_t want = 0;
  for (int i = 0; i < 8; ++i) {
    const int v = hex_value(line[static_cast<std::size_t>(i)]);
    if (v < 0) return "expected 8 lowercase hex digits (the CRC-32) at the start of the line";
    want = (want << 4) | static_cast<std::uint32_t>(v);
  }
  if (line[8] != ' ') return "expected one space after the checksum";
  const std::string_view text = line.substr(9);
  const std::uint32_t got = session_crc32(text);
  if (got != want) return "bad checksum (record says " + hex8(want) + ", text gives " + hex8(got) + ")";
  try {
    out = nlohmann::json::parse(text.begin(), text.end());
  } catch (const nlohmann::json::parse_error& e) {
    return std::string("not valid JSON: ") + e.what();
  }
  if (!out.is_object()) return "the record is not a JSON object";
  const std::string* kind = record_kind_of(out);
  if (kind == nullptr) return std::string("the record has no string \"") + record_field::kKind + "\" (kind)";
  if (*kind != record_kind::kHeader && *kind != record_kind::kSummary) {
    const auto t = out.find(record_field::kTime);
    if (t == out.end() || !t->is_number()) return "\"" + *kind + "\" record has no number \"" + record_field::kTime + "\"";
  }
  return {};
}

}  // namespace

SessionLog parse_session(std::string_view text, const std::string& source) {
  SessionLog log;
  log.path = source;
  std::size_t pos = 0, line_no = 0;
  while (pos < text.size()) {
    ++line_no;
    const std::size_t nl = text.find('\n', pos);
    const bool has_newline = nl != std::string_view::npos;
    const std::string_view line = text.substr(pos, has_newline ? nl - pos : std::string_view::npos);
    pos = has_newline ? nl + 1 : text.size();
    const bool last = pos >= text.size();
    log.lines = line_no;
    if (!has_newline) {  // a torn write: the newline is written last
      log.truncated = true;
      log.truncation = source + ":" + std::to_string(line_no) + ": last line has no newline (torn write), dropped";
      break;
    }
    nlohmann::json record;
    const std::string why = parse_line(line, record);
    if (!why.empty()) {
      if (last) {
        log.truncated = true;
        log.truncation = source + ":" + std::to_string(line_no) + ": last line dropped: " + why;
        break;
      }
      throw SessionLogError(source + ":" + std::to_string(line_no) + ": " + why);
    }
    log.records.push_back(std::move(record));
    log.record_lines.push_back(line_no);
  }
  return log;
}

SessionLog read_session(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw SessionLogError(path.string() + ": no such session log");
  if (fs::is_directory(path, ec)) throw SessionLogError(path.string() + ": is a directory, not a session log");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SessionLogError(path.string() + ": cannot open the session log: " + errno_text(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw SessionLogError(path.string() + ": cannot read the session log");
  const std::string text = std::move(ss).str();
  return parse_session(text, path.string());
}

}  // namespace telegrasp
