// Collision benchmarks: discrete self-check, minimum distance with closest pair, per-link clearances,
// and the continuous step check between consecutive commands, at seeded random collision-free
// configurations (and steps of a typical 1 kHz command size). Per-call latency counters: p50_ns,
// p99_ns, max_ns.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>

#include "latency.hpp"
#include "telegrasp/collision/collision_checker.hpp"
#include "telegrasp/model/loader.hpp"
#include "telegrasp/model/random_actuators.hpp"

namespace telegrasp {
namespace {

struct Scene {
  HandModel model;
  AllowedCollisions acm;
  std::unique_ptr<CollisionChecker> cc;
  std::vector<Eigen::VectorXd> free_configs;
};

Scene& scene(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Scene>> cache;
  auto& s = cache[name];
  if (!s) {
    s = std::make_unique<Scene>();
    LoadOptions lo;
    s->model = load_hand(std::filesystem::path(TELEGRASP_BENCH_ROBOTS_DIR) / name / "actuation.yaml", lo);
    s->acm = compute_allowed_collisions(s->model);
    s->cc = std::make_unique<CollisionChecker>(s->model, s->acm);
    std::mt19937 rng(3);
    while (s->free_configs.size() < 512) {
      const Eigen::VectorXd a = random_actuators(s->model, rng);
      if (s->cc->valid(a, 0.0)) s->free_configs.push_back(a);
    }
  }
  return *s;
}

void BM_DiscreteSelfCheck(benchmark::State& state, const std::string& name) {
  Scene& s = scene(name);
  size_t k = 0;
  Latency lat;
  timed(state, lat, [&] {
    s.cc->set_configuration(s.free_configs[k++ & 511]);
    benchmark::DoNotOptimize(s.cc->in_collision(0.001));
  });
}

void BM_MinimumDistance(benchmark::State& state, const std::string& name) {
  Scene& s = scene(name);
  size_t k = 0;
  Latency lat;
  timed(state, lat, [&] {
    s.cc->set_configuration(s.free_configs[k++ & 511]);
    benchmark::DoNotOptimize(s.cc->query(0.001).min_distance_m);
  });
}

void BM_LinkClearances(benchmark::State& state, const std::string& name) {
  Scene& s = scene(name);
  size_t k = 0;
  Latency lat;
  std::vector<LinkClearance> out;
  timed(state, lat, [&] {
    s.cc->set_configuration(s.free_configs[k++ & 511]);
    s.cc->link_clearances(out);
    benchmark::DoNotOptimize(out.data());
  });
}

void BM_StepCheck(benchmark::State& state, const std::string& name) {
  Scene& s = scene(name);
  // Steps of 1 % of each actuator's range from collision-free configurations (fast operator motion at 1 kHz).
  std::vector<Eigen::VectorXd> to;
  std::mt19937 rng(5);
  for (const auto& a : s.free_configs) {
    Eigen::VectorXd b = a;
    for (int i = 0; i < b.size(); ++i) {
      const auto& act = s.model.actuators[static_cast<size_t>(i)];
      b[i] = std::clamp(b[i] + 0.01 * (act.max - act.min) * std::uniform_real_distribution<double>(-1, 1)(rng), act.min, act.max);
    }
    to.push_back(b);
  }
  size_t k = 0;
  Latency lat;
  timed(state, lat, [&] {
    const size_t i = k++ & 511;
    benchmark::DoNotOptimize(s.cc->check_step(s.free_configs[i], to[i], 0.001).safe);
  });
}

BENCHMARK_CAPTURE(BM_DiscreteSelfCheck, robotiq, std::string("robotiq_3f"));
BENCHMARK_CAPTURE(BM_DiscreteSelfCheck, svh, std::string("schunk_svh"));
BENCHMARK_CAPTURE(BM_MinimumDistance, robotiq, std::string("robotiq_3f"));
BENCHMARK_CAPTURE(BM_MinimumDistance, svh, std::string("schunk_svh"));
BENCHMARK_CAPTURE(BM_LinkClearances, robotiq, std::string("robotiq_3f"));
BENCHMARK_CAPTURE(BM_LinkClearances, svh, std::string("schunk_svh"));
BENCHMARK_CAPTURE(BM_StepCheck, robotiq, std::string("robotiq_3f"));
BENCHMARK_CAPTURE(BM_StepCheck, svh, std::string("schunk_svh"));

}  // namespace
}  // namespace telegrasp

BENCHMARK_MAIN();
