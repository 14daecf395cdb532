// Operator devices, both ways (operator issue): the one interface the service uses for whatever
// produces the operator's hand samples and takes the haptic feedback back — a CSV replay of an intent
// recording, the simulated operator, and the remote operator station over the authenticated UDP link
// (src/operator/udp_link.hpp; with glove joint angles it is the data-glove stream). The TakkTile
// tactile CSV of the feedback issue is read by TactileCsvSource (hand-side frames of raw counts).
//
// Threading (as for HandDriver, src/driver/hand_driver.hpp): start() and stop() are set-up calls;
// start() throws OperatorDeviceError (or the link's LinkError) when the device cannot be brought up.
// The control tick (1 kHz) calls poll() and send_feedback() only, from one thread: both are
// non-blocking (at most a short mutex-guarded copy), never throw and never allocate. faults() and
// name() allocate and are for the supervisor, not the tick.
//
// Units and frames: samples as OperatorSample (s; fingertips in the device frame D, m; glove joints in
// rad, human_hand actuator order). Feedback: per operator finger (thumb, index, middle, ring, little)
// a force in N in the master's base frame M (MasterFeedback::forces_M(), mapped to operator fingers)
// and a vibration level 0..4 (GloveFeedback::levels()).
#pragma once

#include <Eigen/Core>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <mutex>

#include <span>
#include <stdexcept>
#include <string>
#include <vector>
#include "telegrasp/util/pi_mutex.hpp"

#include "telegrasp/model/grasp_taxonomy.hpp"
#include "telegrasp/model/hand_model.hpp"
#include "telegrasp/operator/operator_csv.hpp"
#include "telegrasp/operator/operator_sample.hpp"
#include "telegrasp/operator/simulated_operator.hpp"

namespace telegrasp {

struct OperatorDeviceError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

inline constexpr int kMaxVibrationLevel = 4;  ///< GloveFeedback's default 4 thresholds → levels 0..4

/// What OperatorFeedback carries (bits of OperatorFeedback::kinds).
enum FeedbackKindBits : std::uint8_t {
  kFeedbackForce = 1U << 0,      ///< force_N is meaningful (3-finger haptic master)
  kFeedbackVibration = 1U << 1,  ///< vibration_level is meaningful (data glove)
};

/// Haptic feedback for the operator, one message per feedback tick. Entries of fingers whose bit is
/// clear in `fingers` (no robot fingertip mapped to them) are zero and must be ignored.
struct OperatorFeedback {
  OperatorFeedback() {
    for (auto& f : force_N) f.setZero();
  }
  double t_s = 0.0;                                                 ///< service time of the tick the feedback was computed at (s)
  std::uint8_t fingers = 0;                                         ///< bit f (OperatorFinger order): finger f has feedback
  std::uint8_t kinds = 0;                                           ///< FeedbackKindBits
  std::array<Eigen::Vector3d, kNumOperatorFingers> force_N;         ///< N, master base frame M
  std::array<std::uint8_t, kNumOperatorFingers> vibration_level{};  ///< 0 (off) .. kMaxVibrationLevel

  bool has(int finger) const { return (fingers >> finger) & 1U; }
  void set_force(int finger, const Eigen::Vector3d& F_M) {
    force_N[static_cast<size_t>(finger)] = F_M;
    fingers = static_cast<std::uint8_t>(fingers | (1U << finger));
    kinds = static_cast<std::uint8_t>(kinds | kFeedbackForce);
  }
  /// level is clamped to 0..kMaxVibrationLevel.
  void set_vibration(int finger, int level) {
    vibration_level[static_cast<size_t>(finger)] = static_cast<std::uint8_t>(level < 0                    ? 0
                                                                             : level > kMaxVibrationLevel ? kMaxVibrationLevel
                                                                                                          : level);
    fingers = static_cast<std::uint8_t>(fingers | (1U << finger));
    kinds = static_cast<std::uint8_t>(kinds | kFeedbackVibration);
  }
};

class OperatorDevice {
 public:
  virtual ~OperatorDevice() = default;
  virtual std::string name() const = 0;
  /// Brings the device up (opens, binds, starts the clock or the receive thread). Throws on failure.
  virtual void start() = 0;
  /// The latest sample not returned before (latest wins: older unread samples are dropped); false
  /// when nothing new has arrived. Non-blocking, allocation-free, never throws.
  virtual bool poll(OperatorSample& out) noexcept = 0;
  /// Hands the feedback to the device (sent, rendered or recorded). Non-blocking, never throws;
  /// failures are counted and reported by faults().
  virtual void send_feedback(const OperatorFeedback& fb) noexcept = 0;
  /// Faults seen since start, as named reasons with counts (empty: none).
  virtual std::vector<std::string> faults() const = 0;
  virtual void stop() noexcept = 0;
};

/// The playback clock of the replay devices. Real time: the playback time is the steady clock since
/// start() times `speed`. Stepped: the caller moves it with advance()/set_time() (tests, offline runs).
struct ReplayOptions {
  enum class Clock { kRealTime, kStepped };
  Clock clock = Clock::kRealTime;
  double speed = 1.0;  ///< real time only: recording s per wall s, 0.01 … 100
  bool loop = false;   ///< restart at the end; sample times keep increasing (shifted by the period)
};

/// The last feedback handed to a replay/simulated device (they have no haptic hardware: tests and the
/// CLI read it back). Thread-safe; record() is allocation-free.
class FeedbackRecorder {
 public:
  void record(const OperatorFeedback& fb) noexcept;
  /// false when none was sent yet.
  bool last(OperatorFeedback& out) const noexcept;
  std::uint64_t count() const noexcept;

 private:
  mutable PiMutex mutex_;
  OperatorFeedback last_{};
  std::uint64_t count_ = 0;
};

/// A fixed sample stream played against the replay clock: poll() returns the latest sample whose
/// time since the first sample has been reached. Shared by CsvReplayDevice and SimulatedOperatorDevice.
class SampleTimeline {
 public:
  /// Throws OperatorDeviceError for no samples, times not strictly increasing, or bad options.
  SampleTimeline(std::vector<OperatorSample> samples, const ReplayOptions& options, const std::string& what);

  void start() noexcept;
  void stop() noexcept;
  bool running() const noexcept { return running_.load(); }
  /// Stepped clock: moves the playback time forward by dt_s (≥ 0) / to elapsed_s (never backwards).
  /// Ignored for the real-time clock. May be called from any thread.
  void advance(double dt_s) noexcept;
  void set_time(double elapsed_s) noexcept;
  /// Playback time since start (s of recording time).
  double time() const noexcept;
  /// Stepped or real time past the last sample and not looping.
  bool finished() const noexcept;
  bool poll(OperatorSample& out) noexcept;
  /// Samples passed over because a later one was due at the same poll (latest wins).
  std::uint64_t skipped() const noexcept { return skipped_; }
  std::uint64_t delivered() const noexcept { return delivered_; }
  const std::vector<OperatorSample>& samples() const { return samples_; }
  double duration() const { return samples_.back().t - samples_.front().t; }

 private:
  std::vector<OperatorSample> samples_;
  ReplayOptions options_;
  double period_ = 0.0;  // loop period (s): duration + one mean sample interval
  std::atomic<bool> running_{false};
  std::atomic<double> stepped_{0.0};
  std::chrono::steady_clock::time_point t_start_{};
  // Consumer state (the polling thread only).
  std::uint64_t next_ = 0;      // index (over loops) of the first sample not yet passed
  std::uint64_t returned_ = 0;  // 1 + index of the last returned sample (0: none)
  std::uint64_t skipped_ = 0, delivered_ = 0;
};

/// Plays an operator recording in the intent issue's CSV format (read_operator_csv) at its time
/// stamps. A glove-only recording yields samples with fingers == 0 and the glove joints: the caller
/// runs them through GloveFk as for the CLI. Feedback is recorded (last_feedback()).
class CsvReplayDevice final : public OperatorDevice {
 public:
  /// The longest gap between two consecutive samples of a recording read from a file (s): a longer one
  /// would stall the replay (a recording with times 1e6 s apart would wait that long) and is refused.
  static constexpr double kMaxSampleGapS = 60.0;
  /// Throws CsvError (file, line and column) for a bad recording — unreadable, empty, times not finite
  /// or not increasing, or two samples more than kMaxSampleGapS apart — and OperatorDeviceError for bad options.
  explicit CsvReplayDevice(const std::filesystem::path& csv, const ReplayOptions& options = {});
  CsvReplayDevice(OperatorRecording recording, std::string name, const ReplayOptions& options = {});

  std::string name() const override { return name_; }
  void start() override { timeline_.start(); }
  bool poll(OperatorSample& out) noexcept override { return timeline_.poll(out); }
  void send_feedback(const OperatorFeedback& fb) noexcept override { feedback_.record(fb); }
  std::vector<std::string> faults() const override { return {}; }
  void stop() noexcept override { timeline_.stop(); }

  SampleTimeline& timeline() { return timeline_; }
  const OperatorRecording& recording() const { return recording_; }
  bool last_feedback(OperatorFeedback& out) const noexcept { return feedback_.last(out); }
  std::uint64_t feedback_count() const noexcept { return feedback_.count(); }

 private:
  std::string name_;
  OperatorRecording recording_;
  SampleTimeline timeline_;
  FeedbackRecorder feedback_;
};

/// The simulated operator (SimulatedOperator::generate(), drawn at construction) behind the device
/// interface, played like a recording. Feedback is recorded.
class SimulatedOperatorDevice final : public OperatorDevice {
 public:
  /// human_hand: the bundled human-hand model. Throws ModelError/OperatorDeviceError on bad input.
  SimulatedOperatorDevice(const HandModel& human_hand, const OperatorProfile& profile, std::span<const ControlMode> script,
                          const ReplayOptions& options = {});

  std::string name() const override { return name_; }
  void start() override { timeline_.start(); }
  bool poll(OperatorSample& out) noexcept override { return timeline_.poll(out); }
  void send_feedback(const OperatorFeedback& fb) noexcept override { feedback_.record(fb); }
  std::vector<std::string> faults() const override { return {}; }
  void stop() noexcept override { timeline_.stop(); }

  SampleTimeline& timeline() { return timeline_; }
  /// The gestures performed (times relative to the first sample's time 0).
  const std::vector<GestureLabel>& labels() const { return labels_; }
  bool last_feedback(OperatorFeedback& out) const noexcept { return feedback_.last(out); }
  std::uint64_t feedback_count() const noexcept { return feedback_.count(); }

 private:
  SimulatedOperatorDevice(SimulatedOperator op, const ReplayOptions& options);
  std::string name_;
  std::vector<GestureLabel> labels_;
  SampleTimeline timeline_;
  FeedbackRecorder feedback_;
};

/// One row of the feedback issue's tactile CSV: the robot's measured actuators and the TakkTile cells.
struct TactileCsvFrame {
  double t_s = 0.0;                     ///< s, strictly increasing
  int line = 0;                         ///< the CSV line it came from (1-based)
  std::vector<double> actuators;        ///< in actuator_names() order, the actuation file's unit
  std::vector<std::array<int, 4>> raw;  ///< per fingertip (fingertip_names() order): c0..c3, 0..1023
  std::vector<double> glove;            ///< the operator's glove joint angles (glove_joint_names() order), rad
};

/// Reads a tactile recording — the one reader of the tactile CSV (`telegrasp feedback`, the service's
/// tactile path): header `t`, actuator columns, and `<fingertip>_c0` … `<fingertip>_c3` raw counts
/// (integers 0..1023) per fingertip, in any column order, optionally the operator's glove joint angles
/// by name (rad). With `fingertips` / `actuators` given (the robot's HandModel names) those columns are
/// required and any other column is an error (unknown columns are refused, never ignored); with them
/// empty, fingertips are every prefix with all four _c0.._c3 columns and the remaining columns are
/// actuators. `t` must be finite and strictly increasing. Numbers follow the command line's rules
/// (decimal, finite, subnormals accepted). Blank lines and lines starting with '#' are skipped, a UTF-8
/// byte order mark and CRLF line ends are accepted (as by the operator CSV). Every error is one CsvError
/// `<file>:<line>: <column> (column <n>): <what is wrong; what was expected>` (the header's problems
/// name its line; the file is quoted as a printable excerpt).
class TactileCsvSource {
 public:
  explicit TactileCsvSource(const std::filesystem::path& csv, std::span<const std::string> fingertips = {},
                            std::span<const std::string> actuators = {});
  /// The robot's recording: its fingertips' and actuators' columns are required, no other column is
  /// allowed, and every actuator value must lie within that actuator's limits (the actuation file's
  /// min … max): one outside them is a CsvError naming the file, line and column.
  /// With `glove_joints` (the human hand's joint names, for a data-glove operator) those columns are
  /// required too and read into TactileCsvFrame::glove (finite numbers, rad).
  TactileCsvSource(const std::filesystem::path& csv, const HandModel& robot, std::span<const std::string> glove_joints = {});

  const std::vector<std::string>& fingertip_names() const { return fingertips_; }
  const std::vector<std::string>& actuator_names() const { return actuators_; }
  const std::vector<std::string>& glove_joint_names() const { return glove_joints_; }
  const std::vector<TactileCsvFrame>& frames() const { return frames_; }
  /// Index of the latest frame with t_s ≤ t (−1 before the first). O(log n), allocation-free.
  long frame_at(double t_s) const noexcept;

 private:
  struct Limits {
    double min, max;
    std::string unit;
  };
  void read(const std::filesystem::path& csv, std::span<const std::string> fingertips, std::span<const std::string> actuators,
            const std::vector<Limits>& limits, std::span<const std::string> glove_joints);

  std::vector<std::string> fingertips_, actuators_, glove_joints_;
  std::vector<TactileCsvFrame> frames_;
};

}  // namespace telegrasp
