// Force-feedback benchmarks (issue 6): one tactile frame through the estimator (Robotiq, three
// fingertips, two in contact), and the whole feedback tick to the 3-finger master (target ≤ 2 µs median)
// and to a data glove.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>

#include "latency.hpp"
#include "telegrasp/feedback/glove_feedback.hpp"
#include "telegrasp/feedback/master_feedback.hpp"
#include "telegrasp/feedback/tactile_estimator.hpp"
#include "telegrasp/model/loader.hpp"

namespace telegrasp {
namespace {

void BM_TactileEstimatorUpdate(benchmark::State& state) {
  const HandModel m = load_hand(std::filesystem::path(TELEGRASP_BENCH_ROBOTS_DIR) / "robotiq_3f" / "actuation.yaml", LoadOptions{});
  TactileEstimator est(m);
  std::vector<std::array<int, 4>> raw(3, {800, 800, 800, 800});
  est.zero(raw);
  raw[0] = {880, 872, 861, 855};
  raw[2] = {830, 850, 812, 826};
  std::uint64_t seq = 0;
  double t = 0.0;
  Latency lat;
  timed(state, lat, [&] {
    t += 1.0 / 60.0;
    raw[0][seq % 4] ^= 1;  // the readings change every frame
    est.update(t, ++seq, raw);
    benchmark::DoNotOptimize(est.contacts()[0].normal_force_n);
  });
}
BENCHMARK(BM_TactileEstimatorUpdate);

// The feedback ticks' shared input: a zeroed estimator, two fingertips pressed (A and C), the Robotiq
// part-way closed; each frame() changes one cell and finger A a little, as a live stream does.
struct TactileInput {
  explicit TactileInput(const HandModel& robot) : est(robot), raw(3, {800, 800, 800, 800}), a(robot.modes[0].ready) {
    est.zero(raw);
    raw[0] = {880, 872, 861, 855};
    raw[2] = {830, 850, 812, 826};
    a[0] = a[1] = a[2] = 150;
  }
  void frame() {
    t += 0.001;
    raw[0][seq % 4] ^= 1;
    a[0] = 150 + static_cast<double>(seq % 8);
    est.update(t, ++seq, raw);
  }
  TactileEstimator est;
  std::vector<std::array<int, 4>> raw;
  Eigen::VectorXd a;
  std::uint64_t seq = 0;
  double t = 0.0;
};

// One feedback tick, Robotiq → 3-finger master (issue 6 target ≤ 2 µs median): a tactile frame through
// the estimator, the measured configuration's kinematics, J_c^T F_e and the master's forces.
void BM_FeedbackTick(benchmark::State& state) {
  const std::filesystem::path dir(TELEGRASP_BENCH_ROBOTS_DIR);
  const HandModel robot = load_hand(dir / "robotiq_3f" / "actuation.yaml", LoadOptions{});
  const HandModel master = load_hand(dir / "haptic_3f" / "actuation.yaml", LoadOptions{});
  MasterFeedback fb(robot, master);
  TactileInput in(robot);
  Latency lat;
  timed(state, lat, [&] {
    in.frame();
    fb.update(in.a, in.est.contacts(), 0.001);
    benchmark::DoNotOptimize(fb.forces_M()[0].x());
  });
}
BENCHMARK(BM_FeedbackTick);

// One feedback tick, Robotiq → data glove: a tactile frame through the estimator, the measured
// configuration's kinematics, J_c^T F_e, and seed eq. 16 through the human hand's Jacobian at the
// glove's angles (damped pseudo-inverse) to vibration levels.
void BM_GloveFeedbackTick(benchmark::State& state) {
  const std::filesystem::path dir(TELEGRASP_BENCH_ROBOTS_DIR);
  const HandModel robot = load_hand(dir / "robotiq_3f" / "actuation.yaml", LoadOptions{});
  const HandModel human = load_hand(dir / "human_hand" / "actuation.yaml", LoadOptions{});
  GloveFeedback glove(robot, human);
  KinematicsData kin(robot);
  std::vector<Eigen::Vector3d> F_e(robot.fingertips.size()), p_c(robot.fingertips.size());
  Eigen::VectorXd F_q(robot.num_q());
  Eigen::VectorXd q_h = Eigen::VectorXd::Constant(human.num_q(), 0.4);
  TactileInput in(robot);
  Latency lat;
  timed(state, lat, [&] {
    in.frame();
    q_h[3] = 0.4 + 0.001 * static_cast<double>(in.seq % 8);
    update_kinematics(robot, in.a, kin);
    contact_generalized_forces(robot, kin, in.est.contacts(), F_e, p_c, F_q);
    glove.update(F_q, q_h, 0.001);
    benchmark::DoNotOptimize(glove.levels()[0]);
  });
}
BENCHMARK(BM_GloveFeedbackTick);

}  // namespace
}  // namespace telegrasp

BENCHMARK_MAIN();
