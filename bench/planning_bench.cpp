// Transition planning benchmarks: the mode roadmap's online transition from seeded random valid
// configurations to every mode's ready configuration (issue 4 target: ≤ 1 ms p99 Robotiq, ≤ 5 ms p99
// SVH, smoothing and timing included), the roadmap build, and OMPL RRTConnect + simplification for
// the seed's Medium Wrap → Palmar Pinch. Per-call latency counters: p50_ns, p99_ns, max_ns.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>

#include "latency.hpp"
#include "telegrasp/model/loader.hpp"
#include "telegrasp/model/random_actuators.hpp"
#include "telegrasp/planning/mode_roadmap.hpp"

namespace telegrasp {
namespace {

struct Setup {
  HandModel model;
  AllowedCollisions acm;
  std::unique_ptr<TransitionPlanner> planner;
  std::unique_ptr<ModeRoadmap> roadmap;
  std::vector<Eigen::VectorXd> starts;
};

Setup& setup(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Setup>> cache;
  auto& s = cache[name];
  if (!s) {
    s = std::make_unique<Setup>();
    s->model = load_hand(std::filesystem::path(TELEGRASP_BENCH_ROBOTS_DIR) / name / "actuation.yaml", LoadOptions{});
    s->acm = compute_allowed_collisions(s->model);
    s->planner = std::make_unique<TransitionPlanner>(s->model, s->acm);
    s->roadmap = std::make_unique<ModeRoadmap>(*s->planner);
    std::mt19937 rng(11);
    Eigen::VectorXd a(s->model.num_actuators());
    while (s->starts.size() < 200) {
      a = random_actuators(s->model, rng);
      if (s->planner->checker().valid(a, 0.001)) s->starts.push_back(a);
    }
  }
  return *s;
}

void BM_OnlineTransition(benchmark::State& state, const std::string& name) {
  Setup& s = setup(name);
  const int nm = static_cast<int>(s.model.modes.size());
  size_t k = 0;
  int failed = 0;
  Latency lat;
  timed(state, lat, [&] {
    const size_t i = k++;
    const PlanResult p = s.roadmap->transition(s.starts[i % s.starts.size()], s.roadmap->ready(static_cast<int>(i / s.starts.size()) % nm));
    failed += p.status != PlanResult::Status::kSolved;
  });
  state.counters["failed"] = failed;
}

// Every ordered pair of modes, from the ready and from the closed configuration, to the other's ready.
void BM_ModePairTransition(benchmark::State& state, const std::string& name) {
  Setup& s = setup(name);
  std::vector<std::pair<Eigen::VectorXd, Eigen::VectorXd>> pairs;
  const int nm = static_cast<int>(s.model.modes.size());
  for (int a = 0; a < nm; ++a)
    for (int b = 0; b < nm; ++b) {
      if (a != b) pairs.push_back({s.roadmap->ready(a), s.roadmap->ready(b)});
      pairs.push_back({s.roadmap->closed(a), s.roadmap->ready(b)});
    }
  size_t k = 0;
  Latency lat;
  timed(state, lat, [&] {
    const auto& p = pairs[k++ % pairs.size()];
    benchmark::DoNotOptimize(s.roadmap->transition(p.first, p.second).status);
  });
}

void BM_RoadmapBuild(benchmark::State& state, const std::string& name) {
  Setup& s = setup(name);
  Latency lat;
  timed(state, lat, [&] {
    ModeRoadmap r(*s.planner);
    benchmark::DoNotOptimize(r.num_edges());
  });
}

void BM_OmplMediumWrapToPalmarPinch(benchmark::State& state) {
  Setup& s = setup("robotiq_3f");
  const Eigen::VectorXd from = s.roadmap->closed(s.model.find_mode("basic")), to = s.roadmap->closed(s.model.find_mode("pinch"));
  Latency lat;
  timed(state, lat, [&] { benchmark::DoNotOptimize(s.planner->plan(from, to).status); });
}

BENCHMARK_CAPTURE(BM_OnlineTransition, robotiq, std::string("robotiq_3f"));
BENCHMARK_CAPTURE(BM_OnlineTransition, svh, std::string("schunk_svh"));
BENCHMARK_CAPTURE(BM_ModePairTransition, robotiq, std::string("robotiq_3f"));
BENCHMARK_CAPTURE(BM_ModePairTransition, svh, std::string("schunk_svh"));
BENCHMARK_CAPTURE(BM_RoadmapBuild, robotiq, std::string("robotiq_3f"))->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK_CAPTURE(BM_RoadmapBuild, svh, std::string("schunk_svh"))->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_OmplMediumWrapToPalmarPinch)->Unit(benchmark::kMillisecond)->Iterations(20);

}  // namespace
}  // namespace telegrasp

BENCHMARK_MAIN();
