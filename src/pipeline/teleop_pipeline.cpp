#include "telegrasp/pipeline/teleop_pipeline.hpp"

#include <algorithm>
#include <cmath>

#include "telegrasp/feedback/glove_feedback.hpp"
#include "telegrasp/feedback/master_feedback.hpp"
#include "telegrasp/feedback/tactile_estimator.hpp"
#include "telegrasp/planning/async_planner.hpp"

namespace telegrasp {

const char* to_string(PipelineState s) {
  switch (s) {
    case PipelineState::kTransition: return "transition";
    case PipelineState::kBlending: return "blending";
    case PipelineState::kFrozen: return "frozen";
    case PipelineState::kHalted: return "halted";
    case PipelineState::kWaitingForPlan: return "waiting_for_plan";
    default: return "tracking";
  }
}

TeleopPipeline::TeleopPipeline(std::shared_ptr<const HandModel> robot, const AllowedCollisions& allowed, const PipelineOptions& options)
    : robot_(std::move(robot)), options_(options), detector_(options.intent, options.calibration) {
  if (!robot_) throw std::invalid_argument("TeleopPipeline: no hand model");
  const HandModel& m = *robot_;
  mapper_ = make_mapper(options_.mapper, robot_, options_.mapping);
  if (options_.supervise) {
    PlanOptions po;
    po.margin_m = options_.supervisor.margin_m;
    planner_ = std::make_unique<TransitionPlanner>(robot_, allowed, po);
    roadmap_ = std::make_unique<ModeRoadmap>(*planner_);
    supervisor_ = std::make_unique<TransitionSupervisor>(*roadmap_, *planner_, options_.supervisor);
  }
  if (options_.master) {
    estimator_ = std::make_unique<TactileEstimator>(robot_);
    master_feedback_ = std::make_unique<MasterFeedback>(robot_, options_.master);
    for (const Fingertip& tip : options_.master->fingertips)
      operator_finger_of_master_.push_back(tip.name == "thumb"    ? kThumb
                                           : tip.name == "index"  ? kIndex
                                           : tip.name == "middle" ? kMiddle
                                                                  : -1);
  }
  vibration_levels_n_ = options_.vibration_levels_n.empty() ? GloveFeedbackOptions{}.levels_n : options_.vibration_levels_n;
  target_ = m.home_actuators();
  measured_ = Eigen::VectorXd::Zero(m.num_actuators());
}

TeleopPipeline::~TeleopPipeline() = default;

void TeleopPipeline::use_async_planner(AsyncTransitionPlanner* planner) {
  if (supervisor_) supervisor_->use_async_planner(planner);
}

bool TeleopPipeline::reset(const Eigen::VectorXd& a, double t) {
  const HandModel& m = *robot_;
  Eigen::VectorXd start = a.size() == m.num_actuators() ? a : m.home_actuators();
  for (int i = 0; i < m.num_actuators(); ++i)
    start[i] = std::clamp(start[i], m.actuators[static_cast<size_t>(i)].min, m.actuators[static_cast<size_t>(i)].max);
  requested_mode_ = last_mode_ = mapper_->hand_mode(ControlMode::kBasic);
  if (supervisor_ && !supervisor_->reset(start, requested_mode_, t)) return false;
  target_ = start;
  frozen_ = halted_ = estopped_ = hand_bad_ = false;
  last_sample_t_ = last_hand_t_ = t;
  last_feedback_t_ = -1e300;
  last_hand_seq_ = tactile_seq_ = 0;
  have_hand_ = false;
  last_fault_ = SampleFault::kNone;
  pending_hold_ = held_ = -1;
  detector_.reset();
  return true;
}

const Eigen::VectorXd& TeleopPipeline::command() const { return supervisor_ ? supervisor_->command() : target_; }

void TeleopPipeline::add_event(PipelineEvent::Kind kind, const char* what, const char* detail) noexcept {
  if (step_.num_events < PipelineStep::kMaxEvents) step_.events[static_cast<size_t>(step_.num_events++)] = {kind, what, detail};
}

void TeleopPipeline::ingest_sample(const OperatorSample& sample, const PipelineInput& in) noexcept {
  const IntentState& st = detector_.update(sample);
  if (st.fault != last_fault_) {
    if (st.fault != SampleFault::kNone) {
      add_event(PipelineEvent::Kind::kSampleFault, "sample_fault", to_string(st.fault));
      step_.new_fault = st.fault;
    }
    last_fault_ = st.fault;
  }
  // The mapper sees every sample (its own guard holds the command on a rejected one).
  last_map_ = mapper_->map(sample, st, target_);
  if (st.fault != SampleFault::kNone) return;
  // Only accepted samples keep the stale-input watchdog quiet.
  ++step_.samples_accepted;
  last_sample_t_ = in.t;
  if (st.event.kind != IntentEvent::Kind::kNone) {
    if (step_.num_intent_events < PipelineStep::kMaxIntentEvents)
      step_.intent_events[static_cast<size_t>(step_.num_intent_events++)] = st.event;
    if (st.event.kind == IntentEvent::Kind::kGraspStart) {
      // Zero the tactile cells immediately before the grasp (the fingers are still off the object).
      if (estimator_ && in.hand && in.hand->tactile_raw.size() == robot_->fingertips.size()) estimator_->zero(in.hand->tactile_raw);
      // An object the operator is closing on counts as held from the first firm pad contact (feedback()).
      const int object = scenario_ ? scenario_->object_at(in.t) : -1;
      if (object >= 0) {
        scenario_->grasp_started(object, in.t);
        pending_hold_ = object;
      }
    } else {
      pending_hold_ = -1;
      if (held_ >= 0) {
        step_.hold_ended = held_;
        held_ = -1;
        if (supervisor_) supervisor_->set_holding(false);
      }
    }
  }
  requested_mode_ = mapper_->hand_mode(st.grasp_mode);
}

void TeleopPipeline::feedback(const PipelineInput& in) {
  if (!master_feedback_ || !in.hand) return;
  const HandDriverState& ds = *in.hand;
  if (ds.tactile_seq != tactile_seq_ && ds.tactile_raw.size() == robot_->fingertips.size()) {
    tactile_seq_ = ds.tactile_seq;
    estimator_->update(ds.tactile_t_s, ds.tactile_seq, ds.tactile_raw);
  }
  estimator_->tick(ds.t_s);
  if (pending_hold_ >= 0) {
    int pressing = 0;
    for (const FingertipContact& fc : estimator_->contacts()) pressing += fc.contact && fc.normal_force_n > options_.hold_contact_n;
    if (pressing >= 1) {
      step_.hold_started = held_ = pending_hold_;
      pending_hold_ = -1;
      if (supervisor_) supervisor_->set_holding(true);  // no mode change while the object is held
    }
  }
  master_feedback_->update(measured_, estimator_->contacts(), options_.tick_period_s);
  if (in.t - last_feedback_t_ < options_.feedback_period_s - 1e-9) return;
  last_feedback_t_ = in.t;
  step_.feedback_due = true;
  OperatorFeedback& fb = step_.feedback;
  fb.t_s = in.t;
  const auto& F = master_feedback_->forces_M();
  for (size_t mf = 0; mf < operator_finger_of_master_.size() && mf < F.size(); ++mf) {
    const int f = operator_finger_of_master_[mf];
    if (f < 0) continue;
    fb.set_force(f, F[mf]);
    fb.set_vibration(f, vibration_level(F[mf].norm(), vibration_levels_n_));
  }
}

const PipelineStep& TeleopPipeline::step(const PipelineInput& in) {
  ingest(in);
  control(in);
  feedback(in);
  return step_;
}

void TeleopPipeline::ingest(const PipelineInput& in) {
  step_.commanding = false;
  step_.mode_switched = step_.planned = step_.plan_failed = step_.plan_refused = step_.feedback_due = false;
  step_.samples_accepted = 0;
  step_.new_fault = SampleFault::kNone;
  step_.num_intent_events = step_.num_events = 0;
  step_.hold_started = step_.hold_ended = -1;
  step_.feedback = OperatorFeedback{};

  // Operator → intent → mapping.
  for (const OperatorSample& s : in.samples) ingest_sample(s, in);
}

void TeleopPipeline::control(const PipelineInput& in) {
  const int na = robot_->num_actuators();
  PipelineState state = PipelineState::kTracking;

  // Stale input → frozen → halted; the e-stop halts.
  const double age = in.t - last_sample_t_;  // since the last accepted sample, or since reset()
  input_age_s_ = age;
  if (in.estop || estopped_) {
    if (!estopped_) add_event(PipelineEvent::Kind::kEstop, "estop", "e-stop: the hand holds its last command for the rest of the run");
    estopped_ = true;
    state = PipelineState::kHalted;
  } else if (age > options_.stale_input_s + options_.halt_after_s) {
    if (!halted_) {
      halted_ = true;
      detector_.reset();
      add_event(PipelineEvent::Kind::kHalt, "halt", "operator input stale: halted until it returns");
    }
    state = PipelineState::kHalted;
  } else if (age > options_.stale_input_s) {
    if (!frozen_) {
      frozen_ = true;
      add_event(PipelineEvent::Kind::kStaleInput, "stale_input", "no operator sample: the hand freezes at the last safe command");
    }
    state = PipelineState::kFrozen;
  } else {
    if (frozen_ || halted_) add_event(PipelineEvent::Kind::kInputResumed, "input_resumed", "operator input resumed");
    frozen_ = halted_ = false;
  }

  // The hand: a device fault, a lost link or a state that stopped coming halts commanding. Drivers latch
  // historic faults in `fault`, which alone does not stop a healthy link; `ready` does.
  if (in.hand) {
    if (!have_hand_ || in.hand->seq != last_hand_seq_) last_hand_seq_ = in.hand->seq, last_hand_t_ = in.t;
    have_hand_ = true;
    if (in.hand->actuators.size() == na) measured_ = in.hand->actuators;
  }
  if (options_.watch_hand) {
    const bool bad = (in.hand && !in.hand->ready) || in.t - last_hand_t_ > options_.hand_stale_s;
    if (bad) {
      if (!hand_bad_)
        add_event(PipelineEvent::Kind::kDriverFault, "driver_fault",
                  "the gripper reports a fault, is not ready or its state stopped: commanding halted");
      hand_bad_ = true;
      state = PipelineState::kHalted;
    } else if (hand_bad_) {
      hand_bad_ = false;
      add_event(PipelineEvent::Kind::kDriverOk, "driver_ok", "the gripper's state is good again");
    }
  }

  // Supervisor → command.
  if (supervisor_) {
    if (state != PipelineState::kTracking) {
      supervisor_->hold_time(in.t);  // frozen or halted: the next step is one period's worth
    } else {
      const SupervisorOutput& out = supervisor_->tick(in.t, target_, requested_mode_);
      step_.planned = out.planned;
      step_.plan_failed = out.plan_failed;
      step_.plan_refused = out.plan_refused;
      state = out.awaiting_plan                           ? PipelineState::kWaitingForPlan
              : out.state == SupervisorState::kTransition ? PipelineState::kTransition
              : out.state == SupervisorState::kBlending   ? PipelineState::kBlending
                                                          : PipelineState::kTracking;
      if (out.mode != last_mode_) {
        step_.mode_switched = true;
        last_mode_ = out.mode;
      }
      step_.commanding = true;
    }
  } else {
    step_.commanding = state == PipelineState::kTracking;
    if (requested_mode_ != last_mode_) step_.mode_switched = true, last_mode_ = requested_mode_;
  }
  step_.state = state;
  step_.hand_mode = last_mode_;
  step_.requested_mode = requested_mode_;
}

}  // namespace telegrasp
