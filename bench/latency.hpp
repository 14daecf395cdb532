// Per-call latency for the benchmarks: each call timed with steady_clock inside the benchmark loop,
// reported as counters p50_ns, p99_ns and max_ns (the clock read costs ~25 ns and is included).
#pragma once

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <vector>

namespace telegrasp {

// Records per-call latency percentiles as counters (p50, p99, max in ns).
class Latency {
 public:
  void add(double ns) { ns_.push_back(ns); }
  void report(benchmark::State& state) {
    if (ns_.empty()) return;
    std::sort(ns_.begin(), ns_.end());
    auto at = [&](double q) { return ns_[std::min(ns_.size() - 1, static_cast<size_t>(q * ns_.size()))]; };
    state.counters["p50_ns"] = at(0.50);
    state.counters["p99_ns"] = at(0.99);
    state.counters["max_ns"] = ns_.back();
  }

 private:
  std::vector<double> ns_;
};

template <class F>
void timed(benchmark::State& state, Latency& lat, F&& f) {
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    lat.add(std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count());
  }
  lat.report(state);
}

}  // namespace telegrasp
