// (private to telegrasp::runtime) The service's session log writer: the control tick pushes fixed-size
// records into a lock-free ring (never allocating or blocking); a logger thread drains it, adds the
// exact clearance of every new command (its own collision checker: the supervisor's per-tick figure is
// only a lower bound), turns them into the schema's records (telegrasp/session/records.hpp) and appends
// them to the log. Records from other threads (plans, hold checks, events) go through a mutex-guarded
// side queue.
#pragma once

#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "telegrasp/collision/collision_checker.hpp"
#include "telegrasp/model/grasp_taxonomy.hpp"
#include "telegrasp/operator/operator_sample.hpp"
#include "telegrasp/pipeline/teleop_pipeline.hpp"
#include "telegrasp/session/records.hpp"
#include "telegrasp/session/session_log.hpp"
#include "telegrasp/util/spsc_ring.hpp"

namespace telegrasp::runtime_detail {

inline constexpr int kMaxActuators = 16;

struct TickItem {
  double t = 0.0;
  int na = 0, nm = 0;
  std::array<double, kMaxActuators> a{}, target{}, measured{};
  int mode = -1;
  PipelineState state = PipelineState::kTracking;
  bool grasping = false;
  double area_hat = 0.0, area_rate = 0.0;
  std::array<double, 4> d_hat{};
  double work_us = 0.0;
  std::uint64_t index = 0;  ///< the tick's number (validate finds lost records by its gaps)
};
struct SampleItem {
  std::uint64_t seq = 0;
  OperatorSample s;
};
struct IntentItem {
  double t = 0.0;
  bool start = true;
  ControlMode mode = ControlMode::kBasic;
};
struct FeedbackItem {
  double t = 0.0;
  std::array<std::array<double, 3>, 5> f{};
  std::array<int, 5> vib{};
};
struct EventItem {
  double t = 0.0;
  const char* what = "";    // static text
  const char* detail = "";  // static text
};
struct HoldItem {  // the operator closed on (active) or released (not active) the task object `index`
  double t = 0.0;
  int index = -1;
  bool active = false;
  int na = 0;
  std::array<double, kMaxActuators> a{};
};
using LogItem = std::variant<TickItem, SampleItem, IntentItem, FeedbackItem, EventItem, HoldItem>;
/// A record from another thread than the tick's.
using SideRecord = std::variant<PlanRecord, HoldCheckRecord, EventRecord>;

class SessionRecorder {
 public:
  /// object_names/object_grasps: the task objects' names and grasps for hold records (may be empty).
  SessionRecorder(HandModelPtr robot, const AllowedCollisions& acm, std::vector<std::string> object_names,
                  std::vector<std::string> object_grasps);
  ~SessionRecorder();

  /// Takes the log (opened by the caller: SessionLogWriter::open creates it exclusively) and writes the header.
  void open(SessionLogWriter&& log, const HeaderRecord& header);
  void start();
  /// Drains what is left, flushes; the summary is then appended by finish().
  void stop();
  /// Appends the summary record, closes the log, and writes the summary file, never over an existing
  /// one (SessionLogWriter::write_summary). The summary file is written even when closing the log
  /// failed; the first error is thrown after both.
  void finish(nlohmann::json summary, const std::filesystem::path& summary_path);

  /// The tick's side: allocation-free, never blocks.
  bool push(const LogItem& item) noexcept { return ring_.push(item); }
  /// Other threads: allocates, takes a mutex.
  void push_side(SideRecord record);

  std::uint64_t dropped() const { return ring_.dropped(); }
  double min_clearance_m() const { return clearance_min_; }  ///< after stop()
  std::size_t records_written() const { return writer_.records_written(); }
  std::string error() const;

 private:
  nlohmann::json record(const LogItem& item) const;
  void drain();
  void loop();

  HandModelPtr robot_;
  std::vector<std::string> object_names_, object_grasps_;
  std::unique_ptr<CollisionChecker> clearance_cc_;
  Eigen::VectorXd clearance_a_;
  double clearance_last_ = 0.0, clearance_min_ = INFINITY;
  SessionLogWriter writer_;
  SpscRing<LogItem> ring_{1 << 15};
  mutable std::mutex side_mutex_;  // guards side_, error_, failures_
  std::vector<SideRecord> side_;
  std::string error_;
  long failures_ = 0;
  std::atomic<bool> running_{false};
  std::thread thread_;
};

}  // namespace telegrasp::runtime_detail
