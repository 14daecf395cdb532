// The teleoperation pipeline: one step per 1 kHz tick through intent, mapping, the supervisor (with the
// planning thread), the safety states and force feedback. Checked: the whole step allocates nothing
// over a session with grasps, mode changes, holds and feedback; every command is within the limits and
// speed limits and collision-free on the independent FCL check; the safety states fire at their
// configured times; grasps are scored by the one rule.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "support/alloc_counter.hpp"
#include "support/independent_check.hpp"
#include "support/test_paths.hpp"
#include "telegrasp/intent/intent_evaluation.hpp"
#include "telegrasp/operator/simulated_operator.hpp"
#include "telegrasp/pipeline/teleop_pipeline.hpp"
#include "telegrasp/planning/async_planner.hpp"

namespace telegrasp {
namespace {

using test::CountAllocations;

// A scenario that says an object is in the hand during every scripted gesture.
class EveryGesture final : public TaskScenario {
 public:
  explicit EveryGesture(const std::vector<GestureLabel>& labels) : labels_(labels) {}
  int object_at(double t) const noexcept override {
    for (size_t i = 0; i < labels_.size(); ++i)
      if (t >= labels_[i].t_close - 0.5 && t <= labels_[i].t_opened) return static_cast<int>(i);
    return -1;
  }
  void grasp_started(int, double) noexcept override { ++started; }
  int started = 0;

 private:
  const std::vector<GestureLabel>& labels_;
};

// A hand state at the command whose tactile cells press (320 counts above the open hand's, 8 N a cell)
// while the operator's hand is more than a third closed in a grasp: an object between the fingers.
void fake_hand_state(const HandModel& m, const Eigen::VectorXd& cmd, bool pressing, double t, HandDriverState& ds) {
  ds.t_s = t;
  ++ds.seq;
  ds.ready = true;
  ds.actuators = cmd;
  ds.tactile_raw.resize(m.fingertips.size());
  for (auto& cells : ds.tactile_raw) cells = pressing ? std::array<int, 4>{{420, 420, 420, 420}} : std::array<int, 4>{{100, 100, 100, 100}};
  ++ds.tactile_seq;
  ds.tactile_t_s = t;
}

class Pipeline : public ::testing::TestWithParam<std::string> {};

TEST_P(Pipeline, WholeStepAllocatesNothingAndKeepsEveryCommandSafe) {
  const auto robot = std::make_shared<const HandModel>(test::bundled(GetParam()));
  const HandModel& m = *robot;
  const HandModel human = test::bundled("human_hand");
  const AllowedCollisions acm = compute_allowed_collisions(m);
  PipelineOptions po;
  po.master = std::make_shared<const HandModel>(test::bundled("haptic_3f"));
  TeleopPipeline pipeline(robot, acm, po);
  AsyncTransitionPlanner async(m, acm);
  pipeline.use_async_planner(&async);
  Rng rng(11);
  SimulatedOperator op(human, OperatorProfile::draw(11), SimulatedOperator::balanced_script(8, rng));
  std::vector<OperatorSample> samples = op.generate();
  for (size_t i = 13; i < samples.size(); i += 211) samples[i].p_D[kIndex].y() = NAN;  // the rejection path too
  EveryGesture scenario(op.labels());
  pipeline.set_scenario(&scenario);
  test::IndependentCheck independent(m, acm);

  const double t0 = samples.front().t;
  ASSERT_TRUE(pipeline.reset(m.home_actuators(), t0));
  HandDriverState ds;
  ds.actuators = m.home_actuators();
  fake_hand_state(m, ds.actuators, false, t0, ds);
  long allocations = 0;
  int grasps = 0, switches = 0, feedbacks = 0, holds = 0, releases = 0, faults = 0, unsafe = 0, over_speed = 0, out_of_limits = 0;
  size_t next = 0;
  Eigen::VectorXd prev = pipeline.command();
  for (long k = 1;; ++k) {
    const double t = t0 + 1e-3 * static_cast<double>(k);
    if (t > samples.back().t + 0.5) break;
    const size_t first = next;
    while (next < samples.size() && samples[next].t <= t) ++next;
    PipelineInput in;
    in.t = t;
    in.samples = std::span<const OperatorSample>(samples.data() + first, next - first);
    in.hand = &ds;
    long n = 0;
    {
      CountAllocations count(CountAllocations::Scope::kThisThread);
      const PipelineStep& st = pipeline.step(in);
      n = count.count();
      for (int e = 0; e < st.num_intent_events; ++e)
        grasps += st.intent_events[static_cast<size_t>(e)].kind == IntentEvent::Kind::kGraspStart;
      switches += st.mode_switched;
      feedbacks += st.feedback_due;
      holds += st.hold_started >= 0;
      releases += st.hold_ended >= 0;
      faults += st.new_fault != SampleFault::kNone;
      if (st.state == PipelineState::kWaitingForPlan) std::this_thread::sleep_for(std::chrono::microseconds(100));
    }
    allocations += n;
    const Eigen::VectorXd& cmd = pipeline.command();
    for (int i = 0; i < m.num_actuators(); ++i) {
      const auto& act = m.actuators[static_cast<size_t>(i)];
      out_of_limits += cmd[i] < act.min - 1e-9 || cmd[i] > act.max + 1e-9;
      over_speed += std::abs(cmd[i] - prev[i]) > act.max_speed * 1e-3 * (1 + 1e-9) + 1e-12;
    }
    if ((cmd - prev).cwiseAbs().maxCoeff() > 0) unsafe += independent.collides(cmd) || independent.collides(0.5 * (cmd + prev));
    prev = cmd;
    fake_hand_state(m, cmd, pipeline.intent().grasping && pipeline.intent().closure > 0.33, t, ds);
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_GE(grasps, 6);
  EXPECT_GE(switches, 2);               // mode changes were planned and executed
  EXPECT_GT(feedbacks, 1000);           // 100 Hz feedback over the session
  EXPECT_GE(holds, 1);                  // pads pressed on a scripted object
  EXPECT_LE(scenario.started, grasps);  // grasp starts within a gesture's window asked the scenario
  EXPECT_GE(scenario.started, grasps - 1);
  EXPECT_GE(releases, 1);
  EXPECT_GE(faults, 1);
  EXPECT_EQ(unsafe, 0);
  EXPECT_EQ(over_speed, 0);
  EXPECT_EQ(out_of_limits, 0);
}

INSTANTIATE_TEST_SUITE_P(Hands, Pipeline, ::testing::Values("robotiq_3f", "schunk_svh"));

std::vector<OperatorSample> still_hand(const HandModel& human, double t_end, double rate_hz) {
  Rng rng(3);
  SimulatedOperator op(human, OperatorProfile::draw(3), SimulatedOperator::balanced_script(1, rng));
  const OperatorSample open = op.generate().front();
  std::vector<OperatorSample> out;
  for (double t = 0.0; t <= t_end; t += 1.0 / rate_hz) {
    OperatorSample s = open;
    s.t = t;
    out.push_back(s);
  }
  return out;
}

TEST(PipelineSafety, StaleInputFreezesThenHaltsAndResumes) {
  const auto robot = std::make_shared<const HandModel>(test::bundled("robotiq_3f"));
  const HandModel human = test::bundled("human_hand");
  PipelineOptions po;
  po.watch_hand = false;
  po.stale_input_s = 0.05;
  po.halt_after_s = 0.2;
  TeleopPipeline p(robot, compute_allowed_collisions(*robot), po);
  ASSERT_TRUE(p.reset(robot->home_actuators(), 0.0));
  const std::vector<OperatorSample> samples = still_hand(human, 2.0, 100.0);
  // Samples until 0.5 s, none until 1.0 s, then again.
  double frozen_at = -1, halted_at = -1, resumed_at = -1;
  int stale_events = 0, halt_events = 0;
  size_t next = 0;
  for (int k = 1; k <= 2000; ++k) {
    const double t = 1e-3 * k;
    const size_t first = next;
    while (next < samples.size() && samples[next].t <= t) ++next;
    PipelineInput in;
    in.t = t;
    if (t < 0.5 || t >= 1.0) in.samples = std::span<const OperatorSample>(samples.data() + first, next - first);
    const PipelineStep& st = p.step(in);
    for (int e = 0; e < st.num_events; ++e) {
      const std::string w = st.events[static_cast<size_t>(e)].what;
      if (w == "stale_input") ++stale_events, frozen_at = t;
      if (w == "halt") ++halt_events, halted_at = t;
      if (w == "input_resumed") resumed_at = t;
    }
    if (st.state == PipelineState::kFrozen || st.state == PipelineState::kHalted) {
      EXPECT_FALSE(st.commanding) << t;
    }
  }
  EXPECT_EQ(stale_events, 1);
  EXPECT_EQ(halt_events, 1);
  // The last sample before the gap is at 0.49 s (100 Hz): frozen once 50 ms passed, halted 200 ms later.
  EXPECT_NEAR(frozen_at, 0.49 + 0.05, 0.0025);
  EXPECT_NEAR(halted_at, 0.49 + 0.25, 0.0025);
  EXPECT_NEAR(resumed_at, 1.0, 0.011);
}

TEST(PipelineSafety, HandNotReadyOrSilentHaltsCommandingAndEstopHalts) {
  const auto robot = std::make_shared<const HandModel>(test::bundled("robotiq_3f"));
  const HandModel human = test::bundled("human_hand");
  PipelineOptions po;
  po.hand_stale_s = 0.1;
  TeleopPipeline p(robot, compute_allowed_collisions(*robot), po);
  ASSERT_TRUE(p.reset(robot->home_actuators(), 0.0));
  const std::vector<OperatorSample> samples = still_hand(human, 1.0, 1000.0);
  HandDriverState ds;
  ds.actuators = robot->home_actuators();
  ds.ready = true;
  int faults = 0, oks = 0;
  for (int k = 1; k <= 900; ++k) {
    const double t = 1e-3 * k;
    PipelineInput in;
    in.t = t;
    in.samples = std::span<const OperatorSample>(&samples[static_cast<size_t>(k)], 1);
    ds.ready = !(t > 0.2 && t < 0.3);  // not ready for 100 ms
    if (t < 0.4 || t > 0.6) ++ds.seq;  // the state stops coming for 200 ms
    in.hand = &ds;
    in.estop = t > 0.8;
    const PipelineStep& st = p.step(in);
    for (int e = 0; e < st.num_events; ++e) {
      const std::string w = st.events[static_cast<size_t>(e)].what;
      faults += w == "driver_fault";
      oks += w == "driver_ok";
    }
    const bool should_halt = (t > 0.2 && t < 0.3) || (t > 0.4 + po.hand_stale_s + 1e-9 && t <= 0.6) || t > 0.8;
    if (std::abs(t - 0.2) > 1.5e-3 && std::abs(t - 0.3) > 1.5e-3 && std::abs(t - 0.5) > 1.5e-3 && std::abs(t - 0.6) > 1.5e-3) {
      EXPECT_EQ(st.state == PipelineState::kHalted, should_halt) << t;
    }
    if (st.state == PipelineState::kHalted) {
      EXPECT_FALSE(st.commanding) << t;
    }
  }
  EXPECT_EQ(faults, 2);
  EXPECT_EQ(oks, 2);
}

IntentEvent start_at(double t_decided, ControlMode mode) {
  IntentEvent e;
  e.kind = IntentEvent::Kind::kGraspStart;
  e.t = t_decided - 0.1;
  e.t_decided = t_decided;
  e.mode = mode;
  return e;
}

GestureLabel label(double t_close, ControlMode mode) {
  GestureLabel l;
  l.mode = mode;
  l.t_close = t_close;
  l.t_onset = t_close + 0.05;
  l.t_closed = t_close + 0.6;
  l.t_open = t_close + 1.2;
  l.t_opened = t_close + 1.8;
  return l;
}

TEST(ScoreGrasps, WindowIsFiftyMillisecondsEarlyToTheOpening) {
  const std::vector<GestureLabel> labels = {label(1.0, ControlMode::kBasic), label(4.0, ControlMode::kPinch),
                                            label(7.0, ControlMode::kRing), label(10.0, ControlMode::kScissor)};
  const std::vector<IntentEvent> starts = {
      start_at(0.96, ControlMode::kBasic),  // 40 ms early: label 0, right mode
      start_at(1.5, ControlMode::kBasic),   // label 0 is taken: spurious
      start_at(3.94, ControlMode::kPinch),  // 60 ms early: outside label 1's window → spurious
      start_at(5.2, ControlMode::kBasic),   // at label 1's opening start: matched, wrong mode
      start_at(8.21, ControlMode::kRing),   // after label 2's opening start (8.2): spurious
  };
  const GraspScore s = score_grasps(starts, labels);
  EXPECT_EQ(s.scripted, 4);
  EXPECT_EQ(s.detected, 5);
  EXPECT_EQ(s.matched, 2);
  EXPECT_EQ(s.correct, 1);
  EXPECT_EQ(s.wrong_mode(), 1);
  EXPECT_EQ(s.missed, 2);
  EXPECT_EQ(s.spurious, 3);
  EXPECT_EQ(s.start_of_label, (std::vector<int>{0, 3, -1, -1}));
  // A run that ended at 9 s: the last gesture (closed at 10.6 s) is not scored.
  const GraspScore early = score_grasps(starts, labels, 9.0);
  EXPECT_EQ(early.scripted, 3);
  EXPECT_EQ(early.missed, 1);
}

}  // namespace
}  // namespace telegrasp
