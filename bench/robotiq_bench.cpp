// Robotiq driver benchmarks (issue 7): register encode/decode, and one command + status exchange with
// the libmodbus peer (tests/support/robotiq_peer) on loopback TCP (FC16 + FC04) and over bridged
// pseudo-terminals in RTU framing (FC23) — the link's own cost, without the driver's pacing to the
// device's 100 / 200 Hz. Frames per second = 1 / exchange time.
#include <benchmark/benchmark.h>
#include <modbus.h>

#include <stdexcept>

#include "latency.hpp"
#include "support/robotiq_peer.hpp"
#include "telegrasp/driver/robotiq_registers.hpp"

namespace telegrasp {
namespace {

void BM_RobotiqEncodeDecode(benchmark::State& state) {
  robotiq::Command c;
  c.activate = c.go = c.individual_fingers = c.individual_scissor = true;
  c.position = {10, 20, 30, 137};
  c.speed.fill(255);
  c.force.fill(128);
  robotiq::Registers st{0xB9EA, 0x00BC, 0xBC00, 0, 0, 0, 0, 0};
  std::uint8_t k = 0;
  Latency lat;
  timed(state, lat, [&] {
    c.position[0] = ++k;
    const robotiq::Registers r = robotiq::encode(c);
    st[2] = static_cast<std::uint16_t>(r[1] << 8);
    const robotiq::Status s = robotiq::decode_status(st);
    benchmark::DoNotOptimize(s.position[0]);
  });
}
BENCHMARK(BM_RobotiqEncodeDecode);

void BM_RobotiqExchange(benchmark::State& state) {
  const bool tcp = state.range(0) == 0;
  test::RobotiqPeer peer(tcp ? test::RobotiqPeer::Transport::kTcp : test::RobotiqPeer::Transport::kRtu);
  modbus_t* ctx = tcp ? modbus_new_tcp("127.0.0.1", peer.port()) : modbus_new_rtu(peer.device().c_str(), robotiq::kRtuBaud, 'N', 8, 1);
  modbus_set_slave(ctx, tcp ? robotiq::kTcpUnit : robotiq::kRtuSlave);
  modbus_set_response_timeout(ctx, 0, 200000);
  if (modbus_connect(ctx) != 0) throw std::runtime_error("robotiq_bench: cannot connect to the peer");
  robotiq::Command c;
  c.activate = true;
  c.individual_fingers = c.individual_scissor = true;
  robotiq::Registers cmd = robotiq::encode(c), st{};
  std::int64_t failures = 0;
  Latency lat;
  timed(state, lat, [&] {
    const int n = tcp ? (modbus_write_registers(ctx, 0, robotiq::kRegisters, cmd.data()) == robotiq::kRegisters &&
                                 modbus_read_input_registers(ctx, 0, robotiq::kRegisters, st.data()) == robotiq::kRegisters
                             ? robotiq::kRegisters
                             : -1)
                      : modbus_write_and_read_registers(ctx, robotiq::kRtuCommandAddress, robotiq::kRegisters, cmd.data(),
                                                        robotiq::kRtuStatusAddress, robotiq::kRegisters, st.data());
    if (n != robotiq::kRegisters) ++failures;
    benchmark::DoNotOptimize(st[0]);
  });
  state.counters["exchanges_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["failures"] = static_cast<double>(failures);
  modbus_close(ctx);
  modbus_free(ctx);
}
BENCHMARK(BM_RobotiqExchange)->Arg(0)->Arg(1)->ArgName("rtu")->UseRealTime();

}  // namespace
}  // namespace telegrasp

BENCHMARK_MAIN();
