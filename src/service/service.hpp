// The teleoperation service (`telegrasp run`): the real-time loop and the threads around it.
//
// The control tick (its own thread, at rate_hz, SCHED_FIFO when permitted) does, allocation-free and
// without throwing:  operator device poll → intent detection (seed 001) → mapping (seed 000) → the
// transition supervisor (collision-checked, speed-limited) → the gripper driver's command;  and the
// driver's state → tactile estimator → force feedback → the operator device. Everything that may block
// or allocate runs elsewhere behind bounded queues: transition planning (AsyncTransitionPlanner), the
// gripper's I/O or its Bullet world (the driver's thread), the session log (a logger thread draining a
// fixed-size ring), hold validation in a separate Bullet world (a worker thread), the simulated task's
// objects (a scenario thread) and progress printing (the caller's thread).
//
// Safety: stale operator input (no accepted sample for stale_input_s) freezes the hand at the last safe
// command; halt_after_s later the service halts (the detector is reset; tracking resumes with fresh
// input). An e-stop (SIGUSR1 in the CLI, or request_estop()) halts for the rest of the run. A stop
// request (SIGINT/SIGTERM) ends the run cleanly: the last command stays with the hand (the Robotiq and
// the SVH hold their position; no release), the logs are flushed and the summary written.
#pragma once

#include <atomic>
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "service/service_config.hpp"

namespace telegrasp {

struct ServiceProgress {
  double t_s = 0.0;
  int grasps = 0, scripted_grasps = 0;
  std::string mode;
  int transitions = 0;
  double tick_p99_us = 0.0;
  long overruns = 0;
  std::string state;
};

class TeleopService {
 public:
  /// Builds everything (hand, collision checker, planners and roadmaps, driver, operator device,
  /// session log). Throws ConfigError / ModelError / DriverError / OperatorDeviceError with the reason.
  TeleopService(const ServiceConfig& config, const std::filesystem::path& session_path);
  ~TeleopService();
  TeleopService(const TeleopService&) = delete;
  TeleopService& operator=(const TeleopService&) = delete;

  /// Runs until duration_s, the end of the operator stream (duration 0) or a stop request; calls
  /// progress about every progress_period_s from the calling thread. Returns the summary (also the
  /// session log's last record and <session>.summary.json).
  nlohmann::json run(const std::function<void(const ServiceProgress&)>& progress = {}, double progress_period_s = 5.0);

  /// Async-signal-safe: end the run / halt for the rest of the run.
  static void request_stop() noexcept;
  static void request_estop() noexcept;
  static void clear_requests() noexcept;

  const std::filesystem::path& session_path() const { return session_path_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::filesystem::path session_path_;
};

}  // namespace telegrasp
