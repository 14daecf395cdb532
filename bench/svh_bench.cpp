// SVH serial driver benchmarks (issue 7): the protocol's frame encode and parse (per call, ns), one
// command + feedback exchange through the pty hand emulator (the driver's per-cycle I/O path: encode
// SET_CONTROL_COMMAND_ALL, write, wait for the reply, parse the feedback; p50/p99/max and frames per
// second), and the control tick's command() + read_state() against a running driver.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "latency.hpp"
#include "support/svh_peer.hpp"
#include "telegrasp/driver/serial_port.hpp"
#include "telegrasp/driver/svh_driver.hpp"
#include "telegrasp/driver/svh_protocol.hpp"
#include "telegrasp/model/loader.hpp"

namespace telegrasp {
namespace {

void BM_SvhEncodeCommandAll(benchmark::State& state) {
  std::array<std::int32_t, kSvhChannels> t{};
  std::array<std::uint8_t, kSvhHostFrameBytes> frame{};
  std::array<std::uint8_t, 64> payload{};
  std::uint8_t index = 0;
  Latency lat;
  timed(state, lat, [&] {
    t[index % kSvhChannels] += 17;
    svh_put_control_command_all(t, payload.data());
    benchmark::DoNotOptimize(svh_encode_frame(index++, SvhCommand::kSetControlCommandAll, 0, payload.data(), 36, frame.data()));
    benchmark::ClobberMemory();
  });
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(kSvhHostFrameBytes));
}
BENCHMARK(BM_SvhEncodeCommandAll);

void BM_SvhParseFeedbackAll(benchmark::State& state) {
  SvhFeedbackAll fb;
  for (int i = 0; i < kSvhChannels; ++i)
    fb.position_ticks[static_cast<size_t>(i)] = -1000 * i, fb.current_ma[static_cast<size_t>(i)] = static_cast<std::int16_t>(i);
  std::uint8_t data[64];
  const std::size_t n = svh_put_feedback_all(fb, data);
  std::array<std::uint8_t, 64 + kSvhFrameOverhead> frame{};
  const std::size_t len = svh_encode_frame(1, SvhCommand::kSetControlCommandAll, 0, data, n, frame.data(), 0);
  SvhParser parser;
  SvhFeedbackAll out;
  Latency lat;
  timed(state, lat, [&] {
    parser.feed(frame.data(), len, [&](const SvhFrameView& f) { svh_parse_feedback_all(f.data, f.length, out); });
    benchmark::DoNotOptimize(out.position_ticks[8]);
  });
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(len));
}
BENCHMARK(BM_SvhParseFeedbackAll);

// One exchange through the pty emulator, as the driver's I/O thread does it.
void BM_SvhCycleThroughPty(benchmark::State& state) {
  test::SvhPeer peer;
  SerialPort port;
  port.open(peer.path());
  SvhParser parser;
  std::array<std::int32_t, kSvhChannels> t{};
  std::array<std::uint8_t, kSvhHostFrameBytes> frame{};
  std::array<std::uint8_t, 64> payload{};
  std::array<std::uint8_t, 512> rx{};
  SvhFeedbackAll fb;
  std::uint8_t index = 0;
  std::int64_t lost = 0;
  Latency lat;
  timed(state, lat, [&] {
    svh_put_control_command_all(t, payload.data());
    const std::uint8_t idx = index;
    index = static_cast<std::uint8_t>((index + 1) % 255);
    const std::size_t len = svh_encode_frame(idx, SvhCommand::kSetControlCommandAll, 0, payload.data(), 36, frame.data());
    port.write_all(frame.data(), len, 0.05);
    bool got = false;
    parser.reset();
    for (int spins = 0; !got && spins < 100; ++spins) {
      const long r = port.read_some(rx.data(), rx.size(), 0.01);
      if (r <= 0) break;
      parser.feed(rx.data(), static_cast<std::size_t>(r), [&](const SvhFrameView& f) {
        if (f.index == idx) got = svh_parse_feedback_all(f.data, f.length, fb);
      });
    }
    if (!got) ++lost;
    benchmark::DoNotOptimize(fb.position_ticks[0]);
  });
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["lost"] = static_cast<double>(lost);
}
BENCHMARK(BM_SvhCycleThroughPty)->UseRealTime()->MinTime(1.0);

// The control tick's side: command() + read_state() while the I/O thread runs at 100 Hz.
void BM_SvhDriverCommandReadState(benchmark::State& state) {
  LoadOptions lo;
  lo.load_meshes = false;
  const HandModel model = load_hand(std::filesystem::path(TELEGRASP_BENCH_ROBOTS_DIR) / "schunk_svh" / "actuation.yaml", lo);
  test::SvhPeer peer;
  SvhDriverOptions o;
  o.device = peer.path();
  SvhDriver driver(model, o);
  driver.start();
  driver.home();
  Eigen::VectorXd a = Eigen::VectorXd::Constant(kSvhChannels, 0.2);
  HandDriverState s;
  driver.read_state(s);
  std::uint64_t k = 0;
  Latency lat;
  timed(state, lat, [&] {
    a[0] = 0.2 + 0.001 * static_cast<double>(++k % 100);
    driver.command(a);
    benchmark::DoNotOptimize(driver.read_state(s));
  });
  state.counters["driver_rate_hz"] = driver.measured_rate_hz();
  driver.stop();
}
BENCHMARK(BM_SvhDriverCommandReadState);

}  // namespace
}  // namespace telegrasp

BENCHMARK_MAIN();
