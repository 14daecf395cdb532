// Kinematics benchmarks: FK of all frames, all fingertip Jacobians, one Robotiq finger IK, one SVH hand IK.
// Each iteration works on the next of 1024 seeded random configurations, so the figures are not one
// lucky point. Run with --benchmark_repetitions=N for median and spread; the *_max counters give the
// worst single call measured with steady_clock inside the loop (tail latency).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <random>

#include "latency.hpp"
#include "telegrasp/kinematics/ik.hpp"
#include "telegrasp/kinematics/kinematics.hpp"
#include "telegrasp/model/loader.hpp"
#include "telegrasp/model/random_actuators.hpp"

namespace telegrasp {
namespace {

const HandModel& hand(const std::string& name) {
  static std::map<std::string, HandModel> cache;
  auto it = cache.find(name);
  if (it == cache.end())
    it = cache.emplace(name, load_hand(std::filesystem::path(TELEGRASP_BENCH_ROBOTS_DIR) / name / "actuation.yaml")).first;
  return it->second;
}

std::vector<Eigen::VectorXd> samples(const HandModel& m, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<Eigen::VectorXd> out;
  for (int k = 0; k < 1024; ++k) {
    Eigen::VectorXd a(m.num_actuators());
    a = random_actuators(m, rng);
    out.push_back(a);
  }
  return out;
}

void BM_ForwardKinematicsAllFrames(benchmark::State& state, const std::string& name) {
  const HandModel& m = hand(name);
  KinematicsData d(m);
  const auto a = samples(m, 1);
  size_t k = 0;
  Latency lat;
  timed(state, lat, [&] {
    actuators_to_joints(m, a[k++ & 1023], d);
    forward_kinematics(m, d);
    benchmark::DoNotOptimize(d.X_BL.back().p.data());
  });
}

void BM_FkAndFingertipJacobians(benchmark::State& state, const std::string& name) {
  const HandModel& m = hand(name);
  KinematicsData d(m);
  const auto a = samples(m, 2);
  size_t k = 0;
  Latency lat;
  timed(state, lat, [&] {
    update_kinematics(m, a[k++ & 1023], d);
    benchmark::DoNotOptimize(d.J_a.data());
  });
}

void BM_RobotiqFingerIk(benchmark::State& state) {
  const HandModel& m = hand("robotiq_3f");
  const FingerIk ik(m, m.find_fingertip("finger_b"), m.find_actuator("finger_b"));
  KinematicsData d(m);
  const auto a = samples(m, 3);
  std::vector<Eigen::Vector3d> targets;
  for (const auto& x : a) {
    update_kinematics(m, x, d);
    targets.push_back(d.p_BF[m.find_fingertip("finger_b")]);
  }
  Eigen::VectorXd x(4);
  size_t k = 0;
  int failed = 0;
  Latency lat;
  timed(state, lat, [&] {
    const size_t i = k++ & 1023;
    x = a[i];
    x[1] = 0.0;  // cold start: the answer is forgotten
    failed += ik.solve(targets[i], x, {1e-5, 60}).status != IkStatus::kSolved;
  });
  state.counters["failed"] = failed;
}

void BM_SvhHandIk(benchmark::State& state) {
  const HandModel& m = hand("schunk_svh");
  HandIk ik(m);
  KinematicsData d(m);
  const auto a = samples(m, 4);
  std::vector<std::vector<IkTarget>> targets;
  for (const auto& x : a) {
    update_kinematics(m, x, d);
    std::vector<IkTarget> t;
    for (int f = 0; f < 5; ++f) t.push_back({f, d.p_BF[f]});
    targets.push_back(t);
  }
  const Eigen::VectorXd home = m.home_actuators();
  Eigen::VectorXd x = home;
  size_t k = 0;
  int failed = 0;
  Latency lat;
  timed(state, lat, [&] {
    x = home;  // cold start from the open hand
    failed += ik.solve(targets[k++ & 1023], x, {1e-5, 60}).status != IkStatus::kSolved;
  });
  state.counters["failed"] = failed;
}

BENCHMARK_CAPTURE(BM_ForwardKinematicsAllFrames, robotiq_3f, std::string("robotiq_3f"));
BENCHMARK_CAPTURE(BM_ForwardKinematicsAllFrames, schunk_svh, std::string("schunk_svh"));
BENCHMARK_CAPTURE(BM_FkAndFingertipJacobians, robotiq_3f, std::string("robotiq_3f"));
BENCHMARK_CAPTURE(BM_FkAndFingertipJacobians, schunk_svh, std::string("schunk_svh"));
BENCHMARK_CAPTURE(BM_FkAndFingertipJacobians, human_hand, std::string("human_hand"));
BENCHMARK(BM_RobotiqFingerIk);
BENCHMARK(BM_SvhHandIk);

}  // namespace
}  // namespace telegrasp

BENCHMARK_MAIN();
