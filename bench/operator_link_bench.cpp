// Operator-station link benchmarks: the cost of one datagram through the codec (encode +
// crypto_auth; crypto_auth_verify + decode) and round trips on loopback through real sockets and the
// link's receive thread. Per-call p50/p99/max in ns as counters (bench/latency.hpp).
//
//   taskset -c 1 build-op/bench/operator_link_bench --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
//
// Pinned to one core, the round trips include the scheduler switching between the benchmark thread
// and the link's receive thread (the poll loop yields).
#include <benchmark/benchmark.h>

#include <chrono>
#include <thread>

#include "latency.hpp"
#include "telegrasp/operator/udp_link.hpp"

namespace telegrasp {
namespace {

const LinkKey& key() {
  static const LinkKey k = LinkKey::generate();
  return k;
}

OperatorSample sample(double t) {
  OperatorSample s;
  s.t = t;
  for (int f = 0; f < kNumOperatorFingers; ++f) s.set(f, Eigen::Vector3d(0.01 * f, 0.02 + 1e-6 * t, 0.1));
  s.has_glove = true;
  for (int j = 0; j < kNumGloveJoints; ++j) s.glove_q[static_cast<size_t>(j)] = 0.05 * j;
  return s;
}

OperatorFeedback feedback(double t) {
  OperatorFeedback fb;
  fb.t_s = t;
  for (int f = 0; f < 3; ++f) fb.set_force(f, Eigen::Vector3d(0.1 * f, -0.2, 0.3 + 1e-6 * t));
  for (int f = 0; f < 5; ++f) fb.set_vibration(f, f % 5);
  return fb;
}

void BM_EncodeSample(benchmark::State& state) {
  const LinkCodec codec(key());
  const OperatorSample s = sample(1.0);
  LinkBuffer buf{};
  std::uint64_t seq = 0;
  Latency lat;
  timed(state, lat, [&] {
    ++seq;
    benchmark::DoNotOptimize(codec.encode_sample(seq, seq, s, buf));
  });
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * kSampleDatagramBytes));
}
BENCHMARK(BM_EncodeSample);

void BM_DecodeSample(benchmark::State& state) {
  const LinkCodec codec(key());
  LinkBuffer buf{};
  const std::size_t n = codec.encode_sample(1, 1, sample(1.0), buf);
  OperatorSample out;
  LinkHeader h;
  Latency lat;
  timed(state, lat, [&] {
    const DecodeStatus st = codec.decode({buf.data(), n}, h, &out, nullptr);
    benchmark::DoNotOptimize(st);
    benchmark::DoNotOptimize(out.t);
  });
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * kSampleDatagramBytes));
}
BENCHMARK(BM_DecodeSample);

// A forged datagram costs the receiver one verification (rejected before any parsing).
void BM_RejectForgedSample(benchmark::State& state) {
  const LinkCodec codec(key());
  LinkBuffer buf{};
  const std::size_t n = codec.encode_sample(1, 1, sample(1.0), buf);
  buf[30] ^= 1;
  OperatorSample out;
  LinkHeader h;
  Latency lat;
  timed(state, lat, [&] { benchmark::DoNotOptimize(codec.decode({buf.data(), n}, h, &out, nullptr)); });
}
BENCHMARK(BM_RejectForgedSample);

void BM_EncodeFeedback(benchmark::State& state) {
  const LinkCodec codec(key());
  const OperatorFeedback fb = feedback(1.0);
  LinkBuffer buf{};
  std::uint64_t seq = 0;
  Latency lat;
  timed(state, lat, [&] {
    ++seq;
    benchmark::DoNotOptimize(codec.encode_feedback(seq, seq, fb, buf));
  });
}
BENCHMARK(BM_EncodeFeedback);

void BM_DecodeFeedback(benchmark::State& state) {
  const LinkCodec codec(key());
  LinkBuffer buf{};
  const std::size_t n = codec.encode_feedback(1, 1, feedback(1.0), buf);
  OperatorFeedback out;
  LinkHeader h;
  Latency lat;
  timed(state, lat, [&] {
    benchmark::DoNotOptimize(codec.decode({buf.data(), n}, h, nullptr, &out));
    benchmark::DoNotOptimize(out.t_s);
  });
}
BENCHMARK(BM_DecodeFeedback);

struct LoopbackPair {
  UdpOperatorLink link;
  OperatorStationClient client;
  static UdpLinkOptions link_options() {
    UdpLinkOptions o;
    o.key = key();
    return o;
  }
  static StationClientOptions client_options(std::uint16_t port) {
    StationClientOptions o;
    o.key = key();
    o.service_port = port;
    return o;
  }
  LoopbackPair() : link(link_options()), client(client_options(start_link(link))) {}
  static std::uint16_t start_link(UdpOperatorLink& l) {
    l.start();
    return l.local_port();
  }
  // Waits (yielding) until the link has a new sample; false after 1 s.
  bool await_sample(OperatorSample& out) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(1);
    while (!link.poll(out)) {
      if (std::chrono::steady_clock::now() > end) return false;
      std::this_thread::yield();
    }
    return true;
  }
};

// Station → service: client.send_sample() until link.poll() returns it.
void BM_LoopbackSampleOneWay(benchmark::State& state) {
  LoopbackPair p;
  OperatorSample s = sample(0.0), out;
  double t = 0.0;
  Latency lat;
  timed(state, lat, [&] {
    s.t = (t += 0.001);
    p.client.send_sample(s);
    if (!p.await_sample(out)) state.SkipWithError("sample lost on loopback");
  });
  state.counters["auth_failed"] = static_cast<double>(p.link.counters().auth_failed);
}
BENCHMARK(BM_LoopbackSampleOneWay)->UseRealTime();

// The full round trip: client sends a sample → link.poll() sees it → link.send_feedback() → the
// client receives the feedback.
void BM_LoopbackRoundTrip(benchmark::State& state) {
  LoopbackPair p;
  OperatorSample s = sample(0.0), out;
  OperatorFeedback fb = feedback(0.0), back;
  double t = 0.0;
  Latency lat;
  timed(state, lat, [&] {
    s.t = fb.t_s = (t += 0.001);
    p.client.send_sample(s);
    if (!p.await_sample(out)) state.SkipWithError("sample lost on loopback");
    p.link.send_feedback(fb);
    if (!p.client.receive_feedback(back, 1.0)) state.SkipWithError("feedback lost on loopback");
  });
  state.counters["replayed"] = static_cast<double>(p.link.counters().replayed);
}
BENCHMARK(BM_LoopbackRoundTrip)->UseRealTime();

}  // namespace
}  // namespace telegrasp

BENCHMARK_MAIN();
