// bench_arm: round trip per command through Boost.Asio serial_port against
// PtySim on a pseudo-terminal (with the AX-12A's default 500 us return delay,
// and without it), SYNC_WRITE send time, parser throughput, IK per point.
#include <benchmark/benchmark.h>

#include <atomic>
#include <random>
#include <thread>

#include "jig/arm/bus.hpp"
#include "jig/arm/config.hpp"
#include "jig/arm/control_table.hpp"
#include "jig/arm/kinematics.hpp"
#include "jig/arm/parser.hpp"
#include "jig/arm/sim.hpp"

using namespace jig::arm;

namespace {
// A PtySim served on a thread for the lifetime of one benchmark.
struct Served {
  PtySim sim;
  std::atomic<bool> stop{false};
  std::thread thread;
  explicit Served(bool return_delay) : sim(options(return_delay)), thread([this] { sim.serve(stop); }) {}
  ~Served() {
    stop = true;
    thread.join();
  }
  static SimOptions options(bool return_delay) {
    SimOptions o;
    o.return_delay = return_delay;
    return o;
  }
};

template <class F>
void round_trip(benchmark::State& state, F&& command) {
  Served served(state.range(0) != 0);
  auto port = open_serial(served.sim.path());
  BusOptions bo;
  bo.timeout = std::chrono::milliseconds(50);
  Bus bus(*port, bo);
  long failures = 0;
  for (auto _ : state) {
    const BusResult r = command(bus);
    failures += !r.ok();
  }
  state.counters["failures"] = static_cast<double>(failures);
  state.counters["return_delay_us"] = state.range(0) ? 500 : 0;
}
}  // namespace

static void BM_PtyPing(benchmark::State& state) {
  round_trip(state, [](Bus& bus) { return bus.ping(1); });
}
BENCHMARK(BM_PtyPing)->Arg(1)->Arg(0)->UseRealTime()->Unit(benchmark::kMicrosecond);

static void BM_PtyReadPoll17Bytes(benchmark::State& state) {
  round_trip(state, [](Bus& bus) { return bus.read(3, reg::goal_position, 17); });
}
BENCHMARK(BM_PtyReadPoll17Bytes)->Arg(1)->Arg(0)->UseRealTime()->Unit(benchmark::kMicrosecond);

static void BM_PtyWriteGoal(benchmark::State& state) {
  int g = 500;
  round_trip(state, [&g](Bus& bus) {
    g = g == 500 ? 520 : 500;
    const std::uint8_t d[] = {lo(g), hi(g)};
    return bus.write(2, reg::goal_position, d);
  });
}
BENCHMARK(BM_PtyWriteGoal)->Arg(1)->Arg(0)->UseRealTime()->Unit(benchmark::kMicrosecond);

static void BM_PtySyncWrite5Servos(benchmark::State& state) {
  std::vector<SyncEntry> e;
  for (std::uint8_t id = 1; id <= 5; ++id) e.push_back({id, {lo(512), hi(512), 100, 0}});
  round_trip(state, [&e](Bus& bus) { return bus.sync_write(reg::goal_position, 4, e); });
}
BENCHMARK(BM_PtySyncWrite5Servos)->Arg(1)->UseRealTime()->Unit(benchmark::kMicrosecond);

static void BM_ParserThroughput(benchmark::State& state) {
  std::mt19937 rng(1);
  Bytes stream;
  while (stream.size() < 1 << 16) {
    for (int g = 0; g < 5; ++g) stream.push_back(static_cast<std::uint8_t>(rng()));
    Bytes p(rng() % 20);
    for (auto& b : p) b = static_cast<std::uint8_t>(rng());
    const Bytes pkt = encode_status(static_cast<std::uint8_t>(rng() % 254), 0, p);
    stream.insert(stream.end(), pkt.begin(), pkt.end());
  }
  std::size_t packets = 0;
  for (auto _ : state) {
    PacketParser parser(StreamKind::status);
    for (std::size_t i = 0; i < stream.size(); i += 64) {
      parser.feed(std::span(stream).subspan(i, std::min<std::size_t>(64, stream.size() - i)));
      while (auto f = parser.next()) packets += f->checksum_ok;
    }
  }
  benchmark::DoNotOptimize(packets);
  state.SetBytesProcessed(static_cast<long>(state.iterations() * stream.size()));
}
BENCHMARK(BM_ParserThroughput);

static void BM_InverseKinematics(benchmark::State& state) {
  const ArmConfig arm = read_arm_config(std::string(JIG_DATASETS) + "/arm/arm.json");
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(0, 200), uy(-50, 120);
  double sum = 0;
  for (auto _ : state) {
    const auto r = inverse_kinematics(arm, {ux(rng), uy(rng), 10, 0}, false);
    sum += r.q[1];
  }
  benchmark::DoNotOptimize(sum);
}
BENCHMARK(BM_InverseKinematics);

BENCHMARK_MAIN();
