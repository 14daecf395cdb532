// The session log (issue 8): an append-only text file of checksummed JSON records, one per line, that
// the live service (`telegrasp run`) writes and `telegrasp validate` reads back. docs/session_log.md
// documents the format; the record kinds and their fields are telegrasp/session/records.hpp.
//
// Line format: 8 lowercase hex digits (zlib's CRC-32 of the JSON text), one space, the JSON object
// (compact, no newline inside), '\n'. A crash mid-write leaves at most a torn last line; readers drop
// it and report truncated. A bad line anywhere else is corruption (SessionLogError "FILE:LINE: why").
//
// Threading: SessionLogWriter is not thread-safe; the service owns it from a dedicated logger thread
// (never the 1 kHz tick). Writes are buffered; flush() hands the buffer to the kernel; the flush
// policy also flushes when the buffer grows past max_buffered_bytes or max_interval_s has passed
// since the last flush (checked in append()).
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace telegrasp {

/// A session log that cannot be written or read: the message names the file (and line when known),
/// e.g. "run.log:17: bad checksum (record says 0a1b2c3d, text gives 5e6f7a8b)".
class SessionLogError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A session log or summary that already exists where a new one was to be created: nothing is
/// overwritten (`telegrasp run` exits 2 naming the file).
class SessionLogExistsError : public SessionLogError {
 public:
  using SessionLogError::SessionLogError;
};

/// The summary `telegrasp run` writes beside its session log: "<log>.summary.json".
std::filesystem::path session_summary_path(const std::filesystem::path& log);

/// zlib's crc32 of the bytes.
std::uint32_t session_crc32(std::string_view bytes);
/// One log line for a record: "xxxxxxxx {json}\n". Invalid UTF-8 in strings is replaced (U+FFFD), never thrown.
std::string format_session_line(const nlohmann::json& record);

struct FlushPolicy {
  std::size_t max_buffered_bytes = 256 * 1024;  ///< flush when the buffer holds this much
  double max_interval_s = 0.1;                  ///< … or when this long has passed since the last flush
  bool sync_on_close = true;                    ///< fdatasync at close()
};

class SessionLogWriter {
 public:
  SessionLogWriter() = default;
  explicit SessionLogWriter(const FlushPolicy& policy) : policy_(policy) {}
  ~SessionLogWriter();  ///< closes (errors swallowed: call close() to see them)
  SessionLogWriter(const SessionLogWriter&) = delete;
  SessionLogWriter& operator=(const SessionLogWriter&) = delete;
  /// The open file moves with the writer (the moved-from writer is closed, owning nothing).
  SessionLogWriter(SessionLogWriter&& other) noexcept;
  SessionLogWriter& operator=(SessionLogWriter&& other) noexcept;

  /// Creates the file exclusively (O_EXCL: an existing file is never truncated or appended to, also
  /// when two writers race for one path). Throws SessionLogExistsError naming the file when the log,
  /// or its summary (session_summary_path), already exists, and SessionLogError when it cannot be
  /// created. A log this writer created but never wrote a record to (a set-up that failed after the
  /// log was reserved) is removed again by close() and the destructor.
  void open(const std::filesystem::path& path);
  /// Formats and buffers one record (a JSON object); flushes per the policy. Throws SessionLogError
  /// when not open, when the record is not an object, or when a flush fails.
  void append(const nlohmann::json& record);
  /// Writes the buffer to the file (kernel); throws SessionLogError naming the path on failure.
  void flush();
  /// Flushes, optionally syncs, and closes; a no-op when not open.
  void close();

  bool is_open() const { return fd_ >= 0; }
  const std::filesystem::path& path() const { return path_; }
  std::size_t records_written() const { return records_; }
  std::size_t bytes_written() const { return bytes_; }

  /// Writes a JSON document (pretty-printed) atomically and never over an existing file: a temporary
  /// file beside it, fsync, then moved into place without replacing (renameat2 RENAME_NOREPLACE, or
  /// link + unlink), so a summary that appeared meanwhile is kept. Throws SessionLogExistsError when
  /// the path exists (or appeared), SessionLogError naming the path and the OS error when it cannot be
  /// written; no temporary file is left behind.
  static void write_summary(const std::filesystem::path& path, const nlohmann::json& summary);

 private:
  void release() noexcept;  // closes the descriptor, removing an unwritten log this writer created
  FlushPolicy policy_;
  int fd_ = -1;
  std::filesystem::path path_;
  std::string buffer_;
  std::size_t records_ = 0, bytes_ = 0;
  std::chrono::steady_clock::time_point last_flush_{};
};

/// What read_session found.
struct SessionLog {
  std::filesystem::path path;
  std::vector<nlohmann::json> records;    ///< every intact record, in file order
  std::vector<std::size_t> record_lines;  ///< 1-based line number of each record
  bool truncated = false;                 ///< the last line was torn (no '\n', bad checksum or unparsable) and dropped
  std::string truncation;                 ///< why, when truncated
  std::size_t lines = 0;                  ///< lines in the file, a torn last one included
};

/// Reads a session log. Each record must be a JSON object with a string "k", and a number "t" unless
/// it is the header or the summary. Throws SessionLogError "FILE:LINE: reason" for a bad line that is
/// not the last one, and "FILE: reason" when the file cannot be read.
SessionLog read_session(const std::filesystem::path& path);
/// The same from text in memory (`source` names it in errors).
SessionLog parse_session(std::string_view text, const std::string& source);

}  // namespace telegrasp
