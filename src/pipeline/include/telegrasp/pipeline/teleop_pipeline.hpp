// One teleoperation tick, thread-free and allocation-free: the operator's samples → grasp intent
// (seed 001) → mapping onto the hand (seed 000) → the transition supervisor (every command and every
// step between commands collision-checked, mode changes planned), with the safety states (stale input
// freezes then halts, an e-stop halts, a hand that is not ready or silent halts commanding); and the
// measured hand state → tactile estimator → force feedback for the operator (seed 000 §IV).
//
// `telegrasp run` (the service, one step per 1 kHz tick), `telegrasp regress` (simulated sessions) and
// `telegrasp map` (mapping only, supervise = false) all run this one pipeline; threads, devices, clocks
// and logs are the caller's.
//
// Real time: with an AsyncTransitionPlanner attached (use_async_planner; the service does this) a mode
// change posts its planning request to the planner's thread and step() allocates nothing and does not
// throw (tested). Without one a mode change is planned inline in that step: it allocates and may throw
// (offline use only: regress, map).
//
// Units: time in s; actuator values in the hand's actuation-file units; forces in N in the master's
// base frame M.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include "telegrasp/collision/collision_checker.hpp"
#include "telegrasp/driver/hand_driver.hpp"
#include "telegrasp/intent/intent_detector.hpp"
#include "telegrasp/mapping/mapper.hpp"
#include "telegrasp/model/hand_model.hpp"
#include "telegrasp/operator/operator_device.hpp"
#include "telegrasp/operator/operator_sample.hpp"
#include "telegrasp/pipeline/task_scenario.hpp"
#include "telegrasp/planning/supervisor.hpp"

namespace telegrasp {

class AsyncTransitionPlanner;
class TactileEstimator;
class MasterFeedback;

/// The pipeline's state at a tick. The first three are the supervisor's; the others the safety states.
enum class PipelineState : int {
  kTracking = 0,    ///< following the operator
  kTransition,      ///< executing a planned mode change
  kBlending,        ///< handing control back to the operator after a transition
  kFrozen,          ///< operator input stale: the last safe command is held
  kHalted,          ///< input stale for long, an e-stop, or the hand not ready: nothing is commanded
  kWaitingForPlan,  ///< a mode change is being planned on the planning thread: the command is held
};
/// "tracking", "transition", "blending", "frozen", "halted", "waiting_for_plan".
const char* to_string(PipelineState state);

struct PipelineOptions {
  std::string mapper = "contact_sphere";  ///< make_mapper's names
  MapperOptions mapping{};
  IntentOptions intent{};
  std::optional<OperatorCalibration> calibration;  ///< the detector's initial ranges (none: typical)
  SupervisorOptions supervisor{};                  ///< its margin_m is also the planner's
  /// false: the command is the mapped target itself, unchecked (offline mapping: `telegrasp map`).
  bool supervise = true;
  /// Force feedback to a master: needs the master's model (null: no feedback, no tactile processing).
  std::shared_ptr<const HandModel> master;
  double stale_input_s = 0.05;  ///< no accepted sample this long: frozen
  double halt_after_s = 0.5;    ///< frozen this long: halted (the detector is reset)
  /// Watch the measured hand state: halted while it is not ready or no new state came for
  /// hand_stale_s. Off for sessions without a hand (regress).
  bool watch_hand = true;
  double hand_stale_s = 0.1;
  double tick_period_s = 0.001;                 ///< the caller's step period (the feedback filters' time step)
  double feedback_period_s = 0.01;              ///< feedback to the operator every this long (100 Hz)
  double hold_contact_n = 1.0;                  ///< a pad pressing this hard during a grasp on an object: held
  std::vector<double> vibration_levels_n = {};  ///< empty: GloveFeedbackOptions' default thresholds
};

/// Something that happened at a tick; both strings are static text (`what` is the kind's name).
struct PipelineEvent {
  enum class Kind { kSampleFault, kStaleInput, kHalt, kInputResumed, kEstop, kDriverFault, kDriverOk };
  Kind kind = Kind::kSampleFault;
  const char* what = "";
  const char* detail = "";
};

struct PipelineInput {
  double t = 0.0;  ///< the tick's time (s), increasing
  /// The operator samples that arrived since the last step (the service: at most one), in time order.
  std::span<const OperatorSample> samples{};
  /// The hand state read this tick, or null when none could be read.
  const HandDriverState* hand = nullptr;
  bool estop = false;  ///< halts from this step on, for good (until reset())
};

struct PipelineStep {
  static constexpr int kMaxEvents = 8;
  static constexpr int kMaxIntentEvents = 8;
  PipelineState state = PipelineState::kTracking;
  /// Send command() to the hand this tick (false while frozen or halted: the hand keeps the last one).
  bool commanding = false;
  int hand_mode = -1;          ///< the hand mode being executed (the supervisor's)
  int requested_mode = -1;     ///< the hand mode the operator's intent asks for
  bool mode_switched = false;  ///< hand_mode changed this tick
  /// The supervisor's flags this tick: a transition planned; planned inline but failed; the planning
  /// thread's plan arrived refused.
  bool planned = false, plan_failed = false, plan_refused = false;
  int samples_accepted = 0;
  SampleFault new_fault = SampleFault::kNone;  ///< a sample fault that began this tick (kNone: none)
  /// Grasp starts and ends detected this tick (kind, t, t_decided, mode).
  std::array<IntentEvent, kMaxIntentEvents> intent_events{};
  int num_intent_events = 0;
  /// State changes: stale_input, halt, input_resumed, estop, driver_fault, driver_ok, sample_fault.
  std::array<PipelineEvent, kMaxEvents> events{};
  int num_events = 0;
  /// The object held from this tick (a pad pressed on the object the scenario named) / released.
  int hold_started = -1, hold_ended = -1;
  /// Feedback for the operator's device, when due this tick (every feedback_period_s).
  bool feedback_due = false;
  OperatorFeedback feedback{};
};

class TeleopPipeline {
 public:
  /// Builds the detector, mapper, planner, roadmap, supervisor and (with a master) the tactile
  /// estimator and the master feedback for `robot`. Throws ModelError / std::invalid_argument.
  TeleopPipeline(std::shared_ptr<const HandModel> robot, const AllowedCollisions& allowed, const PipelineOptions& options = {});
  ~TeleopPipeline();
  TeleopPipeline(const TeleopPipeline&) = delete;
  TeleopPipeline& operator=(const TeleopPipeline&) = delete;

  /// Starts at actuators a (clamped to the limits) in the mapper's basic mode at time t. False when a
  /// is not collision-free with the margin (supervise only).
  bool reset(const Eigen::VectorXd& a, double t);
  /// Mode changes planned on this planner's thread (null: inline). Set before reset.
  void use_async_planner(AsyncTransitionPlanner* planner);
  /// The task's scenario (null: none), consulted at grasp starts. Not owned.
  void set_scenario(TaskScenario* scenario) { scenario_ = scenario; }

  /// One tick. Allocation-free and not throwing with an asynchronous planner (see above). The same
  /// as its three stages in turn, which a caller may call itself to time them (the service does):
  const PipelineStep& step(const PipelineInput& input);
  /// Stage 1: starts the tick's step, the samples → intent → mapping (the target, the requested mode).
  void ingest(const PipelineInput& input);
  /// Stage 2: the safety states and the supervisor (the command; whether to send it).
  void control(const PipelineInput& input);
  /// Stage 3: the hand's tactile frame → contacts → holds → the operator's feedback.
  void feedback(const PipelineInput& input);

  /// The command for the hand (actuator units), within the limits.
  const Eigen::VectorXd& command() const;
  /// The mapping's target (the operator's wish before the supervisor).
  const Eigen::VectorXd& target() const { return target_; }
  const Eigen::VectorXd& measured() const { return measured_; }
  const IntentState& intent() const { return detector_.state(); }
  /// At the last step: time since the last accepted operator sample (since the start when none was).
  double input_age_s() const { return input_age_s_; }
  const PipelineStep& last_step() const { return step_; }
  /// The mapping of the last sample ingested (held, unreachable, residual …).
  const MapResult& last_map() const { return last_map_; }
  const HandModel& robot() const { return *robot_; }
  const Mapper& mapper() const { return *mapper_; }
  const TransitionSupervisor* supervisor() const { return supervisor_.get(); }
  const ModeRoadmap* roadmap() const { return roadmap_.get(); }

 private:
  void add_event(PipelineEvent::Kind kind, const char* what, const char* detail) noexcept;
  void ingest_sample(const OperatorSample& sample, const PipelineInput& in) noexcept;

  std::shared_ptr<const HandModel> robot_;
  PipelineOptions options_;
  IntentDetector detector_;
  std::unique_ptr<Mapper> mapper_;
  std::unique_ptr<TransitionPlanner> planner_;
  std::unique_ptr<ModeRoadmap> roadmap_;
  std::unique_ptr<TransitionSupervisor> supervisor_;
  std::unique_ptr<TactileEstimator> estimator_;
  std::unique_ptr<MasterFeedback> master_feedback_;
  std::vector<int> operator_finger_of_master_;  // per master fingertip: OperatorFinger or −1
  std::vector<double> vibration_levels_n_;
  TaskScenario* scenario_ = nullptr;

  PipelineStep step_{};
  MapResult last_map_{};
  Eigen::VectorXd target_, measured_;
  int requested_mode_ = -1, last_mode_ = -1;
  bool frozen_ = false, halted_ = false, estopped_ = false, hand_bad_ = false;
  double input_age_s_ = 0.0;
  double last_sample_t_ = 0.0, last_hand_t_ = 0.0, last_feedback_t_ = -1e300;
  std::uint64_t last_hand_seq_ = 0, tactile_seq_ = 0;
  SampleFault last_fault_ = SampleFault::kNone;
  int pending_hold_ = -1, held_ = -1;
  bool have_hand_ = false;
};

}  // namespace telegrasp
