// Per-sample cost of the teleoperation core: intent detection + mapping + IK, one operator sample in,
// one actuator command out (issue 3 targets on this machine: ≤ 5 µs Robotiq, ≤ 20 µs SVH median).
// The samples are a simulated operator's recording (12 gestures of all four modes at its own rate),
// replayed in a loop, so every mode, the Halt phases and the IK's warm starts are all represented.
// BM_PipelineStep: the whole tick of the service (TeleopPipeline::step) at 1 kHz.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "latency.hpp"
#include "telegrasp/intent/intent_detector.hpp"
#include "telegrasp/mapping/mapper.hpp"
#include "telegrasp/model/loader.hpp"
#include "telegrasp/operator/simulated_operator.hpp"
#include "telegrasp/pipeline/teleop_pipeline.hpp"
#include "telegrasp/planning/async_planner.hpp"

namespace telegrasp {
namespace {

HandModel load(const std::string& name) {
  LoadOptions lo;
  lo.load_meshes = false;
  return load_hand(std::filesystem::path(TELEGRASP_BENCH_ROBOTS_DIR) / name / "actuation.yaml", lo);
}

// The operator's own rate (seed 7: 118 Hz), or a forced rate (the intent refit is O(samples in its
// 100 ms window), so its cost grows with the rate).
std::vector<OperatorSample> make_recording(double rate_hz) {
  const HandModel human = load("human_hand");
  Rng rng(7);
  OperatorProfile p = OperatorProfile::draw(7);
  if (rate_hz > 0) p.rate_hz = rate_hz;
  SimulatedOperator op(human, p, SimulatedOperator::balanced_script(12, rng));
  return op.generate();
}

const std::vector<OperatorSample>& recording() {
  static const std::vector<OperatorSample> samples = make_recording(0.0);
  return samples;
}

const std::vector<OperatorSample>& recording_1khz() {
  static const std::vector<OperatorSample> samples = make_recording(1000.0);
  return samples;
}

void BM_IntentMapIk(benchmark::State& state, const std::string& robot, const std::string& mapper_name) {
  const HandModel hand = load(robot);
  const auto& samples = recording();
  auto mapper = make_mapper(mapper_name, hand);
  IntentDetector det;
  Eigen::VectorXd a = hand.home_actuators();
  size_t k = 0;
  double t_offset = 0.0;
  Latency lat;
  timed(state, lat, [&] {
    if (k == samples.size()) {  // loop the recording with time moving on
      k = 0;
      t_offset += samples.back().t + 0.01;
    }
    OperatorSample s = samples[k++];
    s.t += t_offset;
    const IntentState& st = det.update(s);
    benchmark::DoNotOptimize(mapper->map(s, st, a));
    benchmark::DoNotOptimize(a.data());
  });
}

void BM_IntentOnly(benchmark::State& state, bool at_1khz) {
  const auto& samples = at_1khz ? recording_1khz() : recording();
  IntentDetector det;
  size_t k = 0;
  double t_offset = 0.0;
  Latency lat;
  timed(state, lat, [&] {
    if (k == samples.size()) {
      k = 0;
      t_offset += samples.back().t + 0.01;
    }
    OperatorSample s = samples[k++];
    s.t += t_offset;
    benchmark::DoNotOptimize(det.update(s).area_rate);
  });
}

// One TeleopPipeline step as the service's 1 kHz tick runs it: the operator's samples as their time
// comes (about one tick in eight at 118 Hz), the supervisor (mode changes planned on the planning
// thread), the hand state read back (the command, no tactile contact) and the master feedback.
void BM_PipelineStep(benchmark::State& state, const std::string& robot) {
  const auto hand = std::make_shared<const HandModel>(load(robot));
  const auto& samples = recording();
  const AllowedCollisions acm = compute_allowed_collisions(*hand);
  PipelineOptions po;
  po.master = std::make_shared<const HandModel>(load("haptic_3f"));
  TeleopPipeline pipeline(hand, acm, po);
  AsyncTransitionPlanner async(hand, acm);
  pipeline.use_async_planner(&async);
  const double t0 = samples.front().t;
  pipeline.reset(hand->home_actuators(), t0);
  HandDriverState ds;
  ds.ready = true;
  ds.actuators = hand->home_actuators();
  ds.tactile_raw.assign(hand->fingertips.size(), {{100, 100, 100, 100}});
  OperatorSample s;
  size_t k = 0;
  long tick = 0;
  double t_offset = 0.0;
  Latency lat;
  timed(state, lat, [&] {
    const double t = t0 + 1e-3 * static_cast<double>(++tick);
    if (k == samples.size()) {  // loop the recording with time moving on
      k = 0;
      t_offset = t - t0 + 0.01;
    }
    PipelineInput in;
    in.t = t;
    if (samples[k].t + t_offset <= t) {
      s = samples[k++];
      s.t += t_offset;
      in.samples = std::span<const OperatorSample>(&s, 1);
    }
    ds.t_s = t;
    ++ds.seq;
    ++ds.tactile_seq;
    ds.tactile_t_s = t;
    in.hand = &ds;
    const PipelineStep& st = pipeline.step(in);
    ds.actuators = pipeline.command();
    benchmark::DoNotOptimize(st.state);
  });
}

BENCHMARK_CAPTURE(BM_PipelineStep, robotiq, std::string("robotiq_3f"));
BENCHMARK_CAPTURE(BM_PipelineStep, svh, std::string("schunk_svh"));
BENCHMARK_CAPTURE(BM_IntentOnly, operator_rate, false);
BENCHMARK_CAPTURE(BM_IntentOnly, at_1khz, true);
BENCHMARK_CAPTURE(BM_IntentMapIk, robotiq_contact_sphere, std::string("robotiq_3f"), std::string("contact_sphere"));
BENCHMARK_CAPTURE(BM_IntentMapIk, svh_contact_sphere, std::string("schunk_svh"), std::string("contact_sphere"));
BENCHMARK_CAPTURE(BM_IntentMapIk, robotiq_joint, std::string("robotiq_3f"), std::string("joint"));
BENCHMARK_CAPTURE(BM_IntentMapIk, robotiq_pose, std::string("robotiq_3f"), std::string("pose"));

}  // namespace
}  // namespace telegrasp

BENCHMARK_MAIN();
