// Force-feedback benchmarks (issue 6). So far: one tactile frame through the estimator (Robotiq, three
// fingertips, one of them in contact) — part of the feedback tick, whose whole target is ≤ 2 µs median.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>

#include "feedback/tactile_estimator.hpp"
#include "latency.hpp"
#include "model/loader.hpp"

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

}  // namespace
}  // namespace telegrasp

BENCHMARK_MAIN();
