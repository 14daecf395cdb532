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
// The tick's work is one TeleopPipeline step (telegrasp/pipeline/teleop_pipeline.hpp); the service owns
// only the threads, the devices (the driver made from the gripper URI by the driver factory, the
// operator device), the clock, the session log and the task scenario (the simulated task of the
// embedded default, telegrasp/sim/simulated_task.hpp).
//
// Safety: stale operator input (no accepted sample for stale_input_s) freezes the hand at the last safe
// command; halt_after_s later the service halts (the detector is reset; tracking resumes with fresh
// input). An e-stop (RunControl::estop: SIGUSR1 in the CLI) halts for the rest of the run. A stop
// request (RunControl::stop: SIGINT/SIGTERM in the CLI) ends the run cleanly: the last command stays
// with the hand (the Robotiq and the SVH hold their position; no release), the logs are flushed and the
// summary written.
#pragma once

#include <atomic>
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "telegrasp/runtime/service_config.hpp"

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

/// Requests from outside the run. Lock-free atomics: a signal handler may set them.
struct RunControl {
  std::atomic<bool> stop{false};   ///< end the run cleanly
  std::atomic<bool> estop{false};  ///< halt for the rest of the run
};

class TeleopService {
 public:
  /// Builds everything (hand, collision checker, planners and roadmaps, driver, operator device,
  /// session log). Throws ConfigError / ModelError / DriverError / OperatorDeviceError with the reason.
  /// control: the caller's stop and e-stop requests (null: the service's own, see control()).
  TeleopService(const ServiceConfig& config, const std::filesystem::path& session_path, RunControl* control = nullptr);
  ~TeleopService();
  TeleopService(const TeleopService&) = delete;
  TeleopService& operator=(const TeleopService&) = delete;

  /// Runs until duration_s, the end of the operator stream (duration 0) or a stop request; calls
  /// progress about every progress_period_s from the calling thread. Returns the summary (also the
  /// session log's last record and <session>.summary.json).
  nlohmann::json run(const std::function<void(const ServiceProgress&)>& progress = {}, double progress_period_s = 5.0);

  /// The requests this service obeys.
  RunControl& control() { return *control_; }

  const std::filesystem::path& session_path() const { return session_path_; }

 private:
  /// Stops what runs, appends the summary to the log and closes it, writes <session>.summary.json.
  nlohmann::json finish();
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::filesystem::path session_path_;
  RunControl own_control_;
  RunControl* control_;
};

}  // namespace telegrasp
