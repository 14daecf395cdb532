// End-to-end tick of the teleoperation service (issue 8): the real 1 kHz loop — operator sample →
// intent → mapping → supervisor → the simulated gripper's command, and tactile → feedback → operator —
// with the Robotiq 3F and the Schunk SVH in Bullet, for TELEGRASP_SERVICE_BENCH_S seconds (default 60).
// Reported from the service's own per-tick measurements: work p50 / p99 / max (µs), deadline overruns
// (work longer than the period), and separately the wake-up lateness the OS scheduler adds.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>

#include "telegrasp/runtime/service.hpp"

namespace telegrasp {
namespace {

void BM_ServiceTick(benchmark::State& state) {
  const char* env = std::getenv("TELEGRASP_SERVICE_BENCH_S");
  const double duration = env ? std::atof(env) : 60.0;
  ServiceConfig c;
  c.hand = state.range(0) == 0 ? "robotiq_3f" : "schunk_svh";
  c.duration_s = duration > 0 ? duration : 60.0;
  const auto session = std::filesystem::temp_directory_path() / ("telegrasp_service_bench_" + c.hand + ".log");
  nlohmann::json s;
  std::filesystem::remove(session);
  for (auto _ : state) {
    TeleopService service(c, session);
    s = service.run();
  }
  const auto& t = s["tick"];
  state.counters["work_p50_us"] = t["work_p50_us"].get<double>();
  state.counters["work_p99_us"] = t["work_p99_us"].get<double>();
  state.counters["work_max_us"] = t["work_max_us"].get<double>();
  state.counters["overruns"] = t["overruns"].get<double>();
  state.counters["ticks"] = t["ticks"].get<double>();
  state.counters["late_p50_us"] = t["wake_late_p50_us"].get<double>();
  state.counters["late_p99_us"] = t["wake_late_p99_us"].get<double>();
  state.counters["late_max_us"] = t["wake_late_max_us"].get<double>();
  state.counters["sup_p99_us"] = t["parts_p99_us"]["supervisor"].get<double>();
  state.counters["input_p99_us"] = t["parts_p99_us"]["input_intent_mapping"].get<double>();
  state.counters["feedback_p99_us"] = t["parts_p99_us"]["feedback"].get<double>();
  state.SetLabel(c.hand);
  std::filesystem::remove(session);
  std::filesystem::remove(session.string() + ".summary.json");
}
BENCHMARK(BM_ServiceTick)->Arg(0)->Arg(1)->ArgName("svh")->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace
}  // namespace telegrasp

BENCHMARK_MAIN();
